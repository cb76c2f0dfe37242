/* SPDX-License-Identifier: BSD-3-Clause
 * The board services the embedded images need: console output and exit
 * through ARM semihosting, and the SysTick timer. This is the file set to
 * replace when porting to a real part (docs/embedded.md, "Porting").
 * C interface (snake_case, the C convention), usable from C and C++. */
#ifndef FINGERSMC_BOARD_MPS2_AN386_H
#define FINGERSMC_BOARD_MPS2_AN386_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Processor clock of QEMU's mps2-an386 [Hz] (its SYSCLK, 25 MHz). */
#define BOARD_CPU_CLOCK_HZ 25000000u

/** Writes a NUL-terminated string to the host console (semihosting SYS_WRITE0). */
void board_write(const char* text);

/** Ends the program with an exit status (semihosting SYS_EXIT_EXTENDED):
 * QEMU exits with this status. */
void board_exit(int status) __attribute__((noreturn));

/** Starts SysTick counting down from 0xFFFFFF at the processor clock, with
 * no interrupt: a free-running counter for measuring short intervals. */
void board_systick_free_running(void);

/** Starts SysTick at the processor clock with an interrupt every `ticks`
 * clocks (1..0x1000000): SysTick_Handler runs at that rate. */
void board_systick_periodic(uint32_t ticks);

/** The current SysTick value (24 bits, counting down). */
static inline uint32_t board_systick_now(void) { return *(volatile uint32_t*)0xE000E018u; }

/** Clocks elapsed from `start` to `end`, two board_systick_now() values of
 * a free-running counter less than 2^24 clocks apart. */
static inline uint32_t board_systick_elapsed(uint32_t start, uint32_t end) {
  return (start - end) & 0xFFFFFFu;
}

/** The word board_stack_paint() fills the free stack with. */
#define BOARD_STACK_PAINT 0xC5C5C5C5u

/** The current stack pointer. */
static inline uint32_t board_stack_pointer(void) {
  uint32_t sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

/** Fills the `bytes` below the caller's stack pointer with BOARD_STACK_PAINT
 * (inline, so that it runs in the caller's frame and paints nothing in use;
 * no interrupt may be enabled between this and board_stack_used()). */
static inline __attribute__((always_inline)) void board_stack_paint(uint32_t bytes) {
  volatile uint32_t* p = (volatile uint32_t*)(board_stack_pointer() - bytes);
  volatile uint32_t* const end = (volatile uint32_t*)board_stack_pointer();
  while (p < end) *p++ = BOARD_STACK_PAINT;
}

/** Stack used below the caller's stack pointer since board_stack_paint(bytes)
 * in the same function [bytes]: the distance to the deepest word that no
 * longer holds the paint. A frame reserved but never written is not seen;
 * a result of `bytes` means the painted region was too small. */
static inline __attribute__((always_inline)) uint32_t board_stack_used(uint32_t bytes) {
  const volatile uint32_t* p = (const volatile uint32_t*)(board_stack_pointer() - bytes);
  const volatile uint32_t* const end = (const volatile uint32_t*)board_stack_pointer();
  while (p < end && *p == BOARD_STACK_PAINT) ++p;
  return (uint32_t)((const volatile char*)end - (const volatile char*)p);
}

/** Waits for an interrupt (WFI). */
static inline void board_wait_for_interrupt(void) { __asm volatile("wfi" ::: "memory"); }

/** Weak SysTick interrupt handler: define it in the application. */
void SysTick_Handler(void);

#ifdef __cplusplus
}
#endif

#endif /* FINGERSMC_BOARD_MPS2_AN386_H */
