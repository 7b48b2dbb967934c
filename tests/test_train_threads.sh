#!/bin/sh
# The thread count changes nothing but the speed: 1 and 2 threads give the
# same log.csv (deterministic columns) and the same best genome and header.
set -u
gnp=${B:-build}/gnp
dir=${TMPDIR:-/tmp}/gnp_train_threads_$$
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_train_threads: $*" >&2; exit 1; }
mkdir -p "$dir"
for t in 1 2; do
    $gnp train --preset tiny --quiet --threads $t --run "$dir/t$t" >"$dir/out$t" ||
        fail "--threads $t failed"
    grep -q "on $t threads" "$dir/out$t" || fail "--threads $t: $(cat "$dir/out$t")"
    grep -q "evaluations/s" "$dir/out$t" || fail "no throughput line"
    cut -d, -f1-5 "$dir/t$t/log.csv" > "$dir/log$t"
done
cmp -s "$dir/log1" "$dir/log2" || { diff "$dir/log1" "$dir/log2" | head >&2; fail "logs differ"; }
cmp -s "$dir/t1/best.json" "$dir/t2/best.json" || fail "best.json differs"
cmp -s "$dir/t1/best.h" "$dir/t2/best.h" || fail "best.h differs"
[ "$(wc -l < "$dir/log1")" -eq 7 ] || fail "expected 6 generations in the log"
head -n 1 "$dir/t1/log.csv" | grep -qx 'gen,evaluations,best,mean,std,seconds,evals_per_s,steps_per_s' ||
    fail "log.csv header: $(head -n 1 "$dir/t1/log.csv")"
echo "test_train_threads: ok"
