#!/bin/sh
# check_targets.sh - make check-targets: every public target works on a
# clean tree.
#
# For each target that `make help` lists (read from HEAD, so a new target is
# checked without touching this file): a fresh `git clone` of HEAD (only
# committed files; no build/ at all), the target run there with make
# -j$CHECK_JOBS, at a small scale where the full one is long, then
# `git status --porcelain` must be empty.  One line per target, then
# "N passed, N failed"; the exit status is non-zero if any failed.  Each
# target's output is in $CHECK_LOGS/<target>.log.
#
# Not run here, and said so: check-targets (this script) and
# check-fresh-machine (root only, 10-15 minutes; it runs this script inside
# its chroot).  make test is run like any other target: it is the one a new
# user runs first, and it costs under a minute.
#
# Settings (the Makefile passes them): CHECK_JOBS (default 2), CHECK_LOGS
# (default build/check-targets), CHECK_TIMEOUT seconds per target (1800).
set -u
JOBS=${CHECK_JOBS:-2}
TIMEOUT=${CHECK_TIMEOUT:-1800}
src=$(git rev-parse --show-toplevel) || { echo "check-targets: not in a git repository" >&2; exit 2; }
LOGS=${CHECK_LOGS:-build/check-targets}
mkdir -p "$LOGS" && LOGS=$(cd "$LOGS" && pwd) || exit 2
head=$(git -C "$src" rev-parse HEAD) || exit 2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gnp_check_targets.XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT
# A make that runs this script passes its own flags and command-line
# variables (B=..., -j) in the environment: each target starts from none.
unset MAKEFLAGS MFLAGS MAKELEVEL

# The make variables a target runs with: a tiny scale for the long ones.
# make train is run as the README gives it: its default run is
# deterministic and must reproduce the committed genomes/trained.{json,h}
# byte for byte (a smaller run would rewrite them and dirty the tree).
args_of() {
    case $1 in
    bench) echo "BENCH_EPISODES=4 BENCH_CG_EPISODES=2" ;;
    bench-train) echo "BENCH_TRAIN_GENERATIONS=2" ;;
    bench-mpi) echo "BENCH_MPI_GENERATIONS=2" ;;
    firmware-bench) echo "FW_BENCH_STEPS=500" ;;
    reproduce) echo "RESULTS=check RUNS=2 GENERATIONS=2 POPULATION=20 REPS=1 IMPL_STEPS=100 TRAIN_TRACE_STEPS=100" ;;
    reproduce-quick) echo "RUNS=2 GENERATIONS=2 POPULATION=20 REPS=1 IMPL_STEPS=100 TRAIN_TRACE_STEPS=100" ;;
    analysis) echo "RESULTS=quick" ;;
    study) echo "STUDY=quick" ;;
    study-report) echo "STUDY=quick" ;;
    fuzz) echo "FUZZ_SECONDS=2" ;;
    # Two entries of the catalogue: one the unit tests kill, one (ARM only) make emu-test.
    mutation) echo "MUTATIONS=agent-wheels-swapped,fixed-neg-half-down-arm" ;;
    # Into a staging directory, never the machine's /usr/local.
    install | uninstall) echo "DESTDIR=$tmp/destdir" ;;
    docs-figures) echo "DOCS_FIGURES_TRAIN=0" ;;
    esac
}
# Targets that work on the files a reproduction or a study left read those
# of the tiny reproduce-quick / the study-quick run above, copied into their
# clone (results/ is not committed).
results_made() { case $1 in reproduce-quick) echo quick ;; study-quick) echo study-quick ;; esac; }
results_read() { case $1 in analysis) echo quick ;; study-report) echo study-quick ;; esac; }
not_run_why() {
    case $1 in
    check-targets) echo "this script itself" ;;
    check-fresh-machine) echo "root only and 10-15 minutes; it runs check-targets in its chroot" ;;
    esac
}

git clone --quiet --no-checkout "$src" "$tmp/ref" && git -C "$tmp/ref" checkout --quiet --detach "$head" ||
    { echo "check-targets: cannot clone $src" >&2; exit 2; }
targets=$(make -s -C "$tmp/ref" help | sed -n 's/^make \([a-z][a-z0-9-]*\) .*/\1/p')
[ -n "$targets" ] || { echo "check-targets: make help lists no targets" >&2; exit 2; }
echo "check-targets: HEAD $(git -C "$src" log -1 --format='%h %s' "$head")"
[ -z "$(git -C "$src" status --porcelain --untracked-files=no)" ] ||
    echo "check-targets: note: uncommitted changes in $src are not checked (only HEAD is)"

passed=0
failed=0
not_run=
for t in $targets; do
    why=$(not_run_why "$t")
    if [ -n "$why" ]; then
        printf '  %-8s %-20s (%s)\n' "not run" "$t" "$why"
        not_run="$not_run $t"
        continue
    fi
    clone=$tmp/$t
    log=$LOGS/$t.log
    git clone --quiet --no-checkout "$tmp/ref" "$clone" && git -C "$clone" checkout --quiet --detach "$head" || {
        echo "check-targets: cannot clone for $t" >&2; exit 2
    }
    : >"$log"
    r=$(results_read "$t")
    if [ -n "$r" ]; then
        mkdir -p "$clone/results"
        cp -r "$tmp/results/$r" "$clone/results/$r" 2>/dev/null ||
            echo "check-targets: no results/$r from an earlier target to read" >"$log"
    fi
    args=$(args_of "$t")
    start=$(date +%s)
    rc=0
    [ ! -e "$clone/build" ] || { echo "check-targets: $clone/build exists before $t" >&2; exit 2; }
    # shellcheck disable=SC2086
    (cd "$clone" && timeout "$TIMEOUT" make -j"$JOBS" "$t" $args) >>"$log" 2>&1 || rc=$?
    secs=$(($(date +%s) - start))
    dirty=$(git -C "$clone" status --porcelain)
    if [ "$rc" -eq 0 ] && [ -z "$dirty" ]; then
        printf '  %-8s %-20s %4d s\n' ok "$t" "$secs"
        passed=$((passed + 1))
    else
        why="exit $rc"
        [ "$rc" -ne 124 ] || why="timed out after $TIMEOUT s"
        [ "$rc" -ne 0 ] || why="git status not empty"
        printf '  %-8s %-20s %4d s  (%s; make %s %s; log %s)\n' FAILED "$t" "$secs" "$why" "$t" "$args" "$log"
        [ -z "$dirty" ] || printf '%s\n' "$dirty" | sed 's/^/      /'
        [ "$rc" -eq 0 ] || tail -n 15 "$log" | sed 's/^/      | /'
        failed=$((failed + 1))
    fi
    r=$(results_made "$t")
    if [ -n "$r" ] && [ -d "$clone/results/$r" ]; then
        mkdir -p "$tmp/results" && cp -r "$clone/results/$r" "$tmp/results/$r"
    fi
    rm -rf "$clone"
done
[ -z "$not_run" ] || echo "check-targets: not run here:$not_run"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
