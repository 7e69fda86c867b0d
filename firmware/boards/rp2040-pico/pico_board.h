// The Pico's clocks and UART0 for the device tests (core1_test.cpp): the
// same set-up as main.cpp's clock_init / uart_init (125 MHz clk_sys from the
// 12 MHz crystal through PLL_SYS; UART0 on GP0 at 115200 8N1).
#pragma once

namespace pico {

void clock_init();
void uart_init();
void uart_puts(const char* s);
void uart_flush();  // waits until the last byte has left UART0

}  // namespace pico
