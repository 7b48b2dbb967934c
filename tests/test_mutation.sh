#!/bin/sh
# test_mutation.sh - make test's share of make mutation (tests/mutate.py):
# every catalogue entry's pattern is found exactly once in the sources (so
# the catalogue cannot rot unseen), and a sample of 3 mutations of the
# core's .c files, applied to a scratch copy of the tree, is killed by the
# unit tests (make mutation runs the whole catalogue and make emu-test).
# Needs MUTATION_UNIT_TESTS (make test sets it) and the unit tests built.
set -u
PYTHON=${PYTHON:-/usr/bin/python3}
fail() { echo "test_mutation: $*" >&2; exit 1; }
tests/need_tools.sh test_mutation "$PYTHON" make || exit 1
[ -n "${MUTATION_UNIT_TESTS:-}" ] || fail "MUTATION_UNIT_TESTS is not set: run it through make test"
"$PYTHON" tests/mutate.py --check || fail "the catalogue no longer matches the sources"
# A make of its own in the copy, not a sub-make of make test's.
unset MAKEFLAGS MFLAGS MAKELEVEL
out=$("$PYTHON" tests/mutate.py --sample 3 --unit-only 2>&1)
rc=$?
printf '%s\n' "$out"
[ $rc -eq 0 ] || fail "the sample was not killed (exit $rc)"
printf '%s\n' "$out" | grep -q "^mutation: 3 mutations, 3 killed, 0 survived" || fail "the sample did not run 3 mutations"
echo "test_mutation: ok"
