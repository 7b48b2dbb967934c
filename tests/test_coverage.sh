#!/bin/sh
# test_coverage.sh - make test's share of make coverage (docs/lint.md):
# the core's tests (both sizes) and the trace test, built with gcov's
# instrumentation in $B/cov (the tree make coverage uses), must run every
# line and take every branch of firmware/src.  One test case; the list of
# what is missed is printed when it fails.
set -u
B=${B:-build}
PYTHON=${PYTHON:-/usr/bin/python3}
MAKE=${MAKE:-make}
COV=$B/cov
OUT=$COV/core-report
command -v gcovr >/dev/null 2>&1 || { echo "test_coverage.sh: gcovr not found: run make deps" >&2; exit 1; }
# A make of its own: the flags of the make that runs this script are not
# this build's.
unset MAKEFLAGS MFLAGS MAKELEVEL
mkdir -p "$OUT" || exit 1
bins=$("$MAKE" -s --no-print-directory B="$COV" COVERAGE=1 print-coverage-core-bins) || exit 1
"$MAKE" -s --no-print-directory -j2 B="$COV" COVERAGE=1 coverage-core-bins > "$OUT/build.log" 2>&1 || {
    cat "$OUT/build.log"; echo "test_coverage.sh: the instrumented build failed" >&2; exit 1; }

find "$COV" -name '*.gcda' -exec rm -f {} + || exit 1
B=$COV tests/run.sh $bins > "$OUT/tests.log" 2>&1 || {
    cat "$OUT/tests.log"; echo "test_coverage.sh: the instrumented tests failed" >&2; exit 1; }
# The data files are searched for in the build only: from the root, gcovr
# would walk the whole tree (a check-fresh-machine chroot under build/
# has a /proc).
gcovr -r . --object-directory "$COV" -f 'firmware/src/' --json "$OUT/coverage.json" "$COV" || exit 1
"$PYTHON" tests/coverage_summary.py "$OUT/coverage.json" "$OUT" firmware/src
