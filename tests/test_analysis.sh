#!/bin/sh
# The analysis (analysis/analyze.py) on the small fixed results directory
# tests/data/results_small (made by `make reproduce` at a tiny scale, with
# only the files the analysis reads): every output is made, the numbers of
# Table 3 agree with an independent computation from the CSVs, a second run
# gives identical files, and bad input fails with a message.
set -u
PYTHON=${PYTHON:-/usr/bin/python3}
dir=${TMPDIR:-/tmp}/gnp_analysis_$$
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_analysis: $*" >&2; exit 1; }
# analyze.py draws the genomes with Graphviz's dot when it can and keeps
# the .dot alone when not; make deps installs it, so here the drawings are
# required.
tests/need_tools.sh test_analysis "$PYTHON" dot || exit 1

mkdir -p "$dir"
cp -r tests/data/results_small "$dir/r"
"$PYTHON" analysis/analyze.py "$dir/r" >"$dir/out" 2>"$dir/err" || { cat "$dir/err"; fail "analyze.py failed"; }

for f in table3.csv table3.md fig7.png fig8.png genome_A.dot genome_B.dot REPORT.md summary.json; do
    [ -s "$dir/r/$f" ] || fail "$f not written"
done
for f in fig7.png fig8.png genome_A.png genome_B.png; do
    [ -s "$dir/r/$f" ] || fail "$f not written: $(cat "$dir/err")"
    [ "$(head -c 4 "$dir/r/$f" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "$f is not a PNG"
done

# Case A, per training run: n = number of runs, mean = mean of the run means,
# recomputed here with awk from eval/A.csv (columns by name).
expect=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { s[$col["run"]] += $col["avg_reward"]; n[$col["run"]]++ }
    END { for (r in s) { m += s[r] / n[r]; k++ } printf "%d %.10f\n", k, m / k }' "$dir/r/eval/A.csv")
got=$(awk -F, '$1 == "A" && $2 == "training run" { printf "%d %.10f\n", $3, $4 }' "$dir/r/table3.csv")
[ "$expect" = "$got" ] || fail "case A per-run mean: table3.csv says '$got', the CSV gives '$expect'"
sims=$(awk -F, '$1 == "A" && $2 == "simulation" { print $3 }' "$dir/r/table3.csv")
rows=$(($(wc -l <"$dir/r/eval/A.csv") - 1))
[ "$sims" = "$rows" ] || fail "case A simulations: table3.csv n = $sims, eval/A.csv has $rows rows"
# B > A per training run: Welch's t and df recomputed with awk from the run
# means, and the one-tailed p on the side of "B greater" (p_two / 2 when
# t > 0, 1 - p_two / 2 otherwise), which pins the direction of the test.
welch=$(awk -F, 'FNR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { k = $col["case"] SUBSEP $col["run"]; s[k] += $col["avg_reward"]; n[k]++ }
    END {
        for (k in s) { split(k, p, SUBSEP); m = s[k] / n[k]; c = p[1]
                       cnt[c]++; sum[c] += m; sq[c] += m * m }
        for (c in cnt) { mu[c] = sum[c] / cnt[c]; v[c] = (sq[c] - cnt[c] * mu[c] ^ 2) / (cnt[c] - 1) }
        va = v["B"] / cnt["B"]; vb = v["A"] / cnt["A"]
        printf "%.6f %.4f\n", (mu["B"] - mu["A"]) / sqrt(va + vb),
               (va + vb) ^ 2 / (va ^ 2 / (cnt["B"] - 1) + vb ^ 2 / (cnt["A"] - 1))
    }' "$dir/r/eval/A.csv" "$dir/r/eval/B.csv")
got=$(awk -F, '$1 == "B > A" && $2 == "training run" { printf "%.6f %.4f\n", $6, $7 }' "$dir/r/table3.csv")
[ "$welch" = "$got" ] || fail "B > A Welch t and df: table3.csv '$got', recomputed '$welch'"
awk -F, '$1 == "B > A" && $2 == "training run" {
        want = $6 > 0 ? $9 / 2 : 1 - $9 / 2; d = $8 - want; if (d < 0) d = -d
        if (!($8 >= 0 && $8 <= 1) || d > 1e-9) exit 1; found = 1 }
    END { exit found ? 0 : 1 }' "$dir/r/table3.csv" || fail "B > A one-tailed p is not on the B > A side"
grep -q "## Table 3" "$dir/r/REPORT.md" || fail "REPORT.md has no Table 3"
grep -Eq "B > A: \*\*(holds|does not hold)\*\*" "$dir/r/REPORT.md" || fail "REPORT.md does not judge B > A"

# Reading files only: a second run makes the same numbers.
cp "$dir/r/table3.csv" "$dir/t1" && cp "$dir/r/summary.json" "$dir/s1"
"$PYTHON" analysis/analyze.py "$dir/r" >/dev/null 2>&1 || fail "second run failed"
cmp -s "$dir/t1" "$dir/r/table3.csv" || fail "table3.csv differs on a second run"
cmp -s "$dir/s1" "$dir/r/summary.json" || fail "summary.json differs on a second run"

# Bad input: a missing directory exits 2; a bad row names file:line.
"$PYTHON" analysis/analyze.py "$dir/none" 2>/dev/null
[ $? -eq 2 ] || fail "a missing directory does not exit 2"
sed -i '3s/,[^,]*,\([^,]*\)$/,oops,\1/' "$dir/r/eval/B.csv"
if "$PYTHON" analysis/analyze.py "$dir/r" >/dev/null 2>"$dir/err"; then fail "a bad eval row was accepted"; fi
grep -q "eval/B.csv:3: bad row" "$dir/err" || { cat "$dir/err"; fail "the bad row is not named file:line"; }
"$PYTHON" analysis/analyze.py "$dir/r" >/dev/null 2>&1
[ $? -eq 2 ] || fail "a bad eval row does not exit 2"
printf 'case,run\nA,1\n' >"$dir/r/eval/B.csv"
"$PYTHON" analysis/analyze.py "$dir/r" >/dev/null 2>"$dir/err"
[ $? -eq 2 ] && grep -q "eval/B.csv:1: missing column(s) avg_reward" "$dir/err" ||
    { cat "$dir/err"; fail "a missing column is not named (or does not exit 2)"; }
echo "test_analysis: ok"
