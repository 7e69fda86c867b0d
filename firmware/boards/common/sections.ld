/* Sections shared by the boards' linker scripts (which define MEMORY FLASH and
 * RAM and __stack_size, then INCLUDE this file). */
ENTRY(Reset_Handler)

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        /* A board's device interrupt vectors (IRQ 0, 1, ...), if it has any:
         * they must follow the 16 system vectors (lm3s6965evb.ld asserts it). */
        KEEP(*(.vectors.device))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
        __init_array_start = .;
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array))
        __init_array_end = .;
    } > FLASH

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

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

    /* The stack: a fixed block after .bss; "region RAM overflowed" if it does not fit. */
    .stack (NOLOAD) : ALIGN(8)
    {
        __stack_bottom = .;
        . += __stack_size;
        __stack_top = .;
    } > RAM
}

/* No heap. */
ASSERT(!DEFINED(malloc) && !DEFINED(_malloc_r) && !DEFINED(free) && !DEFINED(_free_r) && !DEFINED(_sbrk),
       "qraster firmware: the heap (malloc/free/_sbrk) was linked in; the firmware allocates nothing at run time")
