#!/bin/sh
# coverage.sh BIN... - make coverage (docs/lint.md): run the unit tests
# built with gcov's instrumentation (B is their build tree), then write the
# line and branch coverage of firmware/ and host_sim/ into OUT: gcovr's
# coverage.json (every line and branch) and its HTML pages, and
# tests/coverage_summary.py's summary (stdout and OUT/summary.txt) with
# the list of every branch never taken (OUT/uncovered-*.txt).  Fails when a
# test fails or firmware/src is below 100 % of its lines or branches.
set -u
: "${B:?coverage.sh: B (the instrumented build tree) is not set}"
: "${OUT:?coverage.sh: OUT (the report directory) is not set}"
PYTHON=${PYTHON:-/usr/bin/python3}
command -v gcovr >/dev/null 2>&1 || { echo "coverage: gcovr not found (make deps installs it)" >&2; exit 1; }
mkdir -p "$OUT" || exit 1
# Counts of an earlier run would add to this one's.
find "$B" -name '*.gcda' -exec rm -f {} + || exit 1
if ! tests/run.sh "$@" > "$OUT/tests.log" 2>&1; then
    grep 'FAILED' "$OUT/tests.log"
    echo "coverage: the instrumented tests failed ($OUT/tests.log)" >&2
    exit 1
fi
echo "coverage: tests $(tail -n 1 "$OUT/tests.log")"
# The data files are searched for in the build only: from the root, gcovr
# would walk the whole tree (a check-fresh-machine chroot under build/
# has a /proc).
gcovr -r . --object-directory "$B" -f 'firmware/' -f 'host_sim/' -j 2 \
    --json "$OUT/coverage.json" --html-details "$OUT/index.html" "$B" || exit 1
"$PYTHON" tests/coverage_summary.py "$OUT/coverage.json" "$OUT"
rc=$?
echo "coverage: every line and branch, file by file: $OUT/index.html"
exit $rc
