#!/usr/bin/python3
"""mutate.py - mutation check of the core's tests (make mutation).

Each entry of CATALOGUE below is one small change to the firmware core
(firmware/src, firmware/include/gnp): a comparison flipped, a rounding
changed, a saturation dropped, an index swapped, a bound off by one.  The
script applies them one at a time to a temporary copy of the tree (never
to the tree itself) and runs the tests against each:

  1. the core's unit tests (the cmocka binaries in MUTATION_UNIT_TESTS,
     which the Makefile passes; the soak's short run is one of them);
  2. if they all pass, `make emu-test`: the host replay and the four
     emulated processors, byte for byte.

A mutation is killed when a test fails (or hangs past its timeout), or
when the build's own checks reject it (the build writes the tests'
genomes and exports them with gnp, both of which validate every genome
through the core); one that no test notices survives, and the run fails.
A mutation that does not compile is an error of the catalogue, not a
kill.  The unmutated copy
must pass everything first, else every mutation would be "killed" for
nothing.

An entry whose `target` is set changes the code for one kind of processor
only (a preprocessor test on the compiler's own macro: __arm__ for every
Cortex-M, __ARM_ARCH_6M__ for the M0 and M0+, __ARM_ARCH_7M__ for the M3,
__ARM_ARCH_7EM__ for the M4, __riscv for RV32): the host's unit tests
cannot see it, so only the emulator comparison can kill it.  They show
that the traces of make emu-test reach the code and that every processor
is compared.

Every pattern must occur exactly once in its file; --check verifies that
for the whole catalogue (make test runs it), so a source change that
moves the code the catalogue names fails loudly instead of leaving an
entry that mutates nothing.  Patterns are anchored on the text that
carries the meaning (a comparison, an expression), not on layout.

Usage (the Makefile sets the environment; see `make mutation`):

  mutate.py --check                 every pattern matches exactly once
  mutate.py --list                  the catalogue, one line per entry
  mutate.py [--only ID,...] [--sample N] [--unit-only] [--keep]

Exit status: 0 every mutation killed (or --check ok), 1 a survivor, a
catalogue error or a failing baseline, 2 bad arguments.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

from tree_copy import copy_tree, keep_version

FIXED = "firmware/include/gnp/gnp_fixed.h"
SARSA = "firmware/include/gnp/gnp_sarsa.h"
RNG_H = "firmware/include/gnp/gnp_rng.h"
FUZZY_H = "firmware/include/gnp/gnp_fuzzy.h"
WHEELS = "firmware/include/gnp/gnp_wheels.h"
AGENT = "firmware/src/gnp_agent.c"
CONTROL = "firmware/src/gnp_control.c"
FUZZY = "firmware/src/gnp_fuzzy.c"
GENOME = "firmware/src/gnp_genome.c"
REWARD = "firmware/src/gnp_reward.c"
RNG = "firmware/src/gnp_rng.c"

# The compiler's macro that selects each processor of a target-only entry.
TARGET_MACROS = {
    "arm": "defined(__arm__)",
    "m0": "defined(__ARM_ARCH_6M__)",
    "m3": "defined(__ARM_ARCH_7M__)",
    "m4": "defined(__ARM_ARCH_7EM__)",
    "riscv": "defined(__riscv)",
}


def M(ident, path, find, replace, what, target=None):
    return {"id": ident, "file": path, "find": find, "replace": replace, "what": what, "target": target}


CATALOGUE = [
    # ---- gnp_fixed.h: saturation and rounding ----
    M("fixed-sat-hi-off-by-one", FIXED, "x > INT16_MAX", "x > INT16_MAX + 1",
      "upper saturation bound off by one (32768 wraps)"),
    M("fixed-sat-lo-off-by-one", FIXED, "x < INT16_MIN", "x < INT16_MIN - 1",
      "lower saturation bound off by one (-32769 wraps)"),
    M("fixed-sat-hi-flipped", FIXED, "x > INT16_MAX", "x < INT16_MAX",
      "upper saturation comparison flipped"),
    M("fixed-sat-lo-late-arm", FIXED, "x < INT16_MIN", "x < INT16_MIN - 4096",
      "on Cortex-M, values down to -9.0 wrap instead of saturating", target="arm"),
    M("fixed-sat-hi-late-arm", FIXED, "x > INT16_MAX", "x > INT16_MAX + 4096",
      "on Cortex-M, values up to 9.0 wrap instead of saturating", target="arm"),
    M("fixed-half-wrong", FIXED, "(uint32_t)1 << (shift - 1u)", "(uint32_t)1 << shift",
      "rounding adds a whole LSB instead of a half"),
    M("fixed-pos-truncate", FIXED, "(((uint32_t)x + half) >> shift)", "(((uint32_t)x) >> shift)",
      "positive values truncate instead of rounding"),
    M("fixed-neg-truncate", FIXED, "(((0u - (uint32_t)x) + half) >> shift)", "(((0u - (uint32_t)x)) >> shift)",
      "negative values truncate toward zero instead of rounding"),
    M("fixed-neg-half-down", FIXED, "(((0u - (uint32_t)x) + half) >> shift)",
      "(((0u - (uint32_t)x) + half - 1u) >> shift)",
      "exact negative halves round toward zero (everywhere)"),
    M("fixed-neg-half-down-arm", FIXED, "(((0u - (uint32_t)x) + half) >> shift)",
      "(((0u - (uint32_t)x) + half - 1u) >> shift)",
      "exact negative halves round toward zero on every Cortex-M (issue 13 defect 9)", target="arm"),
    M("fixed-neg-half-down-m0", FIXED, "(((0u - (uint32_t)x) + half) >> shift)",
      "(((0u - (uint32_t)x) + half - 1u) >> shift)",
      "exact negative halves round toward zero on the Cortex-M0 only", target="m0"),
    M("fixed-neg-half-down-m3", FIXED, "(((0u - (uint32_t)x) + half) >> shift)",
      "(((0u - (uint32_t)x) + half - 1u) >> shift)",
      "exact negative halves round toward zero on the Cortex-M3 only", target="m3"),
    M("fixed-neg-half-down-m4", FIXED, "(((0u - (uint32_t)x) + half) >> shift)",
      "(((0u - (uint32_t)x) + half - 1u) >> shift)",
      "exact negative halves round toward zero on the Cortex-M4 only", target="m4"),
    M("fixed-neg-half-down-riscv", FIXED, "(((0u - (uint32_t)x) + half) >> shift)",
      "(((0u - (uint32_t)x) + half - 1u) >> shift)",
      "exact negative halves round toward zero on RV32 only", target="riscv"),
    M("fixed-pos-half-down-arm", FIXED, "(((uint32_t)x + half) >> shift)",
      "(((uint32_t)x + half - 1u) >> shift)",
      "exact positive halves round toward zero on every Cortex-M", target="arm"),
    M("fixed-add-is-sub", FIXED, "(int32_t)a + (int32_t)b", "(int32_t)a - (int32_t)b",
      "saturating add subtracts"),
    M("fixed-sub-is-add", FIXED, "(int32_t)a - (int32_t)b", "(int32_t)a + (int32_t)b",
      "saturating subtract adds"),
    M("fixed-mul-frac-bits", FIXED, "(int32_t)a * (int32_t)b, GNP_Q12_FRAC_BITS",
      "(int32_t)a * (int32_t)b, GNP_Q12_FRAC_BITS - 1",
      "Q3.12 product shifted by one bit too few"),
    M("fixed-p15-clamp-dropped", FIXED, "GNP_P15_ONE : p)", "p : p)",
      "probability clamp dropped"),
    M("fixed-scale-clamp-hi", FIXED, "x > 65535", "x > 65536",
      "scale's operand clamp one above its documented bound"),
    M("fixed-scale-clamp-lo", FIXED, "x < -65535", "x < -65536",
      "scale's negative operand clamp one below its documented bound"),
    M("fixed-scale-rate-clamp", FIXED, "GNP_P15_ONE : p;", "p : p;",
      "scale's rate clamp dropped"),
    M("fixed-scale-shift-arm", FIXED, "xc * (int32_t)pc, GNP_P15_FRAC_BITS",
      "xc * (int32_t)pc, GNP_P15_FRAC_BITS + 1",
      "on Cortex-M, the learning step is halved", target="arm"),

    # ---- gnp_sarsa.h: the update and the selection ----
    M("sarsa-discount-sign", SARSA, "(int32_t)reward + discounted", "(int32_t)reward - discounted",
      "the discounted next Q is subtracted from the target"),
    M("sarsa-delta-swapped", SARSA, "(int32_t)target - (int32_t)q", "(int32_t)q - (int32_t)target",
      "TD error's operands swapped (the update moves away from the target)"),
    M("sarsa-gamma-ignored", SARSA, "gnp_sat_p15(gamma)", "gnp_sat_p15(gamma | 0x8000u)",
      "the next Q is not discounted (gamma read as 1.0)"),
    M("sarsa-discount-half-up-riscv", SARSA, "GNP_P15_FRAC_BITS);", "GNP_P15_FRAC_BITS) + 1;",
      "on RV32, the discounted next Q is one LSB high", target="riscv"),
    M("sarsa-argmax-ties-last", SARSA, "q[k] > q[best]", "q[k] >= q[best]",
      "greedy choice breaks ties to the last index instead of the first"),
    M("sarsa-argmax-bound", SARSA, "for (k = 1; k < n; k++)", "for (k = 1; k + 1 < n; k++)",
      "greedy choice never looks at the last action"),
    M("sarsa-epsilon-le", SARSA, "gnp_rng_u15(rng) < epsilon", "gnp_rng_u15(rng) <= epsilon",
      "exploration also when the draw equals epsilon (epsilon 0 explores)"),
    M("sarsa-explore-exploit-swapped", SARSA, "gnp_rng_u15(rng) < epsilon", "gnp_rng_u15(rng) >= epsilon",
      "exploration and exploitation swapped"),

    # ---- the PRNG ----
    M("rng-shift-13", RNG_H, "x ^= x << 13;", "x ^= x << 12;", "xorshift's first shift changed"),
    M("rng-u15-bits", RNG_H, "gnp_rng_next(rng) >> 17", "gnp_rng_next(rng) >> 18",
      "u15 draws only 14 bits"),
    M("rng-seed-zero-state", RNG, "0x6d2b79f5u", "h",
      "seed whose hash is 0 leaves xorshift stuck at 0"),
    M("rng-seed-mix", RNG, "h *= 0xc2b2ae35u;", "h *= 0xc2b2ae37u;", "seed scrambler's constant changed"),
    M("rng-below-reject-none", RNG, "uint32_t threshold = (0x10000u - n) % n;", "uint32_t threshold = 0u;",
      "small-range draws never reject (modulo bias)"),
    M("rng-below-threshold", RNG, "(0x10000u - n) % n", "(0x10000u - n) % n + 1u",
      "small-range rejection threshold one too high"),
    M("rng-below-wide-high-word", RNG, "(uint32_t)(m >> 32)", "(uint32_t)(m >> 31)",
      "wide-range draws take the wrong bits of the product"),
    M("rng-below-wide-reject-none", RNG, "uint32_t threshold = (0u - n) % n;", "uint32_t threshold = 0u;",
      "wide-range draws never reject (modulo bias)"),
    M("rng-redraw-cap", RNG_H, "#define GNP_RNG_MAX_REDRAWS 8", "#define GNP_RNG_MAX_REDRAWS 1",
      "the rejection loop gives up after one redraw (biased)"),

    # ---- fuzzy judgment ----
    M("fuzzy-near-compare", FUZZY_H, "(uint32_t)u15 * (uint32_t)(alpha - beta) <",
      "(uint32_t)u15 * (uint32_t)(alpha - beta) <=",
      "P(near) one 32768th too high inside the ramp"),
    M("fuzzy-near-shift", FUZZY_H, "(uint32_t)(x - beta) << 15", "(uint32_t)(x - beta) << 14",
      "P(near) halved inside the ramp"),
    M("fuzzy-mu-clamp-late", FUZZY, "x > GNP_SENSOR_MAX", "x > 2 * GNP_SENSOR_MAX",
      "membership of values 1024..2046 not clamped to 1023's"),
    M("fuzzy-mu-floor", FUZZY, "(num + den - 1u) / den", "num / den",
      "membership floors instead of taking the ceiling"),

    # ---- the agent ----
    M("agent-branch-swapped", AGENT, "near ? (uint8_t)GNP_BRANCH_NEAR : (uint8_t)GNP_BRANCH_FAR",
      "near ? (uint8_t)GNP_BRANCH_FAR : (uint8_t)GNP_BRANCH_NEAR", "near and far branches swapped"),
    M("agent-sensor-index", AGENT, "sensors[s->function]", "sensors[GNP_SENSORS - 1u - s->function]",
      "judgment reads the mirrored sensor"),
    M("agent-fuzzy-beta-halved", AGENT, "(uint16_t)s->param[GNP_PARAM_BETA],\n",
      "(uint16_t)s->param[GNP_PARAM_BETA] / 2u,\n", "judgment's beta halved"),
    M("agent-wheels-swapped", AGENT, "s->function == GNP_WHEEL_RIGHT", "s->function != GNP_WHEEL_RIGHT",
      "processing node drives the other wheel"),
    M("agent-judgment-delay", AGENT, "*units += GNP_DELAY_JUDGMENT;", "*units += GNP_DELAY_JUDGMENT + 1u;",
      "a judgment costs 2 time units"),
    M("agent-processing-delay", AGENT, "*units += GNP_DELAY_PROCESSING;", "*units += GNP_DELAY_PROCESSING - 1u;",
      "a processing node costs 4 time units"),
    M("agent-step-bound", AGENT, "units < GNP_STEP_TIME_UNITS", "units <= GNP_STEP_TIME_UNITS",
      "a step runs until 11 time units instead of 10"),
    M("agent-first-update", AGENT, "learn = L->learning && agent->has_pending;", "learn = L->learning;",
      "the first step updates a pair that was never chosen"),
    M("agent-no-inner-updates", AGENT, "learn = L->learning;\n", "learn = false;\n",
      "only the first transition of a step learns"),
    M("agent-reward-repeated", AGENT, "reward = 0;", "(void)reward;",
      "the step's reward is credited to every transition"),
    M("agent-stage1-next-q", AGENT, "agent->q_sub[i][next.sub], L->alpha", "agent->q_sub[i][0], L->alpha",
      "stage 1 bootstraps from sub node 0, not the chosen one"),
    M("agent-stage2-next-q", AGENT, "q_branch[next.conn], L->alpha", "q_branch[0], L->alpha",
      "stage 2 bootstraps from connection 0, not the chosen one"),
    M("agent-fixed-sub", AGENT, "next.sub = 0;", "next.sub = GNP_SUBNODES - 1u;",
      "fixed stage 1 takes the last sub node instead of the first"),
    M("agent-fix-conn-mask", AGENT, "(L->fixed_stages & GNP_FIX_CONNECTION) != 0u",
      "(L->fixed_stages & GNP_FIX_SUBNODE) != 0u", "fixing stage 1 fixes stage 2 instead"),
    M("agent-epsilon-check", AGENT, "learn->epsilon > GNP_P15_ONE", "learn->epsilon >= GNP_P15_ONE",
      "epsilon 1.0 rejected"),
    M("agent-alpha-check", AGENT, "learn->alpha > GNP_P15_ONE", "learn->alpha > GNP_P15_ONE + 1u",
      "alpha above 1.0 accepted"),
    M("agent-init-q-ignored", AGENT, "? s->q : 0", "? 0 : 0",
      "the genome's sub node Q values are not loaded"),
    M("agent-next-node", AGENT, "branch[next.branch].target[next.conn]", "branch[next.branch].target[0]",
      "the transition ignores the chosen connection"),
    M("agent-store-q-conn", AGENT, "s->branch[q].q[r] = agent->q_conn[i][ip][q][r];",
      "s->branch[q].q[r] = agent->q_conn[i][ip][0][r];", "stored connection Q values all from branch 0"),
    M("agent-work-count", AGENT, "agent->last_units = (uint8_t)units;", "agent->last_units = (uint8_t)nodes;",
      "the step reports its node count as its time units"),

    # ---- the reward ----
    M("reward-near-max-inclusive", REWARD, "sensors[k] >= GNP_REWARD_NEAR_MAX", "sensors[k] > GNP_REWARD_NEAR_MAX",
      "a sensor at exactly 1000 still counts as below 1000"),
    M("reward-near-min-inclusive", REWARD, "sensors[k] > GNP_REWARD_NEAR_MIN", "sensors[k] >= GNP_REWARD_NEAR_MIN",
      "a sensor at exactly 100 counts as above 100"),
    M("reward-sum-is-diff", REWARD, "int sum = r + l;", "int sum = r - l;", "speed sum replaced by difference"),
    M("reward-diff-sign", REWARD, "l - r", "r - l",
      "negative speed difference not made absolute (reads before the table)"),
    M("reward-table-swap", REWARD, "573590, 513971", "513971, 573590", "two straightness entries swapped"),
    M("reward-shift", REWARD, "24 - GNP_Q12_FRAC_BITS", "23 - GNP_Q12_FRAC_BITS", "reward doubled"),
    M("reward-median-count", REWARD, "f->count < 2u", "f->count < 3u",
      "the filter's reading count runs to 3"),
    M("agent-store-start", AGENT, "continue; /* the start node", "(void)0; /* the start node",
      "the start node's Q slots are written by store_q"),
    M("reward-median-first", REWARD, "x < f->old[k]", "x > f->old[k]",
      "second reading's filter output is the larger, not the smaller"),

    # ---- the genome checks and checksum ----
    M("genome-min-nodes", GENOME, "gnp_rom_u16(&g->n_nodes) < 2u", "gnp_rom_u16(&g->n_nodes) < 1u", "a one-node genome accepted"),
    M("genome-max-nodes", GENOME, "|| (gnp_rom_u16(&g->n_nodes) > GNP_MAX_NODES)",
      "|| (gnp_rom_u16(&g->n_nodes) >= GNP_MAX_NODES)",
      "a genome of GNP_MAX_NODES nodes rejected"),
    M("genome-sensor-range", GENOME, "s->function >= GNP_SENSORS", "s->function > GNP_SENSORS",
      "judgment of sensor 8 accepted"),
    M("genome-fuzzy-order", GENOME, "(beta >= alpha)", "(beta > alpha)", "beta = alpha accepted"),
    M("genome-speed-range", GENOME, "speed > GNP_SPEED_MAX", "speed > GNP_SPEED_MAX + 1", "speed 11 accepted"),
    M("genome-target-range", GENOME, "if (t >= gnp_rom_u16(&g->n_nodes))", "if (t > gnp_rom_u16(&g->n_nodes))",
      "connection to one past the last node accepted"),
    M("genome-target-start", GENOME, "if (t == 0u)", "if (t == 0u && i == 0u)",
      "connection back to the start node accepted"),
    M("genome-crc-final-xor", GENOME, "return crc ^ 0xFFFFFFFFu;", "return crc;", "checksum's final inversion dropped"),
    M("genome-crc-high-byte", GENOME, "(uint8_t)(v >> 8)", "(uint8_t)(v & 0xFFu)",
      "checksum of a 16-bit field reads its low byte twice (high bytes unchecked)"),
    M("genome-verify-inverted", GENOME, "gnp_genome_checksum(g) != gnp_rom_u32(&g->checksum)",
      "gnp_genome_checksum(g) == gnp_rom_u32(&g->checksum)",
      "boot check rejects good genomes and accepts corrupted ones"),
    M("genome-status-name-bound", GENOME, "(unsigned)status >= (unsigned)GNP_STATUS_COUNT",
      "(unsigned)status > (unsigned)GNP_STATUS_COUNT", "status name read one past the table"),
    M("genome-branches", GENOME, "(uint8_t)GNP_BRANCHES : (uint8_t)1", "(uint8_t)1 : (uint8_t)GNP_BRANCHES",
      "processing nodes get two branches, judgments one"),

    # ---- the control step ----
    M("control-boot-no-checksum", CONTROL, "gnp_genome_verify(genome, &ctl->fault)",
      "gnp_genome_validate(genome, &ctl->fault)", "boot check skips the checksum"),
    M("control-step-after-fault", CONTROL, "ctl->status != GNP_OK", "ctl->status == GNP_ERR_NULL",
      "a genome rejected at boot still drives the wheels"),

    # ---- wheel speeds ----
    M("wheels-sat-bound", WHEELS, "v > GNP_SPEED_MAX", "v > GNP_SPEED_MAX + 1",
      "speed 11 passes the wheel clamp"),
]

# Mutations tried and dropped because no test can kill them: each is
# equivalent to the original (the same outputs for every input the core
# can receive), with the reason.  --check verifies their patterns too, so
# the reasons stay attached to code that exists.
EQUIVALENT = [
    (M("fixed-round-zero-negative", FIXED, "if (x >= 0) {", "if (x > 0) {", "zero takes the negative path"),
     "x = 0 gives -((0 + half) >> shift) = 0 on the negative path as on the positive one"),
    (M("fuzzy-near-beta-strict", FUZZY_H, "if (x <= beta) {", "if (x < beta) {", "x = beta reaches the product"),
     "at x = beta the product test is u * (alpha - beta) < 0: false, the same \"far\""),
    (M("fuzzy-near-alpha-strict", FUZZY_H, "if (x >= alpha) {", "if (x > alpha) {", "x = alpha reaches the product"),
     "at x = alpha the product test is u * d < d << 15 with u < 2^15: true, the same \"near\""),
    (M("rng-below-narrow-bound", RNG, "n <= 0x10000u", "n < 0x10000u", "n = 65536 takes the 64-bit path"),
     "for n = 2^16 both paths return the draw's top 16 bits and neither rejects (threshold 0)"),
    (M("rng-below-surplus-guard", RNG, "(m & 0xFFFFu) < n", "(m & 0xFFFFu) <= n", "guard of the threshold"),
     "the guard only skips computing the threshold, which is below n: low halves equal to n are never rejected"),
    (M("reward-table-entry-d1", REWARD, "838861, 651286", "838861, 651287", "the d = 1 entry off by one"),
     "an entry is Q.24 and the reward Q.12: one unit moves s * entry by |s| <= 20 of 4096, and for none of the "
     "21 entries, either way, does that cross a rounding half for any speed pair (computed for all 441): "
     "the same rewards"),
    (M("reward-median-lo", REWARD, "c <= lo", "c < lo", "median when c equals the lower"),
     "c = lo returns lo either way (the second test gives c or hi, and c >= hi only when lo = hi = c)"),
    (M("fuzzy-mu-beta-strict", FUZZY, "<= beta)", "< beta)", "x = beta reaches the division"),
     "at x = beta the numerator is 0 and ceil(0 / den) = 0, the value returned early"),
    (M("fuzzy-mu-alpha-strict", FUZZY, ">= alpha)", "> alpha)", "x = alpha reaches the division"),
     "at x = alpha the numerator is den << 15 and ceil(den * 32768 / den) = 32768 = GNP_P15_ONE"),
]


def fail(msg):
    print(f"mutate: {msg}", file=sys.stderr)
    sys.exit(1)


def mutated_text(text, m):
    """The file's text with the mutation applied; raises on a pattern that
    does not occur exactly once."""
    n = text.count(m["find"])
    if n != 1:
        raise ValueError(f"{m['id']}: pattern {m['find']!r} occurs {n} times in {m['file']} (exactly 1 expected): "
                         "the source changed; update the catalogue entry")
    new = m["replace"]
    if m["target"]:
        new = (f"\n#if {TARGET_MACROS[m['target']]} /* mutation {m['id']} */\n{m['replace']}\n"
               f"#else\n{m['find']}\n#endif\n")
    return text.replace(m["find"], new)


def check_catalogue(root):
    errors = []
    ids = set()
    for m in CATALOGUE + [e for e, _ in EQUIVALENT]:
        if m["id"] in ids:
            errors.append(f"{m['id']}: duplicate id")
        ids.add(m["id"])
        if m["target"] is not None and m["target"] not in TARGET_MACROS:
            errors.append(f"{m['id']}: unknown target {m['target']}")
        try:
            with open(os.path.join(root, m["file"]), encoding="utf-8") as f:
                mutated_text(f.read(), m)
        except (OSError, ValueError) as e:
            errors.append(str(e))
    return errors


# The makes in the copy are makes of their own, not sub-makes of the one
# that runs this script (its jobserver and level are not theirs).
CHILD_ENV = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}


def run(cmd, cwd, log, timeout):
    """Run cmd (a list); True when it exits 0.  A timeout counts as failure."""
    with open(log, "a", encoding="utf-8") as out:
        out.write(f"$ {' '.join(cmd)}\n")
        out.flush()
        try:
            return subprocess.run(cmd, cwd=cwd, env=CHILD_ENV, stdout=out, stderr=subprocess.STDOUT,
                                  timeout=timeout).returncode == 0
        except subprocess.TimeoutExpired:
            out.write(f"(timed out after {timeout} s)\n")
            return False


class Runner:
    def __init__(self, copy, unit_tests, emu_prereqs, jobs, make, log, unit_only, timeout):
        self.copy, self.unit_tests, self.emu_prereqs = copy, unit_tests, emu_prereqs
        self.jobs, self.make, self.log, self.unit_only, self.timeout = jobs, make, log, unit_only, timeout

    def make_cmd(self, *targets):
        return [self.make, "--no-print-directory", f"-j{self.jobs}", "B=build", *keep_version(self.copy), *targets]

    def build(self, targets):
        """None when make built the targets; 'build' when a compiler rejected
        the mutation; else the build's own check that failed on it (the
        build runs the programs that write and export the tests' genomes,
        and those check every genome through the core)."""
        start = os.path.getsize(self.log) if os.path.exists(self.log) else 0
        if run(self.make_cmd(*targets), self.copy, self.log, 1800):
            return None
        with open(self.log, encoding="utf-8", errors="replace") as f:
            f.seek(start)
            out = f.read()
        if re.search(r": (fatal )?error:", out):
            return "build"
        return "the build (genome writer / gnp export)"

    def verdict(self):
        """'pass', 'build' (did not compile) or the name of the first check that failed."""
        failed = self.build(self.unit_tests)
        if failed:
            return failed
        for t in self.unit_tests:
            if not run([os.path.join(self.copy, t)], self.copy, self.log, self.timeout):
                return os.path.basename(t)
        if self.unit_only:
            return "pass"
        failed = self.build(self.emu_prereqs)
        if failed:
            return failed
        if not run(self.make_cmd("emu-test"), self.copy, self.log, 1800):
            return "emu-test"
        return "pass"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help="only check that every pattern matches once")
    ap.add_argument("--list", action="store_true", help="list the catalogue")
    ap.add_argument("--only", help="comma-separated ids to run")
    ap.add_argument("--sample", type=int, help="run N entries spread over the catalogue")
    ap.add_argument("--unit-only", action="store_true", help="skip make emu-test (the sample of make test)")
    ap.add_argument("--keep", action="store_true", help="keep the temporary copy and its log")
    ap.add_argument("--jobs", type=int, default=int(os.environ.get("MUTATION_JOBS", "2")))
    ap.add_argument("--timeout", type=int, default=300, help="seconds a unit test may run")
    args = ap.parse_args()
    root = os.getcwd()

    errors = check_catalogue(root)
    if errors:
        for e in errors:
            print(f"mutate: {e}", file=sys.stderr)
        return 1
    if args.list:
        for m in CATALOGUE:
            where = f" [{m['target']} only]" if m["target"] else ""
            print(f"{m['id']:32} {m['file']:36} {m['what']}{where}")
        for m, why in EQUIVALENT:
            print(f"{m['id']:32} {m['file']:36} equivalent, dropped: {why}")
        return 0
    if args.check:
        print(f"mutate: catalogue ok: {len(CATALOGUE)} mutations (+ {len(EQUIVALENT)} equivalent, dropped), "
              "every pattern found exactly once")
        return 0

    entries = CATALOGUE
    if args.only:
        wanted = args.only.split(",")
        unknown = [w for w in wanted if w not in {m["id"] for m in CATALOGUE}]
        if unknown:
            print(f"mutate: --only: unknown ids {', '.join(unknown)}", file=sys.stderr)
            return 2
        entries = [m for m in CATALOGUE if m["id"] in wanted]
    if args.sample:
        # The sample of make test: mutations of the .c files, which rebuild
        # one source each, and (unit tests only) none for one processor.
        entries = [m for m in entries if m["file"].endswith(".c") and not (args.unit_only and m["target"])]
        step = max(1, len(entries) // args.sample)
        entries = entries[::step][:args.sample]

    build = os.environ.get("B", "build")
    unit = os.environ.get("MUTATION_UNIT_TESTS", "").split()
    emu = os.environ.get("MUTATION_EMU_PREREQS", "").split()
    if not unit or (not emu and not args.unit_only):
        print("mutate: MUTATION_UNIT_TESTS and MUTATION_EMU_PREREQS are not set: run it through make mutation",
              file=sys.stderr)
        return 2
    rebase = lambda paths: [os.path.join("build", os.path.relpath(p, build)) for p in paths]
    make = os.environ.get("MAKE", "make")

    copy = tempfile.mkdtemp(prefix="gnp_mutation.")
    log = os.path.join(copy, "mutation.log")
    try:
        copy_tree(root, copy, build)
        runner = Runner(copy, rebase(unit), rebase(emu), args.jobs, make, log, args.unit_only, args.timeout)
        t0 = time.monotonic()
        base = runner.verdict()
        if base != "pass":
            print(f"mutate: the unmutated tree fails ({base}): nothing can be measured; see {log}", file=sys.stderr)
            args.keep = True
            return 1
        print(f"mutate: baseline passes ({time.monotonic() - t0:.0f} s); {len(entries)} mutations"
              f"{' (unit tests only)' if args.unit_only else ''}", flush=True)
        killed, survivors, stillborn = 0, [], []
        for m in entries:
            path = os.path.join(copy, m["file"])
            with open(path, encoding="utf-8") as f:
                original = f.read()
            t0 = time.monotonic()
            with open(log, "a", encoding="utf-8") as out:
                out.write(f"\n==== {m['id']}: {m['what']}\n")
            with open(path, "w", encoding="utf-8") as f:
                f.write(mutated_text(original, m))
            try:
                v = runner.verdict()
            finally:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(original)
            where = f" [{m['target']} only]" if m["target"] else ""
            if v == "pass":
                survivors.append(m["id"])
                status = "SURVIVED"
            elif v == "build":
                stillborn.append(m["id"])
                status = "DOES NOT COMPILE (catalogue error)"
            else:
                killed += 1
                status = f"killed by {v}"
            print(f"  {m['id']:32} {status:28} {time.monotonic() - t0:4.0f} s  {m['what']}{where}", flush=True)
        n = len(entries) - len(stillborn)
        rate = 100.0 * killed / n if n else 0.0
        print(f"mutation: {len(entries)} mutations, {killed} killed, {len(survivors)} survived"
              f"{f', {len(stillborn)} did not compile' if stillborn else ''}: kill rate {rate:.1f} %")
        for s in survivors:
            print(f"mutation: SURVIVED: {s}", file=sys.stderr)
        for s in stillborn:
            print(f"mutation: does not compile: {s}", file=sys.stderr)
        if survivors or stillborn:
            args.keep = True
            return 1
        return 0
    finally:
        if args.keep:
            print(f"mutate: the copy and its log ({log}) are kept in {copy}", file=sys.stderr)
        else:
            shutil.rmtree(copy, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
