#!/bin/sh
# The no-malloc check must reject an object that uses the heap, stdio, soft
# floating point and a mutable global, each named, and accept the real core.
# Then through the real make, on a scratch copy of the tree (this tree is
# never changed): one float in the robot's control loop (robot_main.c,
# board code outside the core) must fail make check-nomalloc, naming the
# soft-float helpers and the object, and fail the robot image's report,
# whose flash it pushes past the goal (issue 13 defect 8).
set -u
B=${B:-build}
PYTHON=${PYTHON:-/usr/bin/python3}
dir=$(mktemp -d "${TMPDIR:-/tmp}/gnp_check.XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_check_nomalloc: $*" >&2; exit 1; }
tests/need_tools.sh test_check_nomalloc arm-none-eabi-gcc arm-none-eabi-nm make "$PYTHON" || exit 1

# The bad object includes <stdio.h>: newlib's headers (libnewlib-arm-none-eabi).
arm-none-eabi-gcc -mcpu=cortex-m0plus -mthumb -Os -c tests/data/forbidden.c -o "$dir/bad.o" ||
    fail "cannot build the bad object (no newlib headers for arm-none-eabi-gcc? run make deps)"
if tests/check_nomalloc.sh arm-none-eabi-nm "$dir/bad.o" 2>"$dir/err"; then
    fail "accepted an object that calls malloc"
fi
for name in malloc puts __aeabi_f2uiz forbidden_counter forbidden_scale; do
    grep -q "$name" "$dir/err" || fail "did not name $name"
done
tests/check_nomalloc.sh arm-none-eabi-nm "$B/arm/libgnp.a" || fail "rejected the core"
# An image's objects may keep state (board code, a main) but not call these.
tests/check_nomalloc.sh --image arm-none-eabi-nm "$dir/bad.o" 2>"$dir/err" && fail "--image accepted malloc"
grep -q forbidden_counter "$dir/err" && fail "--image complained of an image's own state"

# ---- a float in the robot's control loop, through make -------------------------
[ -f "$B/host/gnp_version.h" ] || fail "$B is not built (make test builds it first)"
copy=$dir/tree
mkdir "$copy" && B=$B "$PYTHON" tests/tree_copy.py "$copy" || fail "cannot copy the tree"
"$PYTHON" - "$copy/firmware/port/robot_main.c" <<'PY' || fail "robot_main.c no longer has the line to change"
import sys
path = sys.argv[1]
text = open(path).read()
line = "        gnp_port_set_wheels(wheels);\n"
if text.count(line) != 1:
    sys.exit("robot_main.c: 'gnp_port_set_wheels(wheels);' not found once")
open(path, "w").write(text.replace(line, "        wheels.right = (int8_t)((float)wheels.right * 0.9f);\n" + line))
PY
# A make of its own in the copy (not a sub-make of make test's).
unset MAKEFLAGS MFLAGS MAKELEVEL
mk() { make -C "$copy" --no-print-directory -j2 B=build -o build/host/gnp_version.h "$@"; }
if mk check-nomalloc >"$dir/make.log" 2>&1; then
    fail "make check-nomalloc passed with a float in robot_main.c: $(tail -5 "$dir/make.log")"
fi
grep -q "a firmware image references forbidden routines:.*__aeabi_fmul.*robot.o" "$dir/make.log" ||
    fail "make check-nomalloc failed without naming __aeabi_fmul and the robot's main: $(tail -5 "$dir/make.log")"
if mk build/fw/robot/t-emu-rand1/robot.report >"$dir/report.log" 2>&1; then
    fail "the robot image's report passed with soft float linked in: $(cat "$dir/report.log")"
fi
grep -q "FAIL: flash [0-9]* bytes misses the [0-9]*-byte goal" "$dir/report.log" ||
    fail "the robot image's report failed, but not on its flash goal: $(cat "$dir/report.log")"
echo "test_check_nomalloc: ok ($(grep -o 'flash [0-9]* bytes misses the [0-9]*-byte goal' "$dir/report.log"))"
