/* A minimal Cortex-M4F image around the generated C code (tests/firmware/check.cmake):
 * a vector table, a reset handler that calls the float pipeline once (and the
 * float direct model with PKMDYN_FIRMWARE_DIRECT_MODEL), and nothing else.
 * check.cmake names the mechanism: PKMDYN_FIRMWARE_HEADER ("mepam_fixed.h"),
 * PKMDYN_FIRMWARE_MECHANISM (mepam: the functions' prefix), PKMDYN_FIRMWARE_JOINTS
 * (its joint count, 3 a leg) and PKMDYN_FIRMWARE_HEIGHT (a platform height,
 * m). It is linked against newlib's libm alone, so a call into libc (malloc,
 * printf) or into libgcc's soft double (__aeabi_d*) fails the link. */
#include PKMDYN_FIRMWARE_HEADER

#define PKMDYN_PASTE(m, f) m##_fixed_##f##_f
#define PKMDYN_FIXED(m, f) PKMDYN_PASTE(m, f)

extern unsigned char _estack;  /* m4.ld */

/* Home pose at rest: volatile so the compiler keeps the calls. */
static volatile float pose[12] = {1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f,
                                  0.0f, 0.0f, 1.0f, 0.0f, 0.0f, PKMDYN_FIRMWARE_HEIGHT};
static float R[9], p[3], zero[6], q[PKMDYN_FIRMWARE_JOINTS], lambda[6], tau[6];
volatile int status_pipeline;
#ifdef PKMDYN_FIRMWARE_DIRECT_MODEL
static float qdd[6], acceleration[6];
volatile int status_ddm;
#endif

void reset_handler(void);

void reset_handler(void) {
  for (int k = 0; k < 9; ++k) R[k] = pose[k];
  for (int k = 0; k < 3; ++k) p[k] = pose[9 + k];
  status_pipeline =
      PKMDYN_FIXED(PKMDYN_FIRMWARE_MECHANISM, pipeline_ki_base)(R, p, zero, zero, zero, zero, zero, q, lambda, tau);
#ifdef PKMDYN_FIRMWARE_DIRECT_MODEL
  status_ddm = PKMDYN_FIXED(PKMDYN_FIRMWARE_MECHANISM, ddm_ki_base)(R, p, zero, zero, lambda, zero, qdd, acceleration);
#endif
  for (;;) {
  }
}

__attribute__((section(".isr_vector"), used)) static void* const vectors[2] = {&_estack, (void*)&reset_handler};
