// Writes the platform states of trajectory A (interfaces.md section 2) for
// tests/firmware/trajectory_driver.c: per line R[9] p[3] v[3] omega[3] vdot[3]
// omegadot[3] as hexadecimal floats, so every build reads the same bits.
#include <cstdio>

#include "pkmdyn/trajectory.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: firmware_trajectory_states OUT\n");
    return 2;
  }
  std::FILE* out = std::fopen(argv[1], "w");
  if (!out) return 2;
  const pkmdyn::trajectory_description tr = pkmdyn::paper_trajectory('A');
  for (int s = 0; s < tr.samples; ++s) {
    const pkmdyn::platform_state x = pkmdyn::evaluate(tr, tr.time(s));
    const char* sep = "";
    for (const auto* a : {&x.R[0], &x.p[0], &x.v[0], &x.omega[0], &x.vdot[0], &x.omegadot[0]}) {
      const int n = a == &x.R[0] ? 9 : 3;
      for (int k = 0; k < n; ++k) {
        std::fprintf(out, "%s%a", sep, a[k]);
        sep = " ";
      }
    }
    std::fputc('\n', out);
  }
  return std::fclose(out) == 0 ? 0 : 2;
}
