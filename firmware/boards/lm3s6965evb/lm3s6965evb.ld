/* Stellaris LM3S6965: 256 KB flash at 0x00000000, 64 KB SRAM at 0x20000000. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
__stack_size = 6K;
INCLUDE sections.ld
/* The device vectors (pl022_transport.cpp: IRQ 0..7, SSI0's handler) right after the 16 system vectors. */
ASSERT(qr_device_vectors == qr_vectors + 64, "lm3s6965evb: qr_device_vectors must follow the 16 system vectors")
