"""Table 3 of the paper: implementation-phase average reward per case, with
the statistics computed by scipy.

Input: the implementation phase's per-simulation CSV (gnp eval), one row per
simulation: case, run, start, rep, seed, avg_reward (other columns ignored).

The unit of analysis.  The 3000 simulations of a case are not independent:
they come from 10 trained individuals (one per training run), 300 each.  The
primary comparison therefore takes each training run's mean over its
simulations (n = 10 per case), as the paper's p-value implies (its means and
standard deviations with n = 10 give t = 3.08, df = 18, two-tailed p = 0.0065,
its printed value).  The per-simulation comparison (n = 3000) is also given,
labelled, because it is what the paper's "3000 simulations" suggests.

Test: Welch's t-test (scipy.stats.ttest_ind, equal_var=False), one-tailed in
the paper's direction (B > A); Levene's test (scipy.stats.levene) is reported
so a reader can see whether equal variances were plausible, but Welch is used
either way (failing to reject is not showing equality).  The 95 % confidence
interval of the difference uses the Welch-Satterthwaite degrees of freedom and
scipy.stats.t; the effect size is Hedges' g.
"""

import csv
import math

import numpy as np
from scipy import stats


class BadInput(Exception):
    """A file the analysis cannot use; the message names file[:line]."""


EVAL_COLUMNS = ("case", "run", "avg_reward")


def read_eval_csv(paths):
    """Rows of one or more eval CSVs as dicts; numeric fields converted.
    Raises BadInput naming the file and line of anything unusable."""
    rows = []
    for path in paths:
        try:
            f = open(path, newline="")
        except OSError as e:
            raise BadInput(f"{path}: cannot read: {e.strerror}")
        with f:
            reader = csv.DictReader(f)
            missing = [c for c in EVAL_COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise BadInput(f"{path}:1: missing column(s) {', '.join(missing)}")
            for line, row in enumerate(reader, start=2):
                try:
                    row["avg_reward"] = float(row["avg_reward"])
                    row["run"] = int(row["run"])
                    if not row["case"]:
                        raise ValueError("empty case")
                except (TypeError, ValueError) as e:
                    raise BadInput(f"{path}:{line}: bad row ({e})")
                rows.append(row)
    return rows


def by_case(rows):
    """{case: {run: [avg_reward, ...]}} in file order."""
    out = {}
    for r in rows:
        out.setdefault(r["case"], {}).setdefault(r["run"], []).append(r["avg_reward"])
    return out


def describe(x):
    x = np.asarray(x, dtype=float)
    sd = float(np.std(x, ddof=1)) if len(x) > 1 else float("nan")
    return {"n": int(len(x)), "mean": float(np.mean(x)), "sd": sd}


def compare(a, b):
    """Welch comparison of samples a (e.g. case B) > b (e.g. case A)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    res = {"diff": float(np.mean(a) - np.mean(b))}
    if len(a) < 2 or len(b) < 2:
        res.update(t=float("nan"), df=float("nan"), p_one=float("nan"), p_two=float("nan"),
                   ci_low=float("nan"), ci_high=float("nan"), hedges_g=float("nan"),
                   levene_p=float("nan"))
        return res
    t_one = stats.ttest_ind(a, b, equal_var=False, alternative="greater")
    t_two = stats.ttest_ind(a, b, equal_var=False)
    va, vb = np.var(a, ddof=1) / len(a), np.var(b, ddof=1) / len(b)
    se = math.sqrt(va + vb)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1)) if se > 0 else float("inf")
    lo, hi = stats.t.interval(0.95, df, loc=res["diff"], scale=se) if se > 0 else (res["diff"], res["diff"])
    sp = math.sqrt(((len(a) - 1) * np.var(a, ddof=1) + (len(b) - 1) * np.var(b, ddof=1))
                   / (len(a) + len(b) - 2))
    g = res["diff"] / sp * (1 - 3 / (4 * (len(a) + len(b)) - 9)) if sp > 0 else float("nan")
    res.update(t=float(t_one.statistic), df=float(df), p_one=float(t_one.pvalue),
               p_two=float(t_two.pvalue), ci_low=float(lo), ci_high=float(hi), hedges_g=float(g),
               levene_p=float(stats.levene(a, b).pvalue))
    return res


# The paper's Table 3.  Its printed p (0.0065, labelled one-tailed) is what a
# two-tailed Welch test gives for these figures with n = 10 per case.
PAPER = {"A": {"mean": 0.070, "sd": 0.030}, "B": {"mean": 0.112, "sd": 0.031}, "p_printed": 0.0065}


def table3(rows, high="B", low="A"):
    """The table as a list of dicts (one per case and unit) and the comparisons."""
    cases = by_case(rows)
    table = []
    order = ["A", "B", "RL", "GNP"]
    for case in [c for c in order if c in cases] + sorted(c for c in cases if c not in order):
        runs = cases[case]
        run_means = [float(np.mean(v)) for v in runs.values()]
        sims = [x for v in runs.values() for x in v]
        table.append({"case": case, "unit": "training run", **describe(run_means)})
        table.append({"case": case, "unit": "simulation", **describe(sims)})
    comparisons = []
    if high in cases and low in cases:
        for unit in ("training run", "simulation"):
            if unit == "training run":
                a = [float(np.mean(v)) for v in cases[high].values()]
                b = [float(np.mean(v)) for v in cases[low].values()]
            else:
                a = [x for v in cases[high].values() for x in v]
                b = [x for v in cases[low].values() for x in v]
            comparisons.append({"unit": unit, "high": high, "low": low, **compare(a, b)})
    return table, comparisons


def fmt(x, digits=4):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    if isinstance(x, float) and abs(x) < 1e-4 and x != 0:
        return f"{x:.2e}"
    return f"{x:.{digits}f}"


def write_table3(table, comparisons, csv_path, md_path):
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "unit", "n", "mean", "sd"])
        for r in table:
            w.writerow([r["case"], r["unit"], r["n"], repr(r["mean"]), repr(r["sd"])])
        w.writerow([])
        w.writerow(["comparison", "unit", "diff", "ci95_low", "ci95_high", "t", "df",
                    "p_one_tailed", "p_two_tailed", "hedges_g", "levene_p"])
        for c in comparisons:
            w.writerow([f"{c['high']} > {c['low']}", c["unit"], repr(c["diff"]), repr(c["ci_low"]),
                        repr(c["ci_high"]), repr(c["t"]), repr(c["df"]), repr(c["p_one"]),
                        repr(c["p_two"]), repr(c["hedges_g"]), repr(c["levene_p"])])
    lines = ["| case | unit | n | mean | sd | paper mean | paper sd |",
             "|---|---|---|---|---|---|---|"]
    for r in table:
        paper = PAPER.get(r["case"], {})
        lines.append(f"| {r['case']} | {r['unit']} | {r['n']} | {fmt(r['mean'])} | {fmt(r['sd'])} | "
                     f"{fmt(paper.get('mean'), 3) if paper else '-'} | "
                     f"{fmt(paper.get('sd'), 3) if paper else '-'} |")
    lines += ["", "| comparison | unit | difference | 95 % CI | Welch t (df) | p one-tailed | "
              "p two-tailed | Hedges' g | Levene p |", "|---|---|---|---|---|---|---|---|---|"]
    for c in comparisons:
        lines.append(f"| {c['high']} > {c['low']} | {c['unit']} | {fmt(c['diff'])} | "
                     f"[{fmt(c['ci_low'])}, {fmt(c['ci_high'])}] | {fmt(c['t'], 2)} ({fmt(c['df'], 1)}) | "
                     f"{fmt(c['p_one'])} | {fmt(c['p_two'])} | {fmt(c['hedges_g'], 2)} | "
                     f"{fmt(c['levene_p'], 3)} |")
    with open(md_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return "\n".join(lines)
