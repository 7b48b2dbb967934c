#!/bin/sh
# need_tools.sh WHO TOOL... - fail, naming each missing TOOL, unless all are
# on PATH.  make deps installs every tool the tests use, so a missing one is
# a broken install to report, never a reason to leave a check out:
#     tests/need_tools.sh test_emu "$QEMU" arm-none-eabi-nm || exit 1
who=$1
shift
status=0
for tool in "$@"; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "$who: $tool not found: run make deps" >&2
        status=1
    fi
done
exit $status
