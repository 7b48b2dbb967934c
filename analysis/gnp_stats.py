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
import gzip
import math

import numpy as np
from scipy import stats


class BadInput(Exception):
    """A file the analysis cannot use; the message names file[:line]."""


EVAL_COLUMNS = ("case", "run", "avg_reward")


def open_text(path):
    """A text file for reading, gunzipped on the fly when its name ends in
    .gz (the study driver compresses its tables)."""
    try:
        if path.endswith(".gz"):
            return gzip.open(path, "rt", newline="", encoding="utf-8")
        return open(path, newline="", encoding="utf-8")
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}")


def read_eval_csv(paths, numeric=()):
    """Rows of one or more eval CSVs (plain or .gz) as dicts; case, run,
    avg_reward and the columns named in numeric converted.  Raises BadInput
    naming the file and line of anything unusable."""
    rows = []
    for path in paths:
        f = open_text(path)
        with f:
            try:
                reader = csv.DictReader(f)
                missing = [c for c in EVAL_COLUMNS + tuple(numeric) if c not in (reader.fieldnames or [])]
                if missing:
                    raise BadInput(f"{path}:1: missing column(s) {', '.join(missing)}")
                for line, row in enumerate(reader, start=2):
                    try:
                        row["avg_reward"] = float(row["avg_reward"])
                        row["run"] = int(row["run"])
                        for c in numeric:
                            row[c] = float(row[c])
                            if not math.isfinite(row[c]):
                                raise ValueError(f"{c} is not finite")
                        if not row["case"]:
                            raise ValueError("empty case")
                    except (TypeError, ValueError) as e:
                        raise BadInput(f"{path}:{line}: bad row ({e})")
                    rows.append(row)
            except (OSError, EOFError, UnicodeDecodeError) as e:
                raise BadInput(f"{path}: cannot read: {e}")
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


# ---- for the study (analysis/study_report.py) ---------------------------------------


def p_directed(t, df, direction):
    """p of a t statistic for the alternative 'greater', 'less' or 'two-sided'."""
    if math.isnan(t) or math.isnan(df):
        return float("nan")
    if direction == "greater":
        return float(stats.t.sf(t, df))
    if direction == "less":
        return float(stats.t.cdf(t, df))
    return float(2 * stats.t.sf(abs(t), df))


def _ncp_interval(t, df, level=0.95):
    """The noncentrality parameters whose noncentral t puts t at the upper
    and lower (1 - level) / 2 tails: the exact CI of a standardised effect
    (Steiger and Fouladi)."""
    from scipy.optimize import brentq

    def f(ncp, q):  # decreasing in ncp
        with np.errstate(all="ignore"):
            return float(stats.nct.cdf(t, df, ncp)) - q

    def solve(q):
        lo, hi = t - 10, t + 10
        while f(lo, q) < 0:
            lo -= 10
        while f(hi, q) > 0:
            hi += 10
        if not (f(lo, q) >= 0 >= f(hi, q)):
            raise ValueError("no bracket")
        return brentq(f, lo, hi, args=(q,), xtol=1e-10)

    a = (1 - level) / 2
    try:
        return solve(1 - a), solve(a)
    except (ValueError, RuntimeError):
        # Far in the tails (|t| of tens) scipy's noncentral t gives NaN:
        # the normal approximation of the ncp's spread (Hedges and Olkin) there.
        z = stats.norm.ppf(1 - a) * math.sqrt(1 + t * t / (2 * df))
        return t - z, t + z


def hedges_ci(a, b, level=0.95):
    """Hedges' g of a - b (pooled sd, small-sample corrected) and its CI from
    the noncentral t of the pooled two-sample t statistic."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n1, n2 = len(a), len(b)
    if n1 < 2 or n2 < 2:
        return float("nan"), float("nan"), float("nan")
    sp = math.sqrt(((n1 - 1) * np.var(a, ddof=1) + (n2 - 1) * np.var(b, ddof=1)) / (n1 + n2 - 2))
    if sp == 0:
        return float("nan"), float("nan"), float("nan")
    d = (np.mean(a) - np.mean(b)) / sp
    j = 1 - 3 / (4 * (n1 + n2) - 9)
    scale = math.sqrt(1 / n1 + 1 / n2)
    lo, hi = _ncp_interval(d / scale, n1 + n2 - 2, level)
    return float(j * d), float(j * lo * scale), float(j * hi * scale)


def compare_paired(on, off):
    """Paired comparison of on - off (the same units in both): mean
    difference, its 95 % CI, the paired t test, g_z (mean / sd of the
    differences, small-sample corrected) with its noncentral-t CI."""
    on, off = np.asarray(on, dtype=float), np.asarray(off, dtype=float)
    d = on - off
    n = len(d)
    res = {"diff": float(np.mean(d)) if n else float("nan"), "n": n}
    sd = float(np.std(d, ddof=1)) if n > 1 else float("nan")
    if n < 2 or not sd > 0:
        res.update(sd=sd, t=float("nan"), df=float("nan"), p_one=float("nan"), p_two=float("nan"),
                   ci_low=float("nan"), ci_high=float("nan"), hedges_g=float("nan"),
                   g_low=float("nan"), g_high=float("nan"))
        return res
    se = sd / math.sqrt(n)
    t = res["diff"] / se
    lo, hi = stats.t.interval(0.95, n - 1, loc=res["diff"], scale=se)
    j = 1 - 3 / (4 * (n - 1) - 1)
    nlo, nhi = _ncp_interval(t, n - 1)
    res.update(sd=sd, t=float(t), df=float(n - 1), p_one=p_directed(t, n - 1, "greater"),
               p_two=p_directed(t, n - 1, "two-sided"), ci_low=float(lo), ci_high=float(hi),
               hedges_g=float(j * res["diff"] / sd), g_low=float(j * nlo / math.sqrt(n)),
               g_high=float(j * nhi / math.sqrt(n)))
    check = stats.ttest_rel(on, off)  # scipy's own paired test, as a cross-check
    assert abs(check.pvalue - res["p_two"]) < 1e-9 * max(1.0, check.pvalue) + 1e-12
    return res


def holm(pvalues):
    """Holm's step-down adjusted p-values, in the order given (NaN stays NaN
    and counts in the family size)."""
    m = len(pvalues)
    order = sorted(range(m), key=lambda i: (math.isnan(pvalues[i]), pvalues[i]))
    adjusted, running = [float("nan")] * m, 0.0
    for rank, i in enumerate(order):
        if math.isnan(pvalues[i]):
            continue
        running = max(running, min(1.0, (m - rank) * pvalues[i]))
        adjusted[i] = running
    return adjusted


def _power(ncp, df, alpha, direction):
    if direction == "two-sided":
        c = stats.t.ppf(1 - alpha / 2, df)
        ncp = abs(ncp)
    else:
        c = stats.t.ppf(1 - alpha, df)
    if ncp - c > 30:  # scipy's nct fails far in the tail, where the power is 1
        return 1.0
    with np.errstate(all="ignore"):
        p = stats.nct.sf(c, df, ncp) + (stats.nct.cdf(-c, df, ncp) if direction == "two-sided" else 0.0)
    return float(p)


def welch_df(v1, v2, n1, n2):
    a, b = v1 / n1, v2 / n2
    return (a + b) ** 2 / (a ** 2 / (n1 - 1) + b ** 2 / (n2 - 1))


def power_welch(effect, sd1, sd2, n1, n2, alpha=0.05, direction="greater"):
    """Power of a Welch test at level alpha for a true difference `effect`
    (in the direction tested) with these sds and group sizes (noncentral t)."""
    v1, v2 = sd1 ** 2, sd2 ** 2
    se = math.sqrt(v1 / n1 + v2 / n2)
    if not se > 0 or n1 < 2 or n2 < 2:
        return float("nan")
    return _power(effect / se, welch_df(v1, v2, n1, n2), alpha, direction)


def power_paired(effect, sd, n, alpha=0.05, direction="greater"):
    if not sd > 0 or n < 2:
        return float("nan")
    return _power(effect / (sd / math.sqrt(n)), n - 1, alpha, direction)


def n_for_power(power_of_n, target=0.8, n_max=100000):
    """The smallest n >= 2 with power_of_n(n) >= target (power grows with n),
    or None beyond n_max."""
    if not power_of_n(n_max) >= target:
        return None
    lo, hi = 2, 2
    while power_of_n(hi) < target:
        lo, hi = hi, hi * 2
    if power_of_n(lo) >= target:
        return lo
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if power_of_n(mid) >= target else (mid, hi)
    return hi
