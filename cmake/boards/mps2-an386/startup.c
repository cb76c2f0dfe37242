/* SPDX-License-Identifier: BSD-3-Clause
 * Start-up code of the mps2-an386 images: the vector table, the reset
 * handler (FPU enable, .data copy, .bss clear, static constructors, main)
 * and default exception handlers. No heap is set up, by design. */
#include <stdint.h>

#include "board.h"

int main(void);

/* Symbols of mps2_an386.ld. */
extern uint32_t __stack_top;
extern uint32_t __data_start, __data_end, __data_load;
extern uint32_t __bss_start, __bss_end;
typedef void (*board_init_function)(void);
extern board_init_function __init_array_start[], __init_array_end[];

void Reset_Handler(void) __attribute__((noreturn));
void Default_Handler(void);
void HardFault_Handler(void);
void NMI_Handler(void) __attribute__((weak, alias("Default_Handler")));
void MemManage_Handler(void) __attribute__((weak, alias("HardFault_Handler")));
void BusFault_Handler(void) __attribute__((weak, alias("HardFault_Handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("HardFault_Handler")));
void SVC_Handler(void) __attribute__((weak, alias("Default_Handler")));
void DebugMon_Handler(void) __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

/* The ARMv7-M vector table: initial stack pointer, then the system
 * exceptions (the device interrupts of the board are not used). */
__attribute__((section(".isr_vector"), used)) static const void* const board_vectors[16] = {
    &__stack_top,
    (const void*)Reset_Handler,
    (const void*)NMI_Handler,
    (const void*)HardFault_Handler,
    (const void*)MemManage_Handler,
    (const void*)BusFault_Handler,
    (const void*)UsageFault_Handler,
    0,
    0,
    0,
    0,
    (const void*)SVC_Handler,
    (const void*)DebugMon_Handler,
    0,
    (const void*)PendSV_Handler,
    (const void*)SysTick_Handler,
};

void Reset_Handler(void) {
  /* CPACR: full access to CP10 and CP11 (the FPU) before any float code
   * runs (ARMv7-M ARM B3.2.20); the barriers make it take effect. */
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= (0xFu << 20);
  __asm volatile("dsb\n\tisb" ::: "memory");

  const uint32_t* src = &__data_load;
  for (uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0u;
  for (board_init_function* f = __init_array_start; f < __init_array_end; ++f) (*f)();

  board_exit(main());
}

/* An unexpected exception ends the run with a distinct status, so that a
 * test sees it instead of hanging until its timeout. */
void HardFault_Handler(void) {
  board_write("board: hard fault\n");
  board_exit(3);
}

void Default_Handler(void) {
  board_write("board: unexpected exception\n");
  board_exit(4);
}
