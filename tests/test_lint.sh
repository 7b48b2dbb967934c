#!/bin/sh
# test_lint.sh - make lint's findings as test cases (docs/lint.md).
#
# make test builds the lint reports ($B/lint, the same rules as make lint);
# this script counts them, one case per tool and tree, checks that the
# deviations of docs/misra-deviations.md are exactly those the tools are
# given, and that a violation planted in a copy of the tree is reported
# through those same deviations and flags.  It prints cmocka's summary
# line, so tests/run.sh counts each case; its exit status is the number of
# failed cases.
set -u
B=${B:-build}
LINT=$B/lint
DOC=docs/misra-deviations.md
SUPP=firmware/misra-suppressions.txt
run=0
failed=0
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gnp_test_lint.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT

# case NAME COMMAND...: one test case; COMMAND's output is shown on failure.
case_() {
    name=$1
    shift
    run=$((run + 1))
    if out=$("$@" 2>&1); then
        echo "[       OK ] $name"
    else
        failed=$((failed + 1))
        printf '%s\n' "$out"
        echo "[  FAILED  ] $name"
    fi
}

# No finding in one part of the reports.
clean() {
    list=$(tests/lint_summary.sh "$LINT" "$1")
    [ -z "$list" ] && return 0
    printf '%s\n' "$list"
    echo "$(printf '%s\n' "$list" | grep -c '^') findings: fix them, or see docs/lint.md"
    return 1
}

# The deviations of the doc's tables, "rule file" pairs one a line: those
# above its "## clang-tidy" section (misra), or in it (tidy).
doc_rows() {
    awk -v want="$1" '/^## clang-tidy/ { part = "tidy" } /^## / && !/^## clang-tidy/ { part = "misra" }
        part == want' "$DOC" | sed -n 's/^| `\([^`]*\)` | `\([^`]*\)` |.*/\1 \2/p' | sort
}

# same_list DOC_LIST CODE_LIST WHERE: the doc's deviations ($tmp/DOC_LIST)
# and those the tools are given ($tmp/CODE_LIST, from WHERE) are the same.
same_list() {
    [ -s "$tmp/$1" ] || { echo "$DOC: no deviation rows found"; return 1; }
    if ! cmp -s "$tmp/$1" "$tmp/$2"; then
        echo "$DOC and $3 differ (< only in the doc, > only in $3):"
        diff "$tmp/$1" "$tmp/$2" | grep '^[<>]'
        return 1
    fi
    echo "$(grep -c . "$tmp/$1") deviations, the same in both"
}

misra_match() {
    doc_rows misra > "$tmp/doc-misra"
    grep -v '^#' "$SUPP" | grep . | sed 's/:/ /' | sort > "$tmp/supp"
    same_list doc-misra supp "$SUPP"
}

# The clang-tidy deviations: the checks firmware/.clang-tidy excludes (for
# all of firmware/) and each NOLINT comment in firmware/ (check, file).
tidy_match() {
    doc_rows tidy > "$tmp/doc-tidy"
    { sed -n 's/^ *-\([a-z][a-z0-9.-]*\),\{0,1\}$/\1 firmware\//p' firmware/.clang-tidy
      grep -rno 'NOLINT[A-Z]*([^)]*)' firmware --include='*.[ch]' |
          sed 's/^\([^:]*\):[0-9]*:NOLINT[A-Z]*(\(.*\))$/\2 \1/' | sort -u; } | sort > "$tmp/tidy"
    same_list doc-tidy tidy "firmware/.clang-tidy + NOLINT"
}

# Every clang-analyzer check runs on host_sim, and on firmware/.
analyzer_on() {
    for tree in host_sim firmware; do
        "$CLANG_TIDY" --config-file=$tree/.clang-tidy --list-checks 2>/dev/null > "$tmp/checks" || {
            echo "$CLANG_TIDY --list-checks failed for $tree"; return 1; }
        for c in clang-analyzer-core.NullDereference clang-analyzer-core.uninitialized.Assign \
                 clang-analyzer-core.DivideZero clang-analyzer-unix.Malloc bugprone-narrowing-conversions \
                 cert-err34-c; do
            grep -q "^ *$c\$" "$tmp/checks" || { echo "$tree/.clang-tidy: $c does not run"; return 1; }
        done
    done
}

# A copy of the firmware tree with a function added to one file: cppcheck with
# make lint's flags and deviations must report exactly the planted rule.
plant_misra() {
    rm -rf "$tmp/fw" && mkdir -p "$tmp/fw" && cp -R firmware "$tmp/fw/" || return 1
    # Rule 15.1: a goto, in a file whose 15.5 and 10.4 are deviations.
    printf '\nint gnp_lint_planted(int x);\nint gnp_lint_planted(int x)\n{\n    int y = x;\n    if (x > 0) {\n        goto out;\n    }\n    y = 1;\nout:\n    return y;\n}\n' \
        >> "$tmp/fw/firmware/src/gnp_rng.c"
    (cd "$tmp/fw" && eval "$CPPCHECK $CPPCHECK_FLAGS firmware/src/gnp_rng.c") > "$tmp/out" 2>&1
    found=$(grep -c 'gnp_rng.c:[0-9]*:[0-9]*:[a-z]*:misra-c2012-15.1:' "$tmp/out")
    others=$(grep -v 'misra-c2012-15.1:\|unmatchedSuppression' "$tmp/out" | grep -c ':[a-z]*:[a-zA-Z0-9.-]*:')
    [ "$found" -ge 1 ] && [ "$others" -eq 0 ] && { echo "planted goto reported (rule 15.1)"; return 0; }
    cat "$tmp/out"
    echo "expected the planted 15.1 and nothing else: $found of 15.1, $others others"
    return 1
}

# A null dereference planted in a host_sim file and one in a firmware file:
# clang-tidy with make lint's flags reports the analyzer's finding.
plant_tidy() {
    mkdir -p "$tmp/host_sim/io" "$tmp/firmware/src"
    printf '#include <stddef.h>\nint io_planted(int *p);\nint io_planted(int *p)\n{\n    if (p == NULL) {\n        return *p;\n    }\n    return 0;\n}\n' \
        > "$tmp/host_sim/io/io_planted.c"
    cp "$tmp/host_sim/io/io_planted.c" "$tmp/firmware/src/gnp_planted.c"
    eval "$CLANG_TIDY $tmp/host_sim/io/io_planted.c $TIDY_HOST_FLAGS" > "$tmp/host.out" 2>&1
    eval "$CLANG_TIDY $tmp/firmware/src/gnp_planted.c $TIDY_FW_FLAGS" > "$tmp/fw.out" 2>&1
    ok=0
    for t in host fw; do
        grep -q 'warning: .*\[clang-analyzer-core.NullDereference\]' "$tmp/$t.out" || {
            cat "$tmp/$t.out"; echo "$t: the planted null dereference was not reported"; ok=1; }
    done
    return $ok
}

if [ ! -f "$LINT/flags.sh" ]; then
    echo "test_lint.sh: no $LINT/flags.sh: make test (or make lint) builds the lint reports first" >&2
    echo "[==========] 1 test(s) run."
    exit 1
fi
. "$LINT/flags.sh"
case_ "cppcheck (MISRA C:2012) on firmware/: no finding beyond the deviations" clean cppcheck-firmware
case_ "clang-tidy (bugprone, cert, clang-analyzer) on firmware/: no finding" clean tidy-firmware
case_ "clang-tidy (bugprone, cert, clang-analyzer) on host_sim/: no finding" clean tidy-host
case_ "the analyzer's core checks run on host_sim/ and firmware/" analyzer_on
case_ "MISRA deviations: docs/misra-deviations.md = firmware/misra-suppressions.txt" misra_match
case_ "clang-tidy deviations: docs/misra-deviations.md = firmware/.clang-tidy + NOLINT" tidy_match
case_ "a MISRA violation planted in the core is reported through the deviations" plant_misra
case_ "a null dereference planted in host_sim/ and firmware/ is reported" plant_tidy
echo "[==========] $run test(s) run."
echo "[  PASSED  ] $((run - failed)) test(s)."
exit $failed
