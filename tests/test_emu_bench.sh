#!/bin/sh
# test_emu_bench.sh - instructions per control step on the emulated
# Cortex-M0 (microbit), Cortex-M3 (mps2-an385), Cortex-M4 (netduinoplus2)
# and RV32IMC (virt), and cycles on the AVR (simavr's ATmega1284P), run by
# make firmware-bench.
#
# QEMU runs with -icount (align=off,sleep=off): every instruction advances
# virtual time by 2^shift ns.  On Cortex-M, shift 10 and SysTick at the
# processor clock: 16.384 ticks per instruction on microbit (16 MHz), 25.6
# on mps2 (25 MHz), 172.032 on netduinoplus2 (168 MHz); on RV32, shift 0
# and the minstret counter, which QEMU derives from its instruction count:
# one per instruction (tests/emu_machines.sh).  On AVR, simavr's cycle
# count (SYS_ELAPSED of firmware/tools/simavr_semihost.c): cycles, which
# the table marks; most AVR instructions take one or two.  Repeatable to the
# instruction (docs/firmware.md).  The bench image reads its clock just
# before and after each gnp_control_step() (the core's step plus the
# stopped-robot test, about 6 instructions) and subtracts the cost of an
# empty measurement.  SysTick is 24 bits: one step may take at most 2^24
# ticks (about 97,000 instructions at 168 MHz), far above the worst case.
#
# Traces: synthetic (gnp record --synthetic), long, learning on and off, for
# a random 61-node genome, for the worst case of the core's work bound
# (only judgment nodes, epsilon 1 so that both stages always draw twice),
# and for GENOME when it is set (make firmware-bench sets it when
# genomes/$GENOME.json exists, and says so when not; set, the file must
# exist).  The bench images also write the replay result, which must equal
# the host's.
set -u
B=${B:-build}
. tests/emu_machines.sh
ROOT=$(pwd)
GNP=$ROOT/$B/gnp
STEPS=${BENCH_STEPS:-20000}
dir=$(mktemp -d "${TMPDIR:-/tmp}/gnp_bench.XXXXXX")
trap 'rm -rf "$dir"' EXIT
status=0
tests/need_tools.sh firmware-bench "$QEMU" "$QEMU_RV32" "$SIMAVR_SEMIHOST" timeout || exit 1
if [ -n "${GENOME:-}" ] && [ ! -f "$ROOT/genomes/$GENOME.json" ]; then
    echo "firmware-bench: GENOME=$GENOME but genomes/$GENOME.json does not exist" >&2
    exit 1
fi

# bench LABEL TAG GENOME_JSON RECORD_ARGS...
bench() {
    label=$1
    tag=$2
    genome=$3
    shift 3
    "$GNP" record --genome "$genome" -o "$dir/t.trace" "$@" || { status=1; return; }
    "$GNP" replay --genome "$genome" -o "$dir/host.res" "$dir/t.trace" || { status=1; return; }
    for t in $EMU_TARGETS; do
        per=$(emu_per_instruction $t)
        # shellcheck disable=SC2046
        line=$(cd "$dir" && timeout 300 $(emu_command $t "$(emu_icount $t)" "$ROOT/$B/fw/$t/$tag/bench.elf" \
            emu_replay t.trace emu.res) 2>&1)
        rc=$?
        if [ $rc -ne 0 ] || ! cmp -s "$dir/host.res" "$dir/emu.res"; then
            echo "firmware-bench: $label on $t: exit $rc or result differs from the host: $line" >&2
            status=1
            continue
        fi
        printf '%s\n' "$line" | awk -v m="$t" -v l="$label" -v per="$per" '/^bench:/ {
            for (k = 2; k < NF; k += 2) v[$k] = $(k + 1)
            sum = v["sum_ticks_hi"] * 4294967296 + v["sum_ticks_lo"]
            printf "  %-9s %-34s %6d  %7.1f %6.0f %6.0f\n", m, l, v["steps"],
                   sum / v["steps"] / per, v["max_ticks"] / per, v["min_ticks"] / per }'
    done
}

echo "firmware-bench: instructions per control step (QEMU -icount, SysTick), cycles on avr (simavr);" \
    "synthetic traces $STEPS steps"
printf '  %-9s %-34s %6s  %7s %6s %6s\n' machine trace steps mean max min
R1=$ROOT/$B/emu/genomes/emu-rand1.json
W=$ROOT/$B/emu/genomes/emu-worst.json
S="--synthetic --steps $STEPS"
bench "random genome, learning on (A)" t-emu-rand1 "$R1" $S --seed 1
bench "random genome, learning off" t-emu-rand1 "$R1" $S --seed 2 --no-learning
bench "random genome, learning on (B)" t-emu-rand1 "$R1" $S --seed 3 --epsilon 0.15 --alpha 0.70
bench "worst case, eps 1, learning on" t-emu-worst "$W" $S --seed 4 --epsilon 1
bench "worst case, eps 1, learning off" t-emu-worst "$W" $S --seed 5 --epsilon 1 --no-learning
if [ -n "${GENOME:-}" ]; then
    # The deployed case: the trained genome in the implementation arena,
    # 3000 steps learning on-line (the paper's implementation phase), and
    # the same without learning; then synthetic data for the same genome.
    G=$ROOT/genomes/$GENOME.json
    A="--arena $ROOT/host_sim/arenas/implementation.arena --steps 3000"
    bench "$GENOME, episode, learning on" "g-$GENOME" "$G" $A --seed 1
    bench "$GENOME, episode, learning off" "g-$GENOME" "$G" $A --seed 1 --no-learning
    bench "$GENOME, synthetic, learning on" "g-$GENOME" "$G" $S --seed 1
fi
exit $status
