#!/usr/bin/python3
"""fw_report.py - size, worst-case stack and budget check of a firmware image.

Usage (make firmware runs it; paths as the Makefile passes them):

  fw_report.py --name NAME --elf IMAGE.elf --size arm-none-eabi-size
               --nm arm-none-eabi-nm [--flash-budget B] [--ram-budget B]
               [--flash-goal B] [--ram-goal B]
               [--indirect CALLER=F1,F2 ...] CI_FILE...
  fw_report.py ... --objdump avr-objdump SU_FILE...          (AVR)

Sizes come from `size -A` of the linked image: flash = the end of the last
section loaded into flash (vectors, any gap, text, rodata, .data's initial
values); RAM = .data + .bss + the worst-case stack.

The worst-case stack is the deepest path of the static call graph that GCC
writes with -fcallgraph-info=su (one .ci file per object, VCG text), each
function weighted by its -fstack-usage frame, from Reset_Handler; plus, on
top of the deepest point, one exception frame (32 bytes, 8-byte aligned:
ARMv6-M/ARMv7-M push 8 words, +4 for alignment) and the fault handler's own
path, since a fault can strike anywhere (on RV32 a trap pushes nothing:
there the frame is a margin).  libgcc's helper routines (division
on Cortex-M0) have no .ci file; they are leaves using at most
LIBGCC_LEAF_BYTES, added once when the image links any.  Recursion, a
dynamic frame, an unknown callee or an unresolved indirect call fail the
report: then the bound would be a guess.  Indirect calls are resolved with
--indirect CALLER=TARGETS (the image's callbacks; a caller mapped to nothing,
CALLER=, is declared never to call through its pointer in this image).

AVR (--objdump): avr-gcc 5 has no -fcallgraph-info, so the call graph is
read from the linked image's disassembly instead (call and rcall; a jmp or
rjmp into another function, a tail call; icall, eicall and ijmp, calls
through a pointer, resolved by --indirect as above), each function
weighted by its -fstack-usage frame, which on AVR includes the return
address and the pushed registers.  The root is main (avr-libc's start-up
calls it with nothing else on the stack); interrupts are never enabled, so
there is no exception frame and no fault handler on top.  The stack is the
RAM above .bss (no .stack reserve): --ram-budget, the part's RAM, bounds
it and must be given.

A goal (--flash-goal, --ram-goal) is checked like a budget: an image that
misses it fails, the report says which.

Exit status: 0 within budgets and goals, 1 over one or analysis
impossible, 2 bad arguments.
"""
import argparse
import bisect
import re
import subprocess
import sys

EXCEPTION_FRAME_BYTES = 32 + 4
LIBGCC_LEAF_BYTES = 32
ROOT = "Reset_Handler"
AVR_ROOT = "main"
# The sections loaded into flash: the vector table (Cortex-M) or the entry
# (RV32, .text.start), the KL02 flash configuration, code and constants.
FLASH_SECTIONS = (".vectors", ".text.start", ".flash_config", ".text", ".ARM.exidx")
FAULT_ROOT = "Fault_Handler"

NODE_RE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"(.*)\}')
EDGE_RE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME_RE = re.compile(r"\\n(\d+) bytes \(([a-z,]+)\)$")


class ReportError(Exception):
    pass


def short(title):
    """A static function's title is "path:name"; show the name."""
    return title.rsplit(":", 1)[-1]


def read_lines(path):
    """The lines of a compiler's report file, or a ReportError naming it."""
    try:
        with open(path, encoding="utf-8") as f:
            return f.read().splitlines()
    except OSError as e:
        raise ReportError(f"{path}: {e.strerror}")


def load_graph(ci_files):
    frames = {}  # title -> bytes (defined functions only)
    kinds = {}
    edges = {}
    for path in ci_files:
        for line in read_lines(path):
            m = NODE_RE.match(line)
            if m:
                title, label = m.group(1), m.group(2)
                f = FRAME_RE.search(label)
                if f:
                    frames[title] = int(f.group(1))
                    kinds[title] = f.group(2)
                    edges.setdefault(title, [])
                continue
            m = EDGE_RE.match(line)
            if m:
                edges.setdefault(m.group(1), []).append(m.group(2))
    for title, kind in kinds.items():
        if kind != "static":
            raise ReportError(f"{short(title)}: {kind} stack frame, no static bound")
    return frames, edges


SU_RE = re.compile(r"^[^\t]*:([^:\t]+)\t(\d+)\t([a-z,]+)$")
FUNC_RE = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
INSN_RE = re.compile(r"^ *([0-9a-f]+):\t(?:[0-9a-f]{2} )+\s*\t(\S+)(?:\t[^;]*; 0x([0-9a-f]+))?")


def load_graph_objdump(objdump, elf, su_files):
    """The AVR call graph: frames from the .su files, edges from the disassembly."""
    frames = {}
    for path in su_files:
        for line in read_lines(path):
            m = SU_RE.match(line)
            if not m:
                raise ReportError(f"{path}: not a -fstack-usage line: {line}")
            name, size, kind = m.group(1), int(m.group(2)), m.group(3)
            if kind != "static":
                raise ReportError(f"{name}: {kind} stack frame, no static bound")
            # Two static functions of one name: the larger frame bounds both.
            frames[name] = max(size, frames.get(name, 0))
    lines = subprocess.run([objdump, "-d", elf], check=True, capture_output=True, text=True).stdout.splitlines()
    # Every labelled address of the code: a transfer's target is named by
    # the label at or below it (objdump's own comment may name an absolute
    # symbol that happens to be near, such as a region length).
    def canon(name):
        """GCC 5's .su names a clone "f.constprop", its symbol is "f.constprop.2"."""
        bare = re.sub(r"\.\d+$", "", name)
        return bare if name not in frames and bare in frames else name

    starts = sorted((int(m.group(1), 16), canon(m.group(2))) for m in map(FUNC_RE.match, lines) if m)
    addrs = [a for a, _ in starts]
    edges = {}
    fn = None
    for line in lines:
        m = FUNC_RE.match(line)
        if m:
            fn = canon(m.group(2))
            edges.setdefault(fn, [])
            continue
        m = INSN_RE.match(line)
        # Only the functions the .su files describe have frames; the others
        # the disassembly shows are the start-up's and libgcc's.
        if not m or fn not in frames:
            continue
        op = m.group(2)
        if op in ("icall", "eicall", "ijmp", "eijmp"):
            edges[fn].append("__indirect_call")
            continue
        if op not in ("call", "rcall", "jmp", "rjmp") or m.group(3) is None:
            continue
        target = int(m.group(3), 16)
        k = bisect.bisect_right(addrs, target) - 1
        start, name = starts[k] if k >= 0 else (None, None)
        if name == fn:
            # A branch inside the function, or the "rcall ." avr-gcc uses
            # to reserve two bytes of its frame.
            continue
        if start != target:
            raise ReportError(f"{fn}: {op} into the middle of {name}")
        edges[fn].append(name)
    return frames, {f: e for f, e in edges.items() if f in frames}


def worst_path(root, frames, edges, indirect, libgcc, linked):
    """Deepest (bytes, [chain]) from root; raises on recursion or unknowns."""
    memo = {}

    def visit(fn, stack):
        if fn in memo:
            return memo[fn]
        if fn in stack:
            chain = " -> ".join(short(f) for f in stack[stack.index(fn):] + [fn])
            raise ReportError(f"recursion, stack unbounded: {chain}")
        if fn not in frames:
            if fn.startswith("__") and fn in libgcc:
                return (LIBGCC_LEAF_BYTES, [fn + " (libgcc)"])
            if fn.startswith("__") and fn not in linked:
                # A helper call GCC planned, then optimised away: not in the image.
                return (0, [])
            raise ReportError(f"no stack information for {short(fn)} (called from {short(stack[-1])})")
        best = (0, [])
        for callee in edges.get(fn, []):
            if callee == "__indirect_call":
                if short(fn) not in indirect:
                    raise ReportError(f"{short(fn)} calls through a pointer: pass --indirect {short(fn)}=TARGETS")
                # Callbacks are usually static: find their full titles.
                targets = [t for name in indirect[short(fn)] for t in frames if short(t) == name]
                if len(targets) != len(indirect[short(fn)]):
                    raise ReportError(f"--indirect {short(fn)}: {indirect[short(fn)]} not all in the call graph")
            else:
                targets = [callee]
            for t in targets:
                sub = visit(t, stack + [fn])
                if sub[0] > best[0]:
                    best = sub
        memo[fn] = (frames[fn] + best[0], [f"{short(fn)} ({frames[fn]})"] + best[1])
        return memo[fn]

    return visit(root, [])


def section_sizes(size_tool, elf):
    out = subprocess.run([size_tool, "-A", "-d", elf], check=True, capture_output=True, text=True).stdout
    secs = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1].isdigit() and parts[2].isdigit():
            secs[parts[0]] = (int(parts[1]), int(parts[2]))
    return secs


def symbols(nm_tool, elf):
    out = subprocess.run([nm_tool, elf], check=True, capture_output=True, text=True).stdout
    syms = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3:
            syms[parts[2]] = int(parts[0], 16)
    return syms


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--name", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--size", required=True)
    ap.add_argument("--nm", required=True)
    ap.add_argument("--flash-budget", type=int)
    ap.add_argument("--ram-budget", type=int)
    ap.add_argument("--flash-goal", type=int)
    ap.add_argument("--ram-goal", type=int)
    ap.add_argument("--indirect", action="append", default=[])
    ap.add_argument("--objdump", help="AVR: the call graph from this objdump; the files are .su files")
    ap.add_argument("ci", nargs="+")
    args = ap.parse_args()

    indirect = {}
    for spec in args.indirect:
        if "=" not in spec:
            print(f"fw_report: --indirect {spec}: expected CALLER=F1,F2", file=sys.stderr)
            return 2
        caller, targets = spec.split("=", 1)
        indirect[caller] = [t for t in targets.split(",") if t]

    try:
        secs = section_sizes(args.size, args.elf)
        syms = symbols(args.nm, args.elf)
        if args.objdump:
            if args.ram_budget is None:
                raise ReportError("--objdump (AVR): the stack is the RAM above .bss, give --ram-budget")
            frames, edges = load_graph_objdump(args.objdump, args.elf, args.ci)
        else:
            frames, edges = load_graph(args.ci)
        # Only libgcc is linked besides our own objects, so any other "__"
        # routine of the image is one of its helpers (on AVR also avr-libc's
        # start-up, which main never calls).
        libgcc = {s for s in syms if s.startswith("__") and s not in frames}
        main_bytes, main_chain = worst_path(AVR_ROOT if args.objdump else ROOT, frames, edges, indirect,
                                            libgcc, syms)
        if args.objdump:
            exception_bytes, fault_bytes = 0, 0
        else:
            exception_bytes = EXCEPTION_FRAME_BYTES
            fault_bytes = worst_path(FAULT_ROOT, frames, edges, indirect, libgcc, syms)[0]
    except (ReportError, subprocess.CalledProcessError) as e:
        print(f"fw_report: {args.name}: {e}", file=sys.stderr)
        return 1

    in_flash = [(addr, size) for name, (size, addr) in secs.items() if name in FLASH_SECTIONS and size > 0]
    text = sum(size for _, size in in_flash)
    data = secs.get(".data", (0, 0))[0]
    bss = secs.get(".bss", (0, 0))[0]
    reserve = secs.get(".stack", (0, 0))[0]
    # Flash: from the start of flash (0 on the robot, 0x08000000 or
    # 0x80000000 on some emulated machines) to the end of the last loaded
    # byte (.data's image follows .text).
    flash = max(addr + size for addr, size in in_flash) - min(addr for addr, _ in in_flash) + data
    stack = main_bytes + exception_bytes + fault_bytes
    ram = data + bss + stack

    print(f"{args.name}: text {text}, data {data}, bss {bss} bytes (+ {reserve} stack reserve)")
    print(f"{args.name}: flash {flash} bytes (image end, any alignment gap included)")
    print(f"{args.name}: worst-case stack {stack} bytes = {main_bytes} (call chain) + "
          f"{exception_bytes} (exception frame) + {fault_bytes} (fault handler)")
    print(f"{args.name}:   chain: " + " -> ".join(main_chain))
    print(f"{args.name}: RAM {ram} bytes = data + bss + worst-case stack")
    status = 0
    # AVR has no reserve: there the RAM budget bounds the stack.
    if (stack > reserve) and not args.objdump:
        print(f"{args.name}: FAIL: worst-case stack {stack} exceeds the {reserve}-byte reserve of the linker script",
              file=sys.stderr)
        status = 1
    for what, value, budget, goal in (("flash", flash, args.flash_budget, args.flash_goal),
                                      ("RAM", ram, args.ram_budget, args.ram_goal)):
        if budget is not None:
            verdict = "ok" if value <= budget else "OVER BUDGET"
            line = f"{args.name}: {what} {value} / budget {budget}: {verdict}"
            if goal is not None:
                line += f"; goal {goal}: {'met' if value <= goal else 'missed'}"
            print(line)
            if value > budget:
                status = 1
        # The goal is the robot's real limit (docs/firmware.md): missing it
        # fails the build as surely as the budget, so a change that grows
        # the image (soft-float helpers from one float) cannot pass.
        if goal is not None and value > goal:
            print(f"{args.name}: FAIL: {what} {value} bytes misses the {goal}-byte goal", file=sys.stderr)
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
