/* SPDX-License-Identifier: BSD-3-Clause
 * UART0 of the mps2-an386 board: an Arm CMSDK APB UART at 0x40004000, the
 * first -serial of QEMU. Polling, no interrupts, no buffer: the
 * processor-in-the-loop firmware blocks on every byte by design (the host
 * owns time). A board port replaces this file and uart.c. */
#ifndef FINGERSMC_BOARD_MPS2_AN386_UART_H
#define FINGERSMC_BOARD_MPS2_AN386_UART_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Enables transmitter and receiver. QEMU ignores the rate but transmits
 * only with a baud divider of at least 16; a real part sets its rate here. */
void board_uart_init(void);

/** Waits for one received byte and returns it. */
uint8_t board_uart_read_byte(void);

/** Sends `n` bytes, waiting for room before each. */
void board_uart_write(const uint8_t* data, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* FINGERSMC_BOARD_MPS2_AN386_UART_H */
