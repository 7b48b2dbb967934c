#!/bin/sh
# The study's report (analysis/study_report.py) on the small fixed results
# directory tests/data/study_small: every output is made, numbers of its
# tables agree with an independent computation from the compressed CSVs,
# the Holm adjustment of the primary family is recomputed, a second run
# gives identical files, and bad input exits 2 naming the file.
#
# The directory is one run of tests/data/study_small.ini, kept with only
# the files the report reads.  To remake it (after a change to what gnp
# eval writes, say):
#   rm -rf tests/data/study_small
#   host_sim/study.py tests/data/study_small.ini --results tests/data/study_small
#   cd tests/data/study_small && rm -rf REPORT.md summary.json tables figures report.json &&
#     find train \( -name best.json -o -name best.h -o -name config.ini \) -delete
set -u
PYTHON=${PYTHON:-/usr/bin/python3}
dir=${TMPDIR:-/tmp}/gnp_study_report_$$
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_study_report: $*" >&2; exit 1; }

mkdir -p "$dir"
cp -r tests/data/study_small "$dir/r"
r=$dir/r
# A study file's claim may span lines (an INI continuation): the report
# must keep each hypothesis on one table row (it broke the paper study's table).
"$PYTHON" - "$r/plan.json" <<'EOF' || fail "cannot edit plan.json"
import json, sys
plan = json.load(open(sys.argv[1]))
plan["hypotheses"][0]["claim"] = "B > A,\nsaid over two lines"
json.dump(plan, open(sys.argv[1], "w"))
EOF
"$PYTHON" analysis/study_report.py "$r" >"$dir/out" 2>"$dir/err" || { cat "$dir/err"; fail "study_report.py failed"; }

# ---- every output ----------------------------------------------------------
for f in REPORT.md summary.json tables/table3_runs.csv tables/table3_comparisons.csv tables/grid_b_minus_a.csv \
    tables/learning_gain.csv tables/behaviour.csv tables/training.csv tables/hypotheses.csv tables/grid_runs.csv \
    figures/fig8.png figures/gain.png figures/behaviour.png figures/grid_implementation.png \
    figures/grid_all.png figures/grid_training_ref.png figures/fig7_implementation.png \
    figures/fig7_training_ref.png; do
    [ -s "$r/$f" ] || fail "$f not written"
done
for f in "$r"/figures/*.png; do
    [ "$(head -c 4 "$f" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "$f is not a PNG"
done
for h in "## Hypotheses and verdicts" "## Table 3 per arena" "## B - A over the implementation grid" \
    "## Learning gain" "## Behaviour" "## Figure 7" "## Figure 8" "## Compute"; do
    grep -q "^$h" "$r/REPORT.md" || fail "REPORT.md has no '$h'"
done
# Every hypothesis of the plan has a verdict in the report.
nh=$("$PYTHON" -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["hypotheses"]))' "$r/plan.json")
nv=$(grep -cE '^\| [HS][0-9A-Za-z_.]* \| (primary|secondary) \|.*\| (supported|not supported|not testable)' "$r/REPORT.md")
[ "$nh" -eq "$nv" ] || fail "the plan has $nh hypotheses, REPORT.md judges $nv"

# ---- Table 3 recomputed with awk from the eval CSVs ---------------------------
# Per-run means of A_noisy and B_noisy in the headline cell of the
# implementation arena (columns by name), then each case's mean over runs,
# B - A, and Welch's t and df.
cell=n50-on-carried-paper
zcat "$r/eval/A_noisy/implementation/$cell.csv.gz" >"$dir/A.csv"
zcat "$r/eval/B_noisy/implementation/$cell.csv.gz" >"$dir/B.csv"
runmeans='FNR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { k = $col["case"] SUBSEP $col["run"]; s[k] += $col["avg_reward"]; n[k]++ }
    END {
        for (k in s) { split(k, p, SUBSEP); m = s[k] / n[k]; c = p[1]
                       cnt[c]++; sum[c] += m; sq[c] += m * m }
        for (c in cnt) { mu[c] = sum[c] / cnt[c]; v[c] = (sq[c] - cnt[c] * mu[c] ^ 2) / (cnt[c] - 1) }
        va = v["B_noisy"] / cnt["B_noisy"]; vb = v["A_noisy"] / cnt["A_noisy"]
        printf "%d %.10f %.10f %.10f %.6f %.4f\n", cnt["A_noisy"], mu["A_noisy"], mu["B_noisy"],
               mu["B_noisy"] - mu["A_noisy"], (mu["B_noisy"] - mu["A_noisy"]) / sqrt(va + vb),
               (va + vb) ^ 2 / (va ^ 2 / (cnt["B_noisy"] - 1) + vb ^ 2 / (cnt["A_noisy"] - 1))
    }'
expect=$(awk -F, "$runmeans" "$dir/A.csv" "$dir/B.csv")
# The table's numbers, by column name.
pick='NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }'
a=$(awk -F, "$pick"' $col["arena"] == "implementation" && $col["condition"] == "A_noisy" &&
        $col["metric"] == "avg_reward" { printf "%d %.10f", $col["n"], $col["mean"] }' "$r/tables/table3_runs.csv")
b=$(awk -F, "$pick"' $col["arena"] == "implementation" && $col["condition"] == "B_noisy" &&
        $col["metric"] == "avg_reward" { printf "%.10f", $col["mean"] }' "$r/tables/table3_runs.csv")
c=$(awk -F, "$pick"' $col["arena"] == "implementation" && $col["high"] == "B_noisy" && $col["low"] == "A_noisy" &&
        $col["metric"] == "avg_reward" { printf "%.10f %.6f %.4f", $col["diff"], $col["t"], $col["df"] }' \
    "$r/tables/table3_comparisons.csv")
[ "$expect" = "$a $b $c" ] ||
    fail "Table 3, implementation, B_noisy - A_noisy: the tables say '$a $b $c', the CSVs give '$expect'"
runs=$(awk -F, 'NR > 1 { r[$2] = 1 } END { print length(r) }' "$dir/A.csv")
[ "$runs" -eq 3 ] || fail "the fixture's A_noisy has $runs runs, not 3"

# The gain of B_noisy (on minus off, paired by run) in the implementation
# arena, recomputed the same way.
zcat "$r/eval/B_noisy/implementation/n50-off-carried-paper.csv.gz" >"$dir/Boff.csv"
expect=$(awk -F, 'FNR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; f++; next }
    { s[f, $col["run"]] += $col["avg_reward"]; n[f, $col["run"]]++; runs[$col["run"]] = 1 }
    END { for (k in runs) { d = s[1, k] / n[1, k] - s[2, k] / n[2, k]; t += d; m++ } printf "%.10f\n", t / m }' \
    "$dir/B.csv" "$dir/Boff.csv")
got=$(awk -F, "$pick"' $col["condition"] == "B_noisy" && $col["arena"] == "implementation" &&
        $col["cell"] == "'"$cell"'" && $col["baseline"] == "n50-off-carried-paper" { printf "%.10f\n", $col["diff"] }' \
    "$r/tables/learning_gain.csv")
[ "$expect" = "$got" ] || fail "B_noisy's learning gain: learning_gain.csv '$got', the CSVs give '$expect'"

# ---- Holm over the primary family, recomputed --------------------------------
# From hypotheses.csv's raw p of the primary rows: sort ascending, multiply
# the i-th (from 0) by m - i, keep the running maximum, clip at 1.
awk -F, "$pick"' $col["family"] == "primary" { print $col["id"], $col["p"], $col["p_holm"] }' \
    "$r/tables/hypotheses.csv" | sort -g -k2 >"$dir/fam"
m=$(wc -l <"$dir/fam")
[ "$m" -eq 6 ] || fail "the fixture's primary family has $m members, its study file 6"
awk -v m="$m" '{ adj = (m - NR + 1) * $2; if (adj > 1) adj = 1; if (adj < run) adj = run; run = adj
        d = adj - $3; if (d < 0) d = -d; if (d > 1e-12) { print $1 ": Holm " $3 ", recomputed " adj; bad = 1 } }
    END { exit bad }' "$dir/fam" || fail "the Holm-adjusted p-values do not recompute"
# H1's raw p is Table 3's one-tailed Welch p of the same comparison.
h1=$(awk -F, "$pick"' $col["id"] == "H1" { printf "%.12f", $col["p"] }' "$r/tables/hypotheses.csv")
t3=$(awk -F, "$pick"' $col["arena"] == "implementation" && $col["high"] == "B_noisy" && $col["low"] == "A_noisy" &&
        $col["metric"] == "avg_reward" { printf "%.12f", $col["p_one_greater"] }' "$r/tables/table3_comparisons.csv")
[ "$h1" = "$t3" ] || fail "H1's p ($h1) is not Table 3's one-tailed p ($t3)"
# And gnp_stats.holm on a family worked by hand: p = .01 .04 .03 .005, m = 4:
# .005 x 4 = .02, .01 x 3 = .03, .03 x 2 = .06, .04 x 1 = .04 -> max(.06, .04).
got=$(cd analysis && "$PYTHON" -c 'import gnp_stats; print(" ".join("%.4f" % p for p in gnp_stats.holm([0.01, 0.04, 0.03, 0.005])))')
[ "$got" = "0.0300 0.0600 0.0600 0.0200" ] || fail "gnp_stats.holm gives '$got' for the worked family"

# ---- reading files only: a second run makes the same files --------------------
mkdir -p "$dir/first"
(cd "$r" && cp -r REPORT.md summary.json tables figures "$dir/first/")
"$PYTHON" analysis/study_report.py "$r" >/dev/null 2>&1 || fail "second run failed"
(cd "$dir/first" && find . -type f) | while read -r f; do
    cmp -s "$dir/first/$f" "$r/$f" || { echo "test_study_report: $f differs on a second run" >&2; exit 1; }
done || exit 1

# ---- bad input: exit 2, naming the file ----------------------------------------
expect_bad() {  # what, expected message part
    "$PYTHON" analysis/study_report.py "$r" >/dev/null 2>"$dir/err"
    rc=$?
    [ "$rc" -eq 2 ] || { cat "$dir/err"; fail "$1: exit $rc, not 2"; }
    grep -qF "$2" "$dir/err" || { cat "$dir/err"; fail "$1: the message does not say '$2'"; }
}
"$PYTHON" analysis/study_report.py "$dir/none" 2>/dev/null
[ $? -eq 2 ] || fail "a missing directory does not exit 2"
bad=eval/B_noisy/implementation/$cell.csv.gz
cp "$r/$bad" "$dir/keep.gz"
zcat "$dir/keep.gz" | sed '3s/^\(\([^,]*,\)\{8\}\)[^,]*/\1oops/' | gzip >"$r/$bad"
expect_bad "a bad eval row" "$bad:3: bad row"
printf 'not gzip\n' >"$r/$bad"
expect_bad "a file that is not gzip" "$bad: cannot read"
cp "$dir/keep.gz" "$r/$bad"
mv "$r/eval/B_noisy/implementation/$cell.json" "$dir/marker"
expect_bad "a missing marker" "eval/B_noisy/implementation/$cell.json: missing"
mv "$dir/marker" "$r/eval/B_noisy/implementation/$cell.json"
tr=trace/A_noisy/implementation.csv.gz
cp "$r/$tr" "$dir/trace.gz"
zcat "$dir/trace.gz" | sed 's/^# fitness: .*/# fitness: 0.999/' | gzip >"$r/$tr"
expect_bad "a trace that is not its simulation" "$tr: fitness 0.999"
cp "$dir/trace.gz" "$r/$tr"
log=$(ls -d "$r"/train/A_noisy/run02)/log.csv
cp "$log" "$dir/log"
sed -i '$d' "$log"
expect_bad "a short training log" "train/A_noisy/run02/log.csv: 19 generations"
cp "$dir/log" "$log"
cp "$r/plan.json" "$dir/plan"
printf '{"format": "gnp-study-plan",\n oops\n' >"$r/plan.json"
expect_bad "a broken plan.json" "plan.json:2: not JSON"
cp "$dir/plan" "$r/plan.json"
"$PYTHON" analysis/study_report.py "$r" >/dev/null 2>&1 || fail "the restored directory no longer reports"
echo "test_study_report: ok"
