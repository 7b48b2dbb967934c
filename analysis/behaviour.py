#!/usr/bin/python3
"""Does a trained controller follow walls?  The behaviour metrics of a
`gnp eval` table, per start, against the behaviour goal (docs/experiments.md).

  /usr/bin/python3 analysis/behaviour.py EVAL.csv [--band 0.80] [--laps 1] [--contact 0.01]

Reads the per-simulation CSV of `gnp eval` (columns start, avg_reward,
band_share, outer_laps, contact_share, mean_wall_mm, wall_passed; others are
ignored) and prints one line per start position (means over its
repetitions), then whether every start meets the goal:

  band_share >= --band     share of steps with the body 5-40 mm from a wall
  outer_laps >= --laps     net laps of the outer wall
  contact_share <= --contact

Exit status: 0 every start meets the goal, 1 some start does not, 2 bad input.
It reads only the file; it never runs a simulation.
"""
import argparse
import csv
import sys

COLUMNS = ("start", "avg_reward", "band_share", "mean_wall_mm", "wall_passed", "outer_laps",
           "contact_share")


class BadInput(Exception):
    pass


def read(path):
    """{start: [row, ...]} in file order, numeric columns as floats."""
    starts = {}
    try:
        f = open(path, newline="", encoding="utf-8")
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}")
    with f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise BadInput(f"{path}:1: missing column(s) {', '.join(missing)} (a gnp eval table?)")
        for line, row in enumerate(reader, start=2):
            try:
                values = {c: float(row[c]) for c in COLUMNS[1:]}
            except (TypeError, ValueError) as e:
                raise BadInput(f"{path}:{line}: bad row ({e})")
            starts.setdefault(row["start"], []).append(values)
    if not starts:
        raise BadInput(f"{path}: no rows")
    return starts


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv", help="output of gnp eval")
    ap.add_argument("--band", type=float, default=0.80, help="least band share per start (0.80)")
    ap.add_argument("--laps", type=float, default=1.0, help="least laps of the outer wall (1)")
    ap.add_argument("--contact", type=float, default=0.01, help="most contact share (0.01)")
    args = ap.parse_args(argv)
    try:
        starts = read(args.csv)
    except BadInput as e:
        print(f"behaviour.py: {e}", file=sys.stderr)
        return 2
    print(f"{'start':8} {'reward':>7} {'band %':>7} {'wall mm':>8} {'passed %':>9} {'laps':>6} "
          f"{'contact %':>10}  goal")
    failing = []
    for name, rows in starts.items():
        m = {c: sum(r[c] for r in rows) / len(rows) for c in COLUMNS[1:]}
        ok = m["band_share"] >= args.band and m["outer_laps"] >= args.laps and \
            m["contact_share"] <= args.contact
        if not ok:
            failing.append(name)
        print(f"{name:8} {m['avg_reward']:7.3f} {100 * m['band_share']:7.1f} {m['mean_wall_mm']:8.1f} "
              f"{100 * m['wall_passed']:9.1f} {m['outer_laps']:6.2f} {100 * m['contact_share']:10.2f}  "
              f"{'met' if ok else 'NOT met'}")
    goal = (f"band >= {100 * args.band:g} %, laps >= {args.laps:g}, contact <= "
            f"{100 * args.contact:g} %")
    if failing:
        print(f"behaviour goal ({goal}): not met from {len(failing)} of {len(starts)} starts "
              f"({', '.join(failing)})")
        return 1
    print(f"behaviour goal ({goal}): met from all {len(starts)} starts")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
