#!/usr/bin/env python3
"""Compares two metrics.json files, or every metrics.json under two results folders, number by
number: numbers equal to a relative tolerance (default 1e-9), everything else exactly. Wall-time
keys are ignored (wall_seconds, wall_s, real_time_factor, and the identification's stage timings
`seconds`). Lists what differs, and what one side has and the other has not.

usage: compare_metrics.py A B [--rtol 1e-9] [--ignore KEY ...] [--max-lines N]
exit status: 0 when every value both sides have agrees, 1 otherwise (keys only one side has are
listed, and count as a difference only with --strict).
"""
import argparse
import json
import math
import os
import re
import sys

IGNORED = {"wall_seconds", "wall_s", "real_time_factor", "seconds"}


def files_of(root):
    if os.path.isfile(root):
        return {"": root}
    found = {}
    for folder, _, names in os.walk(root):
        if "metrics.json" in names:
            rel = os.path.relpath(os.path.join(folder, "metrics.json"), root)
            found[rel] = os.path.join(folder, "metrics.json")
    return found


class Diff:
    def __init__(self, rtol, ignored):
        self.rtol = rtol
        self.ignored = ignored
        self.values = 0       # leaves compared
        self.different = []   # (path, a, b, relative difference)
        self.only_a = []
        self.only_b = []
        self.largest = 0.0  # largest relative difference of the numbers that agree

    def compare(self, a, b, path):
        if isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b)):
                if k in self.ignored:
                    continue
                p = f"{path}.{k}" if path else k
                if k not in b:
                    self.only_a.append(p)
                elif k not in a:
                    self.only_b.append(p)
                else:
                    self.compare(a[k], b[k], p)
            return
        if isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                self.different.append((path, f"{len(a)} entries", f"{len(b)} entries", math.inf))
            for i, (x, y) in enumerate(zip(a, b)):
                self.compare(x, y, f"{path}[{i}]")
            return
        self.values += 1
        number = (int, float)
        if isinstance(a, number) and isinstance(b, number) and not isinstance(a, bool) and not isinstance(b, bool):
            scale = max(abs(a), abs(b))
            rel = 0.0 if a == b else abs(a - b) / scale
            if rel > self.rtol:
                self.different.append((path, a, b, rel))
            else:
                self.largest = max(self.largest, rel)
        elif a != b:
            self.different.append((path, a, b, math.inf))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--ignore", nargs="*", default=[], help="more keys to ignore")
    ap.add_argument("--max-lines", type=int, default=60, help="differences listed per file")
    ap.add_argument("--strict", action="store_true", help="keys only one side has count as differences")
    args = ap.parse_args()
    fa, fb = files_of(args.a), files_of(args.b)
    if not fa or not fb:
        sys.exit(f"compare_metrics: no metrics.json in {args.a if not fa else args.b}")
    if "" in fa or "" in fb:  # a file on either side: compare those two
        fa, fb = {"metrics.json": next(iter(fa.values()))}, {"metrics.json": next(iter(fb.values()))}
    failed = False
    for rel in sorted(set(fa) | set(fb)):
        if rel not in fb:
            print(f"{rel}: only in {args.a}")
            failed |= args.strict
            continue
        if rel not in fa:
            print(f"{rel}: only in {args.b}")
            failed |= args.strict
            continue
        d = Diff(args.rtol, IGNORED | set(args.ignore))
        d.compare(json.load(open(fa[rel])), json.load(open(fb[rel])), "")
        status = "same" if not d.different else f"{len(d.different)} differ"
        print(f"{rel}: {d.values} values compared, {status} (rtol {args.rtol:g}; largest relative difference "
              f"of the others {d.largest:.1e}); {len(d.only_a)} keys only in A, {len(d.only_b)} only in B")
        for path, x, y, rel_diff in d.different[: args.max_lines]:
            extra = "" if math.isinf(rel_diff) else f"  (rel {rel_diff:.2e})"
            print(f"  differs {path}: {x!r} vs {y!r}{extra}")
        if len(d.different) > args.max_lines:
            print(f"  ... and {len(d.different) - args.max_lines} more")
        for label, keys in (("only in A", d.only_a), ("only in B", d.only_b)):
            if keys:
                shown = ", ".join(sorted(set(re.sub(r"\[\d+\]", "[]", k) for k in keys))[:20])
                print(f"  {label}: {len(keys)} keys, e.g. {shown}")
        failed |= bool(d.different) or (args.strict and bool(d.only_a or d.only_b))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
