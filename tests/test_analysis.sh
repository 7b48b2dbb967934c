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

mkdir -p "$dir"
cp -r tests/data/results_small "$dir/r"
"$PYTHON" analysis/analyze.py "$dir/r" >"$dir/out" 2>"$dir/err" || { cat "$dir/err"; fail "analyze.py failed"; }

for f in table3.csv table3.md fig7.png fig8.png genome_A.dot genome_B.dot REPORT.md summary.json; do
    [ -s "$dir/r/$f" ] || fail "$f not written"
done
for f in fig7.png fig8.png; do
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
awk -F, '$1 == "B > A" { if (!($8 >= 0 && $8 <= 1 && $9 >= 0 && $9 <= 1)) exit 1; found = 1 }
    END { exit found ? 0 : 1 }' "$dir/r/table3.csv" || fail "no B > A comparison with p-values in [0, 1]"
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
echo "test_analysis: ok"
