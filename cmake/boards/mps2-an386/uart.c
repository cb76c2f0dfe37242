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
#define BOARD_UART_CTRL_RX_IRQ_ENABLE 8u
#define BOARD_UART_INTCLEAR BOARD_UART_REG(0x0Cu)
#define BOARD_UART_INT_RX 2u
/* NVIC (ARMv7-M ARM B3.4): UART0's receive interrupt is IRQ 0 on mps2-an386. */
#define BOARD_NVIC_ISER0 (*(volatile uint32_t*)0xE000E100u)
#define BOARD_NVIC_ICPR0 (*(volatile uint32_t*)0xE000E280u)
#define BOARD_UART0_RX_IRQ_BIT 1u

void board_uart_init(void) {
  BOARD_UART_BAUDDIV = 16u; /* the smallest divider the CMSDK UART accepts */
  /* The receive interrupt only wakes the core from WFI: PRIMASK keeps it
   * from being taken (no handler), so waiting for a byte sleeps instead of
   * spinning, which leaves the host's simulator the processor time. */
  __asm volatile("cpsid i" ::: "memory");
  BOARD_UART_CTRL = BOARD_UART_CTRL_TX_ENABLE | BOARD_UART_CTRL_RX_ENABLE | BOARD_UART_CTRL_RX_IRQ_ENABLE;
  BOARD_NVIC_ISER0 = BOARD_UART0_RX_IRQ_BIT;
}

uint8_t board_uart_read_byte(void) {
  uint8_t b;
  while ((BOARD_UART_STATE & BOARD_UART_STATE_RX_FULL) == 0u) {
    __asm volatile("wfi" ::: "memory");
  }
  b = (uint8_t)(BOARD_UART_DATA & 0xFFu);
  BOARD_UART_INTCLEAR = BOARD_UART_INT_RX;
  BOARD_NVIC_ICPR0 = BOARD_UART0_RX_IRQ_BIT;
  return b;
}

void board_uart_write(const uint8_t* data, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i) {
    while ((BOARD_UART_STATE & BOARD_UART_STATE_TX_FULL) != 0u) {
    }
    BOARD_UART_DATA = data[i];
  }
}
