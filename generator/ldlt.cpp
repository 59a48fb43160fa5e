#include "pkmdyn/generator/ldlt.hpp"

namespace pkmdyn::gen {

using GiNaC::pow;

ldlt_factors ldlt_factor(program& p, const std::vector<ex>& M, const ldlt_guard* guard) {
  ldlt_factors f;
  f.L.assign(36, 0);
  std::array<ex, 6> d;
  for (int j = 0; j < 6; ++j) {
    // v_k = L_jk d_k, shared by the pivot and the column below it.
    std::array<ex, 6> v;
    ex s = M[6 * j + j];
    for (int k = 0; k < j; ++k) {
      v[k] = p.name(f.L[6 * j + k] * d[k]);
      s -= f.L[6 * j + k] * v[k];
    }
    d[j] = p.name(s);
    f.inv_d[j] = p.name(pow(d[j], -1));
    if (guard) {
      // Signed: a negative pivot (indefinite matrix) fails as well as a small one.
      p.guard(d[j], true, guard->threshold[j], guard->status,
              guard->what + ", pivot " + std::to_string(j + 1), false, f.inv_d[j]);
      // Scale-free: of an SPD matrix, every term of d_j = M_jj - sum L_jk^2 d_k
      // is at most M_jj, so d_j's rounding error is epsilons of M_jj however
      // large M is, more as the pivots before it lose rank (ldlt_guard::relative).
      // d_1 is M_11 itself.
      if (j > 0)
        p.guard(d[j], true, guard->relative, guard->status,
                guard->what + ", pivot " + std::to_string(j + 1) + " small against its diagonal", false, f.inv_d[j],
                M[6 * j + j]);
    }
    for (int i = j + 1; i < 6; ++i) {
      ex t = M[6 * i + j];
      for (int k = 0; k < j; ++k) t -= f.L[6 * i + k] * v[k];
      f.L[6 * i + j] = p.name(p.name(t) * f.inv_d[j]);
    }
  }
  return f;
}

std::array<ex, 6> ldlt_solve(program& p, const ldlt_factors& f, const std::array<ex, 6>& w) {
  std::array<ex, 6> z;
  for (int i = 0; i < 6; ++i) {
    ex s = w[i];
    for (int k = 0; k < i; ++k) s -= f.L[6 * i + k] * z[k];
    z[i] = p.name(s);
  }
  std::array<ex, 6> x;
  for (int i = 5; i >= 0; --i) {
    ex s = z[i] * f.inv_d[i];
    for (int k = i + 1; k < 6; ++k) s -= f.L[6 * k + i] * x[k];
    x[i] = p.name(s);
  }
  return x;
}

std::array<double, 6> ldlt_pivots(const std::vector<double>& M) {
  double L[6][6] = {};
  std::array<double, 6> d{};
  for (int j = 0; j < 6; ++j) {
    d[j] = M[6 * j + j];
    for (int k = 0; k < j; ++k) d[j] -= L[j][k] * L[j][k] * d[k];
    for (int i = j + 1; i < 6; ++i) {
      double t = M[6 * i + j];
      for (int k = 0; k < j; ++k) t -= L[i][k] * L[j][k] * d[k];
      L[i][j] = t / d[j];
    }
  }
  return d;
}

}  // namespace pkmdyn::gen
