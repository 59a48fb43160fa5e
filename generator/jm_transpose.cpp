#include "pkmdyn/generator/jm_transpose.hpp"

#include <cmath>

namespace pkmdyn::gen {

using namespace GiNaC;

namespace {

using dvec3 = std::array<double, 3>;

// Rounding of exact zeros and units of the geometry restored, so they fold.
double snap(double v) {
  for (double t : {0.0, 1.0, -1.0})
    if (std::fabs(v - t) < 1e-14) return t;
  return v;
}

std::optional<dvec3> constant_vector(const program& p, const vec3& v) {
  dvec3 r{};
  for (int k = 0; k < 3; ++k) {
    const auto c = p.constant_value(v[k]);
    if (!c) return std::nullopt;
    r[k] = *c;
  }
  return r;
}

dvec3 dcross(const dvec3& a, const dvec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

dvec3 normalised(dvec3 a) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (double& x : a) x = snap(x / n);
  return a;
}

double det3(const double A[3][3]) {
  return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
         A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

void invert3(const double A[3][3], double R[3][3]) {
  const double d = det3(A);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
      R[i][j] = (A[i1][j1] * A[i2][j2] - A[i1][j2] * A[i2][j1]) / d;
    }
}

vec3 times(const dvec3& a, const ex& s) { return {number(a[0]) * s, number(a[1]) * s, number(a[2]) * s}; }

}  // namespace

std::optional<structured_jm_transpose> structured_jm_transpose::build(program& p, const sym_mechanism& m,
                                                                     const std::vector<axis_jacobian>& J,
                                                                     const std::vector<vec3>& rho,
                                                                     guard_threshold det_threshold) {
  structured_jm_transpose s;
  for (const auto& j : J) s.J_.push_back(j.J);
  s.rho_ = rho;
  int n_col = 0;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    int passive = -1, n_active = 0;
    std::array<int, 3> act{-1, -1, -1};
    for (int k = 0; k < static_cast<int>(leg.joints.size()); ++k) {
      if (leg.joints[k].active) {
        if (n_active == 2) return std::nullopt;
        act[n_active++] = k;
      } else {
        if (passive >= 0) return std::nullopt;
        passive = k;
      }
    }
    if (passive < 0 || n_active != 2 || n_col + 2 > 6) return std::nullopt;
    // The basis is chosen in the leg's axis frame A, where J_3i has its
    // zeros, and carried into B (B_R_A is constant) for the balance.
    const auto c = constant_vector(p, column(J[i].J, passive));
    std::array<std::optional<dvec3>, 3> R_cols;
    for (int k = 0; k < 3; ++k) R_cols[k] = constant_vector(p, column(J[i].B_R_A, k));
    if (!c || !R_cols[0] || !R_cols[1] || !R_cols[2]) return std::nullopt;
    const dvec3 cn = normalised(*c);
    dvec3 u{0, 0, 0}, w{0, 0, 0};
    int n_zero = 0;
    for (int k = 0; k < 3; ++k) n_zero += cn[k] == 0.0;
    if (n_zero == 2) {
      // c along an axis of A: the other two axes, in order.
      int k_u = -1, k_w = -1;
      for (int k = 0; k < 3; ++k)
        if (cn[k] == 0.0) (k_u < 0 ? k_u : k_w) = k;
      u[k_u] = 1;
      w[k_w] = 1;
    } else {
      // The axis least aligned with c, made normal to it: u; then w = c x u.
      int k_min = 0;
      for (int k = 1; k < 3; ++k)
        if (std::fabs(cn[k]) < std::fabs(cn[k_min])) k_min = k;
      dvec3 e{0, 0, 0};
      e[k_min] = 1;
      const double ec = cn[k_min];
      u = normalised({e[0] - ec * cn[0], e[1] - ec * cn[1], e[2] - ec * cn[2]});
      w = normalised(dcross(cn, u));
    }
    const auto in_B = [&](const dvec3& a) {
      dvec3 b{};
      for (int r = 0; r < 3; ++r) b[r] = snap((*R_cols[0])[r] * a[0] + (*R_cols[1])[r] * a[1] + (*R_cols[2])[r] * a[2]);
      return b;
    };
    s.col_[n_col++] = {static_cast<int>(i), in_B(u), u};
    s.col_[n_col++] = {static_cast<int>(i), in_B(w), w};
    s.active_.push_back(act);
  }
  if (n_col != 6) return std::nullopt;
  // The eliminated unknowns: the best-conditioned 3 x 3 block of the constant
  // upper half T = [u_1 w_1 u_2 w_2 u_3 w_3].
  double best = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b)
      for (int c = b + 1; c < 6; ++c) {
        double T[3][3];
        for (int r = 0; r < 3; ++r) {
          T[r][0] = s.col_[a].basis[r];
          T[r][1] = s.col_[b].basis[r];
          T[r][2] = s.col_[c].basis[r];
        }
        if (std::fabs(det3(T)) > best + 1e-12) {
          best = std::fabs(det3(T));
          s.piv_ = {a, b, c};
        }
      }
  if (best < 1e-6) return std::nullopt;
  int nr = 0;
  for (int k = 0; k < 6; ++k)
    if (k != s.piv_[0] && k != s.piv_[1] && k != s.piv_[2]) s.rest_[nr++] = k;
  double Tp[3][3];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) Tp[r][k] = s.col_[s.piv_[k]].basis[r];
  invert3(Tp, s.P_);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) s.P_[r][k] = snap(s.P_[r][k]);
  // T_p z_p + T_r z_r = f  =>  z_p = P f + Q z_r, Q = -P T_r.
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < 3; ++j) {
      double q = 0;
      for (int k = 0; k < 3; ++k) q -= s.P_[r][k] * s.col_[s.rest_[j]].basis[k];
      s.Q_[r][j] = snap(q);
    }
  // The vertex offsets as combinations of B_R_P's entries, so that the sums
  // over legs below collect their coefficients (the three vertices of a
  // symmetric platform cancel most of them).
  std::vector<vec3> rho_lin;
  for (const auto& r : rho) {
    vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = p.linear_form(r[k], 9).value_or(r[k]);
    rho_lin.push_back(v);
  }
  // S z_r = n - M_p P f with S[:, j] = M[:, rest_j] + M_p Q[:, j]: each column
  // a sum over legs of rho_i x g_ij, g_ij constant.
  mat3 S;
  for (int j = 0; j < 3; ++j) {
    std::vector<dvec3> g(m.legs.size(), dvec3{0, 0, 0});
    for (int r = 0; r < 3; ++r) g[s.col_[s.rest_[j]].leg][r] += s.col_[s.rest_[j]].basis[r];
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) g[s.col_[s.piv_[k]].leg][r] += s.Q_[k][j] * s.col_[s.piv_[k]].basis[r];
    vec3 sum = {0, 0, 0};
    for (std::size_t i = 0; i < g.size(); ++i) {
      const vec3 gi = {number(snap(g[i][0])), number(snap(g[i][1])), number(snap(g[i][2]))};
      sum = sum + cross(rho_lin[i], gi);
    }
    vec3 col;
    for (int r = 0; r < 3; ++r) col[r] = p.name(sum[r].expand());
    for (int r = 0; r < 3; ++r) S[3 * r + j] = col[r];
  }
  // Adjugate: adj[j][i] = cofactor of S[i][j].
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      s.adj_[3 * j + i] = p.name(S[3 * i1 + j1] * S[3 * i2 + j2] - S[3 * i1 + j2] * S[3 * i2 + j1]);
    }
  s.det_ = p.name(S[0] * s.adj_[0] + S[1] * s.adj_[3] + S[2] * s.adj_[6]);
  s.inv_det_ = p.name(pow(s.det_, -1));
  if (det_threshold.value > 0)
    p.guard(s.det_, true, det_threshold, status_parallel_singular,
            "parallel singularity: the legs' forces cannot balance every platform wrench", true, s.inv_det_);
  return s;
}

std::array<ex, 6> structured_jm_transpose::apply(program& p, const std::array<ex, 6>& y) const {
  const vec3 f = {y[0], y[1], y[2]}, n = {y[3], y[4], y[5]};
  // z_p0 = P f, and the moment its forces make: sum_i rho_i x h_i.
  std::array<ex, 6> z;
  for (int k = 0; k < 3; ++k) {
    ex e = 0;
    for (int r = 0; r < 3; ++r) e += number(P_[k][r]) * f[r];
    z[piv_[k]] = p.name(e);
  }
  std::vector<vec3> h(rho_.size(), vec3{0, 0, 0});
  for (int k = 0; k < 3; ++k) h[col_[piv_[k]].leg] = h[col_[piv_[k]].leg] + times(col_[piv_[k]].basis, z[piv_[k]]);
  vec3 rhs = n;
  for (std::size_t i = 0; i < h.size(); ++i) rhs = rhs - p.name(cross(rho_[i], p.name(h[i])));
  rhs = p.name(rhs);
  for (int j = 0; j < 3; ++j)
    z[rest_[j]] = p.name(inv_det_ * p.name(adj_[3 * j] * rhs[0] + adj_[3 * j + 1] * rhs[1] + adj_[3 * j + 2] * rhs[2]));
  for (int k = 0; k < 3; ++k) {
    ex e = z[piv_[k]];
    for (int j = 0; j < 3; ++j) e += number(Q_[k][j]) * z[rest_[j]];
    z[piv_[k]] = p.name(e);
  }
  std::array<ex, 6> x;
  int out = 0;
  for (std::size_t i = 0; i < rho_.size(); ++i) {
    vec3 F = {0, 0, 0};
    for (int c = 0; c < 6; ++c)
      if (col_[c].leg == static_cast<int>(i)) F = F + times(col_[c].local, z[c]);
    F = p.name(F);
    for (int a = 0; a < 2; ++a) x[out++] = p.name(dot(column(J_[i], active_[i][a]), F));
  }
  return x;
}

}  // namespace pkmdyn::gen
