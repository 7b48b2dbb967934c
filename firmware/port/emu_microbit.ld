/* emu_microbit.ld - QEMU -M microbit (nRF51822, Cortex-M0): 256 KB flash,
 * 16 KB RAM.  The replay image runs here exactly as on the robot MCU. */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 256K
    RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 16K
}
__stack_size = 2048;
ENTRY(Reset_Handler)
SECTIONS
{
    .vectors : { KEEP(*(.vectors)) } > FLASH
    INCLUDE gnp_sections.ld
}
