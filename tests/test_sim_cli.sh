#!/bin/sh
# gnp run and gnp bench as a user meets them: a run writes the trajectory CSV
# whose rows and fitness agree with what it printed, and the trajectory plot
# draws it; bad input (flags, arena, genome, start pose) exits 2 with a
# message naming the file or flag and writes nothing; the batch run on two
# threads equals the sequential one; the IR sweep starts on the table.
set -u
B=${B:-build}
GNP=$PWD/$B/gnp
PYTHON=${PYTHON:-/usr/bin/python3}
dir=$(mktemp -d "${TMPDIR:-/tmp}/gnp_sim_cli.XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_sim_cli: $*" >&2; exit 1; }
tests/need_tools.sh test_sim_cli "$PYTHON" || exit 1
WF=genomes/wall_follower.json

# ---- a good run ---------------------------------------------------------------
out=$("$GNP" run -g $WF -a host_sim/arenas/implementation.arena --start p01 -n 500 --seed 9 \
    -o "$dir/run.csv") || fail "gnp run failed"
rows=$(grep -vc '^#' "$dir/run.csv")
[ "$rows" -eq 501 ] || fail "run.csv has $rows lines, expected a header and 500 rows"
grep -q '^step,x_mm,y_mm,heading_rad,s0,s1,s2,s3,s4,s5,s6,s7,reward_in_q12,vL,vR,contact,reward_q12,reward,signal_q12$' \
    "$dir/run.csv" || fail "run.csv: unexpected header"
printed=$(echo "$out" | sed -n 's/^fitness \([-0-9.]*\) over 500 steps.*/\1/p')
[ -n "$printed" ] || fail "gnp run printed no fitness: $out"
# The fitness is the mean of the reward column, and the file says so too.
mean=$(grep -v '^#' "$dir/run.csv" | awk -F, 'NR > 1 { s += $17 } END { printf "%.6f", s / 4096 / (NR - 1) }')
[ "$mean" = "$printed" ] || fail "mean reward $mean, printed fitness $printed"
infile=$(sed -n 's/^# fitness: //p' "$dir/run.csv")
awk "BEGIN { d = $infile - $printed; exit !(d < 5e-7 && d > -5e-7) }" ||
    fail "the CSV's fitness line $infile differs from $printed"
# A wall follower near the wall earns: the run is real.
awk "BEGIN { exit !($printed > 0.3) }" || fail "the wall follower scored only $printed"
# The fed reward is the previous step's learning signal, which is eq. (7)
# on the noisy readings by default.
grep -v '^#' "$dir/run.csv" | awk -F, 'NR > 2 && $13 != prev { bad = 1 } { prev = $19 } END { exit bad }' ||
    fail "reward_in_q12 is not the previous row's signal_q12"
# The behaviour line, and the same numbers in the file.
band=$(echo "$out" | sed -n 's/^behaviour: \([0-9.]*\) % of steps 5-40 mm from a wall.*//p')
[ -n "$band" ] || fail "gnp run printed no behaviour line: $out"
grep -q '^# behaviour: band_share ' "$dir/run.csv" || fail "run.csv has no behaviour line"
echo "$out" | grep -q '^model: ir khepera1, score clean, signal noisy$' || fail "default model not printed: $out"
# The first model's settings give the first model's score: the mean of the
# noisy signal column.
"$GNP" run -g $WF -a host_sim/arenas/implementation.arena --start p01 -n 500 --seed 9 --ir-model khepera2 \
    --score noisy -o "$dir/first.csv" >"$dir/first.out" || fail "gnp run --ir-model khepera2 --score noisy failed"
grep -v '^#' "$dir/first.csv" | awk -F, 'NR > 1 && $17 != $19 { bad = 1 } END { exit bad }' ||
    fail "with --score noisy the score is not the noisy signal"
# Same seed, same file; another seed, another run.
"$GNP" run -g $WF -a host_sim/arenas/implementation.arena --start p01 -n 500 --seed 9 \
    -o "$dir/again.csv" >/dev/null || fail "second run failed"
cmp -s "$dir/run.csv" "$dir/again.csv" || fail "the same run twice gave different files"
"$GNP" run -g $WF -a host_sim/arenas/implementation.arena --start p01 -n 500 --seed 10 \
    -o "$dir/other.csv" >/dev/null || fail "run with seed 10 failed"
cmp -s "$dir/run.csv" "$dir/other.csv" && fail "seeds 9 and 10 gave the same run"
"$PYTHON" analysis/plot_trajectory.py "$dir/run.csv" "$dir/other.csv" -o "$dir/run.png" ||
    fail "plot_trajectory.py failed"
[ -s "$dir/run.png" ] && head -c 8 "$dir/run.png" | grep -q PNG || fail "no PNG written"

# ---- special outputs: written in place, never replaced ----------------------
# A FIFO gets the CSV streamed into it, and stays a FIFO.
mkfifo "$dir/fifo"
cat "$dir/fifo" >"$dir/fifo.out" &
reader=$!
"$GNP" run -g $WF -n 20 -o "$dir/fifo" >/dev/null || { kill $reader; fail "gnp run -o FIFO failed"; }
# (Replaced, the FIFO would never see a writer: the reader is stopped, not waited for.)
[ -p "$dir/fifo" ] || { kill $reader; fail "gnp run replaced the FIFO"; }
wait $reader
[ "$(grep -vc '^#' "$dir/fifo.out")" -eq 21 ] || fail "the FIFO did not get the CSV"
# A symlink is followed: its target is replaced, the link stays.
: >"$dir/target.csv"
ln -s target.csv "$dir/link.csv"
"$GNP" run -g $WF -n 20 -o "$dir/link.csv" >/dev/null || fail "gnp run -o symlink failed"
[ -L "$dir/link.csv" ] && [ "$(grep -vc '^#' "$dir/target.csv")" -eq 21 ] || fail "the symlink was not followed"
# "-" is standard output.
[ "$("$GNP" run -g $WF -n 20 -o - | grep -c '^[0-9]*,')" -eq 20 ] || fail "gnp run -o - wrote no rows"
# Device nodes of our own (mknod needs root; as root a regression would
# replace a node in this directory, not in /dev): /dev/null's twin stays a
# device, and /dev/full's reports its ENOSPC with exit 1.
if mknod "$dir/null" c 1 3 2>/dev/null && mknod "$dir/full" c 1 7 2>/dev/null; then
    "$GNP" run -g $WF -n 20 -o "$dir/null" >/dev/null || fail "gnp run -o a null device failed"
    [ -c "$dir/null" ] || fail "gnp run replaced a character device"
    "$GNP" run -g $WF -n 20 -o "$dir/full" >/dev/null 2>"$dir/full.err"
    rc=$?
    [ $rc -eq 1 ] && grep -q "No space left" "$dir/full.err" || fail "a full device: exit $rc, $(cat "$dir/full.err")"
    [ -c "$dir/full" ] || fail "gnp run replaced the full device"
else
    echo "test_sim_cli: not root: the device-node checks need mknod (the FIFO check ran)"
fi

# ---- bad input: exit 2, a message naming the culprit, nothing written --------
expect_bad() { # expect_bad "message part" args...
    want=$1
    shift
    "$GNP" run "$@" >"$dir/bad.out" 2>"$dir/bad.err"
    rc=$?
    [ $rc -eq 2 ] || fail "gnp run $*: exit $rc, expected 2"
    grep -q -- "$want" "$dir/bad.err" || fail "gnp run $*: message '$(cat "$dir/bad.err")' lacks '$want'"
    [ -e "$dir/bad.csv" ] && fail "gnp run $*: wrote bad.csv"
    return 0
}
expect_bad "--genome and --output are required"
expect_bad "cannot open" -g $WF -a "$dir/none.arena" -o "$dir/bad.csv"
expect_bad "tests/data/arenas/crossing.arena:4:" -g $WF -a tests/data/arenas/crossing.arena -o "$dir/bad.csv"
expect_bad "$dir/none.json" -g "$dir/none.json" -o "$dir/bad.csv"
expect_bad "has no start pose 'nowhere'" -g $WF --start nowhere -o "$dir/bad.csv"
expect_bad "over a wall or outside" -g $WF --pose 10,300,0 -o "$dir/bad.csv"
expect_bad "--pose" -g $WF --pose 10,300 -o "$dir/bad.csv"
expect_bad "|DEG| <= 3600" -g $WF --pose 100,60,1e300 -o "$dir/bad.csv"
expect_bad "|X|, |Y| <= 1e6" -g $WF --pose 1e300,60,0 -o "$dir/bad.csv"
expect_bad "--steps" -g $WF -n 0 -o "$dir/bad.csv"
expect_bad "--output: $dir/none/r.csv: cannot write: directory $dir/none does not exist" -g $WF -o "$dir/none/r.csv"
expect_bad "--output: an empty value (FILE)" -g $WF -o ""
cp $WF "$dir/self.json"
expect_bad "is one of its inputs" -g "$dir/self.json" -o "$dir/self.json"
cmp -s "$dir/self.json" $WF || fail "gnp run overwrote its own genome"
expect_bad "--ir-model: 'khepera9' is not khepera1 or khepera2" -g $WF --ir-model khepera9 -o "$dir/bad.csv"
expect_bad "--score: 'dirty' is not clean or noisy" -g $WF --score dirty -o "$dir/bad.csv"
expect_bad "--signal: 'x' is not noisy, clean or median3" -g $WF --signal x -o "$dir/bad.csv"
expect_bad "--sigma" -g $WF --sigma -1 -o "$dir/bad.csv"
expect_bad "--case" -g $WF --case C -o "$dir/bad.csv"
expect_bad "--alpha" -g $WF --alpha 1.5 -o "$dir/bad.csv"
expect_bad "unknown option" -g $WF --speed 3 -o "$dir/bad.csv"
"$GNP" bench --episodes 0 >/dev/null 2>&1
[ $? -eq 2 ] || fail "gnp bench --episodes 0 did not exit 2"
"$GNP" bench --threads 257 >/dev/null 2>"$dir/bench.err"
[ $? -eq 2 ] && grep -q "not a thread count in 0..256" "$dir/bench.err" || fail "gnp bench --threads 257 not refused"

# ---- gnp bench: the batch equals the sequential run -------------------------
"$GNP" bench --episodes 8 --steps 300 --threads 2 >"$dir/bench.out" || fail "gnp bench failed"
grep -q 'results identical to the sequential run: yes' "$dir/bench.out" || fail "$(cat "$dir/bench.out")"
"$GNP" bench --ir-sweep "$dir/ir.csv" || fail "gnp bench --ir-sweep failed"
grep -q '^khepera2,0,20.0,450.000000$' "$dir/ir.csv" || fail "ir sweep: khepera2's s2 at 20 mm does not read 450"
grep -q '^khepera1,0,20.0,190.000000$' "$dir/ir.csv" || fail "ir sweep: khepera1's s2 at 20 mm does not read 190"
grep -q '^khepera1,0,50.5,0.000000$' "$dir/ir.csv" || fail "ir sweep: khepera1's s2 reads beyond 50 mm"
"$PYTHON" analysis/sensor_response.py "$dir/ir.csv" -o "$dir/ir.png" || fail "sensor_response.py failed"
echo "test_sim_cli: ok"
