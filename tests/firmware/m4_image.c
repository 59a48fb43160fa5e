/* A minimal Cortex-M4F image around the generated C code (tests/firmware/check.cmake):
 * a vector table, a reset handler that calls the float pipeline once (and the
 * float direct model with PKMDYN_FIRMWARE_DIRECT_MODEL), and nothing else. It is linked against newlib's libm
 * alone, so a call into libc (malloc, errno, printf) or into libgcc's soft
 * double (__aeabi_d*) fails the link. */
#include "mepam_fixed.h"

extern unsigned char _estack;  /* m4.ld */

/* Home pose at rest: volatile so the compiler keeps the calls. */
static volatile float pose[12] = {1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.26f};
static float R[9], p[3], zero[6], q[9], lambda[6], tau[6];
volatile int status_pipeline;
#ifdef PKMDYN_FIRMWARE_DIRECT_MODEL
static float qdd[6], acceleration[6];
volatile int status_ddm;
#endif

void reset_handler(void);

void reset_handler(void) {
  for (int k = 0; k < 9; ++k) R[k] = pose[k];
  for (int k = 0; k < 3; ++k) p[k] = pose[9 + k];
  status_pipeline = mepam_fixed_pipeline_ki_base_f(R, p, zero, zero, zero, zero, zero, q, lambda, tau);
#ifdef PKMDYN_FIRMWARE_DIRECT_MODEL
  status_ddm = mepam_fixed_ddm_ki_base_f(R, p, zero, zero, lambda, zero, qdd, acceleration);
#endif
  for (;;) {
  }
}

__attribute__((section(".isr_vector"), used)) static void* const vectors[2] = {&_estack, (void*)&reset_handler};
