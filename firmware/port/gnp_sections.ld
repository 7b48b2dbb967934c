/*
 * gnp_sections.ld - output sections shared by every image, INCLUDEd by the
 * target scripts (robot_kl02.ld, emu_microbit.ld, emu_mps2.ld) after they
 * define the FLASH and RAM regions, __stack_size and the vector table.
 *
 * RAM layout: .data, .bss, then the stack reserve at the top; the link
 * fails if they do not fit.  No heap: nothing in the firmware allocates.
 */
.text : ALIGN(4)
{
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
} > FLASH

/* Exception-unwinding tables: nothing unwinds, but libgcc's division
 * routines may carry an entry. */
.ARM.exidx : { *(.ARM.exidx .ARM.exidx.*) } > FLASH

.data : ALIGN(4)
{
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
} > RAM AT > FLASH
__data_load = LOADADDR(.data);

.bss (NOLOAD) : ALIGN(4)
{
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
} > RAM

.stack (NOLOAD) : ALIGN(8)
{
    . = . + __stack_size;
} > RAM
__stack_top = ORIGIN(RAM) + LENGTH(RAM);
ASSERT(ADDR(.stack) + SIZEOF(.stack) <= __stack_top, "RAM overflow: .data + .bss + stack reserve do not fit")

/DISCARD/ : { *(.comment) *(.ARM.attributes.discard) }
