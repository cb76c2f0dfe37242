/* SPDX-License-Identifier: BSD-3-Clause
 * Semihosting and SysTick of the mps2-an386 board (board.h). */
#include "board.h"

/* ARM semihosting operations (ARM "Semihosting for AArch32 and AArch64"). */
enum {
  kSysWrite0 = 0x04,
  kSysExitExtended = 0x20,
};
/* ADP_Stopped_ApplicationExit: the reason code of a normal exit. */
#define BOARD_ADP_STOPPED_APPLICATION_EXIT 0x20026u

static uint32_t semihost_call(uint32_t op, const void* arg) {
  register uint32_t r0 __asm("r0") = op;
  register const void* r1 __asm("r1") = arg;
  /* On M-profile cores the semihosting trap is BKPT 0xAB. */
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void board_write(const char* text) { (void)semihost_call(kSysWrite0, text); }

void board_exit(int status) {
  /* SYS_EXIT_EXTENDED takes {reason, subcode}; QEMU exits with subcode. */
  const uint32_t block[2] = {BOARD_ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
  (void)semihost_call(kSysExitExtended, block);
  for (;;) {
  }
}

/* SysTick registers (ARMv7-M Architecture Reference Manual, B3.3). */
#define BOARD_SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define BOARD_SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define BOARD_SYST_CVR (*(volatile uint32_t*)0xE000E018u)
#define BOARD_SYST_CSR_ENABLE 1u
#define BOARD_SYST_CSR_TICKINT 2u
#define BOARD_SYST_CSR_CLKSOURCE_CPU 4u

void board_systick_free_running(void) {
  BOARD_SYST_CSR = 0u;
  BOARD_SYST_RVR = 0xFFFFFFu;
  BOARD_SYST_CVR = 0u; /* any write clears the counter */
  BOARD_SYST_CSR = BOARD_SYST_CSR_ENABLE | BOARD_SYST_CSR_CLKSOURCE_CPU;
}

void board_systick_periodic(uint32_t ticks) {
  BOARD_SYST_CSR = 0u;
  BOARD_SYST_RVR = (ticks - 1u) & 0xFFFFFFu;
  BOARD_SYST_CVR = 0u;
  BOARD_SYST_CSR = BOARD_SYST_CSR_ENABLE | BOARD_SYST_CSR_TICKINT | BOARD_SYST_CSR_CLKSOURCE_CPU;
}
