// UART0 (PA0/PA1, the EK-LM3S6965's USB virtual COM port; QEMU's serial0):
// 115200 8N1, transmit only, polled.
#pragma once

void uart_init();
void uart_puts(const char* s);
