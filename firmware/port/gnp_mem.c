/*
 * gnp_mem.c - the four functions GCC may call even in freestanding code
 * (struct copies and initialisers become memcpy / memset; GCC manual,
 * "C Language Standards"), since nothing else is linked but libgcc.
 * Byte loops: the copies in the firmware are small (a gnp_learning_t, a
 * stack buffer) and size matters more than speed here.  Built with
 * -fno-tree-loop-distribute-patterns so that GCC does not turn the loops
 * back into calls to themselves.
 */
#include <stddef.h>

void *memcpy(void *dst, const void *src, size_t n);
void *memmove(void *dst, const void *src, size_t n);
void *memset(void *dst, int c, size_t n);
int memcmp(const void *a, const void *b, size_t n);

void *memcpy(void *dst, const void *src, size_t n)
{
    unsigned char *d = dst;
    const unsigned char *s = src;
    while (n-- > 0u) {
        *d++ = *s++;
    }
    return dst;
}

void *memmove(void *dst, const void *src, size_t n)
{
    unsigned char *d = dst;
    const unsigned char *s = src;
    if (d < s) {
        return memcpy(dst, src, n);
    }
    while (n-- > 0u) {
        d[n] = s[n];
    }
    return dst;
}

void *memset(void *dst, int c, size_t n)
{
    unsigned char *d = dst;
    while (n-- > 0u) {
        *d++ = (unsigned char)c;
    }
    return dst;
}

int memcmp(const void *a, const void *b, size_t n)
{
    const unsigned char *p = a;
    const unsigned char *q = b;
    for (; n > 0u; n--, p++, q++) {
        if (*p != *q) {
            return (*p < *q) ? -1 : 1;
        }
    }
    return 0;
}
