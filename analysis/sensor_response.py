#!/usr/bin/python3
"""Plot the simulated IR sensor's value against distance (PNG).

Reads the CSV of `gnp bench --ir-sweep` (the simulator's own noise-free
front sensor, at incidence 0, 30 and 60 degrees, for each IR model) and marks
the points of the response tables it interpolates (host_sim/sim/sim_ir.h,
docs/simulator.md): one panel per model.

  /usr/bin/python3 analysis/sensor_response.py sweep.csv -o ir.png
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The documented tables (host_sim/sim/sim_ir.h): distance mm -> value.
TABLES = {
    "khepera1": ("Khepera I (default): Khepera II's points at half the distance, 0 at 50 mm",
                 [(0, 1023), (4, 1023), (5, 1000), (10, 450), (15, 275), (20, 190), (25, 150),
                  (30, 125), (35, 110), (40, 100), (45, 50), (50, 0)]),
    "khepera2": ("Khepera II manual table (the first model)",
                 [(0, 1023), (8, 1023), (10, 1000), (20, 450), (30, 275), (40, 190), (50, 150),
                  (60, 125), (70, 110), (80, 100), (90, 90), (100, 80)]),
}


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv", help="output of gnp bench --ir-sweep")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    args = ap.parse_args(argv)
    curves = {}
    try:
        with open(args.csv, encoding="utf-8", newline="") as f:
            rows = csv.DictReader(line for line in f if not line.startswith("#"))
            for n, row in enumerate(rows, 3):
                try:
                    model = row["model"]
                    if model not in TABLES:
                        raise ValueError(model)
                    a = int(row["angle_deg"])
                    c = curves.setdefault(model, {}).setdefault(a, ([], []))
                    c[0].append(float(row["distance_mm"]))
                    c[1].append(float(row["value"]))
                except (KeyError, TypeError, ValueError):
                    print(f"sensor_response.py: {args.csv}:{n}: needs model ({', '.join(TABLES)}), "
                          "angle_deg, distance_mm, value", file=sys.stderr)
                    return 2
    except OSError as e:
        print(f"sensor_response.py: {args.csv}: cannot read: {e.strerror}", file=sys.stderr)
        return 2
    if not curves:
        print(f"sensor_response.py: {args.csv}: no rows", file=sys.stderr)
        return 2
    fig, axes = plt.subplots(1, len(curves), figsize=(6.5 * len(curves), 4.5), squeeze=False)
    for ax, model in zip(axes[0], sorted(curves)):
        title, table = TABLES[model]
        for a in sorted(curves[model]):
            d, v = curves[model][a]
            ax.plot(d, v, linewidth=1.5, label=f"simulated s2, wall at {a}\u00b0 incidence")
        ax.plot([p[0] for p in table], [p[1] for p in table], "ko", markersize=4, label="table points")
        ax.axhline(100, color="0.6", linewidth=0.8, linestyle="--")
        ax.axhline(1000, color="0.6", linewidth=0.8, linestyle="--")
        ax.text(128, 105, "reward C: one sensor > 100", fontsize=7, color="0.4", ha="right")
        ax.text(128, 960, "and all < 1000", fontsize=7, color="0.4", ha="right")
        ax.set_xlabel("distance from the sensor to the wall (mm, perpendicular)")
        ax.set_ylabel("sensor value (0..1023)")
        ax.set_xlim(0, 130)
        ax.set_ylim(-20, 1060)
        ax.legend(fontsize=8)
        ax.set_title(f"{model}: {title}", fontsize=9)
    fig.suptitle("IR proximity sensor models: 3 rays over \u00b120\u00b0, table interpolated", fontsize=10)
    fig.tight_layout()
    try:
        fig.savefig(args.output, dpi=130)
    except OSError as e:
        print(f"sensor_response.py: {args.output}: cannot write: {e.strerror}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
