// x = J_M^T y without J_M^-1: the active joint forces x that balance a
// platform wrench y = [force; moment about P's origin] (in B).
//
// Leg i pushes on its vertex with F_i = J_3i^-T [x_i; 0], a force with no
// component along the velocity column c_i of its passive joint (the passive
// joint does no work). Where c_i keeps a constant direction in B (MEPaM: the
// prismatic axis, parallel to the base axis), F_i = a_i u_i + b_i w_i in a
// constant basis of the plane normal to c_i, and the balance
//     sum_i [F_i; rho_i x F_i] = y
// has a constant upper half. Three of the six unknowns are eliminated with
// numbers fixed at generation time, leaving a 3 x 3 system whose matrix is
// linear in the rho_i, solved by its adjugate; then x_i = active rows of
// J_3i^T F_i. The basis is taken in the leg's axis frame A (axis_jacobian),
// on the axes of A normal to c_i where there are two, so F_i has no
// constants there and x_i reads J_3i in A, where it has its zeros. The 3 x 3
// determinant vanishes exactly where J_M^-1 loses rank (a true parallel
// singularity, never a pivot of an elimination order), and J_3i is never
// inverted.
#pragma once

#include <optional>
#include <vector>

#include "pkmdyn/generator/kinematics.hpp"

namespace pkmdyn::gen {

class structured_jm_transpose {
 public:
  // nullopt unless every leg has one passive joint whose column of J_3i
  // (in the leg's axis frame, `J`) is a constant and the mechanism has six
  // active joints.
  // det_threshold.value > 0 guards |det| with status_parallel_singular.
  static std::optional<structured_jm_transpose> build(program& p, const sym_mechanism& m,
                                                      const std::vector<axis_jacobian>& J,
                                                      const std::vector<vec3>& rho, guard_threshold det_threshold);
  // J_M^T y (active joints, legs in order, KK order).
  std::array<ex, 6> apply(program& p, const std::array<ex, 6>& y) const;
  // The determinant of the reduced 3 x 3 system.
  const ex& det() const { return det_; }

 private:
  struct unknown {
    int leg = 0;
    std::array<double, 3> basis{};  // in B
    std::array<double, 3> local{};  // the same in the leg's axis frame
  };
  std::vector<mat3> J_;  // J_3i in the legs' axis frames
  std::vector<vec3> rho_;
  std::vector<std::array<int, 3>> active_;  // per leg: active joint indices (-1 unused)
  std::array<unknown, 6> col_;              // unknowns: (a_i, b_i) leg by leg
  std::array<int, 3> piv_{}, rest_{};       // eliminated and kept unknowns
  double P_[3][3] = {}, Q_[3][3] = {};      // z_piv = P f + Q z_rest
  std::array<ex, 9> adj_;                   // adjugate of S (row-major)
  ex det_, inv_det_;
};

}  // namespace pkmdyn::gen
