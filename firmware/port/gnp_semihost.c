/* gnp_semihost.c - raw semihosting calls (see gnp_semihost.h). */
#include "gnp_semihost.h"

#include "gnp_semihost_ops.h"

/* The host reads and writes the block behind the argument register, hence
 * the memory clobber.  Pointers go into the 32-bit words of a block through
 * uintptr_t: they are 16 bits on AVR. */
#if defined(__riscv)
/* RISC-V semihosting: a0 = operation, a1 = block, and the ebreak between
 * the two marker instructions QEMU looks for; all three uncompressed, and
 * aligned so that they cannot straddle a page. */
static uint32_t semihost(uint32_t op, const void *arg)
{
    register uint32_t a0 __asm__("a0") = op;
    register const void *a1 __asm__("a1") = arg;
    __asm__ volatile(".option push\n"
                     ".option norvc\n"
                     ".balign 16\n"
                     "slli zero, zero, 0x1f\n"
                     "ebreak\n"
                     "srai zero, zero, 7\n"
                     ".option pop\n"
                     : "+r"(a0)
                     : "r"(a1)
                     : "memory");
    return a0;
}
#elif defined(__AVR__)
/* AVR under simavr, which has no semihosting: firmware/tools/simavr_semihost.c
 * serves the same operations (and argument blocks) through three of the
 * ATmega's general-purpose I/O registers (gnp_semihost_ops.h); the runner
 * performs the call before the next instruction. */
#define AVR_REG(addr) (*(volatile uint8_t *)(uintptr_t)(addr))

static uint32_t semihost(uint32_t op, const void *arg)
{
    volatile uint32_t call[2];
    uintptr_t at = (uintptr_t)call;
    call[0] = op;
    call[1] = (uint32_t)(uintptr_t)arg;
    AVR_REG(GNP_AVR_TRAP_GPIOR1) = (uint8_t)(at & 0xFFu);
    AVR_REG(GNP_AVR_TRAP_GPIOR2) = (uint8_t)(at >> 8);
    __asm__ volatile("" ::: "memory");
    AVR_REG(GNP_AVR_TRAP_GPIOR0) = 1u;
    __asm__ volatile("" ::: "memory");
    return call[0];
}
#else
static uint32_t semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
#endif

static uint32_t length(const char *s)
{
    uint32_t n = 0;
    while (s[n] != '\0') {
        n++;
    }
    return n;
}

int32_t gnp_sh_open(const char *path, uint32_t mode)
{
    uint32_t block[3];
    block[0] = (uint32_t)(uintptr_t)path;
    block[1] = mode;
    block[2] = length(path);
    return (int32_t)semihost(GNP_SYS_OPEN, block);
}

int gnp_sh_close(int32_t fd)
{
    uint32_t block[1];
    block[0] = (uint32_t)fd;
    return (semihost(GNP_SYS_CLOSE, block) == 0u) ? 0 : -1;
}

/* GNP_SYS_READ / GNP_SYS_WRITE return the count not transferred.  A pipe (the
 * closed loop, docs/firmware.md) may transfer part of a request: go on until
 * all n bytes moved; a call that moves nothing is the end of the file or an
 * error. */
static int transfer(uint32_t op, int32_t fd, uintptr_t buf, uint32_t n)
{
    while (n != 0u) {
        uint32_t block[3];
        uint32_t left;
        block[0] = (uint32_t)fd;
        block[1] = (uint32_t)buf;
        block[2] = n;
        left = semihost(op, block);
        if (left >= n) {
            return -1;
        }
        buf += (uintptr_t)(n - left);
        n = left;
    }
    return 0;
}

int gnp_sh_read(int32_t fd, uint8_t *buf, uint32_t n)
{
    return transfer(GNP_SYS_READ, fd, (uintptr_t)buf, n);
}

int gnp_sh_write(int32_t fd, const uint8_t *buf, uint32_t n)
{
    return transfer(GNP_SYS_WRITE, fd, (uintptr_t)buf, n);
}

int32_t gnp_sh_flen(int32_t fd)
{
    uint32_t block[1];
    block[0] = (uint32_t)fd;
    return (int32_t)semihost(GNP_SYS_FLEN, block);
}

int gnp_sh_cmdline(char *buf, uint32_t size)
{
    uint32_t block[2];
    block[0] = (uint32_t)(uintptr_t)buf;
    block[1] = size;
    return (semihost(GNP_SYS_GET_CMDLINE, block) == 0u) ? 0 : -1;
}

void gnp_sh_puts(const char *s)
{
    (void)semihost(GNP_SYS_WRITE0, s);
}

uint32_t gnp_sh_elapsed(void)
{
    uint32_t block[2] = {0u, 0u}; /* the host writes the count here */
    (void)semihost(GNP_SYS_ELAPSED, block);
    return block[0];
}

void gnp_sh_exit(uint32_t code)
{
    uint32_t block[2];
    block[0] = GNP_ADP_STOPPED_APPLICATION_EXIT;
    block[1] = code;
    (void)semihost(GNP_SYS_EXIT_EXTENDED, block);
    for (;;) {
        /* not reached under QEMU; on a board without a debugger, stay here */
    }
}

unsigned gnp_sh_split_words(char *line, char *words[], unsigned max)
{
    unsigned n = 0;
    char *p = line;
    while ((*p != '\0') && (n < max)) {
        while (*p == ' ') {
            *p++ = '\0';
        }
        if (*p == '\0') {
            break;
        }
        words[n++] = p;
        while ((*p != ' ') && (*p != '\0')) {
            p++;
        }
    }
    return n;
}
