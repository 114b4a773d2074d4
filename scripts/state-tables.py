#!/usr/bin/env python3
"""The "Every state, by CF" section of docs/paper-comparison.md, from a graph
file: a table of the states with the most PCs, lists by dimension for the
others. Usage: scripts/state-tables.py paper.json > section.md"""
import json
import sys
from collections import defaultdict


def pc_type(pc):
    a, b = pc.split("-")
    return a[0] + "-" + b[0]


def main(path):
    with open(path) as f:
        graph = json.load(f)
    by_card = defaultdict(list)
    for s in graph["states"]:
        by_card[len(s["cf"])].append(s)
    top = max(by_card)
    out = []
    for card in sorted(by_card, reverse=True):
        states = sorted(by_card[card], key=lambda s: s["cf"])
        noun = "PC" if card == 1 else "PCs"
        out.append(f"### {card} {noun} ({len(states)} states)\n")
        if card == top:
            out.append("| id | CF | dimension | PC types |")
            out.append("|---|---|---|---|")
            for s in states:
                cf = "{" + ", ".join(s["cf"]) + "}"
                types = " + ".join(sorted(pc_type(p) for p in s["cf"]))
                out.append(f"| {s['id']} | {cf} | {s['dimension']} | {types} |")
        else:
            by_dim = defaultdict(list)
            for s in states:
                by_dim[s["dimension"]].append("`{" + ", ".join(s["cf"]) + "}`")
            for d in sorted(by_dim):
                out.append(f"- dimension {d} ({len(by_dim[d])}): " + " ".join(by_dim[d]))
        out.append("")
    print("\n".join(out).rstrip())


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
