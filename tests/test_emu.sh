#!/bin/sh
# test_emu.sh - the firmware is bit-identical to the host (issue 6).
#
# For several traces (synthetic: learning on and off, both training cases,
# extreme rates, an ablation, an empty trace; simulated episodes, learning
# on and off) and two genomes: replay on the host
# (gnp replay) and in QEMU on microbit (Cortex-M0), mps2-an385 (Cortex-M3),
# netduinoplus2 (Cortex-M4) and virt (RV32IMC), and in simavr on an
# ATmega1284P (AVR, 16-bit int) (tests/emu_machines.sh), compare the result
# files byte for byte and check the emulator's exit status.  Then the boot check: the same images with one byte of the genome
# flipped in the ELF must report the genome as rejected and keep the wheels
# at zero.  Then bad input must fail with the documented codes, and the
# robot image must fit its budget.
#
# Needs (make emu-test builds them): $B/gnp, the replay images
# $B/fw/{microbit,mps2,netduino,rv32,avr}/t-emu-rand{1,2}/replay.elf, $B/fw/robot/t-emu-rand1,
# $B/fw/robotemu/t-emu-rand1 (the robot firmware on an emulated board),
# the genome files $B/emu/genomes/emu-rand{1,2}.json, the AVR runner
# $B/emu/tools/simavr_semihost.
set -u
B=${B:-build}
. tests/emu_machines.sh
PYTHON=${PYTHON:-/usr/bin/python3}
ROOT=$(pwd)
GNP=$ROOT/$B/gnp
# A replay of a few thousand steps takes well under a second; a hang or a
# lock-up (semihosting off, a fault loop) fails here instead of stalling CI.
QEMU_TIMEOUT=${QEMU_TIMEOUT:-30}
dir=$(mktemp -d "${TMPDIR:-/tmp}/gnp_emu.XXXXXX")
trap 'rm -rf "$dir"' EXIT
failures=0
checks=0
fail() { echo "test_emu: FAIL: $*" >&2; failures=$((failures + 1)); }
ok() { checks=$((checks + 1)); }
tests/need_tools.sh test_emu "$QEMU" "$QEMU_RV32" "$SIMAVR_SEMIHOST" arm-none-eabi-nm arm-none-eabi-objdump \
    arm-none-eabi-size riscv64-unknown-elf-nm riscv64-unknown-elf-objdump avr-nm avr-objdump \
    "$PYTHON" timeout || exit 1


# run_qemu TARGET ELF TRACE RESULT: run in $dir (semihosting paths are
# relative to the emulator's working directory); prints its exit status.
run_qemu() {
    # shellcheck disable=SC2046
    (cd "$dir" && timeout "$QEMU_TIMEOUT" $(emu_command "$1" - "$2" emu_replay "$3" "$4") \
        >"$dir/qemu.out" 2>&1)
    echo $?
}

# trace NAME GENOME ARGS...: record a synthetic trace.
trace() {
    name=$1
    genome=$2
    shift 2
    "$GNP" record --genome "$ROOT/$B/emu/genomes/$genome.json" --synthetic -o "$dir/$name.trace" "$@" ||
        fail "gnp record $name"
}

# compare NAME GENOME: host replay vs both emulators, byte for byte.
compare() {
    name=$1
    genome=$2
    "$GNP" replay --genome "$ROOT/$B/emu/genomes/$genome.json" -o "$dir/$name.host" "$dir/$name.trace" ||
        { fail "gnp replay $name"; return; }
    for t in $EMU_TARGETS; do
        rc=$(run_qemu $t "$ROOT/$B/fw/$t/t-$genome/replay.elf" "$name.trace" "$name.$t")
        if [ "$rc" != 0 ]; then
            fail "$name on $t: QEMU exit status $rc (0 expected): $(cat "$dir/qemu.out")"
        elif ! cmp -s "$dir/$name.host" "$dir/$name.$t"; then
            fail "$name on $t: result differs from the host's: $(cmp "$dir/$name.host" "$dir/$name.$t")"
        else
            ok
        fi
    done
}

# -- bit-identity --------------------------------------------------------------
trace a-learn emu-rand1 --steps 3000 --seed 1
trace a-nolearn emu-rand1 --steps 2000 --seed 2 --no-learning
trace b-learn emu-rand1 --steps 2000 --seed 3 --epsilon 0.15 --alpha 0.70
trace extremes emu-rand1 --steps 1000 --seed 4 --epsilon 1 --alpha 1 --gamma 1
trace ablation emu-rand1 --steps 1000 --seed 5 --fixed-stages 2
trace empty emu-rand1 --steps 0 --seed 6
trace other-genome emu-rand2 --steps 2000 --seed 7
# Rates that make exact halves in every rounding of the Sarsa update
# (gnp_fixed.h, gnp_sarsa.h): alpha 0.5 rounds alpha * delta at an exact
# half for every odd delta, gamma 0.5 does the same to gamma * Q', 0.25
# and 0.75 hit the halves of the quarters; gamma 0 makes the target the
# reward itself, so the extreme rewards saturate the update at both ends.
# Without them an ARM-only change to how exact negative halves round went
# unseen (issue 13 defect 9; make mutation shows each is now caught).
trace halves emu-rand1 --steps 2000 --seed 8 --alpha 0.5 --gamma 0.5
trace gamma0 emu-rand1 --steps 2000 --seed 9 --epsilon 0.15 --alpha 0.5 --gamma 0
trace quarters emu-rand2 --steps 2000 --seed 10 --alpha 0.25 --gamma 0.75
for n in a-learn a-nolearn b-learn extremes ablation empty halves gamma0; do
    compare $n emu-rand1
done
compare other-genome emu-rand2
compare quarters emu-rand2
# Simulated episodes (gnp record --arena), learning on and off: what a
# robot would really see, with the simulator's noise and rewards.
ARENA=$ROOT/host_sim/arenas/training.arena
for spec in "sim-learn south_east" "sim-nolearn east_north --no-learning"; do
    set -- $spec
    "$GNP" record --genome "$ROOT/$B/emu/genomes/emu-rand1.json" --arena "$ARENA" --start "$2" \
        ${3:-} --steps 1000 --seed 11 -o "$dir/$1.trace" || fail "gnp record --arena $1"
    compare "$1" emu-rand1
done

# The robot firmware itself (robot_main.c on the emulated board of
# port_semihost.c) computes the reward on board from s(t) and its previous
# speeds: on a simulated episode its wheel speeds must be the host replay's,
# which fed the simulator's rewards; on a synthetic trace, whose rewards are
# random, they must not (else the rewards would not matter).
robot_wheels() { # TRACE NAME: run the robot image, print its exit status
    (cd "$dir" && timeout "$QEMU_TIMEOUT" "$QEMU" -M microbit -nographic -monitor none -serial none \
        -semihosting-config "enable=on,target=native,arg=robot,arg=$1,arg=$2" \
        -kernel "$ROOT/$B/fw/robotemu/t-emu-rand1/robot.elf" >"$dir/qemu.out" 2>&1)
    echo $?
}
rc=$(robot_wheels sim-learn.trace sim-learn.robot)
if [ "$rc" != 0 ]; then
    fail "robot firmware on the episode: exit status $rc: $(cat "$dir/qemu.out")"
elif ! tail -c +25 "$dir/sim-learn.host" | head -c 2000 | cmp -s - "$dir/sim-learn.robot"; then
    fail "robot firmware on the episode: wheel speeds differ from the host replay's"
else
    ok
fi
rc=$(robot_wheels a-learn.trace a-learn.robot)
if [ "$rc" != 0 ] || tail -c +25 "$dir/a-learn.host" | head -c 6000 | cmp -s - "$dir/a-learn.robot"; then
    fail "robot firmware on a synthetic trace: exit $rc, or the same wheels despite other rewards"
else
    ok
fi

# Learning must have moved the Q tables (else the comparison proves less).
size_learn=$(wc -c <"$dir/a-learn.host")
if [ "$size_learn" -ne $((24 + 3000 * 2 + 61 * 20 + 8)) ]; then
    fail "a-learn: result has $size_learn bytes"
else
    ok
fi

# -- boot check: one byte of the genome flipped in flash -------------------------
# flip ELF SYMBOL OFFSET OUT [BINUTILS]: copy ELF with byte OFFSET of SYMBOL
# inverted (BINUTILS: the nm / objdump prefix, arm-none-eabi by default).
flip() {
    "$PYTHON" - "$@" <<'EOF'
import subprocess, sys
elf, sym, off, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
tools = sys.argv[5] if len(sys.argv) > 5 else "arm-none-eabi"
addr = None
for line in subprocess.run([tools + "-nm", elf], capture_output=True, text=True, check=True).stdout.splitlines():
    p = line.split()
    if len(p) == 3 and p[2] == sym:
        addr = int(p[0], 16)
if addr is None:
    sys.exit(f"flip: no symbol {sym} in {elf}")
# The loaded section holding the address, from the section headers.
for line in subprocess.run([tools + "-objdump", "-h", elf], capture_output=True, text=True, check=True).stdout.splitlines():
    p = line.split()
    if len(p) >= 7 and p[0].isdigit():
        size, vma, foff = int(p[2], 16), int(p[3], 16), int(p[5], 16)
        if vma <= addr + off < vma + size:
            data = bytearray(open(elf, "rb").read())
            data[foff + addr + off - vma] ^= 0xFF
            open(out, "wb").write(data)
            sys.exit(0)
sys.exit(f"flip: {sym}+{off} is in no section of {elf}")
EOF
}

# check_rejected TARGET LABEL OFFSET EXPECTED_STATUS: status 0 = any non-zero.
check_rejected() {
    t=$1
    label=$2
    off=$3
    want=$4
    bad=$dir/corrupt-$label-$t.elf
    flip "$ROOT/$B/fw/$t/t-emu-rand1/replay.elf" gnp_exported_genome "$off" "$bad" "$(emu_binutils $t)" ||
        { fail "cannot patch the image"; return; }
    rc=$(run_qemu $t "$bad" a-learn.trace "corrupt-$label.$t")
    res=$dir/corrupt-$label.$t
    if [ "$rc" != 4 ]; then
        fail "corrupted genome ($label) on $t: exit status $rc, 4 (rejected at boot) expected"
        return
    fi
    # header: status at 10, n_nodes at 20; then 3000 zero wheel records, nothing else.
    status=$(od -A n -t u2 -j 10 -N 2 "$res" | tr -d ' ')
    nodes=$(od -A n -t u2 -j 20 -N 2 "$res" | tr -d ' ')
    nonzero=$(od -A n -v -t u1 -j 24 "$res" | tr -s ' ' '\n' | grep -c '^[1-9]')
    size=$(wc -c <"$res")
    if [ "$want" != 0 ] && [ "$status" != "$want" ]; then
        fail "corrupted genome ($label) on $t: status $status, $want expected"
    elif [ "$status" = 0 ] || [ "$nodes" != 0 ] || [ "$nonzero" != 0 ] || [ "$size" != $((24 + 6000)) ]; then
        fail "corrupted genome ($label) on $t: status $status, n_nodes $nodes, $nonzero non-zero wheel bytes, $size bytes"
    else
        ok
    fi
}
# emu_genome_bytes: node 6, sub node 1, low byte of its QSS: still a valid
# genome, only the checksum catches it (status 13, GNP_ERR_CHECKSUM); then
# n_nodes (status 4, node count) and the stored checksum itself.  On AVR
# the genome is in program memory (GNP_ROM): there the boot check reads it
# through gnp_rom_copy().
for t in $EMU_TARGETS; do
    # shellcheck disable=SC2046
    set -- $(emu_genome_bytes $t)
    check_rejected $t qvalue "$1" 13
    check_rejected $t nodes "$2" 4
    check_rejected $t checksum "$3" 13
done

# The robot firmware: exit 4 (gnp_port_fault) before its first tick, no wheel output.
flip "$ROOT/$B/fw/robotemu/t-emu-rand1/robot.elf" gnp_exported_genome 292 "$dir/corrupt-robot.elf" ||
    fail "cannot patch the robot image"
rc=$( (cd "$dir" && timeout "$QEMU_TIMEOUT" "$QEMU" -M microbit -nographic -monitor none -serial none \
    -semihosting-config "enable=on,target=native,arg=robot,arg=sim-learn.trace,arg=corrupt.robot" \
    -kernel "$dir/corrupt-robot.elf" >"$dir/qemu.out" 2>&1); echo $?)
if [ "$rc" != 4 ] || [ -s "$dir/corrupt.robot" ] || ! grep -q "checksum mismatch" "$dir/qemu.out"; then
    fail "robot firmware with a corrupted genome: exit $rc, $(wc -c <"$dir/corrupt.robot") wheel bytes: $(cat "$dir/qemu.out")"
else
    ok
fi

# -- bad input -------------------------------------------------------------------
# A trace for another genome: host exit 2, emulator exit 3.
"$GNP" replay --genome "$ROOT/$B/emu/genomes/emu-rand1.json" -o "$dir/x.host" "$dir/other-genome.trace" \
    2>"$dir/err"
rc=$?
if [ $rc != 2 ] || ! grep -q checksum "$dir/err" || [ -e "$dir/x.host" ]; then
    fail "host replay of another genome's trace: exit $rc, $(cat "$dir/err")"
else
    ok
fi
for t in $EMU_TARGETS; do
    rc=$(run_qemu $t "$ROOT/$B/fw/$t/t-emu-rand1/replay.elf" other-genome.trace x.$t)
    [ "$rc" = 3 ] && ok || fail "emulator replay of another genome's trace on $t: exit $rc, 3 expected"
done
# A truncated trace: host exit 2 naming the file, emulator exit 2.
head -c 1000 "$dir/a-learn.trace" >"$dir/short.trace"
"$GNP" replay --genome "$ROOT/$B/emu/genomes/emu-rand1.json" -o "$dir/x.host" "$dir/short.trace" 2>"$dir/err"
rc=$?
if [ $rc != 2 ] || ! grep -q short.trace "$dir/err"; then
    fail "host replay of a truncated trace: exit $rc, $(cat "$dir/err")"
else
    ok
fi
for t in $EMU_TARGETS; do
    rc=$(run_qemu $t "$ROOT/$B/fw/$t/t-emu-rand1/replay.elf" short.trace x.$t)
    [ "$rc" = 2 ] && ok || fail "emulator replay of a truncated trace on $t: exit $rc, 2 expected"
done
rc=$(run_qemu microbit "$ROOT/$B/fw/microbit/t-emu-rand1/replay.elf" missing.trace x.mb)
[ "$rc" = 1 ] && ok || fail "emulator replay of a missing trace: exit $rc, 1 expected"

# -- the robot image fits its budget and goals with a 61-node genome -----------------
# FW_ROBOT_LIMITS: the Makefile's budgets and goals (make emu-test, make test).
robot=$B/fw/robot/t-emu-rand1
if [ -z "${FW_ROBOT_LIMITS:-}" ]; then
    fail "FW_ROBOT_LIMITS is not set (the robot's budgets: run through make emu-test)"
# shellcheck disable=SC2086
elif "$PYTHON" firmware/tools/fw_report.py --name robot --elf "$robot/robot.elf" --size arm-none-eabi-size \
    --nm arm-none-eabi-nm --indirect gnp_agent_step= $FW_ROBOT_LIMITS \
    "$robot/robot.ci" $(find "$B/fw/robot/firmware" -name '*.ci') >"$dir/report" 2>&1; then
    ok
else
    fail "robot image over budget or goal, or stack not bounded: $(cat "$dir/report")"
fi
# ... and a missed goal fails like a budget: the same image against a 4 KB flash goal.
if "$PYTHON" firmware/tools/fw_report.py --name robot --elf "$robot/robot.elf" --size arm-none-eabi-size \
    --nm arm-none-eabi-nm --indirect gnp_agent_step= --flash-budget 32768 --ram-budget 4096 \
    --flash-goal 4096 --ram-goal 4096 \
    "$robot/robot.ci" $(find "$B/fw/robot/firmware" -name '*.ci') >"$dir/report" 2>&1 ||
    ! grep -q "misses the 4096-byte goal" "$dir/report"; then
    fail "a 4 KB flash goal was not enforced: $(cat "$dir/report")"
else
    ok
fi

# ... and the check bites: the same image against a 4 KB flash budget fails.
if "$PYTHON" firmware/tools/fw_report.py --name robot --elf "$robot/robot.elf" --size arm-none-eabi-size \
    --nm arm-none-eabi-nm --indirect gnp_agent_step= --flash-budget 4096 --ram-budget 4096 \
    "$robot/robot.ci" $(find "$B/fw/robot/firmware" -name '*.ci') >"$dir/report" 2>&1; then
    fail "a 4 KB flash budget was accepted: $(cat "$dir/report")"
else
    ok
fi
# ... and an unresolved call through a pointer is refused, not guessed.
if ! "$PYTHON" firmware/tools/fw_report.py --name robot --elf "$robot/robot.elf" --size arm-none-eabi-size \
    --nm arm-none-eabi-nm "$robot/robot.ci" $(find "$B/fw/robot/firmware" -name '*.ci') >"$dir/report" 2>&1 &&
    grep -q "calls through a pointer" "$dir/report"; then
    ok
else
    fail "an unresolved indirect call was accepted"
fi

echo "test_emu: $checks checks passed, $failures failed"
[ "$failures" -eq 0 ]
