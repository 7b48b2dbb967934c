#!/usr/bin/env python3
"""coverage_summary.py COVERAGE_JSON OUT_DIR [TREE...] - make coverage's summary.

Reads gcovr's JSON (every source line: its execution count and, for each
branch the compiler made there, how often it was taken) and prints, for
firmware/src, firmware/ and host_sim/: lines covered / lines, branches
taken / branches.  Writes the same to OUT_DIR/summary.txt and, per tree,
OUT_DIR/uncovered-<tree>.txt: every line with a branch never taken
("file:line: branches 1, 3 of 4 never taken").  Exit 1 when firmware/src is
below 100 % of its lines or of its branches (docs/lint.md).  TREE...
(default: all three) limits the summary to those trees.
"""
import json
import sys

TREES = [("firmware/src", "firmware-src"), ("firmware", "firmware"), ("host_sim", "host_sim")]


def tally(files, tree):
    lines = covered = branches = taken = 0
    missing = []
    for f in sorted(files, key=lambda f: f["file"]):
        if not f["file"].startswith(tree + "/"):
            continue
        for ln in f["lines"]:
            if ln.get("gcovr/noncode") or ln.get("gcovr/excluded"):
                continue
            lines += 1
            covered += ln["count"] > 0
            never = [k + 1 for k, b in enumerate(ln["branches"]) if b["count"] == 0]
            branches += len(ln["branches"])
            taken += len(ln["branches"]) - len(never)
            if never:
                missing.append("%s:%d: branch%s %s of %d never taken" % (
                    f["file"], ln["line_number"], "es" if len(never) > 1 else "",
                    ", ".join(map(str, never)), len(ln["branches"])))
    return lines, covered, branches, taken, missing


def pct(a, b):
    return 100.0 * a / b if b else 100.0


def main():
    data = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    wanted = sys.argv[3:] or [tree for tree, _ in TREES]
    report = []
    ok = True
    for tree, name in [(t, n) for t, n in TREES if t in wanted]:
        lines, covered, branches, taken, missing = tally(data["files"], tree)
        if lines == 0:
            print("coverage: no line of %s/ was measured" % tree, file=sys.stderr)
            ok = False
        report.append("%-13s lines %6.2f %% (%d / %d), branches %6.2f %% (%d / %d), %d lines with a branch never taken"
                      % (tree + "/", pct(covered, lines), covered, lines, pct(taken, branches), taken, branches,
                         len(missing)))
        with open("%s/uncovered-%s.txt" % (out, name), "w") as fh:
            fh.write("".join(m + "\n" for m in missing))
        if tree == "firmware/src" and (covered < lines or taken < branches):
            ok = False
            report.extend("  " + m for m in missing)
            for f in data["files"]:
                if f["file"].startswith(tree + "/"):
                    report.extend("  %s:%d: line never run" % (f["file"], ln["line_number"]) for ln in f["lines"]
                                  if ln["count"] == 0 and not ln.get("gcovr/noncode") and not ln.get("gcovr/excluded"))
    report.append("coverage: the branches never taken are listed in %s/uncovered-*.txt" % out)
    if not ok:
        report.append("coverage: firmware/src must stay at 100 % of its lines and branches (docs/lint.md)")
    with open("%s/summary.txt" % out, "w") as fh:
        fh.write("\n".join(report) + "\n")
    print("\n".join(report))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
