#!/usr/bin/env python3
"""Whether two csgen graph files hold the same graph: every field equal
except the timings and the search's own effort counters (how many candidate
paths each variant family tried, tracked or gave up early), which a faster
search changes without changing the graph. Prints the first differing
top-level fields and stats entries; exit 0 when the same, 1 otherwise.

With --structure, the transitions' witness paths (their pieces) and the
piece and Krawczyk-test counters may differ too: the same states, regions
and transitions, certified by other pieces (a change to how paths are cut
into certified pieces).

Usage: bench/same_graph.py [--structure] A.json B.json
"""
import json
import sys

EFFORT = ("seconds", "tried", "tracked", "ended_not_free", "failed_before_tracking")


def comparable(path, structure):
    with open(path) as f:
        d = json.load(f)
    st = d.get("stats", {})
    if structure:
        for t in d.get("transitions", []):
            t.pop("certificate", None)
        st.pop("krawczyk", None)
        st.get("witness", {}).pop("pieces", None)
    st.pop("seconds", None)
    for k in ("seconds_certify", "seconds_search"):
        st.get("witness", {}).pop(k, None)
    for family in st.get("search_variants", {}).values():
        for k in EFFORT:
            family.pop(k, None)
    return d


def main():
    args = sys.argv[1:]
    structure = "--structure" in args
    args = [a for a in args if a != "--structure"]
    if len(args) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    a, b = comparable(args[0], structure), comparable(args[1], structure)
    if a == b:
        print("same graph")
        return 0
    for k in sorted(set(a) | set(b)):
        if a.get(k) != b.get(k):
            print("differs:", k)
            if k == "stats":
                for kk in sorted(set(a[k]) | set(b.get(k, {}))):
                    if a[k].get(kk) != b[k].get(kk):
                        print("  stats.%s: %s | %s" % (kk, str(a[k].get(kk))[:160], str(b[k].get(kk))[:160]))
    return 1


if __name__ == "__main__":
    sys.exit(main())
