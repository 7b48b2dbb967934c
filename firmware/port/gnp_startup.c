/*
 * gnp_startup.c - the minimal start-up every image shares: a reset handler
 * that copies .data, zeroes .bss and calls main(), and the entry to it.
 * No C library: nothing runs before main() but this.
 *
 *   Cortex-M0/M0+/M3/M4: the vector table (initial stack pointer, reset
 *     vector, every other exception to Fault_Handler);
 *   RV32 (QEMU virt, machine mode): _start sets the stack pointer and the
 *     trap vector (mtvec = Fault_Handler, direct mode), then jumps to
 *     Reset_Handler.
 *
 * The linker script (gnp_sections.ld, included by each target's script)
 * provides the symbols below and places .vectors / .text.start at the
 * start of flash.  Interrupts are not used by the control loop (the tick is
 * polled, see gnp_port.h), so every exception or trap but reset goes to
 * gnp_fault_handler(), which each image defines: the robot stops its
 * wheels, the emulator exits with GNP_EXIT_FAULT so that a crash fails a
 * test instead of hanging it.
 */
#include <stdint.h>

#include "gnp_port.h"

/* The linker script's symbols: their names are the toolchain's convention
 * (gnp_sections.ld), reserved to the implementation on purpose. */
/* NOLINTBEGIN(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) */
extern uint32_t __data_load[];
extern uint32_t __data_start[];
extern uint32_t __data_end[];
extern uint32_t __bss_start[];
extern uint32_t __bss_end[];
extern uint32_t __stack_top[];
/* NOLINTEND(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) */

int main(void);
void Reset_Handler(void);
void Fault_Handler(void);

void Reset_Handler(void)
{
    uint32_t *src = __data_load;
    uint32_t *dst;
    for (dst = __data_start; dst < __data_end; dst++) {
        *dst = *src++;
    }
    for (dst = __bss_start; dst < __bss_end; dst++) {
        *dst = 0u;
    }
    (void)main();
    gnp_fault_handler();
}

#if defined(__riscv)
/* mtvec's direct mode needs a 4-byte aligned handler. */
__attribute__((aligned(4)))
#endif
void Fault_Handler(void)
{
    gnp_fault_handler();
}

#if defined(__riscv)
void _start(void);

__attribute__((naked, section(".text.start"))) void _start(void)
{
    /* -march=rv32imc keeps libgcc's rv32im multilib; the CSR instruction
     * (Zicsr) is allowed here only. */
    __asm__ volatile("la sp, __stack_top\n"
                     "la t0, Fault_Handler\n"
                     ".option push\n"
                     ".option arch, +zicsr\n"
                     "csrw mtvec, t0\n"
                     ".option pop\n"
                     "j Reset_Handler\n");
}
#else

/* 16 system exceptions + GNP_VECTOR_IRQS device interrupts (the robot's MCU
 * has 32); entry 0 is the initial stack pointer.  None is enabled, so every
 * entry but reset leads to the fault handler. */
#ifndef GNP_VECTOR_IRQS
#define GNP_VECTOR_IRQS 32
#endif
#define FAULT {.handler = Fault_Handler}
#define FAULT4 FAULT, FAULT, FAULT, FAULT
#define FAULT16 FAULT4, FAULT4, FAULT4, FAULT4

typedef union {
    void (*handler)(void);
    uint32_t *stack;
} gnp_vector_t;

__attribute__((section(".vectors"), used)) const gnp_vector_t gnp_vectors[16 + GNP_VECTOR_IRQS] = {
    {.stack = __stack_top}, {.handler = Reset_Handler}, FAULT4, FAULT4, FAULT4, FAULT, FAULT,
#if GNP_VECTOR_IRQS == 32
    FAULT16, FAULT16,
#elif GNP_VECTOR_IRQS != 0
#error "GNP_VECTOR_IRQS: 0 or 32"
#endif
};
#endif
