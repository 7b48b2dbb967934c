/*
 * gnp_semihost_ops.h - the semihosting calls the emulator images make
 * (operation numbers of ARM's "Semihosting for AArch32 and AArch64", which
 * QEMU serves), and the trap the AVR makes them with.  One definition for
 * both sides of the AVR's channel: the images' half (gnp_semihost.c) and
 * the runner that serves it under simavr (firmware/tools/simavr_semihost.c).
 */
#ifndef GNP_SEMIHOST_OPS_H
#define GNP_SEMIHOST_OPS_H

#define GNP_SYS_OPEN 0x01u
#define GNP_SYS_CLOSE 0x02u
#define GNP_SYS_WRITE0 0x04u
#define GNP_SYS_WRITE 0x05u
#define GNP_SYS_READ 0x06u
#define GNP_SYS_FLEN 0x0Cu
#define GNP_SYS_GET_CMDLINE 0x15u
#define GNP_SYS_EXIT_EXTENDED 0x20u
#define GNP_SYS_ELAPSED 0x30u
/* SYS_EXIT_EXTENDED's reason for a normal exit with a status. */
#define GNP_ADP_STOPPED_APPLICATION_EXIT 0x20026u

/* The AVR trap: data-space addresses of GPIOR0, GPIOR1 and GPIOR2, the same
 * on the ATmega328P and ATmega1284P (data sheets, register summary).
 * GPIOR1 (low byte) and GPIOR2 take the address of a call block of two
 * 32-bit words {operation, argument}; writing GPIOR0 is the trap, after
 * which the block's first word holds the result. */
#define GNP_AVR_TRAP_GPIOR0 0x3Eu
#define GNP_AVR_TRAP_GPIOR1 0x4Au
#define GNP_AVR_TRAP_GPIOR2 0x4Bu

#endif /* GNP_SEMIHOST_OPS_H */
