#!/usr/bin/env python3
"""Statement (line) and branch coverage of the flight module's sources from gcov.

Run by tools/coverage.sh after the instrumented flight-only build (build/coverage) has run
its tests. Reads every .gcda of the build through `gcov --json-format --stdout` (gcc 12),
keeps flight/src/*.cpp, flight/include/pinpoint/flight/*.hpp and flight/fc/*.cpp when the
tests reach it (not tests/, not the generated weight headers), merges the translation
units, prints a table per file and the totals, writes BUILD/coverage.csv and lists the
uncovered lines and branches as file:line. Python 3 standard library only.

Lines: a line is covered when any translation unit or template instantiation executed it.
Branches: each branch of each instantiation counts (the float and fixed-point code are
different machine code and both fly); branches gcov marks as exception edges are left
out (flight code is built with -fno-exceptions; in the test programs they are the
calls that could throw). Inline functions that no test program emits are invisible to
gcov (no line counted at all), as with any gcov-based tool.

MC/DC is not measured: gcc 12's gcov has no condition coverage (gcc 14 adds
-fcondition-coverage) and the installed clang-14 has no -fcoverage-mcdc (clang 18 adds it).
"""
import csv
import json
import os
import re
import subprocess
import sys
from collections import defaultdict

TARGET_LINES = 98.0
TARGET_BRANCHES = 95.0
KEEP = re.compile(r"^flight/(src/[^/]+\.cpp|include/pinpoint/flight/[^/]+\.hpp|fc/[^/]+\.cpp)$")


def gcov_json(gcda, build):
    """The gcov JSON documents of one .gcda (one per line of gcov's output)."""
    out = subprocess.run(["gcov", "--json-format", "--stdout", "--branch-probabilities", gcda], cwd=build,
                         capture_output=True, text=True, check=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def collect(build, root):
    """(lines, branches): {(file, line): executed}, {(file, line, function, index): taken}."""
    lines, branches = defaultdict(bool), defaultdict(bool)
    for d, _, names in os.walk(build):
        for name in (n for n in names if n.endswith(".gcda")):
            for doc in gcov_json(os.path.join(d, name), build):
                for f in doc["files"]:
                    rel = os.path.relpath(os.path.realpath(os.path.join(build, f["file"])), root)
                    if KEEP.match(rel):
                        add_file(rel, f["lines"], lines, branches)
    return lines, branches


def add_file(rel, entries, lines, branches):
    for e in entries:
        key = (rel, e["line_number"])
        lines[key] |= e["count"] > 0
        real = [b for b in e["branches"] if not b["throw"]]
        for i, b in enumerate(real):
            branches[key + (e.get("function_name", ""), i)] |= b["count"] > 0


def per_file(lines, branches):
    """{file: [lines covered, lines total, branches covered, branches total]}."""
    table = defaultdict(lambda: [0, 0, 0, 0])
    for (f, _), hit in lines.items():
        table[f][0] += hit
        table[f][1] += 1
    for (f, *_), hit in branches.items():
        table[f][2] += hit
        table[f][3] += 1
    return table


def reached(table, lines):
    """fc/ counts only when a test executes any of it."""
    hit = {f for (f, _), h in lines.items() if h}
    return {f: v for f, v in table.items() if not f.startswith("flight/fc/") or f in hit}


def pct(a, b):
    return 100.0 * a / b if b else 100.0


def print_table(table, out_csv):
    rows, tot = [], [0, 0, 0, 0]
    fmt = "{:<46} {:>7}/{:<6} {:>6.1f}%  {:>6}/{:<6} {:>6.1f}%"
    print("{:<46} {:>14} {:>7}  {:>13} {:>7}".format("file", "lines", "", "branches", ""))
    for f in sorted(table):
        lc, lt, bc, bt = table[f]
        tot = [x + y for x, y in zip(tot, table[f])]
        rows.append([f, lc, lt, f"{pct(lc, lt):.2f}", bc, bt, f"{pct(bc, bt):.2f}"])
        print(fmt.format(f, lc, lt, pct(lc, lt), bc, bt, pct(bc, bt)))
    print(fmt.format("TOTAL", tot[0], tot[1], pct(tot[0], tot[1]), tot[2], tot[3], pct(tot[2], tot[3])))
    rows.append(["TOTAL", tot[0], tot[1], f"{pct(tot[0], tot[1]):.2f}", tot[2], tot[3], f"{pct(tot[2], tot[3]):.2f}"])
    with open(out_csv, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["file", "lines_covered", "lines_total", "line_pct",
                    "branches_covered", "branches_total", "branch_pct"])
        w.writerows(rows)
    return pct(tot[0], tot[1]), pct(tot[2], tot[3])


def print_uncovered(table, lines, branches):
    print("\nuncovered lines (file:line):")
    for f, n in sorted(k for k, h in lines.items() if not h and k[0] in table):
        print(f"  {f}:{n}")
    missed = defaultdict(lambda: [0, 0])
    for (f, n, *_), hit in branches.items():
        if f in table:
            missed[(f, n)][0] += not hit
            missed[(f, n)][1] += 1
    print("\nlines with branches not taken (file:line: not taken/branches over all instantiations):")
    for (f, n), (m, t) in sorted(missed.items()):
        if m:
            print(f"  {f}:{n}: {m}/{t}")


def main():
    build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build/coverage")
    root = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else ".")
    lines, branches = collect(build, root)
    table = reached(per_file(lines, branches), lines)
    if not table:
        sys.exit("coverage.py: no .gcda data of flight/ sources under " + build)
    fc = {os.path.relpath(os.path.join(d, n), root) for d, _, ns in os.walk(os.path.join(root, "flight/fc"))
          for n in ns if n.endswith(".cpp")}
    skipped = sorted(({f for f, _ in lines} | fc) - set(table))
    line_pct, branch_pct = print_table(table, os.path.join(build, "coverage.csv"))
    if skipped:
        print("not reached by the flight tests, left out: " + ", ".join(skipped))
    print_uncovered(table, lines, branches)
    print(f"\nwritten: {os.path.join(build, 'coverage.csv')}")
    print("MC/DC: not measured (gcc 12 gcov has no condition coverage; clang-14 has no -fcoverage-mcdc)")
    ok = line_pct >= TARGET_LINES and branch_pct >= TARGET_BRANCHES
    print(f"targets: lines >= {TARGET_LINES}% ({line_pct:.2f}%), branches >= {TARGET_BRANCHES}% "
          f"({branch_pct:.2f}%): {'met' if ok else 'NOT met'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
