#!/bin/sh
# check_nomalloc.sh [--image] NM OBJECT...  - fail if the given firmware
# objects or libraries reference heap, stdio or floating-point routines
# (undefined symbols: the calls the compiler emitted, soft-float helpers
# included, which x86 never needs but every Cortex-M and RV32IMC image
# would link from libgcc without a word), or define any writable
# file-scope data (.data/.bss/common: nm types D d B b C).
#
# --image: the objects of a firmware image (board code, the images' mains,
# the trace replay): the same calls are forbidden, but the mutable state
# check is left out, since board code and a main own their state (the
# control struct, the emulated board); the core's objects are checked
# without --image.  Used by `make check-nomalloc` on the core and on every
# object of every image; tests/test_check_nomalloc.sh proves it bites.
what="the core"
state=1
if [ "${1:-}" = --image ]; then
    what="a firmware image"
    state=0
    shift
fi
nm=$1
shift
heap='malloc|calloc|realloc|free|sbrk|_sbrk|_sbrk_r|_malloc_r|_calloc_r|_realloc_r|_free_r|memalign|aligned_alloc|posix_memalign'
stdio='[a-z]*printf|_[a-z]*printf_r|[a-z]*scanf|_[a-z]*scanf_r|puts|putchar|putc|fputc|fputs|getchar|getc|fgetc|gets|fgets|fopen|fclose|fflush|fwrite|fread|fseek|stdin|stdout|stderr|_impure_ptr|__sinit'
# ARM EABI (__aeabi_fadd, __aeabi_dmul, __aeabi_i2f, __aeabi_cfcmple, ...),
# GCC's generic names (RV32: __addsf3, __muldf3, __floatsidf, __fixdfsi,
# __extendsfdf2, __truncdfsf2, __ltdf2, __unordsf2, ...), half precision.
softfloat='__aeabi_[fd][a-z0-9]*|__aeabi_c[fd][a-z0-9]*|__aeabi_u?[il]2[fd]|__aeabi_h2f[a-z]*|__[a-z]*[sdtx]f[0-9]|__float[a-z]*|__fix[a-z]*|__extend[a-z]*|__trunc[a-z]*|__gnu_[fh]2[fh][a-z_]*'
status=0
bad=$("$nm" -u "$@" 2>/dev/null | awk 'NF {print $NF}' | grep -E -x "$heap|$stdio|$softfloat" | sort -u)
if [ -n "$bad" ]; then
    # Name the objects that call them.
    who=$(for f in "$@"; do
        "$nm" -u "$f" 2>/dev/null | awk 'NF {print $NF}' | grep -E -q -x "$heap|$stdio|$softfloat" && echo "$f"
    done)
    echo "check-nomalloc: $what references forbidden routines:" $bad "(in:" $who")" >&2
    status=1
fi
if [ $state = 1 ]; then
    data=$("$nm" "$@" 2>/dev/null | awk 'NF == 3 && $2 ~ /^[DdBbC]$/ {print $3}' | sort -u)
    if [ -n "$data" ]; then
        echo "check-nomalloc: $what has mutable file-scope state:" $data >&2
        status=1
    fi
fi
exit $status
