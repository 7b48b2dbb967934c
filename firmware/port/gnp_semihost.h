/*
 * gnp_semihost.h - ARM semihosting without newlib: the handful of raw
 * operations the emulator images need to read a trace from the host, write a
 * result, print a line and exit with a status QEMU passes on.
 *
 * A call is "bkpt 0xAB" with r0 = operation and r1 = pointer to an argument
 * block (ARM "Semihosting for AArch32 and AArch64", v2); on RV32 the same
 * operations with a0 / a1 and the slli / ebreak / srai sequence of the
 * RISC-V semihosting specification.  QEMU serves it when
 * started with -semihosting-config enable=on,target=native; without that the
 * bkpt locks the core up.  Paths are relative to QEMU's working directory.
 */
#ifndef GNP_SEMIHOST_H
#define GNP_SEMIHOST_H

#include <stdint.h>

/* SYS_OPEN modes (ISO C fopen modes, by index). */
#define GNP_SH_MODE_RB 1u
#define GNP_SH_MODE_WB 5u

/* A handle, or -1 on failure. */
int32_t gnp_sh_open(const char *path, uint32_t mode);
int gnp_sh_close(int32_t fd);
/* 0 when all n bytes were transferred (in as many calls as it takes: a
 * pipe may move part of a request), -1 at the end of the file or on an
 * error. */
int gnp_sh_read(int32_t fd, uint8_t *buf, uint32_t n);
int gnp_sh_write(int32_t fd, const uint8_t *buf, uint32_t n);
/* File length in bytes, or -1. */
int32_t gnp_sh_flen(int32_t fd);
/* The command line QEMU was given (-semihosting-config arg=...), NUL
 * terminated, in buf[0..size-1]; 0 on success, -1 if none or too long. */
int gnp_sh_cmdline(char *buf, uint32_t size);

/* Split a command line in place at spaces into at most max words; returns
 * the word count. */
unsigned gnp_sh_split_words(char *line, char *words[], unsigned max);
/* Write a NUL-terminated string to QEMU's stdout (SYS_WRITE0). */
void gnp_sh_puts(const char *s);
/* SYS_ELAPSED: the low 32 bits of the host's tick count since the start
 * (simavr_semihost: the AVR's cycles; the AVR bench image's clock). */
uint32_t gnp_sh_elapsed(void);
/* SYS_EXIT_EXTENDED: QEMU exits with this status. */
void gnp_sh_exit(uint32_t code) __attribute__((noreturn));

#endif /* GNP_SEMIHOST_H */
