#!/bin/sh
# check_nomalloc.sh NM LIB...  - fail if the given firmware objects or
# libraries reference heap, stdio or floating-point routines, or define any
# writable file-scope data (.data/.bss/common: nm types D d B b C).
# Used by `make check-nomalloc`; tests/test_check_nomalloc.sh proves it bites.
nm=$1
shift
forbidden='malloc|calloc|realloc|free|printf|fprintf|sprintf|snprintf|vprintf|puts|putchar|fopen|fwrite|fputs|fread|stdout|stderr'
softfloat='__aeabi_[fd][a-z0-9]*|__aeabi_u?[il]2[fd]|__[a-z]*[sdt]f[0-9]|__float[a-z]*|__fix[a-z]*|__extend[a-z]*|__trunc[a-z]*'
status=0
bad=$("$nm" -u "$@" 2>/dev/null | awk 'NF {print $NF}' | grep -E -x "$forbidden|$softfloat" | sort -u)
if [ -n "$bad" ]; then
    echo "check-nomalloc: the core references forbidden routines:" $bad >&2
    status=1
fi
data=$("$nm" "$@" 2>/dev/null | awk 'NF == 3 && $2 ~ /^[DdBbC]$/ {print $3}' | sort -u)
if [ -n "$data" ]; then
    echo "check-nomalloc: the core has mutable file-scope state:" $data >&2
    status=1
fi
exit $status
