#!/usr/bin/python3
"""Draw arenas: their walls and start poses (PNG), one panel per arena.

Reads arena files only (the format of host_sim/sim/sim_arena.h, through
plot_trajectory.py's reader); never runs a simulation.  Each start pose is
drawn as the robot's 55 mm body with an arrow along its heading, so the
clearances can be judged by eye.

  /usr/bin/python3 analysis/plot_arenas.py host_sim/arenas/*.arena -o arenas.png
  options: --columns N (default 2)
           --title TEXT
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_trajectory as pt  # noqa: E402

ROBOT_RADIUS_MM = 27.5  # sim_robot.h


def extent(walls):
    xs = [p[0] for _kind, pts in walls for p in pts]
    ys = [p[1] for _kind, pts in walls for p in pts]
    return min(xs), min(ys), max(xs), max(ys)


def draw_arena(ax, path):
    name, walls, starts = pt.read_arena(path)
    for kind, pts in walls:
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color="black",
                linewidth=2.0 if kind == "boundary" else 1.5, solid_capstyle="round")
    x0, y0, x1, y1 = extent(walls)
    label = max(10.0, 0.018 * max(x1 - x0, y1 - y0))  # mm of text height, roughly
    for sname, x, y, h in starts:
        hx, hy = math.cos(math.radians(h)), math.sin(math.radians(h))
        ax.add_patch(Circle((x, y), ROBOT_RADIUS_MM, facecolor="tab:blue", alpha=0.25,
                            edgecolor="tab:blue", linewidth=0.6))
        ax.annotate("", xy=(x + 3 * ROBOT_RADIUS_MM * hx, y + 3 * ROBOT_RADIUS_MM * hy),
                    xytext=(x, y), arrowprops=dict(arrowstyle="->", color="tab:blue", lw=1.2))
        # The name on the side away from the arrow.
        ax.text(x - (1.5 * ROBOT_RADIUS_MM + 0.8 * label) * hx,
                y - (1.5 * ROBOT_RADIUS_MM + 0.5 * label) * hy, sname,
                fontsize=6, color="tab:blue", ha="center", va="center")
    segments = sum(len(pts) - 1 for _kind, pts in walls)
    ax.set_title(f"{name}: {x1 - x0:.0f} x {y1 - y0:.0f} mm, {segments} segments, "
                 f"{len(starts)} starts", fontsize=9)
    ax.set_aspect("equal")
    margin = 0.03 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - margin, x1 + margin)
    ax.set_ylim(y0 - margin, y1 + margin)
    ax.tick_params(labelsize=6)


def main(argv):
    ap = argparse.ArgumentParser(description="Plot arenas with their walls and start poses.")
    ap.add_argument("arena", nargs="+", help="arena files (host_sim/arenas/*.arena)")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    ap.add_argument("--columns", type=int, default=2, help="panels per row (default 2)")
    ap.add_argument("--title", help="figure title")
    args = ap.parse_args(argv)
    if args.columns < 1:
        print("plot_arenas.py: --columns must be at least 1", file=sys.stderr)
        return 2
    cols = min(args.columns, len(args.arena))
    rows = (len(args.arena) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(6.5 * cols, 4.8 * rows), squeeze=False)
    try:
        for k, path in enumerate(args.arena):
            draw_arena(axes[k // cols][k % cols], path)
    except pt.BadInput as e:
        print(f"plot_arenas.py: {e}", file=sys.stderr)
        return 2
    for k in range(len(args.arena), rows * cols):
        axes[k // cols][k % cols].set_axis_off()
    fig.suptitle(args.title or "Arenas (mm): walls, and each start pose as the 55 mm robot "
                 "with its heading", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.35 / (4.8 * rows)))  # room for the suptitle
    try:
        fig.savefig(args.output, dpi=110)
    except OSError as e:
        print(f"plot_arenas.py: {args.output}: cannot write: {e.strerror}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
