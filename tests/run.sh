#!/bin/sh
# Run cmocka test binaries and the shell/python checks given as arguments,
# then print one summary line: "N passed, N failed" (N counts test cases).
# A cmocka binary's exit code is its number of failed tests; a binary that
# dies (signal, sanitizer) counts its whole run as failed.
passed=0
failed=0
for bin in "$@"; do
    out=$("$bin" 2>&1)
    rc=$?
    run=$(printf '%s\n' "$out" | sed -n 's/^\[==========\] \([0-9][0-9]*\) test(s) run\./\1/p' | tail -n 1)
    if [ -z "$run" ]; then
        # Not a cmocka binary (or it died before its summary): one case.
        run=1
        [ "$rc" -eq 0 ] && fails=0 || fails=1
    elif [ "$rc" -gt "$run" ]; then
        fails=$run
    else
        fails=$rc
    fi
    passed=$((passed + run - fails))
    failed=$((failed + fails))
    if [ "$fails" -ne 0 ]; then
        printf '%s\n' "$out"
        echo "FAILED: $bin ($fails of $run)"
    else
        echo "ok: $bin ($run)"
    fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
