// The trajectory family of interfaces.md section 2 and the platform state it
// defines, with the analytic twist and acceleration. Header-only, no Eigen.
#pragma once

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pkmdyn {

// x_k(t) = offset_k + amplitude_k sin(n_k pi t / duration + phase_k),
// k over (px, py, pz, phi1, phi2, phi3).
struct trajectory_description {
  double duration = 10.0;
  int samples = 201;
  std::array<double, 6> offset{}, amplitude{}, n{}, phase{};

  double time(int s) const { return s * duration / (samples - 1); }
};

// Platform state, everything in B. R = B_R_P row-major, p = origin of P (m),
// v, vdot its velocity (m/s) and acceleration (m/s^2), omega, omegadot the
// angular velocity (rad/s) and acceleration (rad/s^2).
struct platform_state {
  std::array<double, 9> R{};
  std::array<double, 3> p{}, v{}, omega{}, vdot{}, omegadot{};
};

// The pose coordinates with their first and second time derivatives.
struct pose_coordinates {
  std::array<double, 6> x{}, xd{}, xdd{};  // px py pz phi1 phi2 phi3
};

inline pose_coordinates evaluate_coordinates(const trajectory_description& tr, double t) {
  pose_coordinates c;
  const double pi = 3.14159265358979323846;
  for (int k = 0; k < 6; ++k) {
    const double w = tr.n[k] * pi / tr.duration;
    const double arg = w * t + tr.phase[k];
    c.x[k] = tr.offset[k] + tr.amplitude[k] * std::sin(arg);
    c.xd[k] = tr.amplitude[k] * w * std::cos(arg);
    c.xdd[k] = -tr.amplitude[k] * w * w * std::sin(arg);
  }
  return c;
}

// Q = Rz(phi1) Ry(phi2) Rx(phi3) and the angular velocity and acceleration of
// the ZYX Euler angles, in B:
//   omega = phi1d z + phi2d Rz y + phi3d Rz Ry x.
inline platform_state platform_state_from_coordinates(const pose_coordinates& c) {
  platform_state s;
  const double c1 = std::cos(c.x[3]), s1 = std::sin(c.x[3]);
  const double c2 = std::cos(c.x[4]), s2 = std::sin(c.x[4]);
  const double c3 = std::cos(c.x[5]), s3 = std::sin(c.x[5]);
  s.R = {c1 * c2, c1 * s2 * s3 - s1 * c3, c1 * s2 * c3 + s1 * s3,
         s1 * c2, s1 * s2 * s3 + c1 * c3, s1 * s2 * c3 - c1 * s3,
         -s2,     c2 * s3,                c2 * c3};
  const double d1 = c.xd[3], d2 = c.xd[4], d3 = c.xd[5];
  const double a1 = c.xdd[3], a2 = c.xdd[4], a3 = c.xdd[5];
  // Axes: z, y' = Rz y = (-s1, c1, 0), x'' = Rz Ry x = (c1 c2, s1 c2, -s2).
  const std::array<double, 3> ey{-s1, c1, 0.0}, ex{c1 * c2, s1 * c2, -s2};
  // Their time derivatives.
  const std::array<double, 3> ey_d{-c1 * d1, -s1 * d1, 0.0};
  const std::array<double, 3> ex_d{-s1 * d1 * c2 - c1 * s2 * d2, c1 * d1 * c2 - s1 * s2 * d2, -c2 * d2};
  for (int i = 0; i < 3; ++i) {
    const double ez = i == 2 ? 1.0 : 0.0;
    s.p[i] = c.x[i];
    s.v[i] = c.xd[i];
    s.vdot[i] = c.xdd[i];
    s.omega[i] = d1 * ez + d2 * ey[i] + d3 * ex[i];
    s.omegadot[i] = a1 * ez + a2 * ey[i] + d2 * ey_d[i] + a3 * ex[i] + d3 * ex_d[i];
  }
  return s;
}

inline platform_state evaluate(const trajectory_description& tr, double t) {
  return platform_state_from_coordinates(evaluate_coordinates(tr, t));
}

// Trajectories A and B of the paper (mepam-model.md section 8).
inline trajectory_description paper_trajectory(char which) {
  const double pi = 3.14159265358979323846;
  trajectory_description tr;
  tr.duration = 10.0;
  tr.samples = 201;
  tr.offset = {0, 0, 0.26, 0, 0, 0};
  tr.amplitude = {0.05, 0.04, 0.07, pi / 4, pi / 6, pi / 5};
  tr.phase = {0, 0, 3 * pi / 2, 0, 0, 0};
  if (which == 'A')
    tr.n = {6, 4, 4, 4, 2, 6};
  else if (which == 'B')
    tr.n = {4, 6, 6, 2, 6, 4};
  else
    throw std::invalid_argument(std::string("unknown paper trajectory '") + which + "' (expected A or B)");
  return tr;
}

}  // namespace pkmdyn
