#!/bin/sh
# The no-malloc check must reject an object that uses the heap, stdio, soft
# floating point and a mutable global, each named, and accept the real core.
set -u
dir=${TMPDIR:-/tmp}/gnp_check_$$
mkdir -p "$dir"
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_check_nomalloc: $*" >&2; exit 1; }
tests/need_tools.sh test_check_nomalloc arm-none-eabi-gcc arm-none-eabi-nm || exit 1

# The bad object includes <stdio.h>: newlib's headers (libnewlib-arm-none-eabi).
arm-none-eabi-gcc -mcpu=cortex-m0plus -mthumb -Os -c tests/data/forbidden.c -o "$dir/bad.o" ||
    fail "cannot build the bad object (no newlib headers for arm-none-eabi-gcc? run make deps)"
if tests/check_nomalloc.sh arm-none-eabi-nm "$dir/bad.o" 2>"$dir/err"; then
    fail "accepted an object that calls malloc"
fi
for name in malloc puts __aeabi_f2uiz forbidden_counter forbidden_scale; do
    grep -q "$name" "$dir/err" || fail "did not name $name"
done
tests/check_nomalloc.sh arm-none-eabi-nm "${B:-build}/arm/libgnp.a" || fail "rejected the core"
echo "test_check_nomalloc: ok"
