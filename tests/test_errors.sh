#!/bin/sh
# docs/errors.md is what gnp does: every bad input it lists runs through the
# real CLI (tests/errors_catalogue.py) with the exit status and the one-line
# message the page gives; a difference fails with a diff of the rows.
set -u
PYTHON=${PYTHON:-/usr/bin/python3}
B=${B:-build}
exec "$PYTHON" tests/errors_catalogue.py --check --gnp "$B/gnp"
