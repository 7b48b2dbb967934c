#!/bin/sh
# Bad flags, bad configuration files and a run directory in the way: exit
# status 2, a message that names the flag / file:line / key, and nothing
# written or overwritten.
set -u
gnp=${B:-build}/gnp
dir=${TMPDIR:-/tmp}/gnp_train_cli_$$
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_train_cli: $*" >&2; exit 1; }
mkdir -p "$dir"

# expect_bad "what the message must contain" args...
expect_bad() {
    want=$1
    shift
    "$gnp" train --quiet "$@" >"$dir/out" 2>"$dir/err"
    rc=$?
    [ $rc -eq 2 ] || fail "gnp train $*: status $rc, expected 2 ($(cat "$dir/err"))"
    grep -qF -- "$want" "$dir/err" || fail "gnp train $*: message '$(cat "$dir/err")' lacks '$want'"
}

"$gnp" train --help | grep -q "ga.tournament" || fail "--help does not list the settings"

expect_bad "--bogus" --bogus
expect_bad "--threads: 'x'" --threads x --run "$dir/r"
expect_bad "--generations" --preset tiny --generations 0 --run "$dir/r"
expect_bad "--threads: '100000' is not a thread count in 0..256" --preset tiny --threads 100000 --run "$dir/r"
# An export path that cannot be written is refused before any training.
expect_bad "$dir/none/x.json: cannot write: directory $dir/none does not exist" --preset tiny \
    --export-json "$dir/none/x.json" --run "$dir/r"
expect_bad "is a directory" --preset tiny --export-header "$dir" --run "$dir/r"
expect_bad "ga.population" --preset tiny --population 1 --run "$dir/r"
expect_bad "unknown setting" --preset tiny --set ga.nonsense=3 --run "$dir/r"
expect_bad "configs/nosuch.ini" --preset nosuch --run "$dir/r"
expect_bad "unexpected argument" --preset tiny extra --run "$dir/r"
expect_bad "--resume needs --run" --resume
expect_bad "would change the run" --resume --run "$dir/r" --seed 3

printf '[ga]\npc = 0.1\npm = 1.5\n' > "$dir/bad.ini"
expect_bad "$dir/bad.ini:3: [ga] pm" --config "$dir/bad.ini" --run "$dir/r"
printf '[episode]\narena = %s/missing.arena\n' "$dir" > "$dir/arena.ini"
expect_bad "missing.arena" --config "$dir/arena.ini" --run "$dir/r"
printf '[ga]\npopulation = 5\ntournament = 0\n' > "$dir/tour.ini"
expect_bad "tour.ini:3: [ga] tournament" --config "$dir/tour.ini" --run "$dir/r"
# What inih would misread is refused before it reads: a NUL byte (it ended
# the line silently), a section header without ']' (reported as "unknown
# section []").  A combination check blames the flag or line that set the
# value, not the preset.
printf '[ga]\npc = 0.1\000junk\npm = 0.5\n' > "$dir/nul.ini"
expect_bad "$dir/nul.ini:2: NUL byte in column 9" --config "$dir/nul.ini" --run "$dir/r"
printf '[ga\npc = 0.1\n' > "$dir/open.ini"
expect_bad "$dir/open.ini:1: section header '[ga' has no closing ']'" --config "$dir/open.ini" --run "$dir/r"
expect_bad "gnp train: --set ga.crossover=121: ga.crossover = 121 must be even" --preset default \
    --set ga.crossover=121 --set ga.mutation=178 --run "$dir/r"
expect_bad "gnp train: --set episode.arena=: episode.arena is empty" --preset tiny --set episode.arena= \
    --run "$dir/r"
printf '[ga]\npopulation = 4\nelite = 4\ncrossover = 0\nmutation = 0\n' > "$dir/elite.ini"
expect_bad "$dir/elite.ini:3: ga.elite leaves no offspring" --config "$dir/elite.ini" --run "$dir/r"
# An input that is not a regular file is refused at once (a FIFO blocked
# forever), whatever reads it.
mkfifo "$dir/fifo"
expect_bad "$dir/fifo: cannot read: a FIFO, not a regular file" --config "$dir/fifo" --run "$dir/r"
expect_bad "$dir: cannot read: a directory, not a regular file" --config "$dir" --run "$dir/r"
for cmd in "run -g $dir/fifo" "run -g genomes/wall_follower.json -a $dir/fifo" "export $dir/fifo"; do
    # shellcheck disable=SC2086
    timeout 10 "$gnp" $cmd -o "$dir/out.any" >/dev/null 2>"$dir/err"
    rc=$?
    [ $rc -eq 2 ] && grep -qF "$dir/fifo: cannot read: a FIFO" "$dir/err" ||
        fail "gnp $cmd: exit $rc, $(cat "$dir/err")"
done
[ ! -e "$dir/r" ] || fail "a refused run created its run directory"

# A finished run is not overwritten, by mistake or by another preset.
"$gnp" train --preset tiny --quiet --generations 2 --run "$dir/done" >/dev/null || fail "tiny run failed"
sum=$(cat "$dir/done"/* | cksum)
expect_bad "not empty" --preset tiny --run "$dir/done"
expect_bad "/config.ini: cannot open" --resume --run "$dir/nothing-here"
[ "$(cat "$dir/done"/* | cksum)" = "$sum" ] || fail "a refused run changed the run directory"
# --force starts it again.
"$gnp" train --preset tiny --quiet --generations 2 --force --run "$dir/done" >/dev/null ||
    fail "--force failed"
# One writer per run directory: while a run trains, a second gnp train on
# it (resumed or forced) exits 1 naming the directory, and writes nothing.
"$gnp" train --preset tiny --generations 100000 --quiet --run "$dir/busy" >/dev/null 2>&1 &
busy=$!
n=0
while [ ! -s "$dir/busy/log.csv" ] && [ $n -lt 100 ]; do sleep 0.1; n=$((n + 1)); done
for how in "--resume" "--preset tiny --force"; do
    # shellcheck disable=SC2086
    "$gnp" train $how --quiet --run "$dir/busy" >/dev/null 2>"$dir/busy.err"
    rc=$?
    [ $rc -eq 1 ] && grep -q "run directory $dir/busy is in use by another gnp train" "$dir/busy.err" ||
        { kill $busy; fail "a second gnp train $how on a busy run: exit $rc, $(cat "$dir/busy.err")"; }
done
kill -0 $busy 2>/dev/null || fail "the first run stopped: the second one disturbed it"
kill -9 $busy
wait $busy 2>/dev/null
# A killed run's lock goes with it: the run resumes.
"$gnp" train --resume --quiet --run "$dir/busy" --generations 100000 --threads 1 >/dev/null 2>&1 &
again=$!
sleep 1
kill -0 $again 2>/dev/null || fail "a run killed with -9 could not be resumed"
kill -9 $again
wait $again 2>/dev/null

# [derived] is what gnp train computed: an edit of it, or a key it never
# writes, is refused on --resume (both passed before), naming the line.
"$gnp" train --preset tiny --quiet --generations 2 --run "$dir/dv" >/dev/null || fail "tiny run failed"
cp "$dir/dv/config.ini" "$dir/config.good"
sed '/^\[derived\]/,$ s/^crossover = 4$/crossover = 6/' "$dir/config.good" > "$dir/dv/config.ini"
line=$(grep -n '^crossover = 6$' "$dir/dv/config.ini" | cut -d: -f1)
[ -n "$line" ] || fail "the derived crossover line was not found"
expect_bad "$dir/dv/config.ini:$line: [derived] crossover = 6, but the settings give 4" \
    --resume --run "$dir/dv" --generations 3
{ cat "$dir/config.good"; echo "bogus = 3"; } > "$dir/dv/config.ini"
expect_bad "unknown key 'bogus' in [derived]" --resume --run "$dir/dv" --generations 3
cp "$dir/config.good" "$dir/dv/config.ini"
"$gnp" train --resume --quiet --run "$dir/dv" --generations 3 >/dev/null || fail "the untouched run did not resume"

# A checkpoint whose hash is right but whose contents are not (an
# individual's origin 7, found by tests/fuzz) is refused on --resume,
# naming the file and the individual, and the run is left as it was.
"$gnp" train --preset tiny --quiet --generations 2 --run "$dir/ck" >/dev/null || fail "tiny run failed"
${PYTHON:-/usr/bin/python3} - "$dir/ck/checkpoint.bin" <<'EOF' || fail "could not patch the checkpoint"
import struct, sys
path = sys.argv[1]
data = bytearray(open(path, "rb").read())
population = struct.unpack_from("<I", data, 48)[0]
record = (len(data) - 116 - 8) // population
origin = record - 16  # ga_individual_t: ... origin, eval_gen, eval_index (u32 each), padding
struct.pack_into("<I", data, 116 + record + origin, 7)
h = 0xcbf29ce484222325
for b in data[:-8]:
    h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
struct.pack_into("<Q", data, len(data) - 8, h)
open(path, "wb").write(data)
EOF
sum=$(cat "$dir/ck"/* | cksum)
expect_bad "$dir/ck/checkpoint.bin: individual 1: unknown origin" --resume --run "$dir/ck" --generations 4
[ "$(cat "$dir/ck"/* | cksum)" = "$sum" ] || fail "a refused resume changed the run directory"

# ga.validate: the run says which individual it saved and why, and best.json
# records the validated individual's training fitness.
out=$("$gnp" train --preset tiny --quiet --generations 2 --set ga.validate=5 --run "$dir/val") ||
    fail "a run with ga.validate failed"
line=$(echo "$out" | grep '^validation (ga.validate): saved individual ') || fail "no validation line: $out"
fit=$(echo "$line" | sed -n 's/.*training fitness \([-0-9.]*\),.*/\1/p')
saved=$(sed -n 's/^  "fitness": \([-0-9.e]*\),$/\1/p' "$dir/val/best.json")
awk "BEGIN { d = $fit - $saved; exit !(d < 5e-7 && d > -5e-7) }" ||
    fail "best.json's fitness $saved is not the validated individual's $fit"
echo "$out" | grep -q 'ga.validate_contact' && fail "a contact line without a contact limit: $out"
# With a contact limit of 0 the line says how many of the 5 qualified and
# the saved one's contact; best.json records the settings.
out=$("$gnp" train --preset tiny --quiet --generations 2 --set ga.validate=5 --set ga.validate_trials=2 \
    --set ga.validate_steps=200 --set ga.validate_contact=0 --run "$dir/valc") ||
    fail "a run with ga.validate_contact failed"
echo "$out" | grep -Eq '^validation \(ga.validate_contact = 0\): [0-5] of 5 candidates qualified; the saved one.s wall contact is [0-9.]+ % of steps at most from one start' ||
    fail "no contact line: $out"
grep -Eq '"validate_contact": 0,?$' "$dir/valc/best.json" && grep -Eq '"validate_trials": 2,?$' "$dir/valc/best.json" &&
    grep -Eq '"validate_steps": 200,?$' "$dir/valc/best.json" || fail "best.json lacks the validation settings"
echo "test_train_cli: ok"
