#!/bin/sh
# analysis/plot_arenas.py as a user meets it: it draws every shipped arena
# (walls, circles and start poses) into one PNG; bad input exits 2 with a
# message naming the file and line, and writes nothing.  The Python reader
# builds a circle as the C loader does (sim_arena.h).
set -u
PYTHON=${PYTHON:-/usr/bin/python3}
dir=$(mktemp -d "${TMPDIR:-/tmp}/gnp_arenas.XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_arenas: $*" >&2; exit 1; }
tests/need_tools.sh test_arenas "$PYTHON" || exit 1

"$PYTHON" analysis/plot_arenas.py host_sim/arenas/*.arena -o "$dir/arenas.png" ||
    fail "plot_arenas.py failed on host_sim/arenas"
[ "$(head -c 4 "$dir/arenas.png" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "no PNG written"

expect_bad() { # expect_bad "message part" args...
    want=$1
    shift
    "$PYTHON" analysis/plot_arenas.py "$@" -o "$dir/bad.png" >"$dir/bad.out" 2>"$dir/bad.err"
    rc=$?
    [ $rc -eq 2 ] || fail "plot_arenas.py $*: exit $rc, expected 2"
    grep -q -- "$want" "$dir/bad.err" || fail "plot_arenas.py $*: message '$(cat "$dir/bad.err")' lacks '$want'"
    [ -e "$dir/bad.png" ] && fail "plot_arenas.py $*: wrote bad.png"
    return 0
}
expect_bad "tests/data/arenas/unknown_item.arena:4: unknown item 'wal'" tests/data/arenas/unknown_item.arena
expect_bad "tests/data/arenas/circle_segments.arena:4: circle:" tests/data/arenas/circle_segments.arena
expect_bad "$dir/none.arena: cannot read" "$dir/none.arena"
expect_bad "--columns" host_sim/arenas/training.arena --columns 0

# circle 200 200 50: 16 vertices from angle 0, closed, on the circle.
"$PYTHON" - <<'PY' || fail "plot_trajectory.circle_points differs from the loader's circle"
import math, sys
sys.path.insert(0, "analysis")
import plot_trajectory as pt
p = pt.circle_points(["200", "200", "50"])
assert len(p) == 17 and p[0] == p[16] == (250.0, 200.0), p[:2]
assert abs(p[4][0] - 200) < 1e-9 and abs(p[4][1] - 250) < 1e-9, p[4]
assert all(abs(math.hypot(x - 200, y - 200) - 50) < 1e-9 for x, y in p)
assert len(pt.circle_points(["0", "0", "30", "8"])) == 9
PY
echo "test_arenas: ok"
