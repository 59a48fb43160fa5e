// Uses the installed pkmdyn: the generated MEPaM pipeline at the home pose, the
// runtime's inverse geometry on a MEPaM description built here and, built with
// CMake (PKMDYN_CONSUMER_API), the library: load the installed config, derive
// the pipeline, evaluate it interpreted. Exit 0 on success.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Core>

#include "mepam_fixed.hpp"
#include "pkmdyn/description.hpp"
#include "pkmdyn/kinematics.hpp"
#ifdef PKMDYN_CONSUMER_API
#include "pkmdyn/api.hpp"
#endif

// The C entry points of the installed library, declared by their C header.
#include "mepam_fixed_capi.h"

namespace {

constexpr double pi = 3.14159265358979323846;

pkmdyn::angle pi_angle(long num, long den) {
  pkmdyn::angle a;
  a.value = pi * static_cast<double>(num) / static_cast<double>(den);
  a.pi_num = num;
  a.pi_den = den;
  return a;
}

// MEPaM's geometry (configs/mepam.yaml); inertia is not needed for the geometry.
pkmdyn::mechanism_description mepam_geometry() {
  pkmdyn::mechanism_description m;
  m.name = "mepam";
  const std::array<pkmdyn::angle, 3> gammas{pi_angle(1, 2), pi_angle(7, 6), pi_angle(11, 6)};
  for (int i = 0; i < 3; ++i) {
    pkmdyn::leg_description leg;
    leg.name = std::to_string(i + 1);
    leg.elbow = 1;
    leg.motors = {1, 0, 1, 1};
    pkmdyn::joint_description j1, j2, j3;
    j1.type = pkmdyn::joint_type::revolute;
    j1.active = true;
    j1.gamma = gammas[i];
    j1.b = 0.11;
    j1.alpha = pi_angle(1, 2);
    j1.r = 0.167;
    j2.type = pkmdyn::joint_type::revolute;
    j2.active = true;
    j2.d = 0.137;
    j3.type = pkmdyn::joint_type::prismatic;
    j3.alpha = pi_angle(1, 1);
    j3.d = 0.1375;
    j3.range = std::array<double, 2>{0.0, 0.25};
    leg.joints = {j1, j2, j3};
    leg.bodies.resize(3);
    for (auto& b : leg.bodies) b.m = 1.0;
    m.legs.push_back(leg);
  }
  const double d3 = 0.052, psi = pi / 6;
  m.vertices = {{d3, 0, 0}, {-d3 * std::sin(psi), d3 * std::cos(psi), 0}, {-d3 * std::sin(psi), -d3 * std::cos(psi), 0}};
  return m;
}

int failures = 0;
void check(bool ok, const char* what, double got, double want) {
  std::printf("%s %s: %.17g (expected %.17g)\n", ok ? "ok  " : "FAIL", what, got, want);
  if (!ok) ++failures;
}

}  // namespace

int main() {
  // Home pose: R = I, p = (0, 0, 0.26), at rest, no external wrench.
  const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double p[3] = {0, 0, 0.26};
  const double zero3[3] = {0, 0, 0};
  const double wrench[6] = {0, 0, 0, 0, 0, 0};
  double q[9], lambda[6], tau[6];
  const int status =
      pkmdyn::mepam::fixed::pipeline_ki_full<double>(R, p, zero3, zero3, zero3, zero3, wrench, q, lambda, tau);
  check(status == 0, "pipeline_ki_full status", status, 0);
  if (status != 0) return 1;
  check(std::abs(q[2] - 0.115) < 1e-12, "l_1 = q[2]", q[2], 0.115);
  bool finite = true;
  for (double t : tau) finite = finite && std::isfinite(t);
  check(finite, "motor torques finite (tau[0] shown)", tau[0], tau[0]);

  // The compiled library (libpkmdyn_generated_mepam) gives the same answer.
  double q_lib[9], lambda_lib[6], tau_lib[6];
  const int status_lib = pkmdyn_mepam_pipeline_ki_full(R, p, zero3, zero3, zero3, zero3, wrench, q_lib, lambda_lib, tau_lib);
  check(status_lib == 0, "library pkmdyn_mepam_pipeline_ki_full status", status_lib, 0);
  double diff = 0.0;
  for (int k = 0; k < 6; ++k) diff = std::max(diff, std::abs(tau_lib[k] - tau[k]));
  for (int k = 0; k < 9; ++k) diff = std::max(diff, std::abs(q_lib[k] - q[k]));
  check(status_lib == 0 && diff < 1e-12, "max |library - header|", diff, 0.0);

  // The runtime's inverse geometry agrees with the generated one.
  const pkmdyn::mechanism_description m = mepam_geometry();
  const std::vector<Eigen::Vector3d> qr =
      pkmdyn::runtime::inverse_geometry(m, pkmdyn::runtime::rotation_matrix({1, 0, 0, 0, 1, 0, 0, 0, 1}),
                                        Eigen::Vector3d(0, 0, 0.26));
  double worst = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(qr[i][j] - q[3 * i + j]));
  check(worst < 1e-12, "max |q_runtime - q_generated|", worst, 0.0);

#ifdef PKMDYN_CONSUMER_API
  // The library derives the same function from the installed config and its
  // interpreter gives the compiled numbers.
  const auto mech = pkmdyn::api::mechanism::load(PKMDYN_CONFIG);
  const pkmdyn::api::model f = pkmdyn::api::derive(
      mech, {pkmdyn::gen::function_scope::pipeline, pkmdyn::gen::function_method::ki, pkmdyn::gen::parameter_set::full,
             pkmdyn::gen::emission_mode::fixed});
  std::vector<std::vector<double>> in = {std::vector<double>(R, R + 9), std::vector<double>(p, p + 3),
                                         std::vector<double>(3, 0.0), std::vector<double>(3, 0.0),
                                         std::vector<double>(3, 0.0), std::vector<double>(3, 0.0),
                                         std::vector<double>(6, 0.0)},
                                  out;
  const int status_api = f.evaluate(in, out);
  check(status_api == 0, "api pipeline_ki_full status", status_api, 0);
  double gap = 0.0;
  const std::vector<double>& tau_api = out[f.output_index("tau")];
  for (int k = 0; k < 6; ++k) gap = std::max(gap, std::abs(tau_api[k] - tau[k]));
  check(status_api == 0 && gap < 1e-12 * (1 + std::abs(tau[0])), "max |interpreted - compiled| tau", gap, 0.0);
#endif
  return failures == 0 ? 0 : 1;
}
