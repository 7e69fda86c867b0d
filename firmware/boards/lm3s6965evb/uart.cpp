#include "uart.h"

#include "lm3s6965.h"

using namespace lm3s;

void uart_init() {
    reg(kRcgc1) |= kRcgc1Uart0;
    reg(kRcgc2) |= kRcgc2GpioA;
    (void)read(kRcgc2);
    reg(kGpioA + kGpioAfsel) |= 3u;  // PA0 U0Rx, PA1 U0Tx
    reg(kGpioA + kGpioDen) |= 3u;
    reg(kUart0 + kUartCtl) = 0;
    // 8 MHz / (16 * 115200) = 4.34: IBRD 4, FBRD round(0.34 * 64) = 22.
    reg(kUart0 + kUartIbrd) = 4;
    reg(kUart0 + kUartFbrd) = 22;
    reg(kUart0 + kUartLcrh) = (3u << 5) | (1u << 4);  // 8 bits, FIFOs on
    reg(kUart0 + kUartCtl) = (1u << 0) | (1u << 8);   // UARTEN, TXE
}

void uart_puts(const char* s) {
    for (; *s; ++s) {
        if (*s == '\n') {
            while (reg(kUart0 + kUartFr) & kUartFrTxff) {
            }
            reg(kUart0 + kUartDr) = '\r';
        }
        while (reg(kUart0 + kUartFr) & kUartFrTxff) {
        }
        reg(kUart0 + kUartDr) = static_cast<uint8_t>(*s);
    }
    while (reg(kUart0 + kUartFr) & kUartFrBusy) {
    }
}
