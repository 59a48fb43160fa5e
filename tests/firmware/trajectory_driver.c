/* Runs the generated C code (pipeline_ki_base and ddm_ki_base, double and
 * float) on platform states read from a file, and writes every status and
 * output as a hexadecimal float, one sample a line (tests/firmware/check.cmake
 * builds it for armhf, runs it under qemu-arm, and builds it for the host):
 *   trajectory_driver run STATES OUT
 *   trajectory_driver compare OUT REFERENCE     exit 1 if they disagree
 * STATES: per line the 24 numbers R[9] p[3] v[3] omega[3] vdot[3] omegadot[3]. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mepam_fixed.h"

enum { inputs = 24, doubles = 9 + 6 + 6 + 6 + 6, columns = 2 * (2 + doubles) };

/* One sample: statuses and outputs of the double code, then of the float code. */
static int run_sample(const double* x, double* out) {
  double q[9], lambda[6], tau[6], qdd[6], acc[6], wrench[6] = {0};
  float xf[inputs], qf[9], lambdaf[6], tauf[6], qddf[6], accf[6], wrenchf[6] = {0};
  int n = 0;
  for (int k = 0; k < inputs; ++k) xf[k] = (float)x[k];
  out[n++] = mepam_fixed_pipeline_ki_base_d(x, x + 9, x + 12, x + 15, x + 18, x + 21, wrench, q, lambda, tau);
  out[n++] = mepam_fixed_ddm_ki_base_d(x, x + 9, x + 12, x + 15, lambda, wrench, qdd, acc);
  for (int k = 0; k < 9; ++k) out[n++] = q[k];
  for (int k = 0; k < 6; ++k) out[n++] = lambda[k];
  for (int k = 0; k < 6; ++k) out[n++] = tau[k];
  for (int k = 0; k < 6; ++k) out[n++] = qdd[k];
  for (int k = 0; k < 6; ++k) out[n++] = acc[k];
  out[n++] = mepam_fixed_pipeline_ki_base_f(xf, xf + 9, xf + 12, xf + 15, xf + 18, xf + 21, wrenchf, qf, lambdaf, tauf);
  out[n++] = mepam_fixed_ddm_ki_base_f(xf, xf + 9, xf + 12, xf + 15, lambdaf, wrenchf, qddf, accf);
  for (int k = 0; k < 9; ++k) out[n++] = qf[k];
  for (int k = 0; k < 6; ++k) out[n++] = lambdaf[k];
  for (int k = 0; k < 6; ++k) out[n++] = tauf[k];
  for (int k = 0; k < 6; ++k) out[n++] = qddf[k];
  for (int k = 0; k < 6; ++k) out[n++] = accf[k];
  return n;
}

static int read_row(FILE* f, double* row, int n) {
  for (int k = 0; k < n; ++k)
    if (fscanf(f, "%la", &row[k]) != 1) return 0;
  return 1;
}

enum { max_samples = 2001 };
static double got[max_samples][columns], ref[max_samples][columns];

static int load(const char* path, double (*rows)[columns]) {
  FILE* f = fopen(path, "r");
  int n = 0;
  if (!f) return -1;
  while (n < max_samples && read_row(f, rows[n], columns)) ++n;
  fclose(f);
  return n;
}

int main(int argc, char** argv) {
  if (argc == 4 && strcmp(argv[1], "run") == 0) {
    FILE* in = fopen(argv[2], "r");
    FILE* out = fopen(argv[3], "w");
    double x[inputs], row[columns];
    int samples = 0;
    if (!in || !out) return 2;
    while (read_row(in, x, inputs)) {
      const int n = run_sample(x, row);
      for (int k = 0; k < n; ++k) fprintf(out, k ? " %a" : "%a", row[k]);
      fputc('\n', out);
      ++samples;
    }
    fclose(in);
    return fclose(out) == 0 && samples > 0 ? 0 : 2;
  }
  if (argc == 4 && strcmp(argv[1], "compare") == 0) {
    const int n = load(argv[2], got), m = load(argv[3], ref);
    int bad = 0;
    if (n <= 0 || n != m) {
      fprintf(stderr, "compare: %d samples against %d\n", n, m);
      return 1;
    }
    /* Per column, max_t |got - ref| / max_t |ref| (interfaces.md section 3):
     * statuses equal, double columns within 1e-14, float columns within 1e-5. */
    for (int c = 0; c < columns; ++c) {
      const int is_status = c == 0 || c == 1 || c == columns / 2 || c == columns / 2 + 1;
      const double tolerance = c < columns / 2 ? 1e-14 : 1e-5;
      double num = 0, den = 0;
      for (int s = 0; s < n; ++s) {
        num = fmax(num, fabs(got[s][c] - ref[s][c]));
        den = fmax(den, fabs(ref[s][c]));
      }
      const double e = den > 0 ? num / den : num;
      if (is_status ? num != 0 : !(e <= tolerance)) {
        fprintf(stderr, "compare: column %d differs by %g (tolerance %g)\n", c, e, is_status ? 0.0 : tolerance);
        bad = 1;
      } else if (!is_status) {
        printf("column %d: %.3g\n", c, e);
      }
    }
    return bad;
  }
  fprintf(stderr, "usage: trajectory_driver run STATES OUT | compare OUT REFERENCE\n");
  return 2;
}
