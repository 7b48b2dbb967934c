#!/bin/sh
# gnp train under Open MPI's mpirun gives the single-process run, byte for
# byte, for 1, 2 and 3 ranks and 1 or 2 threads each: the same log.csv
# (deterministic columns), best.json, best.h, and checkpoint.bin but for
# its two wall-clock fields (seconds, and log_bytes, the length of a log
# whose timing columns vary) and the hash over them.  A checkpoint written
# by 3 ranks resumes on 2 ranks and on one process to the same run.  A
# worker killed with -9 makes the run fail naming that rank; what it wrote
# is a prefix of the right run, and --resume completes it to that run.
# SIGTERM to rank 0 stops the run cleanly at a generation boundary.
set -u
gnp=${B:-build}/gnp
MPIRUN=${MPIRUN:-mpirun}
dir=${TMPDIR:-/tmp}/gnp_train_mpi_$$
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_train_mpi: $*" >&2; exit 1; }
tests/need_tools.sh test_train_mpi "$MPIRUN" || exit 1
mkdir -p "$dir"
mpi() { n=$1; shift; "$MPIRUN" --allow-run-as-root --oversubscribe -np "$n" "$gnp" train "$@"; }

. tests/train_compare.sh

# Every path of the evaluation: two trials each, the elite's re-evaluation,
# random starts and the final validation over every start.
flags="--preset tiny --quiet --set episode.trials=2 --set ga.elite_reeval=true --set ga.validate=3
       --set episode.start=random"
# shellcheck disable=SC2086
$gnp train $flags --threads 1 --run "$dir/one" >"$dir/one.out" || fail "the single-process run failed"
grep -q "^mpi:" "$dir/one.out" && fail "a run without mpirun reports MPI ranks"
for n in 1 2 3; do
    for t in 1 2; do
        # shellcheck disable=SC2086
        mpi $n $flags --threads $t --run "$dir/n${n}t$t" >"$dir/n${n}t$t.out" 2>"$dir/err" ||
            { cat "$dir/err" >&2; fail "mpirun -np $n --threads $t failed"; }
        grep -q "^mpi: $n ranks on 1 host, $((n * t)) threads in all" "$dir/n${n}t$t.out" ||
            fail "-np $n --threads $t: $(cat "$dir/n${n}t$t.out")"
        same_run "$dir/one" "$dir/n${n}t$t" "-np $n --threads $t"
    done
done
# The check itself bites: another seed is another run.
# shellcheck disable=SC2086
$gnp train $flags --seed 8 --threads 2 --run "$dir/other" >/dev/null || fail "the seed-8 run failed"
(same_run "$dir/one" "$dir/other" "seed 8") 2>/dev/null && fail "the comparison does not tell two seeds apart"

# Resume: 3 ranks write the checkpoint of generation 3; 2 ranks, and then
# a single process, finish it.
for how in mpi2 single; do
    # shellcheck disable=SC2086
    mpi 3 $flags --threads 1 --generations 3 --run "$dir/r$how" >/dev/null 2>"$dir/err" ||
        { cat "$dir/err" >&2; fail "the 3-rank first half failed"; }
    if [ $how = mpi2 ]; then
        mpi 2 --resume --quiet --threads 2 --generations 6 --run "$dir/r$how" >/dev/null 2>"$dir/err"
    else
        $gnp train --resume --quiet --threads 1 --generations 6 --run "$dir/r$how" >/dev/null 2>"$dir/err"
    fi || { cat "$dir/err" >&2; fail "resuming the 3-rank checkpoint ($how) failed"; }
    same_run "$dir/one" "$dir/r$how" "3 ranks then $how"
done

# The processes with an argument exactly $1, from /proc in one grep (pgrep
# is procps, which a minimal Debian does not have).
pids_with_arg() {
    grep -l -a -z -x -F -e "$1" /proc/[0-9]*/cmdline 2>/dev/null | sed 's|^/proc/\([0-9]*\)/cmdline$|\1|'
}

# find_rank RUN R: the pid of rank R of the run writing into $dir/RUN, once
# it has a checkpoint and 8 rows of log; the launcher's pid is $launcher.
find_rank() {
    found=
    i=0
    while [ -z "$found" ]; do
        if [ -f "$dir/$1/checkpoint.bin" ] && [ "$(wc -l <"$dir/$1/log.csv")" -ge 8 ]; then
            # This run's rank R: its environment says so.
            for p in $(pids_with_arg "$dir/$1"); do
                if tr '\0' '\n' 2>/dev/null <"/proc/$p/environ" | grep -qx "OMPI_COMM_WORLD_RANK=$2"; then
                    found=$p
                fi
            done
        fi
        i=$((i + 1))
        [ $i -lt 3000 ] || { kill "$launcher"; fail "$1: no checkpoint and rank $2 after 30 s"; }
        kill -0 $launcher 2>/dev/null || fail "$1: the 3-rank run ended before rank $2 was found"
        sleep 0.01
    done
    echo "$found"
}

# A worker dies: kill -9 rank 1 once a checkpoint exists.  The runs are
# long enough (gens generations, a few seconds) that a rank found after
# generation 8 is still alive when it is signalled, also on a loaded
# machine (with 60 they sometimes ended first: "kill: No such process").
gens=300
long="--preset tiny --quiet --threads 1 --generations $gens --set episode.steps=1000 --set run.checkpoint_every=3"
# shellcheck disable=SC2086
$gnp train $long --run "$dir/whole" >/dev/null || fail "the long single-process run failed"
# shellcheck disable=SC2086
mpi 3 $long --run "$dir/killed" >/dev/null 2>"$dir/killed.err" &
launcher=$!
victim=$(find_rank killed 1) || exit 1
kill -9 "$victim" || fail "rank 1 ($victim) ended before it could be killed"
wait $launcher
rc=$?
[ $rc -ne 0 ] || fail "the run went on after rank 1 was killed"
grep -q "rank 1" "$dir/killed.err" || { cat "$dir/killed.err" >&2; fail "the failure does not name rank 1"; }
rows=$(($(wc -l <"$dir/killed/log.csv") - 1))
[ "$rows" -lt "$gens" ] || fail "the killed run has all its rows"
cut -d, -f1-5 "$dir/killed/log.csv" >"$dir/k.csv"
cut -d, -f1-5 "$dir/whole/log.csv" | head -n "$((rows + 1))" >"$dir/w.csv"
cmp -s "$dir/k.csv" "$dir/w.csv" || fail "the killed run's log is not a prefix of the right run's"
[ -z "$(find "$dir/killed" -name '*.tmp*')" ] || fail "the killed run left temporary files"
mpi 2 --resume --quiet --threads 1 --run "$dir/killed" >/dev/null 2>"$dir/err" ||
    { cat "$dir/err" >&2; fail "resuming after the lost rank failed"; }
cut -d, -f1-5 "$dir/killed/log.csv" >"$dir/k.csv"
cut -d, -f1-5 "$dir/whole/log.csv" >"$dir/w.csv"
cmp -s "$dir/k.csv" "$dir/w.csv" || fail "resumed after the lost rank: log.csv differs"
cmp -s "$dir/whole/best.json" "$dir/killed/best.json" || fail "resumed after the lost rank: best.json differs"

# A worker stops answering (SIGSTOP: alive, silent): rank 0 gives up after
# GNP_MPI_TIMEOUT seconds (or 10 x its longest batch), names the rank, and
# the log is a prefix of the right run's, as for a dead rank.
# shellcheck disable=SC2086
GNP_MPI_TIMEOUT=2 mpi 3 $long --run "$dir/hung" >/dev/null 2>"$dir/hung.err" &
launcher=$!
victim=$(find_rank hung 1) || exit 1
kill -STOP "$victim" || fail "rank 1 ($victim) ended before it could be stopped"
wait $launcher
rc=$?
kill -9 "$victim" 2>/dev/null
[ $rc -ne 0 ] || fail "the run went on with rank 1 stopped"
grep -q "rank 1 (.*): no answer in [0-9]* s .*stopped or hung" "$dir/hung.err" ||
    { cat "$dir/hung.err" >&2; fail "a stopped rank 1 is not named as such"; }
rows=$(($(wc -l <"$dir/hung/log.csv") - 1))
cut -d, -f1-5 "$dir/hung/log.csv" >"$dir/k.csv"
cut -d, -f1-5 "$dir/whole/log.csv" | head -n "$((rows + 1))" >"$dir/w.csv"
cmp -s "$dir/k.csv" "$dir/w.csv" || fail "the hung run's log is not a prefix of the right run's"
cut -d, -f1-5 "$dir/whole/log.csv" >"$dir/w.csv"

# SIGTERM to rank 0 alone (the workers live on): it stops at the next
# generation boundary with a checkpoint and exit status 130, as one process
# does, and the run resumes (on one process) to the right run.
# shellcheck disable=SC2086
mpi 3 $long --run "$dir/stopped" >/dev/null 2>"$dir/stopped.err" &
launcher=$!
rank0=$(find_rank stopped 0) || exit 1
kill -TERM "$rank0" || fail "rank 0 ($rank0) ended before it could be signalled"
wait $launcher
rc=$?
[ $rc -eq 130 ] && grep -q "interrupted before generation .*checkpoint written" "$dir/stopped.err" ||
    { cat "$dir/stopped.err" >&2; fail "SIGTERM to rank 0: status $rc, not a clean stop"; }
$gnp train --resume --quiet --threads 1 --run "$dir/stopped" >/dev/null 2>"$dir/err" ||
    { cat "$dir/err" >&2; fail "resuming the stopped run failed"; }
cut -d, -f1-5 "$dir/stopped/log.csv" >"$dir/k.csv"
cmp -s "$dir/k.csv" "$dir/w.csv" && cmp -s "$dir/whole/best.json" "$dir/stopped/best.json" ||
    fail "the stopped and resumed run is not the uninterrupted run"
echo "test_train_mpi: ok (1-3 ranks x 1-2 threads identical; rank 1 killed, rank 1 stopped and given up on;" \
    "rank 0 stopped by SIGTERM and resumed)"
