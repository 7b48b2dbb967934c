#!/usr/bin/python3
"""The sizes and instruction counts the docs quote, from the targets that measure them.

docs_figures.py runs the measuring targets (make firmware, make sizes, make
firmware-bench, make bench's callgrind part, make soak; with --train also make
bench-train) and one callgrind run of a small training, keeps their output
in B/docs-figures/, reads the figures from it and renders every marked block
of the docs,

    <!-- figures:NAME (make docs-figures writes this block; do not edit) -->
    ...
    <!-- /figures -->

and docs/bench-figures.txt whole.  --check exits 1, with a diff, when a
committed block differs from what the code measures now (make test runs it);
--write rewrites the blocks (make docs-figures).  Without --train the
trainer's workloads (make bench-train, about 6 minutes) are taken from the
committed docs/bench-figures.txt, which --write --train refreshes.

Only deterministic figures are generated: sizes, QEMU's -icount
instruction counts, callgrind's instruction counts (the latter within
CALLGRIND_TOL instructions a robot step, see below).  Never seconds.
Exit status: 0 the blocks agree (or were written), 1 they differ or a
measurement failed, 2 usage errors.
"""

import argparse
import difflib
import json
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = ["README.md", "docs/firmware.md", "docs/simulator.md", "docs/algorithm.md", "docs/training.md",
        "docs/testing.md"]
BENCH_FIGURES = "docs/bench-figures.txt"
BLOCK = re.compile(r"^<!-- figures:([a-z0-9-]+) \(make docs-figures writes this block; do not edit\) -->\n"
                   r"(.*?)^<!-- /figures -->$", re.M | re.S)
# The scale every figure is measured at: fixed here, so that a variable in
# the caller's environment cannot change a figure.
MAKE_VARS = {"GENOME": "trained", "FW_BENCH_STEPS": "20000", "BENCH_EPISODES": "20",
             "BENCH_CG_EPISODES": "50", "BENCH_TRAIN_GENERATIONS": "200", "SOAK_STEPS": "10000000"}
PARTS = ["sensing", "noise", "motion", "box2d", "agent", "rest", "total"]
# Callgrind's counts repeat exactly run to run, but not from one checkout to
# another: the length of the paths in the process's arguments and
# environment shifts its stack and heap, and with them glibc's
# alignment-dependent copy loops, a few tenths of an instruction a robot
# step (measured: 350 instructions in 50 episodes for two GNP_DATA_DIRs).  A workload whose every part is within this many instructions a step
# of the committed figure keeps the committed figures (checked and written).
CALLGRIND_TOL = 2
WORKLOADS = ["random", "wall_follower", "train-early", "train-late"]


class Failed(Exception):
    """A measurement that did not run or whose output is not as expected."""


def run(args, out_name, outdir, env=None):
    """Run a command in the repository; its stdout (kept in outdir) as text."""
    path = os.path.join(outdir, out_name + ".out")
    p = subprocess.run(args, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with open(path, "w") as f:
        f.write(p.stdout)
    if p.returncode != 0:
        raise Failed(f"{' '.join(args)} exited {p.returncode} (output in {os.path.relpath(path, ROOT)}):\n"
                     + "\n".join(p.stdout.splitlines()[-15:]))
    return p.stdout


def make(target, b, outdir):
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
    args = [os.environ.get("MAKE", "make"), "--no-print-directory", target, f"B={b}"]
    args += [f"{k}={v}" for k, v in MAKE_VARS.items()]
    return run(args, target, outdir, env)


def need(pattern, text, what):
    m = re.search(pattern, text, re.M)
    if m is None:
        raise Failed(f"{what}: no line matches /{pattern}/")
    return m


# ---- reading the targets' output ----------------------------------------------

# The images make firmware reports, with their table labels.
IMAGES = {"robot": "robot (M0+)", "microbit": "microbit (M0)", "mps2": "mps2 (M3)", "netduino": "netduino (M4)",
          "rv32": "rv32 (RV32IMC)", "avr": "avr (ATmega1284P)"}
# make firmware-bench's machines, as its table's columns name them.
BENCH_MACHINES = {"microbit": "M0", "mps2": "M3", "netduino": "M4", "rv32": "RV32IMC", "avr": "AVR (cycles)"}
# An ATmega328P's RAM, against which the AVR image is judged.
AVR_SMALL_RAM = 2048


def read_firmware(text):
    """make firmware: each image's report."""
    images = {}
    for name in IMAGES:
        tag = rf"^{name} \(([^)]*)\): "
        r = {"cpu": need(tag, text, "make firmware").group(1).split(",")[0]}
        m = need(tag + r"text (\d+), data (\d+), bss (\d+) bytes", text, "make firmware")
        r["text"], r["data"], r["bss"] = (int(x) for x in m.group(2, 3, 4))
        r["flash"] = int(need(tag + r"flash (\d+) bytes \(image end", text, "make firmware").group(2))
        m = need(tag + r"worst-case stack (\d+) bytes = (\d+) \(call chain\) \+ (\d+) \(exception frame\) \+ "
                 r"(\d+) \(fault handler\)", text, "make firmware")
        r["stack"], r["chain_bytes"], r["exception"], r["fault"] = (int(x) for x in m.group(2, 3, 4, 5))
        r["chain"] = need(tag + r"  chain: (.*)$", text, "make firmware").group(2)
        r["ram"] = int(need(tag + r"RAM (\d+) bytes = ", text, "make firmware").group(2))
        images[name] = r
    m = need(r"^robot \([^)]*\): flash (\d+) / budget (\d+): ok; goal (\d+): (met|not met)", text, "make firmware")
    images["robot"]["flash_budget"], images["robot"]["flash_goal"] = int(m.group(2)), int(m.group(3))
    images["robot"]["flash_goal_met"] = m.group(4)
    m = need(r"^robot \([^)]*\): RAM (\d+) / budget (\d+): ok; goal (\d+): (met|not met)", text, "make firmware")
    images["robot"]["ram_budget"], images["robot"]["ram_goal"] = int(m.group(2)), int(m.group(3))
    images["robot"]["ram_goal_met"] = m.group(4)
    return images


def read_sizes(text):
    s = {}
    m = need(r"^agent state \(gnp_agent_t\): (\d+) bytes RAM for (\d+) nodes, m=(\d+), w=(\d+) "
             r"\(Q tables (\d+)\)", text, "make sizes")
    s["agent_host"], s["nodes"], s["m"], s["w"], s["q_tables"] = (int(x) for x in m.groups())
    s["genome"] = int(need(r"^genome \(gnp_genome_t\): (\d+) bytes", text, "make sizes").group(1))
    s["agent_m0"] = int(need(r"^agent state on Cortex-M0\+: (\d+) bytes RAM", text, "make sizes").group(1))
    s["agent_avr"] = int(need(r"^agent state on AVR: (\d+) bytes RAM", text, "make sizes").group(1))
    m = need(r"^Cortex-M0\+ core: text (\d+), data (\d+), bss (\d+) bytes", text, "make sizes")
    s["core_text"], s["core_data"], s["core_bss"] = (int(x) for x in m.groups())
    s["core_median3"] = int(need(r"^Cortex-M0\+ core: of which the median-of-3 filter \(gnp_median3_\*\) (\d+) bytes",
                                 text, "make sizes").group(1))
    return s


def read_soak(text):
    """make soak: its summary lines (counts only, deterministic), as printed."""
    lines = [ln for ln in text.splitlines() if ln.startswith("soak: ")]
    if not lines or lines[-1] != "soak: ok":
        raise Failed("make soak: no 'soak: ok' line")
    return lines


def read_firmware_bench(text):
    rows = {}
    machines = "|".join(BENCH_MACHINES)
    for m in re.finditer(rf"^  ({machines})\s+(\S.*?\S)\s+(\d+)\s+([\d.]+)\s+(\d+)\s+(\d+)$", text, re.M):
        rows[(m.group(1), m.group(2))] = {"steps": int(m.group(3)), "mean": float(m.group(4)),
                                          "max": int(m.group(5)), "min": int(m.group(6))}
    if not rows:
        raise Failed("make firmware-bench: no table rows")
    m = need(r"^RISC-V rv32imc core \(-Os\): text (\d+), data (\d+), bss (\d+) bytes", text, "make firmware-bench")
    rv = dict(zip(("text", "data", "bss"), (int(x) for x in m.groups())))
    rv["median3"] = int(need(r"^RISC-V rv32imc core: of which the median-of-3 filter \(gnp_median3_\*\) (\d+) bytes",
                             text, "make firmware-bench").group(1))
    return rows, rv


def read_split(text, what):
    """bench_split.py's tables in make bench / bench-train output: {workload: {part: instr}}."""
    out = {}
    for m in re.finditer(r"^  part +instr +previous +ratio +\((\S+)\)\n((?:  \S+ +\d+ .*\n?)+)", text, re.M):
        out[m.group(1)] = {row.split()[0]: int(row.split()[1]) for row in m.group(2).splitlines()}
    if not out:
        raise Failed(f"{what}: no bench_split.py table")
    return out


def read_bench(text):
    split = read_split(text, "make bench")
    shares = {}
    for label, name in (("random genomes", "random"), ("genomes/wall_follower.json", "wall_follower")):
        m = need(rf"^  \({re.escape(label)}\) steps through Box2D ([\d.]+) %, steps where a wall changed "
                 r"the motion ([\d.]+) %", text, "make bench")
        shares[name] = (m.group(1), m.group(2))
    return split, shares


def read_committed_bench(path):
    """docs/bench-figures.txt as bench_split.py reads it, in integers."""
    sys.path.insert(0, os.path.join(ROOT, "host_sim"))
    import bench_split  # noqa: E402
    return {w: {p: int(v) for p, v in parts.items()} for w, parts in bench_split.read_figures(path).items()}


def measure_trainer(b, outdir):
    """Instructions of a small whole training under callgrind, and the share
    of them outside the episodes (the GA: operators, checksums, checkpoint)."""
    run_dir = os.path.join(outdir, "trainer-run")
    prof = os.path.join(outdir, "trainer.callgrind")
    gens, pop, steps = 3, 12, 1000
    if shutil.which("valgrind") is None:
        raise Failed("valgrind not found: run make deps")
    text = run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={prof}", os.path.join(b, "gnp"), "train",
                "--preset", "tiny", "--threads", "1", "--generations", str(gens), "--population", str(pop),
                "--set", f"episode.steps={steps}", "--run", run_dir, "--force", "--quiet"], "trainer", outdir)
    robot_steps = int(need(r"^throughput: \d+ evaluations, (\d+) robot steps", text, "gnp train").group(1))
    sys.path.insert(0, os.path.join(ROOT, "host_sim"))
    import bench_split  # noqa: E402
    total, calls = bench_split.parse(prof)
    episodes = bench_split.inclusive(calls, ["sim_episode_run"])
    return {"generations": gens, "population": pop, "steps": steps, "total": total,
            "robot_steps": robot_steps, "outside": 1.0 - episodes / total}


def measure(b, train, outdir):
    os.makedirs(outdir, exist_ok=True)
    fig = {"firmware": read_firmware(make("firmware", b, outdir)),
           "sizes": read_sizes(make("sizes", b, outdir)), "soak": read_soak(make("soak", b, outdir))}
    fig["fwbench"], fig["riscv"] = read_firmware_bench(make("firmware-bench", b, outdir))
    split, fig["shares"] = read_bench(make("bench", b, outdir))
    committed = read_committed_bench(os.path.join(ROOT, BENCH_FIGURES))
    if train:
        split.update(read_split(make("bench-train", b, outdir), "make bench-train"))
    else:
        for w in ("train-early", "train-late"):
            if w not in committed:
                raise Failed(f"{BENCH_FIGURES} has no {w} row (make docs-figures measures it)")
            split[w] = committed[w]
    for w, was in committed.items():
        if w in split and all(abs(split[w][p] - was.get(p, -10**9)) <= CALLGRIND_TOL for p in PARTS):
            split[w] = was
    fig["split"] = split
    fig["trainer"] = measure_trainer(b, outdir)
    with open(os.path.join(ROOT, "genomes/trained.json")) as f:
        g = json.load(f)
    fig["trained"] = {"fitness": g["fitness"], "generation": g["generation"], "checksum": g["checksum"]}
    return fig


# ---- the blocks ------------------------------------------------------------------

def n(v):
    """An integer as the docs print it: 1,234."""
    return f"{v:,}"


def block_firmware_images(f):
    fw, sz = f["firmware"], f["sizes"]
    rows = [(label, k) for k, label in IMAGES.items()]
    r = fw["robot"]
    out = ["| image (CPU) | text | data | bss | flash | worst stack | RAM (data+bss+stack) |",
           "|---|---:|---:|---:|---:|---:|---:|"]
    out += [f"| {label} | {fw[k]['text']} | {fw[k]['data']} | {fw[k]['bss']} | {fw[k]['flash']} | "
            f"{fw[k]['stack']} | {fw[k]['ram']} |" for label, k in rows]
    out += ["",
            f"Robot: flash {r['flash']} / {r['flash_budget']} (goal {r['flash_goal']}: {r['flash_goal_met']}), "
            f"RAM {r['ram']} / {r['ram_budget']} (goal {r['ram_goal']}: {r['ram_goal_met']}). Of the flash, "
            f"{sz['genome']} bytes are the genome and at most {sz['core_text']} the core (the whole library's "
            "size; unused functions are dropped).",
            f"The robot's deepest chain: {r['chain']}, + {r['exception']} exception frame + {r['fault']} fault "
            "handler."]
    return out


FW_BENCH_ROWS = [
    ("trained genome, implementation arena, learning on", "trained, episode, learning on"),
    ("trained genome, implementation arena, learning off", "trained, episode, learning off"),
    ("trained genome, synthetic, learning on", "trained, synthetic, learning on"),
    ("random genome, synthetic, learning on (case A)", "random genome, learning on (A)"),
    ("random genome, synthetic, learning on (case B)", "random genome, learning on (B)"),
    ("random genome, synthetic, learning off", "random genome, learning off"),
    ("worst case, epsilon 1, learning on", "worst case, eps 1, learning on"),
    ("worst case, epsilon 1, learning off", "worst case, eps 1, learning off"),
]


def fw_row(f, machine, label):
    try:
        return f["fwbench"][(machine, label)]
    except KeyError:
        raise Failed(f"make firmware-bench: no row '{label}' on {machine}") from None


def block_firmware_bench(f):
    out = ["| trace (mean / max instructions; AVR: cycles) | steps | " + " | ".join(BENCH_MACHINES.values()) + " |",
           "|---|---:|" + "---:|" * len(BENCH_MACHINES)]
    for text, label in FW_BENCH_ROWS:
        cells = [fw_row(f, m, label) for m in BENCH_MACHINES]
        out.append(f"| {text} | {cells[0]['steps']} | "
                   + " | ".join(f"{c['mean']:.0f} / {c['max']}" for c in cells) + " |")
    deployed = fw_row(f, "microbit", "trained, episode, learning on")["mean"]
    rand = fw_row(f, "microbit", "random genome, learning on (A)")["mean"]
    t = f["trained"]
    out += ["",
            f"The goal (<= 1,500 on average on Cortex-M0) {'holds' if deployed <= 1500 else 'does not hold'} "
            f"for the trained genome deployed ({deployed:.0f}); a random genome, which runs more judgment nodes "
            f"per step, needs {rand:.0f}. The trained-genome rows are for the committed `genomes/trained.json` "
            f"(fitness {t['fitness']:.4f}, generation {t['generation']}, checksum {t['checksum']})."]
    return out


def block_riscv(f):
    rv = f["riscv"]

    def versus(label):
        a, b = fw_row(f, "rv32", label)["mean"], fw_row(f, "mps2", label)["mean"]
        pct = round(100 * (a - b) / b)
        return f"{abs(pct)} % {'more' if pct >= 0 else 'fewer'}", f"{a:.0f} against {b:.0f}"

    on, off = versus("random genome, learning on (A)"), versus("random genome, learning off")
    return [f"On RV32IMC the core needs {on[0]} instructions than on the M3 with learning on (case A: "
            f"{on[1]}) and {off[0]} with learning off ({off[1]}); why was not profiled. The core alone "
            f"(`riscv64-unknown-elf-gcc -march=rv32imc -mabi=ilp32 -Os -ffreestanding -nostdlib`) is text "
            f"{rv['text']}, data {rv['data']}, bss {rv['bss']} bytes ({rv['median3']} of them the median-of-3 "
            "filter) and links with `-nostdlib -lgcc` (`build/rv32/core.elf`)."]


def block_avr(f):
    a = f["firmware"]["avr"]
    label = "trained, episode, learning on"
    cycles, m0 = fw_row(f, "avr", label)["mean"], fw_row(f, "microbit", label)["mean"]
    over = a["ram"] - AVR_SMALL_RAM
    fits = (f"fits the {n(AVR_SMALL_RAM)} bytes of an ATmega328P with {n(-over)} to spare" if over <= 0 else
            f"does not fit the {n(AVR_SMALL_RAM)} bytes of an ATmega328P: it is {n(over)} bytes over")
    return [f"On the ATmega1284P the replay image is {n(a['flash'])} bytes of flash, the genome in program "
            f"memory among them, and {n(a['ram'])} bytes of RAM: .data {a['data']} (avr-gcc copies every other "
            f"constant, tables and strings, into RAM), .bss {a['bss']} (the controller and the replay's buffers) "
            f"and a worst-case stack of {a['stack']} ({a['chain']}). So the replay image {fits}. Of its .bss, "
            f"{f['sizes']['agent_avr']} bytes are the agent's state (`gnp_agent_t`, `make sizes`), what a robot "
            "keeps in RAM besides its port and the control step's stack. A control step "
            f"of the trained genome in the implementation episode, learning on, takes {cycles:.0f} cycles on "
            f"average, {cycles / m0:.1f} times the Cortex-M0's {m0:.0f} instructions."]


def block_core_sizes(f):
    s = f["sizes"]
    return [f"- agent state (`gnp_agent_t`): {s['agent_m0']} bytes on Cortex-M0+ ({s['agent_host']} on a 64-bit "
            f"host) for {s['nodes']} nodes, m = {s['m']}, w = {s['w']} (Q tables {s['q_tables']} bytes);",
            f"- genome (`gnp_genome_t`): {s['genome']} bytes of `const` data (flash);",
            f"- the core for Cortex-M0+ (`-Os -mthumb`, the boot check and control step `gnp_control.c` "
            f"included): {s['core_text']} bytes of code ({s['core_median3']} of them the median-of-3 filter, "
            f"which the robot image links only when it uses it), {s['core_data']} of data, {s['core_bss']} of bss "
            "(`make sizes`)."]


def block_readme_sizes(f):
    s = f["sizes"]
    return ["```",
            f"agent state on Cortex-M0+: {s['agent_m0']} bytes RAM",
            f"Cortex-M0+ core: text {s['core_text']}, data {s['core_data']}, bss {s['core_bss']} bytes",
            "```"]


def block_bench_parts(f):
    sp, sh = f["split"], f["shares"]
    names = {"sensing": "sensing", "noise": "noise", "motion": "motion", "box2d": "Box2D", "agent": "agent",
             "rest": "rest", "total": "**total**"}
    out = ["| part | random genomes | wall follower | trainer, gen. 0-2 | trainer, gen. 200-202 |",
           "|---|---:|---:|---:|---:|"]
    for p in PARTS:
        cells = [n(sp[w][p]) for w in WORKLOADS]
        if p == "total":
            cells = [f"**{c}**" for c in cells]
        out.append(f"| {names[p]} | " + " | ".join(cells) + " |")
    out.append(f"| steps through Box2D | {sh['random'][0]} % | {sh['wall_follower'][0]} % | | |")
    out.append(f"| steps a wall changed | {sh['random'][1]} % | {sh['wall_follower'][1]} % | | |")
    return out


def block_trainer_overhead(f):
    t = f["trainer"]
    return [f"The trainer's own work is small beside the simulation: under `valgrind --tool=callgrind` a "
            f"{t['population']}-individual, {t['steps']}-step run of {t['generations']} generations "
            f"(`gnp train --preset tiny --threads 1 --generations {t['generations']} --population "
            f"{t['population']} --set episode.steps={t['steps']}`) executes {t['total'] / 1e6:.0f} M "
            f"instructions, {t['total'] / t['robot_steps'] / 1e3:.1f} k per robot step in total, of which "
            f"{100 * t['outside']:.0f} % are outside the episodes (the GA's operators, genome checksums, the "
            "checkpoint, loading)."]


def block_soak(f):
    return ["```"] + f["soak"] + ["```"]


BLOCKS = {"firmware-images": block_firmware_images, "firmware-bench": block_firmware_bench,
          "riscv": block_riscv, "avr": block_avr, "core-sizes": block_core_sizes,
          "readme-sizes": block_readme_sizes, "bench-parts": block_bench_parts,
          "trainer-overhead": block_trainer_overhead, "soak": block_soak}


def bench_figures_text(f):
    lines = ["# make bench and make bench-train: callgrind instructions per robot step by part",
             "# (host_sim/bench_split.py), which they print beside these.  Written by make",
             "# docs-figures from the measuring targets; make test checks the make bench rows.",
             "workload " + " ".join(PARTS)]
    lines += [w + " " + " ".join(str(f["split"][w][p]) for p in PARTS) for w in WORKLOADS]
    return "\n".join(lines) + "\n"


def render(path, text, f, used):
    def one(m):
        name = m.group(1)
        if name not in BLOCKS:
            raise Failed(f"{path}: unknown figures block '{name}'")
        used.add(name)
        head = m.group(0).split("\n", 1)[0]
        return head + "\n" + "\n".join(BLOCKS[name](f)) + "\n<!-- /figures -->"
    return BLOCK.sub(one, text)


def main(argv):
    ap = argparse.ArgumentParser(prog="docs_figures.py", description=__doc__.split("\n\n")[0],
                                 epilog="Run by make test (--check) and make docs-figures (--write --train).")
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="exit 1 when a committed block differs")
    mode.add_argument("--write", action="store_true", help="rewrite the blocks and docs/bench-figures.txt")
    ap.add_argument("--train", action="store_true", help="measure the trainer's workloads too (make bench-train)")
    ap.add_argument("--build", default=os.environ.get("B", "build"), metavar="B",
                    help="the build directory (default $B, else build)")
    a = ap.parse_args(argv)
    outdir = os.path.join(ROOT, a.build, "docs-figures")
    try:
        fig = measure(a.build, a.train, outdir)
        used, stale = set(), []
        files = {p: open(os.path.join(ROOT, p)).read() for p in DOCS}
        files[BENCH_FIGURES] = open(os.path.join(ROOT, BENCH_FIGURES)).read()
        new = {p: render(p, t, fig, used) for p, t in files.items() if p != BENCH_FIGURES}
        new[BENCH_FIGURES] = bench_figures_text(fig)
    except (Failed, OSError) as e:
        print(f"docs_figures.py: {e}", file=sys.stderr)
        return 1
    missing = sorted(set(BLOCKS) - used)
    if missing:
        print(f"docs_figures.py: no block in the docs for: {', '.join(missing)}", file=sys.stderr)
        return 1
    for p in files:
        if new[p] != files[p]:
            stale.append(p)
            if a.write:
                with open(os.path.join(ROOT, p), "w") as out:
                    out.write(new[p])
            else:
                sys.stderr.writelines(difflib.unified_diff(files[p].splitlines(True), new[p].splitlines(True),
                                                           p + " (committed)", p + " (measured now)"))
    if a.write:
        print(f"docs-figures: {len(stale)} file(s) rewritten: {' '.join(stale) or 'none'}")
        return 0
    if stale:
        print(f"docs_figures.py: the figures in {', '.join(stale)} differ from what the code measures "
              "(diff above): run make docs-figures and commit", file=sys.stderr)
        return 1
    print(f"docs_figures.py: {len(used)} blocks in {len(DOCS)} docs and {BENCH_FIGURES} agree with the "
          "measured figures")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
