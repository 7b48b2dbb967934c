/* Deliberately breaks every rule tests/check_nomalloc.sh enforces, so that
 * tests/test_check_nomalloc.sh can prove the check bites. */
#include <stdio.h>
#include <stdlib.h>

float forbidden_scale;
int forbidden_counter;

void *forbidden_alloc(unsigned n);
void *forbidden_alloc(unsigned n)
{
    forbidden_counter++;
    puts("allocating");
    return malloc(n * (unsigned)forbidden_scale);
}
