// Tests of the direct geometric model (runtime/include/pkmdyn/forward_geometry.hpp):
// it inverts the runtime's inverse geometry on random poses and along the paper's
// trajectories, keeps the assembly mode, fails loudly, and platform_twist
// inverts J_M^-1.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pkmdyn/forward_geometry.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/trajectory.hpp"

using namespace pkmdyn;
using namespace pkmdyn::runtime;

namespace {

using vector6 = Eigen::Matrix<double, 6, 1>;

const mechanism_description& mepam() {
  static const mechanism_description m = gen::load_mechanism(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
  return m;
}

Eigen::Matrix3d zyx(double phi1, double phi2, double phi3) {
  return (Eigen::AngleAxisd(phi1, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(phi2, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi3, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Rotation angle (rad) between two orientations.
double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

double max_leg_difference(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return d;
}

std::vector<int> elbows_of(const std::vector<Eigen::Vector3d>& q) {
  std::vector<int> e;
  for (const auto& qi : q) e.push_back(std::sin(qi[1]) > 0 ? 1 : -1);
  return e;
}

// Expects a kinematics_error of `kind` whose message contains `text`.
template <class F>
void require_failure(F&& f, kinematic_failure kind, const std::string& text) {
  try {
    f();
    FAIL("no kinematics_error thrown (expected one containing \"" << text << "\")");
  } catch (const kinematics_error& e) {
    INFO(e.what());
    CHECK(e.kind == kind);
    CHECK(std::string(e.what()).find(text) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("forward geometry returns the IGM's pose on random poses, mixed elbows", "[forward_geometry]") {
  // Poses drawn as in runtime_kinematics_test (box around home, ZYX angles up to
  // 0.9 rad), each leg's elbow at random; seed a few mm and degrees away.
  const mechanism_description& m = mepam();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> ux(-0.08, 0.08), uz(0.14, 0.36), ua(-0.9, 0.9);
  std::uniform_real_distribution<double> dp(-0.003, 0.003), da(-0.05, 0.05);  // m, rad (~3 degrees)
  std::bernoulli_distribution flip(0.3);
  int ok = 0, tries = 0, worst_iterations = 0;
  double worst_p = 0, worst_R = 0, worst_q = 0, worst_residual = 0;
  while (ok < 1200 && tries < 50000) {
    ++tries;
    mechanism_description mixed = m;
    for (auto& l : mixed.legs) l.elbow = flip(rng) ? -1 : 1;
    const Eigen::Vector3d p(ux(rng), ux(rng), uz(rng));
    const Eigen::Matrix3d R = zyx(ua(rng), ua(rng), ua(rng));
    const Eigen::Vector3d p_seed = p + Eigen::Vector3d(dp(rng), dp(rng), dp(rng));
    const Eigen::Vector3d w(da(rng), da(rng), da(rng));
    const Eigen::Matrix3d R_seed = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * R;
    std::vector<Eigen::Vector3d> q, q_seed;
    try {
      q = inverse_geometry(mixed, R, p);
      q_seed = inverse_geometry(mixed, R_seed, p_seed);  // the seed's branch is the pose's
    } catch (const kinematics_error&) {
      continue;
    }
    ++ok;
    // The description passed keeps its own elbows (all +1): the branch comes from q_seed.
    const forward_geometry_result f = forward_geometry(m, active_joints(m, q), R_seed, p_seed, q_seed);
    worst_p = std::max(worst_p, (f.p - p).norm());
    worst_R = std::max(worst_R, angle_between(f.R, R));
    worst_q = std::max(worst_q, max_leg_difference(f.q, q));
    worst_residual = std::max(worst_residual, f.residual);
    worst_iterations = std::max(worst_iterations, f.iterations);
    REQUIRE(f.elbow == elbows_of(q));
    REQUIRE((f.residual <= 1e-13 || f.step <= 1e-13));  // one of the two stopping rules
    REQUIRE((f.R.transpose() * f.R - Eigen::Matrix3d::Identity()).norm() < 1e-14);
  }
  INFO(ok << " reachable poses of " << tries);
  REQUIRE(ok >= 1000);
  std::cout << "forward geometry, " << ok << " random poses: max |dp| " << worst_p << " m, max angle " << worst_R
            << " rad, max |dq| " << worst_q << ", max residual " << worst_residual << ", max iterations "
            << worst_iterations << "\n";
  CHECK(worst_p < 1e-10);
  CHECK(worst_R < 1e-10);
  CHECK(worst_q < 1e-10);
  // Measured: residual up to 1.7e-12 rad where a nearly singular leg (|sin beta_b|
  // ~ 0.01) amplifies the IGM's rounding; the step rule then stops the iterations.
  CHECK(worst_residual < 1e-11);
  // Measured: at most 6 iterations here (3 or 4 for 99% of the poses; 9 at most over
  // 95,000 poses of 20 seeds, all with |sin beta_b| < 0.015).
  CHECK(worst_iterations <= 8);
}

TEST_CASE("forward geometry tracks trajectories A and B from the previous sample", "[forward_geometry]") {
  const mechanism_description& m = mepam();
  for (char which : {'A', 'B'}) {
    const trajectory_description tr = paper_trajectory(which);
    const platform_state s0 = evaluate(tr, 0.0);
    forward_geometry_result prev;
    prev.R = rotation_matrix(s0.R);
    prev.p = to_vector(s0.p);
    prev.q = inverse_geometry(m, s0);
    int worst_iterations = 0;
    double worst_p = 0, worst_R = 0;
    for (int k = 1; k < tr.samples; ++k) {
      const platform_state s = evaluate(tr, tr.time(k));
      const auto q = inverse_geometry(m, s);
      const forward_geometry_result f = forward_geometry(m, active_joints(m, q), prev);
      worst_p = std::max(worst_p, (f.p - to_vector(s.p)).norm());
      worst_R = std::max(worst_R, angle_between(f.R, rotation_matrix(s.R)));
      worst_iterations = std::max(worst_iterations, f.iterations);
      REQUIRE(f.elbow == std::vector<int>{1, 1, 1});
      prev = f;
    }
    std::cout << "forward geometry along " << which << " (" << tr.samples << " samples): max |dp| " << worst_p
              << " m, max angle " << worst_R << " rad, max iterations " << worst_iterations << "\n";
    CHECK(worst_p < 1e-10);
    CHECK(worst_R < 1e-10);
    // Measured: at most 4 iterations (50 ms between samples, up to 5 mm and 0.05 rad).
    CHECK(worst_iterations <= 8);
  }
}

TEST_CASE("forward geometry refuses what it cannot solve", "[forward_geometry]") {
  const mechanism_description& m = mepam();
  const Eigen::Matrix3d R_home = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d p_home(0, 0, 0.26);
  const Eigen::Matrix3d R = zyx(0.7, -0.4, 0.5);
  const Eigen::Vector3d p(0.05, -0.04, 0.2);
  const vector6 target = active_joints(m, inverse_geometry(m, R, p));

  SECTION("a far seed with too few iterations") {
    forward_geometry_options o;
    o.max_iterations = 3;
    require_failure([&] { forward_geometry(m, target, R_home, p_home, {}, o); }, kinematic_failure::no_convergence,
                    "did not converge in 3 iterations: active-joint residual");
    // The same seed with the default budget walks there (step limit and halving).
    const forward_geometry_result f = forward_geometry(m, target, R_home, p_home);
    CHECK((f.p - p).norm() < 1e-10);
    CHECK(angle_between(f.R, R) < 1e-10);
    std::cout << "forward geometry from home to a far pose: " << f.iterations << " iterations\n";
  }

  SECTION("unreachable active values") {
    // Each leg's prismatic rod is horizontal (its axis is joint 1's), so the
    // active values fix the height of each vertex. Put the three at heights 0.21 m
    // apart: no platform of side 0.09 m fits, whatever the pose.
    const double heights[3] = {0.32, 0.11, -0.10}, offsets[3] = {0.0, 0.15, 0.0};
    std::vector<Eigen::Vector3d> q(3);
    for (int i = 0; i < 3; ++i) {
      const auto f1 = leg_frames(m, i, Eigen::Vector3d::Zero())[0];
      // A point in leg i's arm plane: radial distance 0.1 m, tangential offset, height.
      const Eigen::Vector3d radial = f1.linear().col(2);  // joint 1 axis, horizontal
      const Eigen::Vector3d tangential = Eigen::Vector3d::UnitZ().cross(radial);
      Eigen::Vector3d vertex = f1.translation() - 0.1 * radial + offsets[i] * tangential;
      vertex.z() = heights[i];
      q[static_cast<std::size_t>(i)] = leg_inverse_geometry(m, i, vertex);
      REQUIRE(std::abs(leg_vertex(m, i, q[static_cast<std::size_t>(i)]).z() - heights[i]) < 1e-12);
    }
    const vector6 impossible = active_joints(m, q);
    require_failure([&] { forward_geometry(m, impossible, R_home, p_home); }, kinematic_failure::no_convergence,
                    "active-joint residual");
  }

  SECTION("a seed the inverse geometry refuses") {
    require_failure([&] { forward_geometry(m, target, R_home, Eigen::Vector3d(0, 0, 0.6)); },
                    kinematic_failure::unreachable, "forward geometry: seed pose: leg");
  }

  SECTION("a seed that is not finite") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Eigen::Matrix3d R_nan = R_home;
    R_nan(1, 2) = nan;
    for (const auto& [Rs, ps] : {std::pair{R_home, Eigen::Vector3d(0, nan, 0.26)}, std::pair{R_nan, p_home}})
      CHECK_THROWS_WITH(forward_geometry(m, target, Rs, ps),
                        "forward geometry: the seed pose (R, p) is not finite");
    std::vector<Eigen::Vector3d> q_nan(3, Eigen::Vector3d::Zero());
    q_nan[1].x() = nan;
    CHECK_THROWS_WITH(forward_geometry(m, target, R_home, p_home, q_nan),
                      "forward geometry: the seed joint values are not finite");
  }

  SECTION("a parallel-singular seed") {
    mechanism_description strict = m;
    strict.limits.parallel_condition = 1.0;  // every pose counts as singular
    require_failure([&] { forward_geometry(strict, target, R_home, p_home); }, kinematic_failure::parallel_singular,
                    "forward geometry: seed pose: parallel singular");
  }
}

TEST_CASE("platform_twist inverts J_M^-1 and gives the trajectory's twist", "[forward_geometry]") {
  const mechanism_description& m = mepam();
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_inverse = 0, worst_trajectory = 0;
  const trajectory_description tr = paper_trajectory('A');
  for (int k = 0; k < tr.samples; ++k) {
    const platform_state s = evaluate(tr, tr.time(k));
    const mechanism_state ms = solve_kinematics(m, s);
    std::vector<Eigen::Vector3d> q, qd;
    for (const auto& l : ms.legs) {
      q.push_back(to_vector(l.q));
      qd.push_back(to_vector(l.qd));
    }
    const Eigen::Matrix3d R = rotation_matrix(s.R);
    const Eigen::Matrix<double, 6, 6> jm_inv = inverse_manipulator_jacobian(m, R, q);
    // Random active rates (rad/s): J_M^-1 of the returned twist gives them back.
    vector6 qd_a;
    for (int j = 0; j < 6; ++j) qd_a[j] = u(rng);
    const vector6 t = platform_twist(m, R, q, qd_a);
    worst_inverse = std::max(worst_inverse, (jm_inv * t - qd_a).norm() / qd_a.norm());
    // The trajectory's active rates give back its analytic twist.
    vector6 t_ref;
    t_ref << to_vector(s.v), to_vector(s.omega);
    const vector6 t_traj = platform_twist(m, R, q, active_joints(m, qd));
    worst_trajectory = std::max(worst_trajectory, (t_traj - t_ref).norm() / t_ref.norm());
  }
  std::cout << "platform_twist: |J_M^-1 t - qd| / |qd| <= " << worst_inverse << ", against the trajectory's twist "
            << worst_trajectory << "\n";
  CHECK(worst_inverse < 1e-12);
  CHECK(worst_trajectory < 1e-12);

  mechanism_description strict = m;
  strict.limits.parallel_condition = 1.0;
  const auto q0 = inverse_geometry(m, evaluate(tr, 0.0));
  require_failure([&] { platform_twist(strict, Eigen::Matrix3d::Identity(), q0, vector6::Ones()); },
                  kinematic_failure::parallel_singular, "platform twist: parallel singular");
}
