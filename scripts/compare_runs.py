#!/usr/bin/env python3
"""Compares the non-timing columns of two results folders' runs.csv (CONTRACT.md section 7: rows
sorted by variant and pair_id, the timing columns (*_ms, *_ms_*) left out). Exit 0 when identical, 1 otherwise,
listing the first differences. Usage: compare_runs.py DIR_A DIR_B [--ignore COL,...]"""
import csv
import sys


def rows(folder, ignore):
    with open(folder + "/runs.csv", newline="") as f:
        data = list(csv.DictReader(f))
    keep = [c for c in (data[0].keys() if data else []) if not (c.endswith("_ms") or "_ms_" in c) and c not in ignore]
    return {(r["variant"], int(r["pair_id"])): {c: r[c] for c in keep} for r in data}


def main():
    args = sys.argv[1:]
    ignore = set()
    if "--ignore" in args:
        i = args.index("--ignore")
        ignore = set(args[i + 1].split(","))
        del args[i:i + 2]
    if len(args) != 2:
        print(__doc__)
        return 2
    a, b = rows(args[0], ignore), rows(args[1], ignore)
    diffs = []
    for key in sorted(set(a) | set(b)):
        if key not in a or key not in b:
            diffs.append(f"{key}: only in {'B' if key not in a else 'A'}")
            continue
        for c in a[key]:
            if a[key][c] != b[key].get(c):
                diffs.append(f"{key} {c}: {a[key][c]!r} != {b[key].get(c)!r}")
    print(f"compare_runs: {len(a)} / {len(b)} rows, {len(diffs)} differing fields")
    for d in diffs[:20]:
        print("  " + d)
    return 0 if not diffs else 1


if __name__ == "__main__":
    sys.exit(main())
