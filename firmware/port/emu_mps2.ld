/* emu_mps2.ld - QEMU -M mps2-an385 (Cortex-M3): 4 MB SSRAM at 0x0 used as
 * flash, 4 MB at 0x20000000 as RAM (only the first 16 KB are used, to keep
 * the same budget as the microbit image). */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
    RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 16K
}
__stack_size = 2048;
ENTRY(Reset_Handler)
SECTIONS
{
    .vectors : { KEEP(*(.vectors)) } > FLASH
    INCLUDE gnp_sections.ld
}
