# emu_machines.sh - the emulated machines of the firmware replay images
# (docs/firmware.md), sourced by tests/test_emu.sh and tests/test_emu_bench.sh.
# QEMU (Cortex-M) and QEMU_RV32 name the QEMU programs, SIMAVR_SEMIHOST the
# AVR's (firmware/tools/simavr_semihost.c, which make builds).
#
#   EMU_TARGETS              the replay targets ($B/fw/<target>/...)
#   emu_command TARGET ICOUNT ELF ARG...
#                            the command that runs ELF on TARGET's machine
#                            with the semihosting command line ARG... (no
#                            spaces in them), for $(...) in the directory
#                            the paths are relative to; its exit status is
#                            the image's.  ICOUNT: QEMU's -icount shift for
#                            make firmware-bench, or "-"
#   emu_tools TARGET         the emulator programs, for tests/need_tools.sh
#   emu_icount TARGET        -icount shift for make firmware-bench
#   emu_per_instruction T    bench clock counts per instruction at that shift
#                            (AVR: 1 per cycle, which is what simavr counts)
#   emu_binutils TARGET      the prefix of its nm / objdump
#   emu_cpu TARGET           the CPU, for reports
#   emu_genome_bytes TARGET  offsets in gnp_genome_t of node 6's sub node 1
#                            QSS (low byte), n_nodes and the checksum
EMU_TARGETS="microbit mps2 netduino rv32 avr"
QEMU=${QEMU:-qemu-system-arm}
QEMU_RV32=${QEMU_RV32:-qemu-system-riscv32}
SIMAVR_SEMIHOST=${SIMAVR_SEMIHOST:-${B:-build}/emu/tools/simavr_semihost}
case $SIMAVR_SEMIHOST in
/*) ;;
*) SIMAVR_SEMIHOST=$(pwd)/$SIMAVR_SEMIHOST ;;
esac

emu_qemu() {
    case $1 in
    microbit) echo "$QEMU -M microbit" ;;
    mps2) echo "$QEMU -M mps2-an385" ;;
    netduino) echo "$QEMU -M netduinoplus2" ;;
    rv32) echo "$QEMU_RV32 -M virt -bios none" ;;
    *) echo "emu_machines: unknown target $1" >&2; return 1 ;;
    esac
}

emu_command() {
    t=$1
    icount=$2
    elf=$3
    shift 3
    if [ "$t" = avr ]; then
        # simavr counts cycles whatever ICOUNT says.
        echo "$SIMAVR_SEMIHOST --mcu atmega1284p $elf $*"
        return
    fi
    args=enable=on,target=native
    for a in "$@"; do
        args="$args,arg=$a"
    done
    echo "$(emu_qemu "$t") $([ "$icount" = - ] || echo "-icount shift=$icount,align=off,sleep=off")" \
        "-nographic -monitor none -serial none -semihosting-config $args -kernel $elf"
}

emu_tools() {
    case $1 in
    avr) echo "$SIMAVR_SEMIHOST" ;;
    rv32) echo "$QEMU_RV32" ;;
    *) echo "$QEMU" ;;
    esac
}

# SysTick runs at the core clock: with -icount shift=10 an instruction is
# 1024 ns, i.e. 16.384 ticks at microbit's 16 MHz, 25.6 at mps2-an385's
# 25 MHz, 172.032 at netduinoplus2's 168 MHz.  RV32 reads minstret, which
# QEMU derives from its instruction count: with shift=0 it is the count.
emu_icount() {
    case $1 in
    rv32) echo 0 ;;
    *) echo 10 ;;
    esac
}

emu_per_instruction() {
    case $1 in
    microbit) echo 16.384 ;;
    mps2) echo 25.6 ;;
    netduino) echo 172.032 ;;
    rv32) echo 1 ;;
    avr) echo 1 ;;
    esac
}

emu_binutils() {
    case $1 in
    rv32) echo riscv64-unknown-elf ;;
    avr) echo avr ;;
    *) echo arm-none-eabi ;;
    esac
}

emu_cpu() {
    case $1 in
    microbit) echo "Cortex-M0" ;;
    mps2) echo "Cortex-M3" ;;
    netduino) echo "Cortex-M4" ;;
    rv32) echo "RV32IMC" ;;
    avr) echo "ATmega1284P" ;;
    esac
}

# gnp_genome_t on ARM (AAPCS; RV32's ilp32 is the same): format_version(2)
# n_subnodes n_connections n_nodes(2) pad(2) checksum(4), then 42-byte nodes
# from byte 12 (kind, pad, two 20-byte sub nodes: function, pad, param[2],
# q, branch[2]{target[2], q[2]}).  On AVR nothing is aligned: a 10-byte
# head, 39-byte nodes (kind, two 19-byte sub nodes).
emu_genome_bytes() {
    case $1 in
    avr) echo "$((10 + 6 * 39 + 1 + 19 + 1 + 4)) 4 6" ;;
    *) echo "$((12 + 6 * 42 + 2 + 20 + 2 + 4)) 4 8" ;;
    esac
}
