// The MuJoCo baseline timed fairly (issue 12 item 3): the inverse dynamics of a
// parallel robot from MuJoCo's own stages on the reference model, with the
// cheapest correct solve on fixed-size matrices and no allocation in the loop.
//
//   stage 1  qpos, qvel, qacc written, mj_kinematics
//   stage 2  mj_comPos
//   stage 3  mj_comVel
//   stage 4  mj_rne (flg_acc = 1): f = M qacc + c (the model has no passive
//            forces and the samples no external wrench, so f is all there is)
//   stage 5  the loop Jacobians J_c = J(tip site) - J(vertex site), mj_jacSite
//   stage 6  the solve of S^T lambda + J_c^T mu = f: the 6 active rows only
//            give lambda, so mu comes from the 3L passive and platform rows (a
//            3L x 3L LU with partial pivoting), then lambda = f_a - (J_c^T mu)_a
//
// Legs is the leg count (3 for MEPaM, 6 for the Gough-Stewart platform); the
// tree has 3 dofs a leg and 6 for the platform.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>

#include "pkmdyn/reference_mujoco.hpp"
#include "pkmdyn/state.hpp"

namespace pkmdyn::bench {

template <int Legs>
class mujoco_baseline {
 public:
  static constexpr int nv = 3 * Legs + 6, nmu = 3 * Legs;
  using vector_nv = Eigen::Matrix<double, nv, 1>;
  using jacobian = Eigen::Matrix<double, 3, nv, Eigen::RowMajor>;  // MuJoCo's layout

  // The reference's compiled model, and the states to cycle over (written
  // into qpos, qvel, qacc the way the reference writes them).
  mujoco_baseline(reference::mujoco_reference& ref, const mechanism_description& mech,
                  const std::vector<mechanism_state>& states)
      : m_(ref.model()), d_(mj_makeData(m_)) {
    if (m_->nv != nv || static_cast<int>(mech.legs.size()) != Legs)
      throw std::invalid_argument("mujoco_baseline: the model is not of " + std::to_string(Legs) + " legs");
    for (int k = 0; k < nv; ++k)
      if (m_->dof_damping[k] != 0 || m_->dof_armature[k] != 0 || m_->dof_frictionloss[k] != 0)
        throw std::invalid_argument("mujoco_baseline: the model has passive forces");
    for (int i = 0, a = 0; i < Legs; ++i) {
      tip_[i] = ref.tip_site(static_cast<std::size_t>(i));
      vertex_[i] = ref.vertex_site(static_cast<std::size_t>(i));
      for (int j = 0; j < 3; ++j)
        (mech.legs[i].joints[j].active ? active_[a++] : other_[passive_++]) = ref.dof(i, j);
    }
    for (int k = 0; k < 6; ++k) other_[passive_ + k] = ref.platform_dof() + k;
    for (const auto& s : states) {
      if (s.wrench != std::array<double, 6>{}) throw std::invalid_argument("mujoco_baseline: a sample has a wrench");
      ref.set_state(s);
      const mjData* rd = ref.data();
      qpos_.emplace_back(rd->qpos, rd->qpos + m_->nq);
      qvel_.emplace_back(rd->qvel, rd->qvel + nv);
      qacc_.emplace_back(rd->qacc, rd->qacc + nv);
    }
  }
  ~mujoco_baseline() { mj_deleteData(d_); }
  mujoco_baseline(const mujoco_baseline&) = delete;
  mujoco_baseline& operator=(const mujoco_baseline&) = delete;

  std::size_t samples() const { return qpos_.size(); }

  // Stages 1..last on sample i; lambda is set when last = 6.
  void run(std::size_t i, int last, Eigen::Matrix<double, 6, 1>& lambda) {
    mju_copy(d_->qpos, qpos_[i].data(), m_->nq);
    mju_copy(d_->qvel, qvel_[i].data(), nv);
    mju_copy(d_->qacc, qacc_[i].data(), nv);
    mj_kinematics(m_, d_);
    if (last < 2) return;
    mj_comPos(m_, d_);
    if (last < 3) return;
    mj_comVel(m_, d_);
    if (last < 4) return;
    mj_rne(m_, d_, 1, f_.data());
    if (last < 5) return;
    for (int l = 0; l < Legs; ++l) {
      mj_jacSite(m_, d_, jt_.data(), nullptr, tip_[l]);
      mj_jacSite(m_, d_, jv_.data(), nullptr, vertex_[l]);
      jc_[l] = jt_ - jv_;
    }
    if (last < 6) return;
    for (int r = 0; r < nmu; ++r)
      for (int l = 0; l < Legs; ++l)
        for (int k = 0; k < 3; ++k) a_(r, 3 * l + k) = jc_[l](k, other_[r]);
    for (int r = 0; r < nmu; ++r) b_[r] = f_[other_[r]];
    lu_.compute(a_);
    mu_ = lu_.solve(b_);
    for (int k = 0; k < 6; ++k) {
      double s = f_[active_[k]];
      for (int l = 0; l < Legs; ++l)
        for (int c = 0; c < 3; ++c) s -= jc_[l](c, active_[k]) * mu_[3 * l + c];
      lambda[k] = s;
    }
  }

 private:
  const mjModel* m_;
  mjData* d_;
  std::array<int, Legs> tip_{}, vertex_{};
  std::array<int, 6> active_{};
  std::array<int, nmu> other_{};  // passive leg dofs, then the platform's six
  int passive_ = 0;
  std::vector<std::vector<double>> qpos_, qvel_, qacc_;
  vector_nv f_ = vector_nv::Zero();
  jacobian jt_ = jacobian::Zero(), jv_ = jacobian::Zero();
  std::array<jacobian, Legs> jc_{};
  Eigen::Matrix<double, nmu, nmu> a_;
  Eigen::Matrix<double, nmu, 1> b_, mu_;
  Eigen::PartialPivLU<Eigen::Matrix<double, nmu, nmu>> lu_{nmu};
};

}  // namespace pkmdyn::bench
