// Tests of the runtime's numeric kinematics (runtime/include/pkmdyn/kinematics.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pkmdyn/kinematics.hpp"

using namespace pkmdyn;
using namespace pkmdyn::runtime;

namespace {

constexpr double pi = 3.14159265358979323846;

angle pi_angle(long num, long den) {
  angle a;
  a.value = pi * static_cast<double>(num) / static_cast<double>(den);
  a.exact = true;
  a.pi_num = num;
  a.pi_den = den;
  return a;
}

// MEPaM from mepam-model.md section 2, built in code (no YAML loader needed).
mechanism_description mepam() {
  mechanism_description m;
  m.name = "mepam";
  const long gamma_num[3] = {1, 7, 11}, gamma_den[3] = {2, 6, 6};
  for (int i = 0; i < 3; ++i) {
    leg_description l;
    l.name = std::to_string(i + 1);
    l.elbow = 1;
    joint_description j1, j2, j3;
    j1.type = joint_type::revolute;
    j1.active = true;
    j1.gamma = pi_angle(gamma_num[i], gamma_den[i]);
    j1.b = 0.11;
    j1.alpha = pi_angle(1, 2);
    j1.d = 0.0;
    j1.r = 0.167;
    j2.type = joint_type::revolute;
    j2.active = true;
    j2.d = 0.137;
    j3.type = joint_type::prismatic;
    j3.active = false;
    j3.alpha = pi_angle(1, 1);
    j3.d = 0.1375;
    l.joints = {j1, j2, j3};
    l.bodies.resize(3);  // inertia does not matter for kinematics
    l.motors = {1, 0, 1, 1};
    m.legs.push_back(l);
  }
  const double d3 = 0.052, psi = pi / 6;
  m.vertices = {{d3, 0, 0}, {-d3 * std::sin(psi), d3 * std::cos(psi), 0}, {-d3 * std::sin(psi), -d3 * std::cos(psi), 0}};
  m.home = std::array<double, 6>{0, 0, 0.26, 0, 0, 0};
  return m;
}

platform_state pose_state(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  platform_state s;
  s.R = row_major(R);
  s.p = to_array(p);
  return s;
}

Eigen::Matrix3d zyx(double phi1, double phi2, double phi3) {
  return (Eigen::AngleAxisd(phi1, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(phi2, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi3, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// 8th-order central difference of a vector function of one variable at 0.
Eigen::VectorXd fd8(const std::function<Eigen::VectorXd(double)>& f, double h) {
  const double c[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  Eigen::VectorXd d = Eigen::VectorXd::Zero(f(0).size());
  for (int k = 1; k <= 4; ++k) d += c[k - 1] * (f(k * h) - f(-k * h));
  return d / h;
}

// Active joint values (beta_ia, beta_ib of every leg) of a MEPaM pose.
Eigen::VectorXd active_q(const mechanism_description& m, const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  const auto q = inverse_geometry(m, R, p);
  Eigen::VectorXd a(6);
  for (int i = 0; i < 3; ++i) a.segment<2>(2 * i) = q[static_cast<std::size_t>(i)].head<2>();
  return a;
}

struct csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int col(const std::string& n) const {
    const auto it = std::find(names.begin(), names.end(), n);
    REQUIRE(it != names.end());
    return static_cast<int>(it - names.begin());
  }
};

csv read_csv(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  csv c;
  std::string line, cell;
  std::getline(in, line);
  std::istringstream hs(line);
  while (std::getline(hs, cell, ',')) c.names.push_back(cell);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::vector<double> row;
    while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
    REQUIRE(row.size() == c.names.size());
    c.rows.push_back(row);
  }
  return c;
}

// For every column: max_t |got - ref| / max_t |ref| (interfaces.md's comparison).
double column_error(const std::vector<Eigen::VectorXd>& got, const std::vector<Eigen::VectorXd>& ref) {
  const Eigen::Index n = ref.front().size();
  double worst = 0;
  for (Eigen::Index c = 0; c < n; ++c) {
    double num = 0, den = 0;
    for (std::size_t s = 0; s < ref.size(); ++s) {
      num = std::max(num, std::abs(got[s](c) - ref[s](c)));
      den = std::max(den, std::abs(ref[s](c)));
    }
    worst = std::max(worst, num / den);
  }
  return worst;
}

kinematics_error expect_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const kinematics_error& e) {
    return e;
  }
  FAIL("no kinematics_error thrown");
  throw;  // unreachable
}

}  // namespace

TEST_CASE("kk_transform is the product of the six elementary transforms", "[kinematics]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int n = 0; n < 200; ++n) {
    joint_description j;
    j.type = n % 2 ? joint_type::revolute : joint_type::prismatic;
    j.gamma.value = u(rng);
    j.alpha.value = u(rng);
    j.theta.value = u(rng);
    j.b = u(rng);
    j.d = u(rng);
    j.r = u(rng);
    const double q = u(rng);
    const double theta = j.type == joint_type::revolute ? q : j.theta.value;
    const double r = j.type == joint_type::revolute ? j.r : q;
    const Eigen::Isometry3d ref = Eigen::AngleAxisd(j.gamma.value, Eigen::Vector3d::UnitZ()) *
                                  Eigen::Translation3d(0, 0, j.b) *
                                  Eigen::AngleAxisd(j.alpha.value, Eigen::Vector3d::UnitX()) *
                                  Eigen::Translation3d(j.d, 0, 0) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
                                  Eigen::Translation3d(0, 0, r);
    REQUIRE((kk_transform(j, q).matrix() - ref.matrix()).norm() < 1e-13);
  }
  // Multiples of pi/2 give exact structural zeros.
  joint_description j;
  j.gamma = pi_angle(1, 2);
  j.alpha = pi_angle(1, 2);
  const Eigen::Matrix3d R = kk_transform(j, 0).linear();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) CHECK((R(a, b) == 0.0 || std::abs(R(a, b)) == 1.0));
}

TEST_CASE("MEPaM home pose check values", "[kinematics]") {
  const auto m = mepam();
  for (const auto& l : m.legs) REQUIRE(has_closed_form(l));
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d p(0, 0, 0.26);
  const auto q = inverse_geometry(m, R, p);
  const auto f = leg_frames(m, 0, q[0]);
  CHECK((f[0].translation() - Eigen::Vector3d(0.167, 0, 0.11)).norm() < 1e-15);
  CHECK((f[2].translation() - Eigen::Vector3d(0.052, 0, 0.26)).norm() < 1e-15);
  CHECK(q[0][2] == Approx(0.115).epsilon(1e-13));
  CHECK(std::sin(q[0][1]) > 0);  // elbow +1
  // The three legs are the same arm rotated by 120 degrees.
  for (int i = 1; i < 3; ++i) CHECK((q[static_cast<std::size_t>(i)] - q[0]).norm() < 1e-13);
}

TEST_CASE("loop closure holds after the IGM on random poses, both elbows", "[kinematics]") {
  for (int elbow : {1, -1}) {
    auto m = mepam();
    for (auto& l : m.legs) l.elbow = elbow;
    std::mt19937 rng(elbow > 0 ? 1234 : 4321);
    std::uniform_real_distribution<double> ux(-0.08, 0.08), uz(0.14, 0.36), ua(-0.9, 0.9);
    int ok = 0, tries = 0;
    double worst = 0;
    while (ok < 1500 && tries < 50000) {
      ++tries;
      const Eigen::Vector3d p(ux(rng), ux(rng), uz(rng));
      const Eigen::Matrix3d R = zyx(ua(rng), ua(rng), ua(rng));
      std::vector<Eigen::Vector3d> q;
      try {
        q = inverse_geometry(m, R, p);
      } catch (const kinematics_error&) {
        continue;
      }
      ++ok;
      for (int i = 0; i < 3; ++i) {
        const auto iu = static_cast<std::size_t>(i);
        const Eigen::Vector3d target = p + R * to_vector(m.vertices[iu]);
        worst = std::max(worst, (leg_vertex(m, i, q[iu]) - target).norm());
        REQUIRE(std::sin(q[iu][1]) * elbow > 0);
      }
    }
    INFO("elbow " << elbow << ": " << ok << " reachable poses of " << tries);
    REQUIRE(ok >= 1000);
    CHECK(worst < 1e-12);
    std::cout << "loop closure, elbow " << elbow << ": " << ok << " poses (of " << tries
              << " tried), max residual " << worst << " m\n";
  }
}

TEST_CASE("the IGM reproduces the reference data's joint values", "[kinematics]") {
  const auto m = mepam();
  for (char which : {'A', 'B'}) {
    const csv data = read_csv(std::string(PKMDYN_SOURCE_DIR) + "/tests/data/paper" + which + ".csv");
    const auto tr = paper_trajectory(which);
    REQUIRE(data.rows.size() == 201);
    const char* pose_cols[6] = {"px", "py", "pz", "phi1", "phi2", "phi3"};
    double worst_q = 0, worst_pose = 0;
    for (const auto& row : data.rows) {
      const double t = row[static_cast<std::size_t>(data.col("t"))];
      pose_coordinates c = evaluate_coordinates(tr, t);
      for (int k = 0; k < 6; ++k) {
        const double v = row[static_cast<std::size_t>(data.col(pose_cols[k]))];
        worst_pose = std::max(worst_pose, std::abs(v - c.x[static_cast<std::size_t>(k)]));
        c.x[static_cast<std::size_t>(k)] = v;  // the file's own pose
      }
      const auto q = inverse_geometry(m, platform_state_from_coordinates(c));
      for (int i = 0; i < 3; ++i) {
        const std::string leg = std::to_string(i + 1);
        const std::string names[3] = {"beta_" + leg + "a", "beta_" + leg + "b", "l_" + leg};
        for (int j = 0; j < 3; ++j) {
          const double ref = row[static_cast<std::size_t>(data.col(names[j]))];
          worst_q = std::max(worst_q, std::abs(q[static_cast<std::size_t>(i)][j] - ref));
        }
      }
    }
    std::cout << "reference " << which << ": max |q - q_ref| = " << worst_q << ", max pose difference "
              << worst_pose << "\n";
    CHECK(worst_pose < 1e-12);
    CHECK(worst_q < 1e-12);
  }
}

TEST_CASE("J_3i and J_M^-1 equal finite differences of the geometry along trajectories A and B", "[kinematics]") {
  const auto m = mepam();
  const double h = 1e-3;
  for (char which : {'A', 'B'}) {
    const auto tr = paper_trajectory(which);
    double worst_j = 0, worst_jinv = 0, worst_jm = 0;
    for (int s = 0; s < tr.samples; ++s) {
      const platform_state st = evaluate(tr, tr.time(s));
      const Eigen::Matrix3d R = rotation_matrix(st.R);
      const Eigen::Vector3d p = to_vector(st.p);
      const auto q = inverse_geometry(m, R, p);
      for (int i = 0; i < 3; ++i) {
        const auto iu = static_cast<std::size_t>(i);
        const Eigen::Matrix3d J = leg_jacobian(m, i, q[iu]);
        Eigen::Matrix3d Jfd, Jinv_fd;
        for (int k = 0; k < 3; ++k) {
          // Forward geometry along joint k, and the leg IGM along B's axis k.
          Jfd.col(k) = fd8([&](double e) -> Eigen::VectorXd { return leg_vertex(m, i, q[iu] + e * Eigen::Vector3d::Unit(k)); }, h);
          const Eigen::Vector3d x = leg_vertex(m, i, q[iu]);
          Jinv_fd.col(k) = fd8([&](double e) -> Eigen::VectorXd { return leg_inverse_geometry(m, i, x + e * Eigen::Vector3d::Unit(k)); }, h * 0.1);
        }
        worst_j = std::max(worst_j, (J - Jfd).norm() / J.norm());
        const Eigen::Matrix3d Jinv = J.inverse();
        worst_jinv = std::max(worst_jinv, (Jinv - Jinv_fd).norm() / Jinv.norm());
      }
      const Eigen::Matrix<double, 6, 6> jm = inverse_manipulator_jacobian(m, R, q);
      Eigen::Matrix<double, 6, 6> jm_fd;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
        jm_fd.col(k) = fd8([&](double x) { return active_q(m, R, p + x * e); }, h * 0.1);
        // omega in B: R(x) = exp(x hat(e)) R.
        jm_fd.col(k + 3) = fd8([&](double x) { return active_q(m, Eigen::AngleAxisd(x, e).toRotationMatrix() * R, p); }, h);
      }
      worst_jm = std::max(worst_jm, (jm - jm_fd).norm() / jm.norm());
    }
    std::cout << "trajectory " << which << ": rel. error J_3i " << worst_j << ", J_3i^-1 " << worst_jinv
              << ", J_M^-1 " << worst_jm << "\n";
    CHECK(worst_j < 1e-6);
    CHECK(worst_jinv < 1e-6);
    CHECK(worst_jm < 1e-6);
  }
}

TEST_CASE("(dJ_3i/dt) qdot equals the derivative of J_3i qdot along qdot", "[kinematics]") {
  const auto m = mepam();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 100; ++n) {
    const int leg = n % 3;
    const Eigen::Vector3d q(u(rng), 1.5 + u(rng), 0.1 + 0.05 * u(rng));
    const Eigen::Vector3d qd(u(rng), u(rng), u(rng));
    const Eigen::Vector3d bias = leg_bias_acceleration(m, leg, q, qd);
    const Eigen::Vector3d ref = fd8([&](double e) -> Eigen::VectorXd { return leg_jacobian(m, leg, q + e * qd) * qd; }, 1e-3);
    REQUIRE((bias - ref).norm() <= 1e-9 * std::max(1.0, ref.norm()));
  }
}

TEST_CASE("joint rates and accelerations equal finite differences of the IGM along A and B", "[kinematics]") {
  const auto m = mepam();
  for (char which : {'A', 'B'}) {
    const auto tr = paper_trajectory(which);
    std::vector<Eigen::VectorXd> q, qd, qdd, q_fd, qd_fd, qdd_fd;
    for (int s = 0; s < tr.samples; ++s) {
      const double t = tr.time(s);
      const mechanism_state a = solve_kinematics(m, evaluate(tr, t));
      const mechanism_state f = finite_difference_state(m, tr, t, 1e-2);
      Eigen::VectorXd v[6];
      for (auto& x : v) x.resize(9);
      for (int i = 0; i < 3; ++i) {
        const auto& la = a.legs[static_cast<std::size_t>(i)];
        const auto& lf = f.legs[static_cast<std::size_t>(i)];
        for (int j = 0; j < 3; ++j) {
          const auto ju = static_cast<std::size_t>(j);
          v[0](3 * i + j) = la.q[ju];
          v[1](3 * i + j) = la.qd[ju];
          v[2](3 * i + j) = la.qdd[ju];
          v[3](3 * i + j) = lf.q[ju];
          v[4](3 * i + j) = lf.qd[ju];
          v[5](3 * i + j) = lf.qdd[ju];
        }
      }
      q.push_back(v[0]);
      qd.push_back(v[1]);
      qdd.push_back(v[2]);
      q_fd.push_back(v[3]);
      qd_fd.push_back(v[4]);
      qdd_fd.push_back(v[5]);
      for (int k = 0; k < 9; ++k) REQUIRE(a.platform.R[static_cast<std::size_t>(k)] == f.platform.R[static_cast<std::size_t>(k)]);
    }
    const double eq = column_error(q, q_fd), ed = column_error(qd, qd_fd), edd = column_error(qdd, qdd_fd);
    std::cout << "trajectory " << which << ": rel. error vs finite differences: q " << eq << ", qdot " << ed
              << ", qddot " << edd << "\n";
    CHECK(eq == 0);
    CHECK(ed < 1e-6);
    CHECK(edd < 1e-6);
    // The default step gives the same to the same tolerance.
    const double t = 3.7;
    const mechanism_state a = solve_kinematics(m, evaluate(tr, t));
    const mechanism_state f = finite_difference_state(m, tr, t);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const auto iu = static_cast<std::size_t>(i), ju = static_cast<std::size_t>(j);
        CHECK(f.legs[iu].qd[ju] == Approx(a.legs[iu].qd[ju]).epsilon(1e-6).margin(1e-9));
        CHECK(f.legs[iu].qdd[ju] == Approx(a.legs[iu].qdd[ju]).epsilon(1e-6).margin(1e-6));
      }
  }
}

TEST_CASE("unreachable, leg-singular, out-of-range poses are errors that name the leg", "[kinematics]") {
  using Catch::Matchers::Contains;
  const auto m = mepam();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();

  SECTION("far above: every leg unreachable, the first is reported") {
    const auto e = expect_error([&] { inverse_geometry(m, I, Eigen::Vector3d(0, 0, 0.6)); });
    CHECK(e.kind == kinematic_failure::unreachable);
    CHECK(e.leg == 0);
    CHECK_THAT(e.what(), Contains("leg 1") && Contains("unreachable"));
    CHECK_THROWS_AS(margins(m, pose_state(I, Eigen::Vector3d(0, 0, 0.6))), kinematics_error);
  }

  SECTION("moving away from leg 2 makes leg 2 unreachable first") {
    const auto q = inverse_geometry(m, I, Eigen::Vector3d(0, 0, 0.26));
    const Eigen::Vector3d axis = leg_frames(m, 1, q[1])[0].linear().col(2);
    const Eigen::Vector3d dir = axis.cross(Eigen::Vector3d::UnitZ()).normalized();
    bool thrown = false;
    for (double sign : {1.0, -1.0}) {
      for (double s = 0; s < 0.5 && !thrown; s += 1e-3) {
        try {
          inverse_geometry(m, I, Eigen::Vector3d(0, 0, 0.26) + sign * s * dir);
        } catch (const kinematics_error& e) {
          thrown = true;
          INFO(e.what());
          CHECK(e.kind == kinematic_failure::unreachable);
          CHECK(e.leg == 1);
          CHECK_THAT(e.what(), Contains("leg 2"));
        }
      }
      if (thrown) break;
    }
    CHECK(thrown);
  }

  SECTION("fully stretched arm: leg singular") {
    // Leg 1 stretched (beta_b = 0) at some beta_a where legs 2 and 3 are reachable.
    bool found = false;
    for (double ba = -pi; ba < pi && !found; ba += 0.01) {
      const Eigen::Vector3d vertex = leg_vertex(m, 0, Eigen::Vector3d(ba, 0.0, 0.115));
      const Eigen::Vector3d p = vertex - to_vector(m.vertices[0]);
      if (p.z() < 0.15) continue;
      bool others = true;
      for (int i = 1; i < 3; ++i) {
        try {
          const Eigen::Vector3d qi = leg_inverse_geometry(m, i, p + to_vector(m.vertices[static_cast<std::size_t>(i)]));
          others = others && std::abs(std::sin(qi[1])) > 0.1;
        } catch (const kinematics_error&) {
          others = false;
        }
      }
      if (!others) continue;
      found = true;
      const auto e = expect_error([&] { inverse_geometry(m, I, p); });
      INFO(e.what());
      CHECK(e.kind == kinematic_failure::leg_singular);
      CHECK(e.leg == 0);
      CHECK_THAT(e.what(), Contains("leg 1") && Contains("singular"));
      const auto k = margins(m, pose_state(I, p));
      CHECK(k.branch_margin < 1e-6);
      CHECK(k.min_leg_sigma_ratio < m.limits.leg_condition);
      // Slightly beyond the stretched arm: unreachable, not NaN.
      const Eigen::Vector3d out = vertex + 1e-6 * (vertex - leg_frames(m, 0, Eigen::Vector3d(ba, 0, 0.115))[0].translation()).normalized();
      const auto e2 = expect_error([&] { inverse_geometry(m, I, out - to_vector(m.vertices[0])); });
      CHECK(e2.kind == kinematic_failure::unreachable);
      CHECK(e2.leg == 0);
    }
    CHECK(found);
  }

  SECTION("joint outside its range") {
    auto m2 = m;
    m2.legs[1].joints[2].range = std::array<double, 2>{0.02, 0.1};  // l = 0.115 at home
    const auto e = expect_error([&] { inverse_geometry(m2, I, Eigen::Vector3d(0, 0, 0.26)); });
    CHECK(e.kind == kinematic_failure::out_of_range);
    CHECK(e.leg == 1);
    CHECK_THAT(e.what(), Contains("leg 2") && Contains("range"));
    // A revolute range is met 2 pi away when it can be.
    auto m3 = m;
    const auto q = inverse_geometry(m, I, Eigen::Vector3d(0, 0, 0.26));
    m3.legs[0].joints[0].range = std::array<double, 2>{2 * pi - 1, 2 * pi + 1};
    const auto q3 = inverse_geometry(m3, I, Eigen::Vector3d(0, 0, 0.26));
    CHECK(q3[0][0] == Approx(q[0][0] + 2 * pi).epsilon(1e-14));
  }

  SECTION("parallel singular: a too strict condition limit") {
    auto m2 = m;
    m2.limits.parallel_condition = 1.0;
    const auto e = expect_error([&] { inverse_geometry(m2, I, Eigen::Vector3d(0, 0, 0.26)); });
    CHECK(e.kind == kinematic_failure::parallel_singular);
    CHECK(e.leg == -1);
  }
}

TEST_CASE("legs without a closed form are solved by Newton iterations", "[kinematics]") {
  const auto m = mepam();
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);

  SECTION("Newton agrees with the closed form on MEPaM legs") {
    const auto tr = paper_trajectory('A');
    for (int s = 0; s < tr.samples; s += 5) {
      const platform_state st = evaluate(tr, tr.time(s));
      const auto q = inverse_geometry(m, st);
      for (int i = 0; i < 3; ++i) {
        const auto iu = static_cast<std::size_t>(i);
        const Eigen::Vector3d seed = q[iu] + Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 0.02 * u(rng));
        const Eigen::Vector3d qn = leg_inverse_geometry_newton(m, i, leg_vertex(m, i, q[iu]), seed);
        REQUIRE((qn - q[iu]).norm() < 1e-11);
      }
    }
  }

  SECTION("a non-planar leg (alpha_2 != 0): loop closure and rates along trajectory A") {
    auto m2 = m;
    for (auto& l : m2.legs) {
      l.joints[1].alpha.value = 0.05;
      l.joints[1].alpha.exact = false;
      REQUIRE_FALSE(has_closed_form(l));
    }
    const auto tr = paper_trajectory('A');
    // Seeded from the planar mechanism's solution at t = 0, then from the previous sample.
    std::vector<Eigen::Vector3d> seed = inverse_geometry(m, evaluate(tr, 0.0));
    std::vector<Eigen::VectorXd> qd, qdd, qd_fd, qdd_fd;
    double worst = 0;
    for (int s = 0; s < tr.samples; ++s) {
      const double t = tr.time(s);
      const platform_state st = evaluate(tr, t);
      const mechanism_state a = solve_kinematics(m2, st, seed);
      const mechanism_state f = finite_difference_state(m2, tr, t, 1e-2, seed);
      Eigen::VectorXd v[4];
      for (auto& x : v) x.resize(9);
      for (int i = 0; i < 3; ++i) {
        const auto iu = static_cast<std::size_t>(i);
        const Eigen::Vector3d qi = to_vector(a.legs[iu].q);
        seed[iu] = qi;
        const Eigen::Vector3d target = to_vector(st.p) + rotation_matrix(st.R) * to_vector(m2.vertices[iu]);
        worst = std::max(worst, (leg_vertex(m2, i, qi) - target).norm());
        for (int j = 0; j < 3; ++j) {
          const auto ju = static_cast<std::size_t>(j);
          REQUIRE(a.legs[iu].q[ju] == f.legs[iu].q[ju]);
          v[0](3 * i + j) = a.legs[iu].qd[ju];
          v[1](3 * i + j) = a.legs[iu].qdd[ju];
          v[2](3 * i + j) = f.legs[iu].qd[ju];
          v[3](3 * i + j) = f.legs[iu].qdd[ju];
        }
      }
      qd.push_back(v[0]);
      qdd.push_back(v[1]);
      qd_fd.push_back(v[2]);
      qdd_fd.push_back(v[3]);
    }
    CHECK(worst < 1e-12);
    CHECK(column_error(qd, qd_fd) < 1e-6);
    CHECK(column_error(qdd, qdd_fd) < 1e-6);
  }

  SECTION("Newton from zeros reaches the home pose; far away it does not converge") {
    auto m2 = m;
    for (auto& l : m2.legs) l.joints[1].alpha.value = 0.05;
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    const auto q = inverse_geometry(m2, I, Eigen::Vector3d(0, 0, 0.26));
    for (int i = 0; i < 3; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      CHECK((leg_vertex(m2, i, q[iu]) - (Eigen::Vector3d(0, 0, 0.26) + to_vector(m2.vertices[iu]))).norm() < 1e-12);
    }
    const auto e = expect_error([&] { inverse_geometry(m2, I, Eigen::Vector3d(0, 0, 0.6)); });
    CHECK(e.kind == kinematic_failure::no_convergence);
    CHECK(e.leg == 0);
  }
}

TEST_CASE("margins along the paper's trajectories A and B", "[kinematics][report]") {
  const auto m = mepam();
  for (char which : {'A', 'B'}) {
    auto tr = paper_trajectory(which);
    tr.samples = 2001;  // finer than the paper's 201 to catch the extremes
    kinematic_margins worst{1e300, 1e300, 1e300, 0};
    double t_reach = 0, t_sin = 0, t_cond = 0;
    for (int s = 0; s < tr.samples; ++s) {
      const double t = tr.time(s);
      const auto k = margins(m, evaluate(tr, t));
      if (k.reach_margin < worst.reach_margin) worst.reach_margin = k.reach_margin, t_reach = t;
      if (k.branch_margin < worst.branch_margin) worst.branch_margin = k.branch_margin, t_sin = t;
      worst.min_leg_sigma_ratio = std::min(worst.min_leg_sigma_ratio, k.min_leg_sigma_ratio);
      if (k.jm_condition > worst.jm_condition) worst.jm_condition = k.jm_condition, t_cond = t;
      REQUIRE_NOTHROW(solve_kinematics(m, evaluate(tr, t)));
    }
    std::cout << std::setprecision(6) << "trajectory " << which << " (" << tr.samples << " samples): min reach margin "
              << worst.reach_margin << " (t = " << t_reach << "), min |sin beta_ib| " << worst.branch_margin
              << " (t = " << t_sin << "), min sigma ratio of J_3i " << worst.min_leg_sigma_ratio
              << ", max cond of scaled J_M^-1 " << worst.jm_condition << " (t = " << t_cond
              << ", length scale " << m.length_scale() << " m)\n";
    CHECK(worst.reach_margin > 0);
    CHECK(worst.min_leg_sigma_ratio > m.limits.leg_condition);
    CHECK(worst.jm_condition < m.limits.parallel_condition);
  }
}

#if __has_include("pkmdyn/generator/mechanism.hpp")
#include "pkmdyn/generator/mechanism.hpp"

TEST_CASE("configs/mepam.yaml gives the same kinematics as the in-code description", "[kinematics][config]") {
  const auto loaded = gen::load_mechanism(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
  const auto m = mepam();
  REQUIRE(loaded.legs.size() == 3);
  for (const auto& l : loaded.legs) REQUIRE(has_closed_form(l));
  CHECK(loaded.length_scale() == Approx(m.length_scale()).epsilon(1e-15));
  for (char which : {'A', 'B'}) {
    const auto tr = paper_trajectory(which);
    const csv data = read_csv(std::string(PKMDYN_SOURCE_DIR) + "/tests/data/paper" + which + ".csv");
    double worst = 0, worst_ref = 0;
    for (int s = 0; s < tr.samples; ++s) {
      const platform_state st = evaluate(tr, tr.time(s));
      const mechanism_state a = solve_kinematics(loaded, st);  // with the config's ranges
      const mechanism_state b = solve_kinematics(m, st);
      const auto& row = data.rows[static_cast<std::size_t>(s)];
      for (int i = 0; i < 3; ++i) {
        const auto iu = static_cast<std::size_t>(i);
        const std::string leg = std::to_string(i + 1);
        const std::string names[3] = {"beta_" + leg + "a", "beta_" + leg + "b", "l_" + leg};
        for (int j = 0; j < 3; ++j) {
          const auto ju = static_cast<std::size_t>(j);
          worst = std::max({worst, std::abs(a.legs[iu].q[ju] - b.legs[iu].q[ju]),
                            std::abs(a.legs[iu].qd[ju] - b.legs[iu].qd[ju]),
                            std::abs(a.legs[iu].qdd[ju] - b.legs[iu].qdd[ju])});
          worst_ref = std::max(worst_ref, std::abs(a.legs[iu].q[ju] - row[static_cast<std::size_t>(data.col(names[j]))]));
        }
      }
    }
    CHECK(worst < 1e-12);
    CHECK(worst_ref < 1e-12);
  }
}
#endif
