#!/usr/bin/env python3
"""Complexity report and gate (issue: staged orchestrators).

Runs lizard over the orchestrating code and prints, per folder, the number of functions, the
mean and worst cyclomatic complexity (CCN) and lines of code (NLOC); then every function over
the limits. Exits 1 when a function in a gated folder is over CCN 15 or 80 lines (lizard's
length, which bounds its NLOC too), or when
explore_step is over its own limit (30 lines, CCN 8). The SIMD and reference kernel bodies
(gap8_accel/src/kernels, gap8_accel/src/x86) are reported but not gated, as CMSIS-NN's long
kernels are not.

  tools/ci/lizard_check.py [--lizard PATH]
"""
import argparse
import csv
import io
import os
import subprocess
import sys

GATED = ["stm32_host", "common", "sim_host", "gap8_accel/src/engine", "gap8_accel/port", "tools"]
REPORTED = ["gap8_accel/src/kernels", "gap8_accel/src/x86"]
CCN_MAX = 15
LENGTH_MAX = 80
# (function, max length in lines, max CCN): the firmware step must stay a list of stages.
SPECIAL = [("explore_step", 30, 8)]


def run_lizard(lizard, folders):
    out = subprocess.run([lizard, "--csv", *folders], check=True, capture_output=True, text=True)
    rows = []
    for r in csv.reader(io.StringIO(out.stdout)):
        if len(r) < 11:
            continue
        rows.append({"nloc": int(r[0]), "ccn": int(r[1]), "length": int(r[4]), "file": r[6],
                     "name": r[7], "line": int(r[9])})
    return rows


def folder_of(path, folders):
    best = ""
    for f in folders:
        if (path == f or path.startswith(f + "/")) and len(f) > len(best):
            best = f
    return best


def print_table(rows, folders):
    print(f"{'folder':<26} {'functions':>9} {'mean CCN':>8} {'max CCN':>7} {'max lines':>9}")
    for f in folders:
        sel = [r for r in rows if folder_of(r["file"], folders) == f]
        if not sel:
            continue
        mean = sum(r["ccn"] for r in sel) / len(sel)
        print(f"{f:<26} {len(sel):>9} {mean:>8.2f} {max(r['ccn'] for r in sel):>7} "
              f"{max(r['length'] for r in sel):>9}")
    if rows:
        print(f"{'all':<26} {len(rows):>9} {sum(r['ccn'] for r in rows) / len(rows):>8.2f}")


def over_limits(rows):
    return [r for r in rows if r["ccn"] > CCN_MAX or r["length"] > LENGTH_MAX]


def special_failures(rows):
    bad = []
    for name, max_len, max_ccn in SPECIAL:
        for r in rows:
            if r["name"] == name and (r["length"] > max_len or r["ccn"] > max_ccn):
                bad.append(f"{r['file']}:{r['line']}: {name}: {r['length']} lines, CCN "
                           f"{r['ccn']} (limit {max_len} lines, CCN {max_ccn})")
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lizard", default="lizard", help="lizard executable")
    args = ap.parse_args()
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    gated = run_lizard(args.lizard, GATED)
    reported = run_lizard(args.lizard, REPORTED)
    print(f"lizard: limits CCN {CCN_MAX}, {LENGTH_MAX} lines")
    print_table(gated + reported, GATED + REPORTED)
    for label, rows in (("gated", gated), ("kernel bodies, not gated", reported)):
        over = over_limits(rows)
        print(f"\nover the limits ({label}): {len(over)}")
        for r in sorted(over, key=lambda r: (-r["ccn"], r["file"])):
            print(f"  {r['file']}:{r['line']}: {r['name']}: CCN {r['ccn']}, {r['length']} lines, "
                  f"{r['nloc']} NLOC")
    bad = special_failures(gated)
    for b in bad:
        print("  " + b)
    failed = len(over_limits(gated)) + len(bad)
    print(f"\nlizard: {failed} gated function(s) over the limits")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
