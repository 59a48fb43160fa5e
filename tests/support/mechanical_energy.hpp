// Total mechanical energy of a mechanism from the bodies' own poses and
// twists, and its time derivative by finite differences: the power-balance
// checks' independent side (shared by dynamics_test and legs_test).
#pragma once

#include <Eigen/Dense>

#include "pkmdyn/description.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/state.hpp"

namespace pkmdyn::test {

// Total kinetic + potential energy from the bodies' own poses and twists
// (runtime KK frames, the body twists composed from the joint rates), with the
// inertial parameters about each frame origin.
inline double own_energy(const mechanism_description& m, const mechanism_state& s) {
  const Eigen::Vector3d g(m.gravity[0], m.gravity[1], m.gravity[2]);
  auto body_energy = [&](const body_description& b, const Eigen::Matrix3d& R, const Eigen::Vector3d& o,
                         const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
    const Eigen::Matrix3d J = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(b.J.data());
    const Eigen::Vector3d c = R * Eigen::Vector3d(b.ms[0], b.ms[1], b.ms[2]);
    const double kinetic = 0.5 * b.m * v.squaredNorm() + v.dot(w.cross(c)) + 0.5 * w.dot(R * J * R.transpose() * w);
    const double potential = -b.m * g.dot(o) - g.dot(c);
    return kinetic + potential;
  };
  double e = 0.0;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const Eigen::Vector3d q(s.legs[i].q[0], s.legs[i].q[1], s.legs[i].q[2]);
    const auto frames = runtime::leg_frames(m, static_cast<int>(i), q);
    for (std::size_t j = 0; j < 3; ++j) {
      const Eigen::Vector3d oj = frames[j].translation();
      Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k <= j; ++k) {
        const Eigen::Vector3d zk = frames[k].linear().col(2);
        const double rate = s.legs[i].qd[k];
        if (m.legs[i].joints[k].type == joint_type::revolute) {
          w += zk * rate;
          v += zk.cross(oj - frames[k].translation()) * rate;
        } else {
          v += zk * rate;
        }
      }
      e += body_energy(m.legs[i].bodies[j], frames[j].linear(), oj, v, w);
    }
  }
  const auto& ps = s.platform;
  e += body_energy(m.platform, runtime::rotation_matrix(ps.R), runtime::to_vector(ps.p), runtime::to_vector(ps.v),
                   runtime::to_vector(ps.omega));
  return e;
}

// 8th-order central first difference.
template <class F>
inline double derivative(F&& f, double t, double h) {
  static const double c[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  double d = 0.0;
  for (int j = 1; j <= 4; ++j) d += c[j - 1] * (f(t + j * h) - f(t - j * h));
  return d / h;
}

}  // namespace pkmdyn::test
