/* Stellaris LM3S6965: 256 KB flash at 0x00000000, 64 KB SRAM at 0x20000000. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
__stack_size = 6K;
INCLUDE sections.ld
