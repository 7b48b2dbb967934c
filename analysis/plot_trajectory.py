#!/usr/bin/python3
"""Draw robot trajectories over an arena's walls (PNG).

Reads what `gnp run` wrote (a trajectory CSV, docs/simulator.md) and the
arena file it names; never runs a simulation.

  /usr/bin/python3 analysis/plot_trajectory.py run.csv [more.csv ...] -o run.png
  options: --arena FILE (default: the arena named in the first CSV)
           --title TEXT
"""
import argparse
import csv
import gzip
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


class BadInput(Exception):
    pass


CIRCLE_SEGMENTS, CIRCLE_MIN_SEGMENTS, CIRCLE_MAX_SEGMENTS = 16, 8, 64  # sim_arena.h


def circle_points(fields):
    """`circle x y r [n]` as the loader builds it: the regular n-gon
    inscribed in the circle, vertex k at angle 2 pi k / n, closed."""
    if len(fields) not in (3, 4):
        raise ValueError("circle: expected 'circle x y r [n]'")
    x, y, r = (float(t) for t in fields[:3])
    n = CIRCLE_SEGMENTS if len(fields) == 3 else float(fields[3])
    if not r > 0 or n != int(n) or not CIRCLE_MIN_SEGMENTS <= n <= CIRCLE_MAX_SEGMENTS:
        raise ValueError(f"circle: needs r > 0 and n a whole number in "
                         f"{CIRCLE_MIN_SEGMENTS}..{CIRCLE_MAX_SEGMENTS}")
    n = int(n)
    pts = [(x + r * math.cos(2 * math.pi * k / n), y + r * math.sin(2 * math.pi * k / n))
           for k in range(n)]
    return pts + [pts[0]]


def read_arena(path):
    """Walls as (kind, points) with kind boundary, obstacle, circle or wall
    (closed polygons repeat their first point; a circle is the polygon the
    simulator uses) and start poses (name, x, y, heading_deg), from the arena format of
    host_sim/sim/sim_arena.h.  The C loader is the strict checker; this reads
    files it accepted, and still names the line of anything it cannot use."""
    walls, starts, name = [], [], path
    try:
        lines = open(path, encoding="utf-8").read().splitlines()
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}")
    for n, line in enumerate(lines, 1):
        tok = line.split("#", 1)[0].split()
        if not tok or tok[0] == "gnp-arena":
            continue
        try:
            if tok[0] == "name":
                name = tok[1]
            elif tok[0] in ("boundary", "obstacle", "wall"):
                v = [float(t) for t in tok[1:]]
                if len(v) % 2:
                    raise ValueError("odd number of coordinates")
                pts = list(zip(v[0::2], v[1::2]))
                if tok[0] != "wall":
                    pts.append(pts[0])
                walls.append((tok[0], pts))
            elif tok[0] == "circle":
                walls.append(("circle", circle_points(tok[1:])))
            elif tok[0] == "start":
                starts.append((tok[1], float(tok[2]), float(tok[3]), float(tok[4])))
            else:
                raise ValueError(f"unknown item '{tok[0]}'")
        except (ValueError, IndexError, OverflowError) as e:
            raise BadInput(f"{path}:{n}: {e}")
    if not walls:
        raise BadInput(f"{path}: no walls")
    return name, walls, starts


def read_trajectory(path):
    meta, xs, ys, rewards = {}, [], [], []
    try:  # plain, or gzipped by the study driver (trace/*.csv.gz)
        f = (gzip.open(path, "rt", encoding="utf-8", newline="") if path.endswith(".gz")
             else open(path, encoding="utf-8", newline=""))
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}")
    with f:
        body = []
        try:
            for line in f:
                if line.startswith("#"):
                    if ":" in line:
                        k, v = line[1:].split(":", 1)
                        meta[k.strip()] = v.strip()
                else:
                    body.append(line)
        except (OSError, EOFError, UnicodeDecodeError) as e:
            raise BadInput(f"{path}: cannot read: {e}")
    rows = csv.DictReader(body)
    for n, row in enumerate(rows, 2 + len(meta) + 1):
        try:
            xs.append(float(row["x_mm"]))
            ys.append(float(row["y_mm"]))
            rewards.append(float(row["reward"]))
        except (KeyError, TypeError, ValueError):
            raise BadInput(f"{path}: row {n - 1 - len(meta)}: needs numbers in x_mm, y_mm, reward")
    if not xs:
        raise BadInput(f"{path}: no trajectory rows")
    return meta, xs, ys, rewards


def main(argv):
    ap = argparse.ArgumentParser(description="Plot gnp run trajectories over the arena walls.")
    ap.add_argument("csv", nargs="+", help="trajectory CSV files written by gnp run")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    ap.add_argument("--arena", help="arena file (default: the one the first CSV names)")
    ap.add_argument("--title", help="figure title")
    args = ap.parse_args(argv)
    try:
        runs = [(p,) + read_trajectory(p) for p in args.csv]
        arena_path = args.arena or runs[0][1].get("arena")
        if not arena_path:
            raise BadInput(f"{args.csv[0]}: names no arena: give --arena")
        name, walls, starts = read_arena(arena_path)
    except BadInput as e:
        print(f"plot_trajectory.py: {e}", file=sys.stderr)
        return 2

    fig, ax = plt.subplots(figsize=(8, 6))
    for kind, pts in walls:
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color="black",
                linewidth=2.5 if kind == "boundary" else 2.0, solid_capstyle="round")
    for sname, x, y, h in starts:
        ax.annotate("", xy=(x + 25 * math.cos(math.radians(h)), y + 25 * math.sin(math.radians(h))),
                    xytext=(x, y), arrowprops=dict(arrowstyle="->", color="0.6", lw=1))
        ax.text(x, y - 12, sname, fontsize=6, color="0.5", ha="center", va="top")
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (path, meta, xs, ys, rewards) in enumerate(runs):
        c = colors[k % len(colors)]
        fit = meta.get("fitness")
        start = meta.get("start", "").split(" ")[0]
        label = f"{start or path}: fitness {float(fit):.3f}" if fit else path
        ax.plot(xs, ys, color=c, linewidth=1.0, alpha=0.85, label=label)
        ax.plot(xs[0], ys[0], "o", color=c, markersize=5)
        ax.plot(xs[-1], ys[-1], "s", color=c, markersize=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    steps = runs[0][1].get("steps", "?")
    genome = runs[0][1].get("genome", "?")
    ax.set_title(args.title or f"{genome} in arena {name}, {steps} steps (o start, \u25a1 end)")
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    try:
        fig.savefig(args.output, dpi=130)
    except OSError as e:
        print(f"plot_trajectory.py: {args.output}: cannot write: {e.strerror}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
