#include "pkmdyn/generator/noc.hpp"

namespace pkmdyn::gen {

namespace {

using vec6 = std::array<ex, 6>;  // [linear; angular]
using mat6 = std::vector<ex>;    // 6 x 6 row-major

vec3 lin(const vec6& a) { return {a[0], a[1], a[2]}; }
vec3 ang(const vec6& a) { return {a[3], a[4], a[5]}; }
vec6 join(const vec3& a, const vec3& b) { return {a[0], a[1], a[2], b[0], b[1], b[2]}; }

// Columns of the B-frame Jacobian of body b of a leg: twist of its origin per
// unit rate of joint k (zero for k > b).
std::array<vec6, 3> body_jacobian_B(program& p, const sym_leg& leg, const leg_frames& f, int b) {
  std::array<vec6, 3> c;
  for (int k = 0; k < 3; ++k) {
    if (k > b) {
      c[k] = {0, 0, 0, 0, 0, 0};
      continue;
    }
    const vec3 z = column(f.B_R[k], 2);
    if (leg.joints[k].type == joint_type::revolute)
      c[k] = join(p.name(cross(z, p.name(f.r_B[b] - f.r_B[k]))), z);
    else
      c[k] = join(z, {0, 0, 0});
  }
  return c;
}

vec6 rotate_to_body(program& p, const mat3& B_R_b, const vec6& a) {
  return join(p.name(mul_t(B_R_b, lin(a))), p.name(mul_t(B_R_b, ang(a))));
}

vec6 name6(program& p, const vec6& a) {
  vec6 r;
  for (int k = 0; k < 6; ++k) r[k] = p.name(a[k]);
  return r;
}

std::vector<int> active_indices(const sym_mechanism& m) {
  std::vector<int> r;
  for (std::size_t i = 0; i < m.legs.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (m.legs[i].joints[k].active) r.push_back(static_cast<int>(3 * i + k));
  return r;
}

// The twist maps of every body, in its own frame, with the body's rotation
// B_R_b and inertial parameters.
struct twist_map {
  mat6 S;
  mat3 B_R;
  chi_vector chi;
};

std::vector<twist_map> twist_maps(program& p, const sym_mechanism& m, const mechanism_motion& x,
                                  const leg_jacobians& jac, const mat6& JM) {
  std::vector<twist_map> maps;
  int active_row = 0;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    // K_i: joint rates of leg i in the active rates. Active joints map to
    // their own rate; passive ones through J_3i^-1 J_ti J_M.
    std::array<vec6, 3> K;
    for (int k = 0; k < 3; ++k) {
      if (leg.joints[k].active) {
        K[k] = {0, 0, 0, 0, 0, 0};
        K[k][active_row++] = 1;
        continue;
      }
      const auto row = platform_row(p, jac.inverse[i].rows[k], jac.rho[i]);
      for (int c = 0; c < 6; ++c) {
        ex s = 0;
        for (int r = 0; r < 6; ++r) s += row[r] * JM[6 * r + c];
        K[k][c] = p.name(s);
      }
    }
    for (int b = 0; b < 3; ++b) {
      const auto cols = body_jacobian_B(p, leg, jac.frames[i], b);
      twist_map t{mat6(36), jac.frames[i].B_R[b], leg.chi[b]};
      for (int c = 0; c < 6; ++c) {
        vec6 s_B = {0, 0, 0, 0, 0, 0};
        for (int k = 0; k < 3; ++k)
          for (int r = 0; r < 6; ++r) s_B[r] += cols[k][r] * K[k][c];
        const vec6 s = rotate_to_body(p, t.B_R, name6(p, s_B));
        for (int r = 0; r < 6; ++r) t.S[6 * r + c] = s[r];
      }
      maps.push_back(t);
    }
  }
  twist_map P{mat6(36), x.platform.R, m.platform_chi};
  for (int c = 0; c < 6; ++c) {
    const vec6 s = rotate_to_body(p, x.platform.R, {JM[c], JM[6 + c], JM[12 + c], JM[18 + c], JM[24 + c], JM[30 + c]});
    for (int r = 0; r < 6; ++r) P.S[6 * r + c] = s[r];
  }
  maps.push_back(P);
  return maps;
}

vec3 inertia_times(const chi_vector& c, const vec3& w) {
  return {c[0] * w[0] + c[1] * w[1] + c[2] * w[2], c[1] * w[0] + c[3] * w[1] + c[4] * w[2],
          c[2] * w[0] + c[4] * w[1] + c[5] * w[2]};
}

// M_b s for a twist-like column s = [v; w].
vec6 mass_times(program& p, const chi_vector& c, const vec6& s) {
  const vec3 eta = {c[6], c[7], c[8]};
  const vec3 v = lin(s), w = ang(s);
  return name6(p, join(c[9] * v + cross(w, eta), cross(eta, v) + inertia_times(c, w)));
}

// W_b s = [-omega x (eta x s_w); omega x (J s_w)].
vec6 gyro_times(program& p, const chi_vector& c, const vec3& omega, const vec6& s) {
  const vec3 eta = {c[6], c[7], c[8]};
  const vec3 w = ang(s);
  const vec3 ew = p.name(cross(eta, w));
  const vec3 Jw = p.name(inertia_times(c, w));
  return name6(p, join(ex(-1) * cross(omega, ew), cross(omega, Jw)));
}

vec6 col6(const mat6& A, int c) { return {A[c], A[6 + c], A[12 + c], A[18 + c], A[24 + c], A[30 + c]}; }

ex dot6(const vec6& a, const vec6& b) {
  ex s = 0;
  for (int k = 0; k < 6; ++k) s += a[k] * b[k];
  return s;
}

}  // namespace

std::vector<ex> noc_lambda(program& p, const sym_mechanism& m, const mechanism_motion& x, const reference_values& ref) {
  const leg_jacobians jac = jacobians_from_joints(p, m, x, ref);
  const wrench wp = platform_wrench(p, m.platform_chi, x.platform, m.gravity, x.wrench);
  vec3 F = wp.f, N = wp.n;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    const leg_frames& fr = jac.frames[i];
    // The leg's maps are written in its first moving frame ("frame 1"): the
    // structure of the chain (parallel axes, planar rotations) folds there.
    std::array<mat3, 3> R1;  // 1_R_b
    std::array<vec3, 3> r1;  // origin of b in frame 1
    R1[0] = identity3();
    r1[0] = {0, 0, 0};
    for (int b = 1; b < 3; ++b) {
      R1[b] = p.name(mul(R1[b - 1], fr.local[b].R));
      r1[b] = p.name(r1[b - 1] + p.name(mul(R1[b - 1], fr.local[b].p)));
    }
    // Angular velocity of frame 1 and gravity, in frame 1.
    const vec3 w1 = leg.joints[0].type == joint_type::revolute ? vec3{0, 0, x.qd[i][0]} : vec3{0, 0, 0};
    const vec3 g1 = p.name(mul_t(fr.B_R[0], m.gravity));
    std::array<vec6, 3> lin_cols;  // body 3's columns: the leg Jacobian in frame 1
    vec3 g = {0, 0, 0};             // sum_b J_b^T w_b, in the leg's joint space
    for (int b = 0; b < 3; ++b) {
      std::array<vec6, 3> cols;
      for (int k = 0; k < 3; ++k) {
        if (k > b) {
          cols[k] = {0, 0, 0, 0, 0, 0};
          continue;
        }
        const vec3 z = column(R1[k], 2);
        cols[k] = leg.joints[k].type == joint_type::revolute ? join(p.name(cross(z, p.name(r1[b] - r1[k]))), z)
                                                             : join(z, {0, 0, 0});
      }
      if (b == 2) lin_cols = cols;
      if (b == 2 && leg.has_tip()) {
        // The leg Jacobian is the vertex's: revolute columns gain z_k x (1_R_3 tip).
        const vec3 t1 = p.name(mul(R1[2], leg.tip));
        for (int k = 0; k < 3; ++k)
          if (leg.joints[k].type == joint_type::revolute) {
            const vec3 z = column(R1[k], 2);
            const vec3 c = p.name(lin(cols[k]) + cross(z, t1));
            lin_cols[k] = join(c, ang(cols[k]));
          }
      }
      // t_b = J_b qd; tdot_b = J_b qdd + Jdot_b qd, the derivative taken in B:
      // in frame 1 it gains omega_1 x t.
      vec6 t = {0, 0, 0, 0, 0, 0}, a = {0, 0, 0, 0, 0, 0};
      for (int k = 0; k <= b; ++k)
        for (int r = 0; r < 6; ++r) {
          t[r] += cols[k][r] * x.qd[i][k];
          a[r] += cols[k][r] * x.qdd[i][k] + p.dt(cols[k][r]) * x.qd[i][k];
        }
      t = name6(p, t);
      const vec3 al = p.name(lin(a) + cross(w1, lin(t))), aw = p.name(ang(a) + cross(w1, ang(t)));
      body_motion bm;
      bm.v = p.name(mul_t(R1[b], lin(t)));
      bm.w = p.name(mul_t(R1[b], ang(t)));
      bm.vd = p.name(mul_t(R1[b], p.name(al - g1)));
      bm.wd = p.name(mul_t(R1[b], aw));
      const wrench w = body_wrench(p, leg.chi[b], bm);
      const vec6 w1b = join(p.name(mul(R1[b], w.f)), p.name(mul(R1[b], w.n)));
      for (int k = 0; k <= b; ++k) g[k] += dot6(cols[k], w1b);
    }
    g = p.name(g);
    // J_3i^-T g in frame 1, then in B.
    mat3 J1;
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) J1[3 * r + k] = lin_cols[k][r];
    const leg_inverse inv1 = invert_leg_jacobian(p, J1, std::nullopt, static_cast<int>(i), &jac.inverse[i].inv_det);
    vec3 f1 = {0, 0, 0};
    for (int k = 0; k < 3; ++k) f1 = f1 + g[k] * inv1.rows[k];
    const vec3 f_leg = p.name(mul(fr.B_R[0], p.name(f1)));
    F = p.name(F + f_leg);
    N = p.name(N + cross(jac.rho[i], f_leg));
  }
  const auto lam = apply_jm_transpose(p, m, jac, {F[0], F[1], F[2], N[0], N[1], N[2]}, ref);
  return std::vector<ex>(lam.begin(), lam.end());
}

std::vector<ex> noc_dense_lambda(program& p, const sym_mechanism& m, const mechanism_motion& x,
                                 const reference_values& ref) {
  const leg_jacobians jac = jacobians_from_joints(p, m, x, ref);
  const mat6 JM = manipulator_jacobian(p, m, jac, ref);
  const auto maps = twist_maps(p, m, x, jac, JM);
  const auto act = active_indices(m);
  vec6 qdA, qddA;
  for (int k = 0; k < 6; ++k) {
    qdA[k] = x.qd[act[k] / 3][act[k] % 3];
    qddA[k] = x.qdd[act[k] / 3][act[k] % 3];
  }
  mat6 I(36, 0), C(36, 0);
  vec6 lg = {0, 0, 0, 0, 0, 0};
  for (const auto& t : maps) {
    vec6 tw = {0, 0, 0, 0, 0, 0};
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) tw[r] += t.S[6 * r + c] * qdA[c];
    const vec3 omega = p.name(ang(tw));
    // Sdot_b = d/dt S_b + diag(hat(omega_b), hat(omega_b)) S_b (mepam-model.md 4.1).
    mat6 Sd(36);
    for (int c = 0; c < 6; ++c) {
      const vec6 s = col6(t.S, c);
      const vec3 sv = cross(omega, lin(s)), sw = cross(omega, ang(s));
      for (int r = 0; r < 3; ++r) {
        Sd[6 * r + c] = p.name(p.dt(s[r]) + sv[r]);
        Sd[6 * (r + 3) + c] = p.name(p.dt(s[r + 3]) + sw[r]);
      }
    }
    std::vector<vec6> MS, MSd_WS;
    for (int c = 0; c < 6; ++c) {
      MS.push_back(mass_times(p, t.chi, col6(t.S, c)));
      const vec6 ms = mass_times(p, t.chi, col6(Sd, c));
      const vec6 ws = gyro_times(p, t.chi, omega, col6(t.S, c));
      vec6 sum;
      for (int r = 0; r < 6; ++r) sum[r] = p.name(ms[r] + ws[r]);
      MSd_WS.push_back(sum);
    }
    const vec3 g_b = p.name(mul_t(t.B_R, m.gravity));
    const vec3 eta = {t.chi[6], t.chi[7], t.chi[8]};
    const vec6 Gg = name6(p, join(t.chi[9] * g_b, cross(eta, g_b)));
    for (int r = 0; r < 6; ++r) {
      const vec6 sr = col6(t.S, r);
      for (int c = 0; c < 6; ++c) {
        I[6 * r + c] = p.name(I[6 * r + c] + dot6(sr, MS[c]));
        C[6 * r + c] = p.name(C[6 * r + c] + dot6(sr, MSd_WS[c]));
      }
      lg[r] = p.name(lg[r] + dot6(sr, Gg));
    }
  }
  std::vector<ex> lambda;
  for (int r = 0; r < 6; ++r) {
    ex s = -lg[r];
    for (int c = 0; c < 6; ++c) s += I[6 * r + c] * qddA[c] + C[6 * r + c] * qdA[c] - JM[6 * c + r] * x.wrench[c];
    lambda.push_back(p.name(s));
  }
  return lambda;
}

std::vector<ex> noc_inertia(program& p, const sym_mechanism& m, const mechanism_motion& x, const reference_values& ref) {
  const leg_jacobians jac = jacobians_from_joints(p, m, x, ref);
  const mat6 JM = manipulator_jacobian(p, m, jac, ref);
  const auto maps = twist_maps(p, m, x, jac, JM);
  mat6 I(36, 0);
  for (const auto& t : maps) {
    std::vector<vec6> MS;
    for (int c = 0; c < 6; ++c) MS.push_back(mass_times(p, t.chi, col6(t.S, c)));
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) I[6 * r + c] = p.name(I[6 * r + c] + dot6(col6(t.S, r), MS[c]));
  }
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < r; ++c) I[6 * r + c] = I[6 * c + r];
  return I;
}

}  // namespace pkmdyn::gen
