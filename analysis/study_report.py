#!/usr/bin/python3
"""The report of a study (make study; host_sim/study.py runs it last).

usage: study_report.py RESULTS

Reads only files of the results directory: plan.json (the study as the
driver resolved it, hypotheses included), train/*/run*/{log.csv,done},
eval/**/*.csv.gz and their .json markers, trace/**/*.csv.gz and .json,
arenas/*.arena.  It never runs a simulation.  Writes, in RESULTS:

  REPORT.md            the hypotheses and their verdicts, every table, the compute
  summary.json         every number of the report
  tables/*.csv         the tables at full precision
  figures/*.png        B - A over the grid (per arena, per learning signal),
                       the learning gain, Figure 7 on every arena, Figure 8,
                       the behaviour metrics

Statistics (docs/experiments.md, "The study"): the unit is the training
run; a run's value in a cell is the mean over its simulations (starts x
repetitions), and "all" is each run's mean over the implementation arenas.
Between conditions: Welch's t (gnp_stats.compare), 95 % CI, Hedges' g with
its noncentral-t CI.  Learning gain (on minus off): the same genomes,
paired t.  The primary hypotheses are Holm-corrected as one family;
power from the noncentral t with the observed sds.

Bad input (a missing or malformed file): a message naming file[:line] and
exit status 2.
"""

import argparse
import calendar
import csv
import itertools
import json
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fig8  # noqa: E402
import gnp_stats  # noqa: E402
import plot_trajectory as pt  # noqa: E402
from gnp_stats import BadInput  # noqa: E402

METRICS = ("avg_reward", "reward_per_node", "band_share", "mean_wall_mm", "wall_passed", "outer_laps",
           "contact_share", "avg_signal")
BEHAVIOUR = ("band_share", "outer_laps", "contact_share", "mean_wall_mm", "wall_passed")
ALPHA = 0.05
PAIRS = (("B", "A"), ("B", "RL"), ("RL", "GNP"))  # case pairs of Table 3, high - low
SIGNALS = ("noisy", "clean", "median3")
STAGES = ("train", "eval", "trace", "report")
GRID_FACTORS = ("noise", "learning", "q", "rates")
CASE_COLORS = {"A": "tab:blue", "B": "tab:red", "RL": "tab:green", "GNP": "tab:gray"}
SIGNAL_STYLES = {"noisy": "-", "clean": "--", "median3": ":"}


def nan():
    return float("nan")


def fmt(x, d=4):
    return gnp_stats.fmt(x, d)


def fmt_p(p):
    if p is None or (isinstance(p, float) and math.isnan(p)):
        return "n/a"
    return f"{p:.2e}" if p < 1e-3 else f"{p:.4f}"


def clean(obj):
    """NaN -> None, numpy scalars -> floats, for JSON."""
    if isinstance(obj, dict):
        return {k: clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        return None if math.isnan(obj) else float(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


# ---- reading the results directory ------------------------------------------------------


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}")
    except ValueError as e:
        raise BadInput(f"{path}:{getattr(e, 'lineno', 1)}: not JSON ({e})")


def load_plan(results):
    path = os.path.join(results, "plan.json")
    plan = read_json(path)
    if not isinstance(plan, dict) or plan.get("format") != "gnp-study-plan" or plan.get("version") != 1:
        raise BadInput(f"{path}:1: not a study plan (format gnp-study-plan, version 1)")
    for k in ("name", "scale", "conditions", "arenas", "grid", "hypotheses", "units"):
        if k not in plan:
            raise BadInput(f"{path}:1: no '{k}'")
    return plan


class Study:
    """The numbers of a results directory, per training run."""

    def __init__(self, results):
        self.results = results
        self.plan = load_plan(results)
        p = self.plan
        self.scale = p["scale"]
        self.conds = {c["id"]: c for c in p["conditions"]}
        self.order = [c["id"] for c in p["conditions"]]
        self.arenas = {a["id"]: a for a in p["arenas"]}
        self.impl = [a["id"] for a in p["arenas"] if not a["reference"]]
        self.refs = [a["id"] for a in p["arenas"] if a["reference"]]
        self.units = {u["id"]: u for u in p["units"]}
        self.markers = {}
        self.trace_rows = {}
        self.per_run = {}
        self.models = set()
        trace_sources = {self.conds[u["condition"]]["cells"][u["arena"]][u["cell"]]
                         for u in p["units"] if u["stage"] == "trace"}
        for u in p["units"]:
            if u["stage"] == "eval":
                self.load_eval(u, u["id"] in trace_sources)
        self.load_training()
        self.traces = [self.load_trace(u) for u in p["units"] if u["stage"] == "trace"]

    def path(self, rel):
        return os.path.join(self.results, rel)

    def marker(self, u, rel):
        path = self.path(rel)
        if not os.path.exists(path):
            raise BadInput(f"{path}: missing: unit {u['id']} is not done (run the study again to finish it)")
        m = read_json(path)
        self.markers[u["id"]] = m
        return m

    def load_eval(self, u, keep_rows):
        self.marker(u, u["marker"])
        path = self.path(u["out"])
        rows = gnp_stats.read_eval_csv([path], numeric=METRICS)
        a = self.arenas[u["arena"]]
        runs = self.scale["runs"]
        per_run = {m: [[] for _ in range(runs)] for m in METRICS}
        signal = self.conds[u["condition"]]["signal"]
        for line, r in enumerate(rows, start=2):
            if r["case"] != u["condition"]:
                raise BadInput(f"{path}:{line}: case '{r['case']}', the unit is {u['condition']}'s")
            if r.get("signal") != signal:
                raise BadInput(f"{path}:{line}: learning signal '{r.get('signal')}', the condition's is {signal}")
            self.models.add((r.get("ir_model"), r.get("score")))
            if not 1 <= r["run"] <= runs or r["start"] not in a["starts"]:
                raise BadInput(f"{path}:{line}: run {r['run']} start {r['start']} is not in the plan")
            for m in METRICS:
                per_run[m][r["run"] - 1].append(r[m])
            if keep_rows:
                self.trace_rows[(u["id"], r["run"], r["start"], r["rep"])] = r
        want = len(a["starts"]) * self.scale["reps"]
        for k in range(runs):
            if len(per_run["avg_reward"][k]) != want:
                raise BadInput(f"{path}: run {k + 1} has {len(per_run['avg_reward'][k])} simulations, "
                               f"the plan {want} ({len(a['starts'])} starts x {self.scale['reps']} reps)")
        self.per_run[u["id"]] = {m: np.array([np.mean(v) for v in per_run[m]]) for m in METRICS}

    def load_training(self):
        self.logs, self.finals = {}, {}
        for u in self.plan["units"]:
            if u["stage"] != "train":
                continue
            self.marker(u, os.path.join(u["dir"], "done"))
            log = self.path(os.path.join(u["dir"], "log.csv"))
            gens, best = fig8.read_best(log)
            if len(gens) != self.scale["generations"]:
                raise BadInput(f"{log}: {len(gens)} generations, the plan {self.scale['generations']}")
            self.logs.setdefault(u["condition"], []).append(log)
            self.finals.setdefault(u["condition"], []).append(float(best[-1]))
        self.finals = {c: np.array(v) for c, v in self.finals.items()}

    def load_trace(self, u):
        m = self.marker(u, u["marker"])
        path = self.path(u["out"])
        meta, xs, ys, _rewards = pt.read_trajectory(path)
        src = self.conds[u["condition"]]["cells"][u["arena"]][u["cell"]]
        row = self.trace_rows.get((src, m.get("run"), u["start"], "0"))
        if row is None:
            raise BadInput(f"{self.path(u['marker'])}: names run {m.get('run')}, which has no rep-0 row "
                           f"from {u['start']} in {self.units[src]['out']}")
        try:
            fitness = float(meta["fitness"])
        except (KeyError, ValueError):
            raise BadInput(f"{path}: no '# fitness:' line")
        if abs(fitness - row["avg_reward"]) > 1e-8:
            raise BadInput(f"{path}: fitness {fitness}, but its simulation's row in "
                           f"{self.units[src]['out']} says {row['avg_reward']}")
        return {"unit": u, "marker": m, "xs": xs, "ys": ys, "fitness": fitness, "row": row,
                "path": path, "source": src}

    def values(self, cond, arena, cell, metric):
        """One value per training run (index run - 1)."""
        if arena == "all":
            return np.mean([self.values(cond, a, cell, metric) for a in self.impl], axis=0)
        return self.per_run[self.conds[cond]["cells"][arena][cell]][metric]

    def same_unit(self, cond, arena, c1, c2):
        arenas = self.impl if arena == "all" else [arena]
        return all(self.conds[cond]["cells"][a][c1] == self.conds[cond]["cells"][a][c2] for a in arenas)

    def cond_of(self, case, signal):
        return next((c for c in self.order if self.conds[c]["case"] == case
                     and self.conds[c]["signal"] == signal), None)


# ---- comparisons ------------------------------------------------------------------------------


def directed(diff, direction):
    return -diff if direction == "less" else abs(diff) if direction == "two-sided" else diff


def welch(a, b, direction, family_size=1):
    c = gnp_stats.compare(a, b)
    g, glo, ghi = gnp_stats.hedges_ci(a, b)
    sd1 = float(np.std(a, ddof=1)) if len(a) > 1 else nan()
    sd2 = float(np.std(b, ddof=1)) if len(b) > 1 else nan()
    eff = directed(c["diff"], direction)
    res = {"test": "Welch", "n_high": len(a), "n_low": len(b), "mean_high": float(np.mean(a)),
           "mean_low": float(np.mean(b)), "sd_high": sd1, "sd_low": sd2, "diff": c["diff"],
           "ci_low": c["ci_low"], "ci_high": c["ci_high"], "t": c["t"], "df": c["df"],
           "p_one_greater": c["p_one"], "p_two": c["p_two"], "p": gnp_stats.p_directed(c["t"], c["df"], direction),
           "hedges_g": g, "g_low": glo, "g_high": ghi, "levene_p": c["levene_p"]}
    res["power"] = power_block(lambda e, n1, n2, al: gnp_stats.power_welch(e, sd1, sd2, n1, n2, al, direction),
                               eff, len(a), len(b), family_size)
    return res


def paired(on, off, direction, family_size=1):
    c = gnp_stats.compare_paired(on, off)
    res = {"test": "paired t", "n": c["n"], "mean_on": float(np.mean(on)), "mean_off": float(np.mean(off)),
           "diff": c["diff"], "sd_diff": c["sd"], "ci_low": c["ci_low"], "ci_high": c["ci_high"], "t": c["t"],
           "df": c["df"], "p_one_greater": c["p_one"], "p_two": c["p_two"],
           "p": gnp_stats.p_directed(c["t"], c["df"], direction),
           "hedges_g": c["hedges_g"], "g_low": c["g_low"], "g_high": c["g_high"]}
    res["power"] = power_block(lambda e, n, _n2, al: gnp_stats.power_paired(e, c["sd"], n, al, direction),
                               directed(c["diff"], direction), c["n"], c["n"], family_size)
    return res


def power_block(power, effect, n1, n2, family_size, reference=None):
    """Power for the observed effect with the observed sds, and the n per
    group for 80 % power at 5 % and at 5 %/m (Holm's first step)."""
    out = {"effect": effect, "power": power(effect, n1, n2, ALPHA) if effect > 0 else nan()}
    for key, al in (("n80", ALPHA), ("n80_family", ALPHA / family_size)):
        out[key] = gnp_stats.n_for_power(lambda n: power(effect, n, n, al)) if effect > 0 else None
    out["_power"] = power
    out["n"] = (n1, n2)
    return out


def with_reference(res, reference, family_size):
    """The power block again for a declared effect of interest."""
    if reference is None:
        return
    pw = res["power"]["_power"]
    n1, n2 = res["power"]["n"]
    res["power_reference"] = {"effect": reference, "power": pw(reference, n1, n2, ALPHA),
                              "n80": gnp_stats.n_for_power(lambda n: pw(reference, n, n, ALPHA)),
                              "n80_family": gnp_stats.n_for_power(lambda n: pw(reference, n, n,
                                                                               ALPHA / family_size))}


def strip_private(res):
    for k in ("power", "power_reference"):
        if k in res:
            res[k] = {a: b for a, b in res[k].items() if not a.startswith("_") and a != "n"}
    return res


def evaluate(st, h, family_size=1):
    """The comparison a hypothesis declares."""
    kind, d, metric, arena = h["kind"], h["direction"], h["metric"], h.get("arena")
    if kind == "training":
        res = welch(st.finals[h["high"]], st.finals[h["low"]], d, family_size)
    elif kind == "difference":
        res = welch(st.values(h["high"], arena, h["cell"], metric), st.values(h["low"], arena, h["cell"], metric),
                    d, family_size)
    elif kind == "gain":
        res = paired(st.values(h["condition"], arena, h["cell"], metric),
                     st.values(h["condition"], arena, h["baseline"], metric), d, family_size)
        res["same_simulations"] = st.same_unit(h["condition"], arena, h["cell"], h["baseline"])
    else:
        gains = [st.values(c, arena, h["cell"], metric) - st.values(c, arena, h["baseline"], metric)
                 for c in (h["high"], h["low"])]
        res = welch(gains[0], gains[1], d, family_size)
    with_reference(res, h.get("reference_effect"), family_size)
    return strip_private(res)


def hypotheses(st):
    hs = st.plan["hypotheses"]
    m = sum(1 for h in hs if h["family"] == "primary")
    out = []
    for h in hs:
        r = evaluate(st, h, m if h["family"] == "primary" else 1)
        out.append({**h, "result": r})
    prim = [x for x in out if x["family"] == "primary"]
    for x, adj in zip(prim, gnp_stats.holm([x["result"]["p"] for x in prim])):
        x["result"]["p_holm"] = adj
    for x in out:
        x["verdict"] = verdict(x)
    return out


def verdict(x):
    r, d = x["result"], x["direction"]
    if math.isnan(r["p"]):
        return "not testable (fewer than 2 runs, or no spread)"
    if x["family"] == "primary":
        p, how = r["p_holm"], "Holm"
    else:
        p, how = r["p"], "uncorrected, exploratory"
    if p < ALPHA:
        return f"supported ({how} p = {fmt_p(p)})"
    text = f"not supported ({how} p = {fmt_p(p)})"
    if d != "two-sided" and r["p_two"] < ALPHA and directed(r["diff"], d) < 0:
        text += f"; the opposite difference is significant (two-tailed p = {fmt_p(r['p_two'])}, uncorrected)"
    return text


# ---- the fixed tables --------------------------------------------------------------------------


def table3(st):
    """Per arena and "all": each condition in the headline cell, per run, and
    the case pairs (B - A per learning signal, B - RL, RL - GNP)."""
    cell = st.plan["grid"]["headline"]
    rows, comps = [], []
    for arena in st.impl + ["all"] + st.refs:
        for c in st.order:
            for metric in ("avg_reward", "reward_per_node"):
                v = st.values(c, arena, cell, metric)
                rows.append({"arena": arena, "condition": c, "metric": metric, **gnp_stats.describe(v)})
        for hi_case, lo_case in PAIRS:
            for s in SIGNALS:
                hi, lo = st.cond_of(hi_case, s), st.cond_of(lo_case, s)
                if hi is None or lo is None:
                    continue
                for metric in ("avg_reward", "reward_per_node"):
                    r = strip_private(welch(st.values(hi, arena, cell, metric), st.values(lo, arena, cell, metric),
                                            "greater"))
                    comps.append({"arena": arena, "high": hi, "low": lo, "metric": metric, "cell": cell, **r})
    return rows, comps


def grid_levels(st):
    lv = st.plan["grid"]["levels"]
    rows = [f"n{n}-{l}" for n, l in itertools.product(lv["noise"], lv["learning"])]
    cols = [f"{q}-{r}" for q, r in itertools.product(lv["q"], lv["rates"])]
    return rows, cols


def grid_diffs(st):
    """B - A in every cell, per arena and learning signal."""
    out = []
    for arena in st.impl + ["all"] + st.refs:
        for s in SIGNALS:
            b, a = st.cond_of("B", s), st.cond_of("A", s)
            if a is None or b is None:
                continue
            for cell in st.plan["grid"]["cells"]:
                r = strip_private(welch(st.values(b, arena, cell, "avg_reward"),
                                        st.values(a, arena, cell, "avg_reward"), "two-sided"))
                out.append({"arena": arena, "signal": s, "cell": cell, "high": b, "low": a, **r})
    return out


def gains(st):
    """On minus off, the same genomes, for every (noise, q, rates) of the grid."""
    lv = st.plan["grid"]["levels"]
    out = []
    if not {"on", "off"} <= set(lv["learning"]):
        return out
    for c in st.order:
        for arena in st.impl + ["all"] + st.refs:
            for n, q, r in itertools.product(lv["noise"], lv["q"], lv["rates"]):
                on, off = f"n{n}-on-{q}-{r}", f"n{n}-off-{q}-{r}"
                res = strip_private(paired(st.values(c, arena, on, "avg_reward"),
                                           st.values(c, arena, off, "avg_reward"), "two-sided"))
                out.append({"condition": c, "arena": arena, "noise": n, "q": q, "rates": r, "cell": on,
                            "baseline": off, "same_simulations": st.same_unit(c, arena, on, off), **res})
    return out


def behaviour(st):
    cell = st.plan["grid"]["headline"]
    return [{"condition": c, "arena": arena, "metric": m, **gnp_stats.describe(st.values(c, arena, cell, m))}
            for arena in st.impl + ["all"] + st.refs for c in st.order for m in BEHAVIOUR]


def grid_runs(st):
    """Every condition in every cell, arena and metric: n, mean, sd over
    runs, and the per-run values themselves (run 1 first)."""
    return [{"condition": c, "arena": arena, "cell": cell, "metric": m, "unit": unit_of(st, c, arena, cell),
             **gnp_stats.describe(v), "runs": " ".join(repr(float(x)) for x in v)}
            for c in st.order for arena in st.impl + ["all"] + st.refs for cell in st.plan["grid"]["cells"]
            for m in METRICS for v in [st.values(c, arena, cell, m)]]


def unit_of(st, c, arena, cell):
    if arena == "all":
        return "mean over " + " ".join(st.conds[c]["cells"][a][cell] for a in st.impl)
    return st.conds[c]["cells"][arena][cell]


def training(st):
    return [{"condition": c, **gnp_stats.describe(st.finals[c])} for c in st.order]


def best_genomes(st):
    out = []
    for t in st.traces:
        u, m = t["unit"], t["marker"]
        src = t["source"]
        run = m["run"]
        vals = {k: float(st.per_run[src][k][run - 1]) for k in ("avg_reward",) + BEHAVIOUR}
        out.append({"condition": u["condition"], "arena": u["arena"], "run": run, "start": u["start"],
                    "cell": u["cell"], "trace_fitness": t["fitness"], "run_means": vals})
    return out


def compute(st):
    stages = {}
    for u in st.plan["units"]:
        m = st.markers.get(u["id"])
        if m is None:
            continue
        s = stages.setdefault(u["stage"], {"units": 0, "seconds": 0.0, "robot_steps": 0, "hosts": set(),
                                            "commits": set(), "first": None, "last": None})
        s["units"] += 1
        s["seconds"] += float(m.get("train_s") or m.get("wall_s") or 0.0)
        s["robot_steps"] += int(m.get("robot_steps", 0))
        s["hosts"].add(m.get("host", "?"))
        s["commits"].add(m.get("commit", "?"))
        f = m.get("finished_utc")
        if f:
            s["first"] = min(s["first"] or f, f)
            s["last"] = max(s["last"] or f, f)
            end = calendar.timegm(time.strptime(f, "%Y-%m-%dT%H:%M:%SZ"))
            s["start_s"] = min(s.get("start_s", end), end - float(m.get("wall_s", 0.0)))
            s["end_s"] = max(s.get("end_s", end), end)
    for s in stages.values():
        s["hosts"], s["commits"] = sorted(s["hosts"]), sorted(s["commits"])
        s["rate"] = s["robot_steps"] / s["seconds"] if s["seconds"] > 0 else None
    return stages


# ---- figures ------------------------------------------------------------------------------------


def plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as p

    p.rcParams["svg.hashsalt"] = "gnp"
    return p


def fig_grid(st, diffs, arena, out):
    p = plt()
    rows, cols = grid_levels(st)
    sigs = [s for s in SIGNALS if any(d["arena"] == arena and d["signal"] == s for d in diffs)]
    if not sigs:
        return None
    vals = [d["diff"] for d in diffs if d["arena"] == arena and not math.isnan(d["diff"])]
    vmax = max([abs(v) for v in vals] + [1e-6])
    fig, axes = p.subplots(1, len(sigs), figsize=(4.8 * len(sigs) + 1.2, 0.75 * len(rows) + 1.9), squeeze=False)
    for ax, s in zip(axes[0], sigs):
        m = np.full((len(rows), len(cols)), np.nan)
        for d in diffs:
            if d["arena"] == arena and d["signal"] == s:
                n, l, q, r = d["cell"].split("-")
                i, j = rows.index(f"{n}-{l}"), cols.index(f"{q}-{r}")
                m[i, j] = d["diff"]
                dark = not math.isnan(d["diff"]) and abs(d["diff"]) > 0.6 * vmax
                ax.text(j, i, f"{d['diff']:+.3f}\n[{d['ci_low']:+.3f},\n{d['ci_high']:+.3f}]",
                        ha="center", va="center", fontsize=6.5, color="white" if dark else "black")
        im = ax.imshow(m, cmap="RdBu", vmin=-vmax, vmax=vmax, aspect="auto")
        ax.set_xticks(range(len(cols)))
        ax.set_xticklabels(cols, fontsize=7, rotation=20)
        ax.set_yticks(range(len(rows)))
        ax.set_yticklabels(rows, fontsize=7)
        ax.set_title(f"signal {s}: B - A", fontsize=9)
    fig.colorbar(im, ax=axes[0].tolist(), shrink=0.8, label="B - A, reward per step")
    fig.suptitle(f"{arena}: B - A per training run, 95 % CI (Welch)", fontsize=10)
    fig.savefig(out, dpi=100)
    p.close(fig)
    return out


def fig_gain(st, gain_rows, out):
    p = plt()
    lv = st.plan["grid"]["headline"].split("-")
    sel = [g for g in gain_rows if g["cell"] == st.plan["grid"]["headline"]]
    if not sel:
        return None
    arenas = st.impl + ["all"] + st.refs
    fig, ax = p.subplots(figsize=(max(6.4, 0.9 * len(arenas) * len(st.order) / 4), 4.2))
    w = 0.8 / len(st.order)
    for k, c in enumerate(st.order):
        g = [next(x for x in sel if x["condition"] == c and x["arena"] == a) for a in arenas]
        x = np.arange(len(arenas)) + (k - (len(st.order) - 1) / 2) * w
        y = np.array([v["diff"] for v in g])
        lo = y - np.array([v["ci_low"] if not math.isnan(v["ci_low"]) else v["diff"] for v in g])
        hi = np.array([v["ci_high"] if not math.isnan(v["ci_high"]) else v["diff"] for v in g]) - y
        ax.bar(x, y, w, label=c, yerr=[lo, hi], capsize=2, error_kw={"linewidth": 0.8})
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xticks(range(len(arenas)))
    ax.set_xticklabels(arenas, fontsize=8)
    ax.set_ylabel("learning on - off, reward per step")
    ax.set_title(f"Learning gain in the implementation phase (noise {lv[0][1:]}, Q {lv[2]}, {lv[3]} rates; "
                 "paired, 95 % CI)", fontsize=9)
    ax.legend(fontsize=7, ncol=4)
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    p.close(fig)
    return out


def fig7(st, arena, out):
    p = plt()
    traces = [t for t in st.traces if t["unit"]["arena"] == arena]
    if not traces:
        return None
    _name, walls, _starts = pt.read_arena(st.path(st.arenas[arena]["copy"]))
    cols = min(4, len(traces))
    rows = (len(traces) + cols - 1) // cols
    fig, axes = p.subplots(rows, cols, figsize=(3.6 * cols, 3.2 * rows), squeeze=False)
    for k, t in enumerate(traces):
        ax = axes[k // cols][k % cols]
        for _kind, pts in walls:
            ax.plot([q[0] for q in pts], [q[1] for q in pts], color="black", linewidth=1.4)
        ax.plot(t["xs"], t["ys"], color="tab:blue", linewidth=0.6)
        ax.plot(t["xs"][0], t["ys"][0], "o", color="tab:green", markersize=4)
        ax.plot(t["xs"][-1], t["ys"][-1], "s", color="tab:red", markersize=3)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        r = t["row"]
        ax.set_title(f"{t['unit']['condition']} (run {t['marker']['run']})", fontsize=8)
        ax.set_xlabel(f"reward {t['fitness']:.3f}, band {r['band_share']:.2f}, laps {r['outer_laps']:.1f}, "
                      f"contact {r['contact_share']:.2f}", fontsize=6)
    for k in range(len(traces), rows * cols):
        axes[k // cols][k % cols].set_axis_off()
    fig.suptitle(f"Figure 7, {arena}: each condition's best genome from {traces[0]['unit']['start']}, "
                 f"{st.scale['impl_steps']} steps", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    p.close(fig)
    return out


def fig_behaviour(st, rows, out):
    p = plt()
    arenas = st.impl + ["all"] + st.refs
    metrics = ("band_share", "outer_laps", "contact_share")
    fig, axes = p.subplots(len(metrics), 1, figsize=(max(6.4, 0.25 * len(arenas) * len(st.order)), 2.6 * len(metrics)),
                           squeeze=False)
    w = 0.8 / len(st.order)
    for ax, m in zip(axes[:, 0], metrics):
        for k, c in enumerate(st.order):
            sel = [next(r for r in rows if r["condition"] == c and r["arena"] == a and r["metric"] == m)
                   for a in arenas]
            x = np.arange(len(arenas)) + (k - (len(st.order) - 1) / 2) * w
            ax.bar(x, [s["mean"] for s in sel], w, yerr=[0 if math.isnan(s["sd"]) else s["sd"] for s in sel],
                   capsize=2, label=c, error_kw={"linewidth": 0.7})
        ax.set_xticks(range(len(arenas)))
        ax.set_xticklabels(arenas, fontsize=8)
        ax.set_ylabel(m, fontsize=8)
        ax.grid(alpha=0.3, axis="y")
    axes[0, 0].legend(fontsize=7, ncol=4)
    axes[0, 0].set_title(f"Behaviour in the cell {st.plan['grid']['headline']} (mean over runs, +-1 sd)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    p.close(fig)
    return out


# ---- tables as files ------------------------------------------------------------------------------


def write_csv(path, rows, columns):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow(["" if r.get(c) is None else repr(r[c]) if isinstance(r.get(c), float) else r.get(c)
                        for c in columns])


COMP_COLS = ["diff", "ci_low", "ci_high", "t", "df", "p_one_greater", "p_two", "hedges_g", "g_low", "g_high"]


def write_tables(res, outdir):
    os.makedirs(outdir, exist_ok=True)
    write_csv(os.path.join(outdir, "table3_runs.csv"), res["table3"]["rows"],
              ["arena", "condition", "metric", "n", "mean", "sd"])
    write_csv(os.path.join(outdir, "table3_comparisons.csv"), res["table3"]["comparisons"],
              ["arena", "high", "low", "metric", "cell", "n_high", "n_low", "mean_high", "mean_low",
               "sd_high", "sd_low"] + COMP_COLS + ["levene_p"])
    write_csv(os.path.join(outdir, "grid_b_minus_a.csv"), res["grid"],
              ["arena", "signal", "cell", "high", "low", "mean_high", "mean_low"] + COMP_COLS)
    write_csv(os.path.join(outdir, "learning_gain.csv"), res["gains"],
              ["condition", "arena", "cell", "baseline", "same_simulations", "n", "mean_on", "mean_off",
               "sd_diff"] + COMP_COLS)
    write_csv(os.path.join(outdir, "behaviour.csv"), res["behaviour"],
              ["arena", "condition", "metric", "n", "mean", "sd"])
    write_csv(os.path.join(outdir, "training.csv"), res["training"], ["condition", "n", "mean", "sd"])
    write_csv(os.path.join(outdir, "grid_runs.csv"), res["grid_runs"],
              ["condition", "arena", "cell", "metric", "unit", "n", "mean", "sd", "runs"])
    hyp = [{"id": h["id"], "family": h["family"], "kind": h["kind"], "direction": h["direction"],
            "metric": h["metric"], "arena": h.get("arena"), **{k: h["result"].get(k) for k in
                                                              COMP_COLS + ["p", "p_holm"]},
            "verdict": h["verdict"]} for h in res["hypotheses"]]
    write_csv(os.path.join(outdir, "hypotheses.csv"), hyp,
              ["id", "family", "kind", "direction", "metric", "arena"] + COMP_COLS + ["p", "p_holm", "verdict"])


# ---- REPORT.md ------------------------------------------------------------------------------------


def comparison_text(h):
    k = h["kind"]
    if k == "difference":
        return f"{h['high']} - {h['low']}"
    if k == "training":
        return f"{h['high']} - {h['low']} (final best training fitness)"
    if k == "gain":
        return f"{h['condition']}: {h['cell']} - {h['baseline']} (paired)"
    return f"gain({h['high']}) - gain({h['low']}), gain = {h['cell']} - {h['baseline']}"


def one_line(text):
    """A study file's multi-line value as one table cell (a newline ends a row)."""
    return " ".join(text.split())


def md_hypotheses(res):
    lines = ["| id | family | claim | comparison | cell | arena | metric | direction | estimate [95 % CI] | "
             "g [95 % CI] | p (raw) | p (Holm) | verdict |", "|" + "---|" * 13]
    for h in res["hypotheses"]:
        r = h["result"]
        lines.append(
            f"| {h['id']} | {h['family']} | {one_line(h['claim'])} | {comparison_text(h)} | {h.get('cell', '-')} | "
            f"{h.get('arena') or '-'} | {h['metric']} | {h['direction']} | {fmt(r['diff'])} "
            f"[{fmt(r['ci_low'])}, {fmt(r['ci_high'])}] | {fmt(r['hedges_g'], 2)} [{fmt(r['g_low'], 2)}, "
            f"{fmt(r['g_high'], 2)}] | {fmt_p(r['p'])} | {fmt_p(r.get('p_holm'))} | {h['verdict']} |")
    return lines


def n_text(n):
    return "> 100000" if n is None else str(n)


def md_power(res):
    m = sum(1 for h in res["hypotheses"] if h["family"] == "primary")
    lines = [f"| id | n per group | observed effect | power at 5 % | n for 80 % at 5 % | n for 80 % at 5 %/{m} | "
             "declared effect | its power | its n at 5 % / at 5 %/m |", "|" + "---|" * 9]
    for h in res["hypotheses"]:
        if h["family"] != "primary":
            continue
        r = h["result"]
        pw = r["power"]
        n = r.get("n", r.get("n_high"))
        ref = r.get("power_reference")
        eff = pw["effect"]
        why = "n/a (not testable)" if math.isnan(eff) else "n/a (observed effect in the other direction)"
        lines.append(
            f"| {h['id']} | {n} | {fmt(eff)} | {fmt(pw['power'], 2) if eff > 0 else why} | "
            f"{n_text(pw['n80']) if eff > 0 else '-'} | {n_text(pw['n80_family']) if eff > 0 else '-'} | "
            + (f"{fmt(ref['effect'])} | {fmt(ref['power'], 2)} | {n_text(ref['n80'])} / {n_text(ref['n80_family'])} |"
               if ref else "- | - | - |"))
    return lines


def md_table3(st, res):
    out = []
    for arena in st.impl + ["all"] + st.refs:
        title = ("the mean over the implementation arenas" if arena == "all" else
                 f"{arena} (reference: the training arena from its other starts)" if arena in st.refs else arena)
        out += [f"### {title}", "", "| condition | per step: mean +- sd (n) | per node execution: mean +- sd (n) |",
                "|---|---|---|"]
        for c in st.order:
            r = {m: next(x for x in res["table3"]["rows"] if x["arena"] == arena and x["condition"] == c
                         and x["metric"] == m) for m in ("avg_reward", "reward_per_node")}
            out.append(f"| {c} | " + " | ".join(f"{fmt(r[m]['mean'])} +- {fmt(r[m]['sd'])} ({r[m]['n']})"
                                               for m in ("avg_reward", "reward_per_node")) + " |")
        out += ["", "| comparison | average | difference [95 % CI] | Hedges' g [95 % CI] | Welch t (df) | "
                    "p one-tailed (high > low) | p two-tailed |", "|---|---|---|---|---|---|---|"]
        for c in res["table3"]["comparisons"]:
            if c["arena"] != arena:
                continue
            out.append(f"| {c['high']} - {c['low']} | {'per step' if c['metric'] == 'avg_reward' else 'per node'} | "
                       f"{fmt(c['diff'])} [{fmt(c['ci_low'])}, {fmt(c['ci_high'])}] | {fmt(c['hedges_g'], 2)} "
                       f"[{fmt(c['g_low'], 2)}, {fmt(c['g_high'], 2)}] | {fmt(c['t'], 2)} ({fmt(c['df'], 1)}) | "
                       f"{fmt_p(c['p_one_greater'])} | {fmt_p(c['p_two'])} |")
        out.append("")
    return out


def md_grid(st, res, figs):
    out = []
    for arena in st.impl + ["all"] + st.refs:
        sel = [d for d in res["grid"] if d["arena"] == arena]
        if not sel:
            continue
        sigs = [s for s in SIGNALS if any(d["signal"] == s for d in sel)]
        out += [f"### {arena}", ""]
        if figs.get(arena):
            out += [f"![B - A over the grid, {arena}](figures/{os.path.basename(figs[arena])})", ""]
        out += ["| cell | " + " | ".join(f"signal {s}: B - A [95 % CI], p two-tailed" for s in sigs) + " |",
                "|---|" + "---|" * len(sigs)]
        for cell in st.plan["grid"]["cells"]:
            cells = [next(d for d in sel if d["signal"] == s and d["cell"] == cell) for s in sigs]
            out.append(f"| {cell} | " + " | ".join(f"{fmt(d['diff'])} [{fmt(d['ci_low'])}, {fmt(d['ci_high'])}], "
                                                   f"{fmt_p(d['p_two'])}" for d in cells) + " |")
        out.append("")
    return out


def md_gains(st, res):
    head = st.plan["grid"]["headline"].split("-")
    n, q = head[0][1:], head[2]
    rates = st.plan["grid"]["levels"]["rates"]
    out = [f"Noise {n}, Q {q}; on minus off for the same genomes, paired t (two-tailed), per training run.",
           "", "| condition | arena | " + " | ".join(f"{r} rates: gain [95 % CI], p" for r in rates) + " |",
           "|---|---|" + "---|" * len(rates)]
    for c in st.order:
        for arena in st.impl + ["all"] + st.refs:
            cells = []
            for r in rates:
                g = next(x for x in res["gains"] if x["condition"] == c and x["arena"] == arena and x["noise"] == n
                         and x["q"] == q and x["rates"] == r)
                cells.append("0 (the same simulations: no learning)" if g["same_simulations"] and
                             st.conds[c]["method"] == "gnp" else
                             f"{fmt(g['diff'])} [{fmt(g['ci_low'])}, {fmt(g['ci_high'])}], {fmt_p(g['p_two'])}")
            out.append(f"| {c} | {arena} | " + " | ".join(cells) + " |")
    return out


def md_behaviour(st, res):
    out = ["| condition | arena | " + " | ".join(BEHAVIOUR) + " |", "|---|---|" + "---|" * len(BEHAVIOUR)]
    for arena in st.impl + ["all"] + st.refs:
        for c in st.order:
            vals = [next(r for r in res["behaviour"] if r["condition"] == c and r["arena"] == arena
                         and r["metric"] == m) for m in BEHAVIOUR]
            out.append(f"| {c} | {arena} | " + " | ".join(f"{fmt(v['mean'], 3)} +- {fmt(v['sd'], 3)}" for v in vals)
                       + " |")
    return out


def md_best(st, res):
    out = ["| condition | best run | arena | start | trace reward | run's mean reward | band_share | "
           "outer_laps | contact_share |", "|" + "---|" * 9]
    for b in res["best"]:
        v = b["run_means"]
        out.append(f"| {b['condition']} | {b['run']} | {b['arena']} | {b['start']} | {fmt(b['trace_fitness'], 3)} | "
                   f"{fmt(v['avg_reward'], 3)} | {fmt(v['band_share'], 3)} | {fmt(v['outer_laps'], 2)} | "
                   f"{fmt(v['contact_share'], 3)} |")
    return out


def md_compute(res):
    out = ["| stage | units | compute (s) | robot steps | robot steps/s | first finished | last finished | "
           "hosts | commits |", "|" + "---|" * 9]
    total = 0.0
    for stage in STAGES:
        s = res["compute"].get(stage)
        if not s:
            continue
        total += s["seconds"]
        rate = f"{s['rate']:.3g}" if s["rate"] else "-"
        out.append(f"| {stage} | {s['units']} | {s['seconds']:.0f} | {s['robot_steps']:.4g} | {rate} | "
                   f"{s['first']} | {s['last']} | {' '.join(s['hosts'])} | {' '.join(s['commits'])} |")
    spans = [s for s in res["compute"].values() if "start_s" in s]
    span = max(s["end_s"] for s in spans) - min(s["start_s"] for s in spans) if spans else 0.0
    out += ["", f"Total: {total:.0f} s ({total / 3600:.2f} h) of unit time. Training time is `gnp train`'s own "
                "count (log.csv `seconds`, across resumes); the other stages' is the driver's wall time per unit. "
                f"From the first unit's start to the last one's end: {span:.0f} s ({span / 3600:.2f} h), "
                "pauses between sittings included."]
    return out


def md_design(st):
    p, s = st.plan, st.scale
    lines = [f"- study file: `{p['study_file']}` (a copy: `study.ini`; sha256 {p['study_sha256'][:16]}...)",
             f"- {s['runs']} training runs per condition, {s['population']} individuals x {s['generations']} "
             f"generations; run k has seed {s['seed']} + k",
             f"- implementation phase: {s['impl_steps']} steps from every start of each arena, {s['reps']} "
             f"repetitions per start; base seed {s['seed']}",
             f"- settings common to all training runs: {', '.join(f'`{x}`' for x in p['training_sets']) or 'none'}",
             "- the model, as the implementation rows record it: " + "; ".join(
                 f"IR model {ir}, score from {sc} readings" for ir, sc in sorted(st.models, key=str)),
             "", "| condition | case | preset | method | signal | training eps / alpha / gamma | distinct grid cells |",
             "|---|---|---|---|---|---|---|"]
    for c in p["conditions"]:
        n = len(set(c["cells"][st.impl[0]].values()))
        lines.append(f"| {c['id']} | {c['case']} | {c['preset']} | {c['method']} | {c['signal']} | "
                     f"{c['epsilon']:g} / {c['alpha']:g} / {c['gamma']:g} | {n} of {len(p['grid']['cells'])} |")
    lines += ["", "| arena | starts | role |", "|---|---|---|"]
    for a in p["arenas"]:
        role = (f"reference: `{a['source']}` without its training start(s) {', '.join(a['removed_starts'])}"
                if a["reference"] else f"implementation: `{a['source']}`")
        lines.append(f"| {a['id']} | {len(a['starts'])} | {role} |")
    g = p["grid"]
    lines += ["", f"Grid: {' x '.join(f'{k} {{' + ', '.join(g['levels'][k]) + '}' for k in GRID_FACTORS)}; "
                  f"paper rates eps {g['paper']['epsilon']:g}, alpha {g['paper']['alpha']:g}, gamma "
                  f"{g['paper']['gamma']:g}; own rates are the condition's training rates; learning off is alpha 0 "
                  f"with the rates' epsilon. Cells that run the same simulations are run once and reported under "
                  f"every label. Headline cell (Table 3): `{g['headline']}`. 'all' is each run's mean over the "
                  f"implementation arenas; the reference is in no 'all'."]
    return lines


def write_report(st, res, figs, out):
    p = st.plan
    L = [f"# Study {p['name']}", "",
         "Made by `analysis/study_report.py` from the files in this directory only; "
         "`host_sim/study.py` ran the units (docs/experiments.md, \"The study\").", ""]
    if p["scale"].get("description"):
        L += [p["scale"]["description"], ""]
    L += ["## Design", ""] + md_design(st) + [""]
    L += ["## Hypotheses and verdicts", "",
          "Declared in the study file before the study ran. The primary ones are one family, Holm-corrected at "
          "5 %, each p in its declared direction (one-tailed for greater / less); the secondary ones are "
          "exploratory, with raw p. The unit is the training run. Differences between conditions: Welch; "
          "gains (on minus off, the same genomes): paired t, with g_z (mean / sd of the differences); gain "
          "differences: Welch on the per-run gains.", ""]
    L += md_hypotheses(res) + [""]
    L += ["### Power of the primary comparisons", "",
          "From the noncentral t with the observed sds: the power to detect the observed effect (a function of "
          "the p-value, shown as asked, not evidence on its own), and the runs per group a new study would need "
          "for 80 % power, at 5 % and at Holm's first step; with the effect the study file declares, where it "
          "declares one.", ""] + md_power(res) + [""]
    L += ["## Table 3 per arena", "",
          f"Cell `{p['grid']['headline']}`, per training run: each run's mean over its simulations "
          f"({p['scale']['reps']} per start, from every start of the arena); per step is eq. 8 (the score averaged over time steps), "
          "per node execution the score summed over the simulation divided by its node executions.", ""]
    L += md_table3(st, res)
    L += ["## B - A over the implementation grid", "",
          "Per arena and learning signal (each signal's A and B conditions), average reward per step, Welch, "
          "two-tailed, uncorrected.", ""] + md_grid(st, res, figs["grid"])
    L += ["## Learning gain", ""] + md_gains(st, res)
    if figs.get("gain"):
        L += ["", "![learning gain](figures/gain.png)"]
    L += ["", "## Behaviour", "", f"Cell `{p['grid']['headline']}`, per training run, mean +- sd over runs "
          "(band_share: steps 5-40 mm from a wall; outer_laps: laps of the outer wall; contact_share: steps "
          "touching a wall; docs/experiments.md).", ""] + md_behaviour(st, res)
    if figs.get("behaviour"):
        L += ["", "![behaviour](figures/behaviour.png)"]
    L += ["", "## Figure 7: the best genome of each condition", "",
          f"The run with the highest mean reward in `{p['grid']['trace_cell']}` averaged over the implementation "
          "arenas; each trajectory reproduces that run's repetition-0 simulation from the arena's trace start "
          "(its reward equals the simulation's row, checked).", ""] + md_best(st, res) + [""]
    for arena, f in figs["fig7"].items():
        if f:
            L += [f"![Figure 7, {arena}](figures/{os.path.basename(f)})", ""]
    L += ["## Figure 8: training", "", "![Figure 8](figures/fig8.png)", "",
          "Mean over runs of the best fitness per generation, with a band of +-1 sd across runs; colour by "
          "case, line style by learning signal (solid noisy, dashed clean, dotted median3).", "",
          "| condition | final best fitness: mean +- sd (n) |", "|---|---|"]
    L += [f"| {t['condition']} | {fmt(t['mean'])} +- {fmt(t['sd'])} ({t['n']}) |" for t in res["training"]]
    L += ["", "## Compute", ""] + md_compute(res) + [""]
    L += ["## Files", "", "`summary.json` (every number), `tables/*.csv` (full precision; `grid_runs.csv`: every "
          "condition in every cell, arena and metric, n, mean, sd and the per-run values, with the unit that ran "
          "it), `figures/*.png`.", ""]
    with open(out, "w") as f:
        f.write("\n".join(L) + "\n")


# ---- main ------------------------------------------------------------------------------------------


def analyze(results):
    st = Study(results)
    res = {"hypotheses": hypotheses(st)}
    rows, comps = table3(st)
    res.update(table3={"rows": rows, "comparisons": comps}, grid=grid_diffs(st), gains=gains(st),
               behaviour=behaviour(st), training=training(st), best=best_genomes(st), compute=compute(st),
               grid_runs=grid_runs(st))
    figdir = os.path.join(results, "figures")
    os.makedirs(figdir, exist_ok=True)
    arenas = st.impl + ["all"] + st.refs
    figs = {"grid": {a: fig_grid(st, res["grid"], a, os.path.join(figdir, f"grid_{a}.png")) for a in arenas},
            "gain": fig_gain(st, res["gains"], os.path.join(figdir, "gain.png")),
            "fig7": {a: fig7(st, a, os.path.join(figdir, f"fig7_{a}.png")) for a in st.impl + st.refs},
            "behaviour": fig_behaviour(st, res["behaviour"], os.path.join(figdir, "behaviour.png"))}
    styles = {c: {"color": CASE_COLORS.get(st.conds[c]["case"]),
                  "linestyle": SIGNAL_STYLES.get(st.conds[c]["signal"], "-")} for c in st.order}
    fig8.draw(os.path.join(figdir, "fig8.png"), {c: st.logs[c] for c in st.order},
              title=f"Study {st.plan['name']}: best fitness in training (+-1 sd)", styles=styles, minmax=False,
              figsize=(7.5, 5.0))
    write_tables(res, os.path.join(results, "tables"))
    summary = {"study": st.plan["name"], "study_sha256": st.plan["study_sha256"], "scale": st.scale, **res,
               "training_final_best": {c: st.finals[c].tolist() for c in st.order}}
    with open(os.path.join(results, "summary.json"), "w") as f:
        json.dump(clean(summary), f, indent=1, sort_keys=True)
    write_report(st, res, figs, os.path.join(results, "REPORT.md"))
    return res


def main(argv):
    ap = argparse.ArgumentParser(prog="study_report.py", description="The report of a study's results directory.")
    ap.add_argument("results", help="results directory written by host_sim/study.py")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.results):
        print(f"study_report.py: {args.results}: not a directory", file=sys.stderr)
        return 2
    try:
        res = analyze(args.results)
    except BadInput as e:
        print(f"study_report.py: {e}", file=sys.stderr)
        return 2
    except pt.BadInput as e:
        print(f"study_report.py: {e}", file=sys.stderr)
        return 2
    for h in res["hypotheses"]:
        if h["family"] == "primary":
            print(f"{h['id']}: {h['verdict']}")
    print(f"study_report.py: wrote {os.path.join(args.results, 'REPORT.md')}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
