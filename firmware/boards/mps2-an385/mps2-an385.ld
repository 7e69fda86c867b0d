/* ARM MPS2 with the AN385 FPGA image as QEMU 7.2 models it (hw/arm/mps2.c):
 * ZBT SSRAM1 at 0x00000000 (4 MB, holds code and the vector table; QEMU loads
 * the ELF there) and ZBT SSRAM2&3 at 0x20000000 (4 MB, data). */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
__stack_size = 16K;
INCLUDE sections.ld
