#!/usr/bin/python3
"""Draw a GNP-TSRL genome's network with Graphviz.

Nodes are the genome's nodes (start, fuzzy judgment J<sensor>, processing
P<wheel>), each with its sub nodes (function, parameters, QSS); edges are the
branch connections (label: branch and connection, QBS).  With a visits file
(gnp eval --visits), the connections the agent actually took are drawn with
a width that grows with the log of their visit count, the others faint and
dashed, and nodes never executed are greyed out.

usage: genome_dot.py GENOME.json OUT.dot [--visits VISITS.csv [--run K]] [--png OUT.png]
                     [--used-only]
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gnp_stats import BadInput  # noqa: E402

WHEEL = {"right": "R", "left": "L"}


def load_visits(path, run):
    counts = {}
    try:
        f = open(path, newline="")
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}")
    with f:
        for line, row in enumerate(csv.DictReader(f), start=2):
            try:
                if run is not None and int(row["run"]) != run:
                    continue
                key = (int(row["node"]), int(row["sub"]), int(row["branch"]), int(row["conn"]))
                counts[key] = counts.get(key, 0) + int(row["count"])
            except (KeyError, TypeError, ValueError) as e:
                raise BadInput(f"{path}:{line}: bad row ({e})")
    return counts


def q(v, scale):
    return f"{v / scale:+.3f}"


def sub_label(node, sub, ip, scale):
    if node["kind"] == "judgment":
        return f"{ip}: s{sub['sensor']} [{sub['beta']},{sub['alpha']}] Q {q(sub['q'], scale)}"
    return f"{ip}: {WHEEL.get(sub['wheel'], sub['wheel'])}={sub['speed']:+d} Q {q(sub['q'], scale)}"


def branches(node, sub):
    if node["kind"] == "judgment":
        return [("near", sub["near"]), ("far", sub["far"])]
    return [("", sub["next"])]


def to_dot(genome, visits=None, used_only=False):
    scale = genome.get("q_scale", 4096)
    nodes = genome["nodes"]
    executed = {}
    if visits:
        for (i, _ip, _b, _c), n in visits.items():
            executed[i] = executed.get(i, 0) + n
    out = ["digraph gnp {", '  graph [rankdir=TB, size="14,14", ratio=compress, fontname="Helvetica", fontsize=10, '
           f'label="{genome.get("name", "")}: case {genome.get("case", "?")}, generation '
           f'{genome.get("generation", "?")}, fitness {genome.get("fitness") or 0:.4f}"];',
           '  node [shape=record, fontname="Helvetica", fontsize=9];',
           '  edge [fontname="Helvetica", fontsize=7, arrowsize=0.5];']
    for node in nodes:
        i = node["id"]
        if used_only and visits is not None and i != 0 and i not in executed:
            continue
        if node["kind"] == "start":
            out.append(f'  n{i} [shape=circle, label="S", style=filled, fillcolor="#dddddd"];')
            continue
        subs = node["sub"]
        kind = "J" if node["kind"] == "judgment" else "P"
        head = f"{kind}{i}" + (f" ({executed[i]})" if i in executed else "")
        label = "{" + head + "|" + "|".join(sub_label(node, s, ip, scale) for ip, s in enumerate(subs)) + "}"
        grey = visits is not None and i not in executed
        color = "#bbbbbb" if grey else ("#1f77b4" if kind == "J" else "#d62728")
        out.append(f'  n{i} [label="{label}", color="{color}", fontcolor="{"#999999" if grey else "black"}"];')
    top = max(visits.values()) if visits else 1
    for node in nodes:
        i = node["id"]
        if node["kind"] == "start":
            out.append(f"  n0 -> n{node['next']};")
            continue
        for ip, sub in enumerate(node["sub"]):
            for b, (bname, conns) in enumerate(branches(node, sub)):
                for r, c in enumerate(conns):
                    n = visits.get((i, ip, b, r), 0) if visits is not None else None
                    if used_only and visits is not None and n == 0:
                        continue
                    label = f"{ip}{bname[:1]}{r} {q(c['q'], scale)}"
                    if n:
                        width = 0.6 + 3.0 * math.log1p(n) / math.log1p(top)
                        # Label only the main paths, or the drawing drowns in text.
                        text = f', label="{label} x{n}"' if n >= 0.05 * top else ""
                        out.append(f'  n{i} -> n{c["to"]} [penwidth={width:.2f}{text}];')
                    elif visits is not None:
                        out.append(f'  n{i} -> n{c["to"]} [style=dashed, color="#cccccc"];')
                    else:
                        out.append(f'  n{i} -> n{c["to"]} [label="{label}"];')
    out.append("}")
    return "\n".join(out) + "\n"


def render_png(dot_path, png_path):
    if shutil.which("dot") is None:
        print("genome_dot.py: graphviz 'dot' not found; wrote only " + dot_path, file=sys.stderr)
        return False
    done = subprocess.run(["dot", "-Tpng", "-Gdpi=90", dot_path, "-o", png_path],
                          stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        print(f"genome_dot.py: dot could not render {png_path}: {done.stderr.strip()}; "
              f"wrote only {dot_path}", file=sys.stderr)
        return False
    return True


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("genome")
    p.add_argument("out")
    p.add_argument("--visits")
    p.add_argument("--run", type=int)
    p.add_argument("--png")
    p.add_argument("--used-only", action="store_true", help="draw only what the agent used")
    a = p.parse_args(argv[1:])
    try:
        with open(a.genome) as f:
            genome = json.load(f)
    except (OSError, ValueError) as e:
        print(f"genome_dot.py: {a.genome}: {e}", file=sys.stderr)
        return 2
    try:
        visits = load_visits(a.visits, a.run) if a.visits else None
        text = to_dot(genome, visits, a.used_only)
    except (BadInput, KeyError, TypeError) as e:
        print(f"genome_dot.py: {a.genome}: {e}", file=sys.stderr)
        return 2
    with open(a.out, "w") as f:
        f.write(text)
    if a.png:
        render_png(a.out, a.png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
