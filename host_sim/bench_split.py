#!/usr/bin/env python3
"""bench_split.py - instructions per robot step by part, from a callgrind
profile of `gnp bench --single-only` (make bench).

A part is the inclusive cost of the functions that own it: every call into
one of them from outside the set, with all it calls, as callgrind recorded it
(the same figure as `callgrind_annotate --inclusive=yes` or a
`--toggle-collect` of the function).  The functions are kept out of line
(host_sim/sim) so that the split survives the compiler:

  sensing  sim_world_sense: rays, the IR table, the culling of walls
  noise    the Gaussian deviates (sim_rng_gauss_fill, sim_rng_gauss)
  motion   sim_world_step without Box2D: kinematics, the free-path test
  box2d    sim_b2_move: the Box2D bridge and b2World::Step
  agent    gnp_agent_step: the firmware core
  rest     the remainder: quantisation, the reward (gnp_reward_q12), the
           episode loop

usage: bench_split.py CALLGRIND_OUT STEPS WORKLOAD [--previous FILE] [--save FILE]

--previous FILE prints the ratio of each part to the figures FILE holds for
WORKLOAD (docs/bench-figures.txt: the committed ones); --save FILE writes
this workload's figures into FILE (other workloads' lines are kept).
"""
import re
import sys

PARTS = [
    ("sensing", ["sim_world_sense"], []),
    ("noise", ["sim_rng_gauss", "sim_rng_gauss_fill"], []),
    ("motion", ["sim_world_step"], ["sim_b2_move"]),
    ("box2d", ["sim_b2_move"], []),
    ("agent", ["gnp_agent_step"], []),
]
COLUMNS = [p[0] for p in PARTS] + ["rest", "total"]


def parse(path):
    """Total cost and {(caller, callee): inclusive cost of the calls}."""
    names = {}
    calls = {}
    total = None
    fn = cfn = None
    pending = False
    ref = re.compile(r"^\((\d+)\)(?: (.*))?$")

    def name_of(text):
        m = ref.match(text)
        if not m:
            return text
        if m.group(2) is not None:
            names[m.group(1)] = m.group(2)
        return names[m.group(1)]

    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if pending:
                parts = line.split()
                cost = int(parts[1]) if len(parts) > 1 else 0
                key = (fn, cfn)
                calls[key] = calls.get(key, 0) + cost
                pending = False
            elif line.startswith("fn="):
                fn = name_of(line[3:])
            elif line.startswith("cfn="):
                cfn = name_of(line[4:])
            elif line.startswith("calls="):
                pending = True
            elif line.startswith("summary:") or line.startswith("totals:"):
                total = int(line.split()[1])
    if total is None:
        sys.exit("bench_split: %s: no summary line (not a callgrind profile?)" % path)
    return total, calls


def inclusive(calls, members):
    s = set(members)
    return sum(c for (caller, callee), c in calls.items() if callee in s and caller not in s)


def read_figures(path):
    figures = {}
    try:
        with open(path) as f:
            for line in f:
                w = line.split()
                if not w or w[0].startswith("#"):
                    continue
                if w[0] == "workload":
                    header = w[1:]
                    continue
                figures[w[0]] = dict(zip(header, (float(x) for x in w[1:])))
    except FileNotFoundError:
        pass
    return figures


def save_figures(path, workload, per_step):
    lines = []
    try:
        with open(path) as f:
            lines = [l for l in f if not l.split() or l.split()[0] != workload]
    except FileNotFoundError:
        pass
    if not any(l.split()[:1] == ["workload"] for l in lines):
        lines = ["# make bench: callgrind instructions per robot step by part (host_sim/bench_split.py);\n",
                 "# make bench prints its figures against these.  Update them (make bench BENCH_SAVE=1)\n",
                 "# in the commit that changes them.\n",
                 "workload " + " ".join(COLUMNS) + "\n"] + lines
    lines.append(workload + " " + " ".join("%.0f" % per_step[c] for c in COLUMNS) + "\n")
    with open(path, "w") as f:
        f.writelines(lines)


def main(argv):
    args = argv[1:]
    previous = save = None
    if "--previous" in args:
        i = args.index("--previous")
        previous = args[i + 1]
        del args[i:i + 2]
    if "--save" in args:
        i = args.index("--save")
        save = args[i + 1]
        del args[i:i + 2]
    if len(args) != 3:
        sys.exit(__doc__.split("\n\n")[2].strip())
    path, steps, workload = args[0], int(args[1]), args[2]
    total, calls = parse(path)
    per_step = {}
    for name, plus, minus in PARTS:
        per_step[name] = (inclusive(calls, plus) - (inclusive(calls, minus) if minus else 0)) / steps
    per_step["total"] = total / steps
    per_step["rest"] = per_step["total"] - sum(per_step[p[0]] for p in PARTS)
    prev = read_figures(previous).get(workload, {}) if previous else {}
    print("  %-8s %8s %8s %7s" % ("part", "instr", "previous", "ratio"))
    for c in COLUMNS:
        was = prev.get(c)
        ratio = "%.2f" % (per_step[c] / was) if was else "-"
        print("  %-8s %8.0f %8s %7s" % (c, per_step[c], "%.0f" % was if was else "-", ratio))
    if save:
        save_figures(save, workload, per_step)


if __name__ == "__main__":
    main(sys.argv)
