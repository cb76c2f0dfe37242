/* SPDX-License-Identifier: BSD-3-Clause
 * Polling driver of the CMSDK APB UART0 (uart.h; Arm CMSDK technical
 * reference manual, "APB UART"). */
#include "uart.h"

#define BOARD_UART0_BASE 0x40004000u
#define BOARD_UART_REG(offset) (*(volatile uint32_t*)(BOARD_UART0_BASE + (offset)))
#define BOARD_UART_DATA BOARD_UART_REG(0x00u)
#define BOARD_UART_STATE BOARD_UART_REG(0x04u)
#define BOARD_UART_CTRL BOARD_UART_REG(0x08u)
#define BOARD_UART_BAUDDIV BOARD_UART_REG(0x10u)
#define BOARD_UART_STATE_TX_FULL 1u
#define BOARD_UART_STATE_RX_FULL 2u
#define BOARD_UART_CTRL_TX_ENABLE 1u
#define BOARD_UART_CTRL_RX_ENABLE 2u

void board_uart_init(void) {
  BOARD_UART_BAUDDIV = 16u; /* the smallest divider the CMSDK UART accepts */
  BOARD_UART_CTRL = BOARD_UART_CTRL_TX_ENABLE | BOARD_UART_CTRL_RX_ENABLE;
}

uint8_t board_uart_read_byte(void) {
  while ((BOARD_UART_STATE & BOARD_UART_STATE_RX_FULL) == 0u) {
  }
  return (uint8_t)(BOARD_UART_DATA & 0xFFu);
}

void board_uart_write(const uint8_t* data, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i) {
    while ((BOARD_UART_STATE & BOARD_UART_STATE_TX_FULL) != 0u) {
    }
    BOARD_UART_DATA = data[i];
  }
}
