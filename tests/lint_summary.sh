#!/bin/sh
# lint_summary.sh - count the findings in make lint's reports (docs/lint.md).
#
#   tests/lint_summary.sh DIR         every finding, one count per tool and
#                                     tree; exit 1 if there is any
#   tests/lint_summary.sh DIR PART    the findings of one part only
#                                     (cppcheck-firmware, tidy-firmware,
#                                     tidy-host), one a line, exit 0
#
# DIR is $(B)/lint: cppcheck-firmware.txt (cppcheck's MISRA C:2012 addon and
# its own checks, one line a finding) and tidy/<source>.txt (clang-tidy, a
# report a translation unit; a header's finding is reported by every unit
# that includes it, and counted once).  A line that says a tool itself
# failed is a finding too, so a tool that breaks cannot pass as clean.
set -u
dir=${1:?usage: lint_summary.sh DIR [PART]}
root=$(pwd)/

findings() {
    case $1 in
    cppcheck-firmware)
        [ -f "$dir/cppcheck-firmware.txt" ] || { echo "$dir/cppcheck-firmware.txt:0: missing report"; return; }
        # file:line:column:severity:id:message, the template of CPPCHECK_FLAGS
        # (line -1: a suppression that matched nothing); any other line is
        # kept as it is, so nothing cppcheck says is lost.
        grep . "$dir/cppcheck-firmware.txt" |
            sed 's|^\([^:]*\):\(-\{0,1\}[0-9]*\):[0-9]*:\([a-z]*\):\([^:]*\):\(.*\)$|\1:\2: \3: \4: \5|' |
            sed "s|^$root||" | sort -u ;;
    tidy-firmware | tidy-host)
        [ "$1" = tidy-firmware ] && tree=firmware || tree=host_sim
        [ -d "$dir/tidy/$tree" ] || { echo "$dir/tidy/$tree: missing reports"; return; }
        find "$dir/tidy/$tree" -name '*.txt' -exec cat {} + |
            sed -n -E -e 's#^(.*):([0-9]+):[0-9]+: (warning|error): (.*)$#\1:\2: \3: \4#p' \
                -e 's#^(warning|error): (.*)$#(no file): \1: \2#p' |
            sed "s|^$root||" | sort -u ;;
    *) echo "lint_summary.sh: unknown part $1" >&2; exit 2 ;;
    esac
}

if [ $# -ge 2 ]; then
    findings "$2"
    exit 0
fi
total=0
for part in cppcheck-firmware tidy-firmware tidy-host; do
    list=$(findings "$part")
    n=$(printf '%s' "$list" | grep -c '^')
    total=$((total + n))
    [ "$n" -eq 0 ] || printf '%s\n' "$list"
    case $part in
    cppcheck-firmware) what="cppcheck (MISRA C:2012 addon) on firmware/" ;;
    tidy-firmware) what="clang-tidy on firmware/" ;;
    tidy-host) what="clang-tidy on host_sim/" ;;
    esac
    echo "lint: $what: $n findings"
done
if [ "$total" -ne 0 ]; then
    echo "lint: $total findings (fix them, or see docs/lint.md for a deviation)" >&2
    exit 1
fi
echo "lint: clean (MISRA deviations: docs/misra-deviations.md)"
