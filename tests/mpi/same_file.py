#!/usr/bin/env python3
"""Whether two csgen graph files are the same apart from timing statistics:
every field equal as written (numbers compared as their text), with only the
stats entries named seconds* left out (wherever they are under "stats").
Prints the first difference; exit 0 when the same, 1 otherwise.

Usage: same_file.py A.json B.json
"""
import json
import sys


def without_timing(node):
    if isinstance(node, dict):
        return {k: without_timing(v) for k, v in node.items() if not k.startswith("seconds")}
    if isinstance(node, list):
        return [without_timing(v) for v in node]
    return node


def load(path):
    with open(path) as f:
        d = json.load(f, parse_float=str, parse_int=str)  # (the text as written)
    d["stats"] = without_timing(d.get("stats", {}))
    return d


def first_difference(a, b, where="$"):
    if type(a) is not type(b):
        return where
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}.{k}"
            d = first_difference(a[k], b[k], f"{where}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where} (length {len(a)} against {len(b)})"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{where}: {str(a)[:80]} against {str(b)[:80]}"


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    d = first_difference(load(sys.argv[1]), load(sys.argv[2]))
    if d:
        print("differs at", d)
        return 1
    print("same file apart from timing statistics")
    return 0


if __name__ == "__main__":
    sys.exit(main())
