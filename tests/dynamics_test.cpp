// The inverse dynamic models against each other and against the independent
// MuJoCo reference (mepam-model.md section 4, interfaces.md sections 3-4):
//  - NOC (projection and dense) = KI, and both = MuJoCo, on trajectories A and
//    B and on seeded random reachable states, for configs/mepam.yaml and for a
//    perturbed config whose legs are not identical;
//  - a non-zero external wrench (KI = NOC = MuJoCo, and its share is -J_M^T w);
//  - base models = full models (chi_base = K chi);
//  - the paper's torques (tests/data/paper{A,B}.csv), through the compiled
//    pipelines and through the compiled idm_* fed by the runtime kinematics;
//  - power balance sum lambda . betadot = dE/dt and tau . thetadot = lambda . betadot;
//  - the regressor (D chi = lambda, D_b chi_b = lambda, D_KI = D_NOC);
//  - I_M symmetric positive definite, and I_M qddot_A = lambda(qd = 0) - lambda(qd = 0, qdd = 0).
//
// MuJoCo gets the platform state only and completes the leg state itself
// (reference::mujoco_reference::complete_state), so a wrong leg value, rate or
// acceleration of the runtime kinematics shows as a torque difference.
//
// Errors are "relative" in the sense of interfaces.md section 3: for each of the
// six columns, max over the samples of |got - ref| over max of |ref|; the figure
// printed and checked is the worst column.
//
// The compiled fixed-mode functions of generated/ are for configs/mepam.yaml; the
// perturbed config (and every inertia-mode check) goes through the generator's
// own IR interpreter (gen::build_function(...).ir.evaluate).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mepam_fixed.hpp"
#include "pkmdyn/description.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/generator/regressor.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "pkmdyn/state.hpp"
#include "pkmdyn/trajectory.hpp"
#include "support/mechanical_energy.hpp"
#include "support/random_states.hpp"
#include "support/reference_csv.hpp"

using namespace pkmdyn;
using test::derivative;
using test::own_energy;
namespace fx = pkmdyn::mepam::fixed;

namespace {

constexpr double pi = 3.14159265358979323846;
using vec6 = std::array<double, 6>;

// --- comparing profiles (interfaces.md section 3) ------------------------------

struct profile_error {
  std::array<double, 6> num{}, den{};
  void add(const vec6& got, const vec6& ref) {
    for (int k = 0; k < 6; ++k) {
      num[k] = std::max(num[k], std::abs(got[k] - ref[k]));
      den[k] = std::max(den[k], std::abs(ref[k]));
    }
  }
  template <class A, class B>
  void add_any(const A& got, const B& ref) {
    vec6 g, r;
    for (int k = 0; k < 6; ++k) {
      g[k] = got[k];
      r[k] = ref[k];
    }
    add(g, r);
  }
  double worst() const {
    double w = 0.0;
    for (int k = 0; k < 6; ++k) w = std::max(w, den[k] > 0 ? num[k] / den[k] : num[k]);
    return w;
  }
};

void report(const std::string& what, double err) {
  std::printf("[dynamics] %-72s %.3e\n", what.c_str(), err);
  std::fflush(stdout);
}

// --- states ----------------------------------------------------------------------

struct flat_state {
  std::array<double, 9> q{}, qd{}, qdd{}, R{};
  std::array<double, 3> p{}, v{}, omega{}, vdot{}, omegadot{};
  std::array<double, 6> wrench{};
};

flat_state flatten(const mechanism_state& s) {
  flat_state f;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      f.q[3 * i + j] = s.legs[i].q[j];
      f.qd[3 * i + j] = s.legs[i].qd[j];
      f.qdd[3 * i + j] = s.legs[i].qdd[j];
    }
  f.R = s.platform.R;
  f.p = s.platform.p;
  f.v = s.platform.v;
  f.omega = s.platform.omega;
  f.vdot = s.platform.vdot;
  f.omegadot = s.platform.omegadot;
  f.wrench = s.wrench;
  return f;
}

using idm_fn = int (*)(const double*, const double*, const double*, const double*, const double*, const double*,
                       const double*, const double*, const double*, const double*, double*);
using pipeline_fn = int (*)(const double*, const double*, const double*, const double*, const double*,
                            const double*, const double*, double*, double*, double*);

vec6 call_idm(idm_fn f, const mechanism_state& s) {
  const flat_state x = flatten(s);
  vec6 lambda{};
  const int status = f(x.q.data(), x.qd.data(), x.qdd.data(), x.R.data(), x.p.data(), x.v.data(), x.omega.data(),
                       x.vdot.data(), x.omegadot.data(), x.wrench.data(), lambda.data());
  REQUIRE(status == 0);
  return lambda;
}

struct pipeline_result {
  std::array<double, 9> q{};
  vec6 lambda{}, tau{};
};

pipeline_result call_pipeline(pipeline_fn f, const platform_state& ps, const vec6& wrench = {}) {
  pipeline_result r;
  const int status = f(ps.R.data(), ps.p.data(), ps.v.data(), ps.omega.data(), ps.vdot.data(), ps.omegadot.data(),
                       wrench.data(), r.q.data(), r.lambda.data(), r.tau.data());
  REQUIRE(status == 0);
  return r;
}

const std::map<std::string, idm_fn>& compiled_idm() {
  static const std::map<std::string, idm_fn> m = {
      {"idm_ki_full", &fx::idm_ki_full<double>},   {"idm_noc_full", &fx::idm_noc_full<double>},
      {"idm_noc_full_dense", &fx::idm_noc_full_dense<double>}, {"idm_ki_base", &fx::idm_ki_base<double>},
      {"idm_noc_base", &fx::idm_noc_base<double>}, {"idm_noc_base_dense", &fx::idm_noc_base_dense<double>}};
  return m;
}

const std::map<std::string, pipeline_fn>& compiled_pipelines() {
  static const std::map<std::string, pipeline_fn> m = {{"pipeline_ki_full", &fx::pipeline_ki_full<double>},
                                                       {"pipeline_noc_full", &fx::pipeline_noc_full<double>},
                                                       {"pipeline_ki_base", &fx::pipeline_ki_base<double>},
                                                       {"pipeline_noc_base", &fx::pipeline_noc_base<double>}};
  return m;
}

mechanism_state state_at(const mechanism_description& m, const trajectory_description& tr, double t) {
  return runtime::solve_kinematics(m, evaluate(tr, t));
}

std::vector<mechanism_state> trajectory_states(const mechanism_description& m, char which) {
  const trajectory_description tr = paper_trajectory(which);
  std::vector<mechanism_state> v;
  for (int s = 0; s < tr.samples; ++s) v.push_back(state_at(m, tr, tr.time(s)));
  return v;
}

using test::random_set;
using test::random_states;

// --- configs -----------------------------------------------------------------------

const mechanism_description& mepam_config() {
  static const mechanism_description m = gen::load_mechanism("configs/mepam.yaml");
  return m;
}

Eigen::Matrix3d small_rotation(std::mt19937& rng, double angle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  axis.normalize();
  return Eigen::AngleAxisd(angle * u(rng), axis).toRotationMatrix();
}

// A body perturbed physically: mass, centre of mass and the tensor about the
// centre of mass (scaled and turned: its principal moments keep the triangle
// inequality), recomposed about the frame origin.
body_description perturb_body(const body_description& b, std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Matrix3d J = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(b.J.data());
  Eigen::Vector3d s = Eigen::Vector3d(b.ms[0], b.ms[1], b.ms[2]) / b.m;
  auto shift = [](double m, const Eigen::Vector3d& c) {
    return Eigen::Matrix3d(m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose()));
  };
  const Eigen::Matrix3d Jc = J - shift(b.m, s);
  const Eigen::Matrix3d Q = small_rotation(rng, 0.2);
  const Eigen::Matrix3d Jc2 = (1.0 + size * u(rng)) * (Q * Jc * Q.transpose());
  const double m2 = b.m * (1.0 + size * u(rng));
  s += Eigen::Vector3d(u(rng), u(rng), u(rng)) * (0.002 + size * s.norm());
  const Eigen::Matrix3d J2 = Jc2 + shift(m2, s);
  body_description r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.J[3 * i + j] = 0.5 * (J2(i, j) + J2(j, i));
  for (int k = 0; k < 3; ++k) r.ms[k] = m2 * s[k];
  r.m = m2;
  return r;
}

// configs/mepam.yaml with every leg different: lengths (b, r of joint 1, d of
// joints 2 and 3, the vertex radius) and inertias perturbed by a few percent.
const mechanism_description& perturbed() {
  static const mechanism_description m = [] {
    mechanism_description p = mepam_config();
    p.name = "mepam_perturbed";
    p.source = "dynamics_test: perturbed configs/mepam.yaml";
    std::mt19937 rng(20160506);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double e = 0.04;
    for (std::size_t i = 0; i < p.legs.size(); ++i) {
      auto& j = p.legs[i].joints;
      j[0].b *= 1 + e * u(rng);
      j[0].r *= 1 + e * u(rng);
      j[1].d *= 1 + e * u(rng);
      j[2].d *= 1 + e * u(rng);
      const double k = 1 + e * u(rng);
      for (double& c : p.vertices[i]) c *= k;
      for (auto& b : p.legs[i].bodies) b = perturb_body(b, rng, 0.05);
    }
    p.platform = perturb_body(p.platform, rng, 0.05);
    for (const auto& leg : p.legs)
      for (const auto& b : leg.bodies) REQUIRE(gen::check_body(b).empty());
    REQUIRE(gen::check_body(p.platform).empty());
    return p;
  }();
  return m;
}

std::vector<double> standard_chi(const mechanism_description& m) { return m.standard_parameters(); }

// --- the generator's models, interpreted ---------------------------------------------

// Everything derived for one config, built once.
struct derived {
  const mechanism_description* mech = nullptr;
  gen::reference_values ref;
  gen::base_parameter_set base;
  gen::base_placement placement;
  std::vector<double> chi, chi_base;
  std::map<std::string, gen::model_function> fn;  // "<name>/<mode>"

  const gen::ir_function& ir(const std::string& name, gen::emission_mode mode) {
    const std::string key = name + (mode == gen::emission_mode::fixed ? "/fixed" : "/inertia");
    auto it = fn.find(key);
    if (it == fn.end()) it = fn.emplace(key, gen::build_function(*mech, name, mode, ref, &placement)).first;
    return it->second.ir;
  }
};

derived& derived_for(const mechanism_description& m) {
  static std::map<const mechanism_description*, std::unique_ptr<derived>> cache;
  auto& d = cache[&m];
  if (!d) {
    d = std::make_unique<derived>();
    d->mech = &m;
    d->ref = gen::compute_reference_values(m);
    d->base = gen::base_parameters_by_rules(m);
    d->placement = gen::placement_of(d->base);
    d->chi = standard_chi(m);
    d->chi_base = d->base.base_values(d->chi);
  }
  return *d;
}

// Inputs of an IR function, array by array in its own order, by name.
std::vector<std::vector<double>> ir_inputs(const gen::ir_function& f, const mechanism_state& s,
                                           const std::vector<double>* chi, const std::vector<double>* chi_base) {
  const flat_state x = flatten(s);
  std::vector<std::vector<double>> in;
  for (const auto& a : f.inputs) {
    auto put = [&](const auto& arr) { in.emplace_back(arr.begin(), arr.end()); };
    if (a.name == "q") put(x.q);
    else if (a.name == "qd") put(x.qd);
    else if (a.name == "qdd") put(x.qdd);
    else if (a.name == "R") put(x.R);
    else if (a.name == "p") put(x.p);
    else if (a.name == "v") put(x.v);
    else if (a.name == "omega") put(x.omega);
    else if (a.name == "vdot") put(x.vdot);
    else if (a.name == "omegadot") put(x.omegadot);
    else if (a.name == "wrench") put(x.wrench);
    else if (a.name == "chi" && chi) put(*chi);
    else if (a.name == "chi_base" && chi_base) put(*chi_base);
    else FAIL(f.name << ": no value for input " << a.name);
    REQUIRE(in.back().size() == a.size);
  }
  return in;
}

std::size_t input_index(const gen::ir_function& f, const std::string& name) {
  for (std::size_t k = 0; k < f.inputs.size(); ++k)
    if (f.inputs[k].name == name) return k;
  FAIL(f.name << " has no input " << name);
  return 0;
}

std::vector<double> output(const gen::ir_function& f, const std::vector<std::vector<double>>& out,
                           const std::string& name) {
  for (std::size_t k = 0; k < f.outputs.size(); ++k)
    if (f.outputs[k].name == name) return out.at(k);
  FAIL(f.name << " has no output " << name);
  return {};
}

// lambda of an IR model (inertia mode takes chi or chi_base of the config).
vec6 ir_lambda(derived& d, const std::string& name, gen::emission_mode mode, const mechanism_state& s) {
  const gen::ir_function& f = d.ir(name, mode);
  std::vector<std::vector<double>> out;
  REQUIRE(f.evaluate(ir_inputs(f, s, &d.chi, &d.chi_base), out) == 0);
  const std::vector<double> l = output(f, out, "lambda");
  REQUIRE(l.size() == 6);
  vec6 r;
  std::copy(l.begin(), l.end(), r.begin());
  return r;
}

vec6 to_vec6(const Eigen::Matrix<double, 6, 1>& v) {
  vec6 r;
  for (int k = 0; k < 6; ++k) r[k] = v[k];
  return r;
}


}  // namespace

// ===================================================================================
// KI = NOC = NOC dense = MuJoCo, configs/mepam.yaml, compiled code
// ===================================================================================

TEST_CASE("MEPaM: KI = NOC = NOC dense = MuJoCo along trajectories A and B (compiled)", "[dynamics][mujoco]") {
  const auto& m = mepam_config();
  reference::mujoco_reference mj(m);
  for (char which : {'A', 'B'}) {
    const auto states = trajectory_states(m, which);
    profile_error noc, dense, mujoco_ki, mujoco_noc, mujoco_dense;
    double worst_residual = 0.0;
    for (const auto& s : states) {
      const vec6 ki = call_idm(&fx::idm_ki_full<double>, s);
      const vec6 n = call_idm(&fx::idm_noc_full<double>, s);
      const vec6 nd = call_idm(&fx::idm_noc_full_dense<double>, s);
      const vec6 ref = to_vec6(mj.inverse_dynamics(s.platform, s.wrench));
      worst_residual = std::max(worst_residual, mj.residual());
      noc.add(n, ki);
      dense.add(nd, ki);
      mujoco_ki.add(ki, ref);
      mujoco_noc.add(n, ref);
      mujoco_dense.add(nd, ref);
    }
    const std::string t = std::string(" trajectory ") + which;
    report("mepam: idm_noc_full vs idm_ki_full" + t, noc.worst());
    report("mepam: idm_noc_full_dense vs idm_ki_full" + t, dense.worst());
    report("mepam: idm_ki_full vs MuJoCo" + t, mujoco_ki.worst());
    report("mepam: idm_noc_full vs MuJoCo" + t, mujoco_noc.worst());
    report("mepam: idm_noc_full_dense vs MuJoCo" + t, mujoco_dense.worst());
    report("mepam: MuJoCo solve residual (max)" + t, worst_residual);
    CHECK(noc.worst() < 1e-10);
    CHECK(dense.worst() < 1e-10);
    CHECK(mujoco_ki.worst() < 1e-8);
    CHECK(mujoco_noc.worst() < 1e-8);
    CHECK(mujoco_dense.worst() < 1e-8);
  }
}

TEST_CASE("MEPaM: KI = NOC = NOC dense = MuJoCo on 1000 random states (compiled)", "[dynamics][mujoco][random]") {
  const auto& m = mepam_config();
  reference::mujoco_reference mj(m);
  const random_set rs = random_states(m, 1000, 1234u, false);
  std::printf("[dynamics] mepam: 1000 random states (%d draws rejected)\n", rs.rejected);
  profile_error noc, dense, mujoco_ki, mujoco_noc, mujoco_dense;
  for (const auto& s : rs.states) {
    const vec6 ki = call_idm(&fx::idm_ki_full<double>, s);
    const vec6 n = call_idm(&fx::idm_noc_full<double>, s);
    const vec6 nd = call_idm(&fx::idm_noc_full_dense<double>, s);
    const vec6 ref = to_vec6(mj.inverse_dynamics(s.platform, s.wrench));
    noc.add(n, ki);
    dense.add(nd, ki);
    mujoco_ki.add(ki, ref);
    mujoco_noc.add(n, ref);
    mujoco_dense.add(nd, ref);
  }
  report("mepam random: idm_noc_full vs idm_ki_full", noc.worst());
  report("mepam random: idm_noc_full_dense vs idm_ki_full", dense.worst());
  report("mepam random: idm_ki_full vs MuJoCo", mujoco_ki.worst());
  report("mepam random: idm_noc_full vs MuJoCo", mujoco_noc.worst());
  report("mepam random: idm_noc_full_dense vs MuJoCo", mujoco_dense.worst());
  CHECK(noc.worst() < 1e-10);
  CHECK(dense.worst() < 1e-10);
  CHECK(mujoco_ki.worst() < 1e-8);
  CHECK(mujoco_noc.worst() < 1e-8);
  CHECK(mujoco_dense.worst() < 1e-8);
}

TEST_CASE("MEPaM: the interpreted models equal the compiled ones", "[dynamics][ir]") {
  derived& d = derived_for(mepam_config());
  const random_set rs = random_states(mepam_config(), 50, 77u, true);
  for (const std::string name : {"idm_ki_full", "idm_noc_full", "idm_noc_full_dense"}) {
    profile_error fixed_err, inertia_err;
    for (const auto& s : rs.states) {
      const vec6 c = call_idm(compiled_idm().at(name), s);
      fixed_err.add(ir_lambda(d, name, gen::emission_mode::fixed, s), c);
      inertia_err.add(ir_lambda(d, name, gen::emission_mode::inertia, s), c);
    }
    report("mepam: IR fixed " + name + " vs compiled", fixed_err.worst());
    report("mepam: IR inertia " + name + " (chi of the config) vs compiled", inertia_err.worst());
    CHECK(fixed_err.worst() < 1e-12);
    CHECK(inertia_err.worst() < 1e-12);
  }
}

// ===================================================================================
// External wrench
// ===================================================================================

TEST_CASE("MEPaM: an external wrench: KI = NOC = MuJoCo, and its share is -J_M^T w", "[dynamics][mujoco][wrench]") {
  const auto& m = mepam_config();
  reference::mujoco_reference mj(m);
  std::vector<mechanism_state> states = random_states(m, 300, 99u, true).states;
  {
    // Trajectory A under a constant wrench too.
    const vec6 w = {1.5, -0.7, 2.5, 0.04, -0.03, 0.06};
    for (auto s : trajectory_states(m, 'A')) {
      s.wrench = w;
      states.push_back(s);
    }
  }
  profile_error noc, dense, mujoco_ki, mujoco_noc, share;
  for (const auto& s : states) {
    const vec6 ki = call_idm(&fx::idm_ki_full<double>, s);
    const vec6 n = call_idm(&fx::idm_noc_full<double>, s);
    const vec6 nd = call_idm(&fx::idm_noc_full_dense<double>, s);
    const vec6 ref = to_vec6(mj.inverse_dynamics(s.platform, s.wrench));
    noc.add(n, ki);
    dense.add(nd, ki);
    mujoco_ki.add(ki, ref);
    mujoco_noc.add(n, ref);
    // lambda(w) - lambda(0) = -J_M^T w (virtual power of the wrench), J_M from
    // the runtime's J_M^-1.
    mechanism_state s0 = s;
    s0.wrench = {};
    const vec6 ki0 = call_idm(&fx::idm_ki_full<double>, s0);
    std::vector<Eigen::Vector3d> q;
    for (const auto& leg : s.legs) q.emplace_back(leg.q[0], leg.q[1], leg.q[2]);
    const Eigen::Matrix<double, 6, 6> jm_inv =
        runtime::inverse_manipulator_jacobian(m, runtime::rotation_matrix(s.platform.R), q);
    const Eigen::Matrix<double, 6, 1> w = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(s.wrench.data());
    const Eigen::Matrix<double, 6, 1> expect = -jm_inv.inverse().transpose() * w;
    vec6 got;
    for (int k = 0; k < 6; ++k) got[k] = ki[k] - ki0[k];
    share.add(got, to_vec6(expect));
  }
  report("mepam wrench: idm_noc_full vs idm_ki_full", noc.worst());
  report("mepam wrench: idm_noc_full_dense vs idm_ki_full", dense.worst());
  report("mepam wrench: idm_ki_full vs MuJoCo", mujoco_ki.worst());
  report("mepam wrench: idm_noc_full vs MuJoCo", mujoco_noc.worst());
  report("mepam wrench: lambda(w) - lambda(0) vs -J_M^T w", share.worst());
  CHECK(noc.worst() < 1e-10);
  CHECK(dense.worst() < 1e-10);
  CHECK(mujoco_ki.worst() < 1e-8);
  CHECK(mujoco_noc.worst() < 1e-8);
  CHECK(share.worst() < 1e-10);

  // The pipelines take the wrench as well.
  profile_error pipe;
  for (const auto& s : states) {
    const vec6 ki = call_idm(&fx::idm_ki_full<double>, s);
    for (const auto& [name, f] : compiled_pipelines()) pipe.add(call_pipeline(f, s.platform, s.wrench).lambda, ki);
  }
  report("mepam wrench: pipelines vs idm_ki_full", pipe.worst());
  CHECK(pipe.worst() < 1e-10);
}

// ===================================================================================
// Perturbed config (legs not identical), interpreted
// ===================================================================================

TEST_CASE("perturbed config: the legs differ and the home pose assembles", "[dynamics][perturbed]") {
  const auto& p = perturbed();
  const auto& m = mepam_config();
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(p.legs[i].joints[1].d != m.legs[i].joints[1].d);
    CHECK(p.legs[i].bodies[1].m != m.legs[i].bodies[1].m);
  }
  CHECK(p.legs[0].joints[2].d != p.legs[1].joints[2].d);
  CHECK(p.legs[1].bodies[0].J[0] != p.legs[2].bodies[0].J[0]);
  CHECK_NOTHROW(runtime::solve_kinematics(p, evaluate(paper_trajectory('A'), 0.0)));
}

TEST_CASE("perturbed config: KI = NOC = NOC dense = MuJoCo on A, B and random states", "[dynamics][mujoco][perturbed]") {
  const auto& m = perturbed();
  derived& d = derived_for(m);
  reference::mujoco_reference mj(m);
  REQUIRE(mj.has_loop_constraints());
  struct set_t {
    std::string name;
    std::vector<mechanism_state> states;
  };
  std::vector<set_t> sets;
  sets.push_back({"trajectory A", trajectory_states(m, 'A')});
  sets.push_back({"trajectory B", trajectory_states(m, 'B')});
  {
    const random_set rs = random_states(m, 1000, 4321u, false);
    std::printf("[dynamics] perturbed: 1000 random states (%d draws rejected)\n", rs.rejected);
    sets.push_back({"1000 random states", rs.states});
  }
  sets.push_back({"random states with a wrench", random_states(m, 200, 555u, true).states});
  for (const auto& set : sets) {
    profile_error noc, dense, mujoco_ki, mujoco_noc;
    double max_cond = 0.0, min_sin = 1.0;
    for (const auto& s : set.states) {
      const runtime::kinematic_margins mg = runtime::margins(m, s.platform);
      max_cond = std::max(max_cond, mg.jm_condition);
      min_sin = std::min(min_sin, mg.branch_margin);
      const vec6 ki = ir_lambda(d, "idm_ki_full", gen::emission_mode::inertia, s);
      const vec6 n = ir_lambda(d, "idm_noc_full", gen::emission_mode::inertia, s);
      const vec6 nd = ir_lambda(d, "idm_noc_full_dense", gen::emission_mode::inertia, s);
      const vec6 ref = to_vec6(mj.inverse_dynamics(s.platform, s.wrench));
      noc.add(n, ki);
      dense.add(nd, ki);
      mujoco_ki.add(ki, ref);
      mujoco_noc.add(n, ref);
    }
    std::printf("[dynamics] perturbed %s: max cond(J_M^-1) %.1f, min |sin beta_b| %.3f\n", set.name.c_str(), max_cond,
                min_sin);
    report("perturbed " + set.name + ": idm_noc_full vs idm_ki_full", noc.worst());
    report("perturbed " + set.name + ": idm_noc_full_dense vs idm_ki_full", dense.worst());
    report("perturbed " + set.name + ": idm_ki_full vs MuJoCo", mujoco_ki.worst());
    report("perturbed " + set.name + ": idm_noc_full vs MuJoCo", mujoco_noc.worst());
    CHECK(noc.worst() < 1e-10);
    CHECK(dense.worst() < 1e-10);
    CHECK(mujoco_ki.worst() < 1e-8);
    CHECK(mujoco_noc.worst() < 1e-8);
  }
  // The unperturbed model is not the answer here (the perturbation matters).
  profile_error unperturbed;
  for (const auto& s : sets[0].states) unperturbed.add(call_idm(&fx::idm_ki_full<double>, s), to_vec6(mj.inverse_dynamics(s.platform, s.wrench)));
  report("perturbed trajectory A: mepam's compiled model vs MuJoCo (must differ)", unperturbed.worst());
  CHECK(unperturbed.worst() > 1e-3);
}

TEST_CASE("perturbed config: the pipelines equal the idm models with runtime kinematics", "[dynamics][perturbed]") {
  const auto& m = perturbed();
  derived& d = derived_for(m);
  const auto states = random_states(m, 100, 31u, true).states;
  for (const char* name : {"pipeline_ki_full", "pipeline_noc_full", "pipeline_ki_base", "pipeline_noc_base"}) {
    const gen::ir_function& f = d.ir(name, gen::emission_mode::inertia);
    profile_error err;
    double q_err = 0.0;
    for (const auto& s : states) {
      std::vector<std::vector<double>> out;
      REQUIRE(f.evaluate(ir_inputs(f, s, &d.chi, &d.chi_base), out) == 0);
      const auto lambda = output(f, out, "lambda");
      const auto q = output(f, out, "q");
      for (int k = 0; k < 9; ++k) q_err = std::max(q_err, std::abs(q[k] - s.legs[k / 3].q[k % 3]));
      err.add_any(lambda, ir_lambda(d, "idm_ki_full", gen::emission_mode::inertia, s));
    }
    report(std::string("perturbed: ") + name + " vs idm_ki_full (runtime kinematics)", err.worst());
    report(std::string("perturbed: ") + name + " q vs runtime IGM (abs)", q_err);
    CHECK(err.worst() < 1e-10);
    CHECK(q_err < 1e-12);
  }
}

// ===================================================================================
// Base models = full models
// ===================================================================================

namespace {

void check_base_equals_full(const mechanism_description& m, const std::string& label, bool compiled) {
  derived& d = derived_for(m);
  INFO(label << ": " << d.base.parameters.size() << " base parameters");
  std::printf("[dynamics] %s: %zu base parameters\n", label.c_str(), d.base.parameters.size());
  CHECK(d.base.parameters.size() == (label == "mepam" ? 28u : d.base.parameters.size()));
  struct set_t {
    std::string name;
    std::vector<mechanism_state> states;
  };
  std::vector<set_t> sets = {{"trajectory A", trajectory_states(m, 'A')},
                             {"trajectory B", trajectory_states(m, 'B')},
                             {"random states", random_states(m, 300, 2468u, true).states}};
  const std::vector<std::pair<std::string, std::string>> pairs = {{"idm_ki_base", "idm_ki_full"},
                                                                  {"idm_noc_base", "idm_noc_full"},
                                                                  {"idm_noc_base_dense", "idm_noc_full_dense"}};
  for (const auto& set : sets) {
    for (const auto& [base, full] : pairs) {
      profile_error ir_err, compiled_err;
      for (const auto& s : set.states) {
        const vec6 lf = ir_lambda(d, full, gen::emission_mode::inertia, s);
        ir_err.add(ir_lambda(d, base, gen::emission_mode::inertia, s), lf);
        if (compiled) compiled_err.add(call_idm(compiled_idm().at(base), s), call_idm(compiled_idm().at(full), s));
      }
      report(label + " " + set.name + ": " + base + "(chi_base = K chi) vs " + full + "(chi)", ir_err.worst());
      CHECK(ir_err.worst() < 1e-10);
      if (compiled) {
        report(label + " " + set.name + ": compiled fixed " + base + " vs " + full, compiled_err.worst());
        CHECK(compiled_err.worst() < 1e-10);
      }
    }
    // The base model with a different chi: lambda is linear in chi_base, and the
    // full model with the base values placed in their slots (E chi_b) is the same.
    profile_error placed_err;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.5, 1.5);
    std::vector<double> cb = d.chi_base;
    for (double& x : cb) x *= u(rng);
    const std::vector<double> placed = d.base.placed(cb);
    const gen::ir_function& fb = d.ir("idm_ki_base", gen::emission_mode::inertia);
    const gen::ir_function& ff = d.ir("idm_ki_full", gen::emission_mode::inertia);
    for (const auto& s : set.states) {
      std::vector<std::vector<double>> ob, of;
      REQUIRE(fb.evaluate(ir_inputs(fb, s, &placed, &cb), ob) == 0);
      REQUIRE(ff.evaluate(ir_inputs(ff, s, &placed, nullptr), of) == 0);
      placed_err.add_any(output(fb, ob, "lambda"), output(ff, of, "lambda"));
    }
    report(label + " " + set.name + ": idm_ki_base(chi_b') vs idm_ki_full(E chi_b')", placed_err.worst());
    CHECK(placed_err.worst() < 1e-10);
  }
}

}  // namespace

TEST_CASE("MEPaM: base models equal full models", "[dynamics][base]") { check_base_equals_full(mepam_config(), "mepam", true); }

TEST_CASE("perturbed config: base models equal full models", "[dynamics][base][perturbed]") {
  check_base_equals_full(perturbed(), "perturbed", false);
}

// ===================================================================================
// The paper's torques
// ===================================================================================

TEST_CASE("MEPaM: compiled pipelines and idm+runtime kinematics give paperA/B.csv", "[dynamics][paper]") {
  const auto& m = mepam_config();
  for (char which : {'A', 'B'}) {
    const auto table = test::read_csv(std::string("tests/data/paper") + which + ".csv");
    const auto tr = paper_trajectory(which);
    const int q0 = table.column("beta_1a"), l0 = table.column("lambda_1a"), t0 = table.column("tau_1a");
    REQUIRE(table.rows.size() == 201u);
    std::map<std::string, profile_error> lam, tau;
    double q_err = 0.0;
    for (const auto& row : table.rows) {
      vec6 want_l, want_t;
      for (int k = 0; k < 6; ++k) {
        want_l[k] = row[l0 + k];
        want_t[k] = row[t0 + k];
      }
      const platform_state ps = evaluate(tr, row[0]);
      for (const auto& [name, f] : compiled_pipelines()) {
        const pipeline_result r = call_pipeline(f, ps);
        lam[name].add(r.lambda, want_l);
        tau[name].add(r.tau, want_t);
        for (int k = 0; k < 9; ++k) q_err = std::max(q_err, std::abs(r.q[k] - row[q0 + k]));
      }
      const mechanism_state s = runtime::solve_kinematics(m, ps);
      for (const auto& [name, f] : compiled_idm()) {
        const vec6 l = call_idm(f, s);
        lam[name + " + runtime kinematics"].add(l, want_l);
        vec6 t;
        for (int i = 0; i < 3; ++i) {  // tau = A^-T lambda, A = [1 0; 1 1]
          t[2 * i] = l[2 * i] - l[2 * i + 1];
          t[2 * i + 1] = l[2 * i + 1];
        }
        tau[name + " + runtime kinematics"].add(t, want_t);
      }
      // And with the runtime's finite-difference kinematics (shares nothing with
      // the Jacobians): limited by its truncation error.
      const mechanism_state sf = runtime::finite_difference_state(m, tr, row[0]);
      lam["idm_ki_full + finite-difference kinematics"].add(call_idm(&fx::idm_ki_full<double>, sf), want_l);
    }
    report(std::string("mepam: pipelines q vs paper") + which + ".csv (abs)", q_err);
    CHECK(q_err < 1e-12);
    for (const auto& [name, e] : lam) {
      report(name + " lambda vs paper" + which + ".csv", e.worst());
      CHECK(e.worst() < 1e-9);
    }
    for (const auto& [name, e] : tau) {
      report(name + " tau vs paper" + which + ".csv", e.worst());
      CHECK(e.worst() < 1e-9);
    }
  }
}

TEST_CASE("MEPaM: the float pipelines follow the double ones", "[dynamics][float]") {
  const auto tr = paper_trajectory('A');
  profile_error ki_err, noc_err;
  for (int s = 0; s < tr.samples; ++s) {
    const platform_state ps = evaluate(tr, tr.time(s));
    const pipeline_result d = call_pipeline(&fx::pipeline_ki_full<double>, ps);
    std::array<float, 9> R;
    std::array<float, 3> p, v, w, vd, wd;
    std::array<float, 6> wrench{}, lambda, tau, lambda_n, tau_n;
    std::array<float, 9> q, qn;
    for (int k = 0; k < 9; ++k) R[k] = static_cast<float>(ps.R[k]);
    for (int k = 0; k < 3; ++k) {
      p[k] = static_cast<float>(ps.p[k]);
      v[k] = static_cast<float>(ps.v[k]);
      w[k] = static_cast<float>(ps.omega[k]);
      vd[k] = static_cast<float>(ps.vdot[k]);
      wd[k] = static_cast<float>(ps.omegadot[k]);
    }
    REQUIRE(fx::pipeline_ki_base<float>(R.data(), p.data(), v.data(), w.data(), vd.data(), wd.data(), wrench.data(),
                                        q.data(), lambda.data(), tau.data()) == 0);
    REQUIRE(fx::pipeline_noc_full<float>(R.data(), p.data(), v.data(), w.data(), vd.data(), wd.data(),
                                         wrench.data(), qn.data(), lambda_n.data(), tau_n.data()) == 0);
    ki_err.add_any(lambda, d.lambda);
    noc_err.add_any(lambda_n, d.lambda);
  }
  report("mepam trajectory A: pipeline_ki_base<float> vs double", ki_err.worst());
  report("mepam trajectory A: pipeline_noc_full<float> vs double", noc_err.worst());
  CHECK(ki_err.worst() < 1e-4);
  CHECK(noc_err.worst() < 1e-4);
}

// ===================================================================================
// Power balance
// ===================================================================================

TEST_CASE("MEPaM: power balance sum lambda . betadot = dE/dt along trajectory A", "[dynamics][power]") {
  const auto& m = mepam_config();
  reference::mujoco_reference mj(m);
  const auto tr = paper_trajectory('A');
  const double h = 2e-3;
  double num = 0.0, den = 0.0, num_own = 0.0, energy_diff = 0.0, energy_max = 0.0, num_motor = 0.0;
  for (int k = 0; k < tr.samples; ++k) {
    const double t = tr.time(k);
    const mechanism_state s = state_at(m, tr, t);
    const vec6 lambda = call_idm(&fx::idm_ki_full<double>, s);
    const pipeline_result pr = call_pipeline(&fx::pipeline_ki_full<double>, s.platform);
    double power = 0.0, motor_power = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double ba = s.legs[i].qd[0], bb = s.legs[i].qd[1];
      power += lambda[2 * i] * ba + lambda[2 * i + 1] * bb;
      // thetadot = A betadot, A = [1 0; 1 1].
      motor_power += pr.tau[2 * i] * ba + pr.tau[2 * i + 1] * (ba + bb);
    }
    const double de = derivative([&](double x) { return mj.energy(state_at(m, tr, x)); }, t, h);
    const double de_own = derivative([&](double x) { return own_energy(m, state_at(m, tr, x)); }, t, h);
    const double e_mj = mj.energy(s), e_own = own_energy(m, s);
    num = std::max(num, std::abs(power - de));
    num_own = std::max(num_own, std::abs(power - de_own));
    num_motor = std::max(num_motor, std::abs(motor_power - power));
    den = std::max(den, std::abs(power));
    energy_diff = std::max(energy_diff, std::abs(e_mj - e_own));
    energy_max = std::max(energy_max, std::abs(e_mj));
  }
  report("mepam A: own energy vs MuJoCo energy (relative)", energy_diff / energy_max);
  report("mepam A: power balance lambda.betadot - dE/dt (MuJoCo energy), relative", num / den);
  report("mepam A: power balance lambda.betadot - dE/dt (own energy), relative", num_own / den);
  report("mepam A: tau.thetadot - lambda.betadot, relative", num_motor / den);
  CHECK(energy_diff / energy_max < 1e-12);
  CHECK(num / den < 1e-10);
  CHECK(num_own / den < 1e-10);
  CHECK(num_motor / den < 1e-12);
}

TEST_CASE("perturbed config: power balance along trajectory A", "[dynamics][power][perturbed]") {
  const auto& m = perturbed();
  derived& d = derived_for(m);
  reference::mujoco_reference mj(m);
  const auto tr = paper_trajectory('A');
  const double h = 2e-3;
  double num = 0.0, num_mj = 0.0, den = 0.0;
  for (int k = 0; k < tr.samples; k += 4) {
    const double t = tr.time(k);
    const mechanism_state s = state_at(m, tr, t);
    const vec6 lambda = ir_lambda(d, "idm_noc_full", gen::emission_mode::inertia, s);
    double power = 0.0;
    for (int i = 0; i < 3; ++i) power += lambda[2 * i] * s.legs[i].qd[0] + lambda[2 * i + 1] * s.legs[i].qd[1];
    const double de = derivative([&](double x) { return own_energy(m, state_at(m, tr, x)); }, t, h);
    const double de_mj = derivative([&](double x) { return mj.energy(state_at(m, tr, x)); }, t, h);
    num = std::max(num, std::abs(power - de));
    num_mj = std::max(num_mj, std::abs(power - de_mj));
    den = std::max(den, std::abs(power));
  }
  report("perturbed A: power balance lambda.betadot - dE/dt (own energy), relative", num / den);
  report("perturbed A: power balance lambda.betadot - dE/dt (MuJoCo energy), relative", num_mj / den);
  CHECK(num / den < 1e-10);
  CHECK(num_mj / den < 1e-10);
}

// ===================================================================================
// Regressor
// ===================================================================================

namespace {

void check_regressor(const mechanism_description& m, const std::string& label) {
  derived& d = derived_for(m);
  const gen::ir_function& ki = d.ir("idm_ki_full", gen::emission_mode::inertia);
  const gen::ir_function& noc = d.ir("idm_noc_full", gen::emission_mode::inertia);
  const gen::ir_function& kib = d.ir("idm_ki_base", gen::emission_mode::inertia);
  const std::size_t n_std = d.chi.size(), n_base = d.chi_base.size();
  REQUIRE(n_std == 100u);
  profile_error lambda_err, base_err;
  double recon_max = 0.0;
  std::vector<mechanism_state> states = random_states(m, 20, 1357u, false).states;
  const auto a = trajectory_states(m, 'A');
  for (int k = 0; k < 201; k += 25) states.push_back(a[k]);
  double max_d = 0.0, max_dnoc = 0.0;
  for (const auto& s : states) {
    const auto D = gen::numeric_regressor(ki, ir_inputs(ki, s, &d.chi, &d.chi_base), input_index(ki, "chi"));
    const auto Dn = gen::numeric_regressor(noc, ir_inputs(noc, s, &d.chi, &d.chi_base), input_index(noc, "chi"));
    const auto Db =
        gen::numeric_regressor(kib, ir_inputs(kib, s, &d.chi, &d.chi_base), input_index(kib, "chi_base"));
    REQUIRE(D.size() == n_std);
    REQUIRE(Db.size() == n_base);
    const vec6 lambda = ir_lambda(d, "idm_ki_full", gen::emission_mode::inertia, s);
    vec6 dchi{}, dbchi{};
    for (std::size_t c = 0; c < n_std; ++c)
      for (int r = 0; r < 6; ++r) {
        dchi[r] += D[c][r] * d.chi[c];
        max_d = std::max(max_d, std::abs(D[c][r]));
        max_dnoc = std::max(max_dnoc, std::abs(Dn[c][r] - D[c][r]));
      }
    for (std::size_t c = 0; c < n_base; ++c)
      for (int r = 0; r < 6; ++r) dbchi[r] += Db[c][r] * d.chi_base[c];
    lambda_err.add(dchi, lambda);
    base_err.add(dbchi, lambda);
    // D_b K = D.
    for (std::size_t c = 0; c < n_std; ++c) {
      vec6 dbk{}, dc;
      for (int r = 0; r < 6; ++r) {
        for (std::size_t b = 0; b < n_base; ++b) dbk[r] += Db[b][r] * d.base.grouping[b][c];
        dc[r] = D[c][r];
      }
      for (int r = 0; r < 6; ++r) recon_max = std::max(recon_max, std::abs(dbk[r] - dc[r]));
    }
  }
  report(label + ": D chi vs lambda (regressor of idm_ki_full)", lambda_err.worst());
  report(label + ": D_b chi_b vs lambda (regressor of idm_ki_base)", base_err.worst());
  report(label + ": max |D_noc - D_ki| / max |D|", max_dnoc / max_d);
  report(label + ": max |D_b K - D| / max |D|", recon_max / max_d);
  CHECK(lambda_err.worst() < 1e-10);
  CHECK(base_err.worst() < 1e-10);
  CHECK(max_dnoc / max_d < 1e-10);
  CHECK(recon_max / max_d < 1e-10);
}

}  // namespace

TEST_CASE("MEPaM: regressor D chi = lambda, D_b chi_b = lambda, D_KI = D_NOC", "[dynamics][regressor]") {
  check_regressor(mepam_config(), "mepam");
}

TEST_CASE("perturbed config: regressor D chi = lambda, D_b chi_b = lambda, D_KI = D_NOC",
          "[dynamics][regressor][perturbed]") {
  check_regressor(perturbed(), "perturbed");
}

// ===================================================================================
// Generalised inertia matrix
// ===================================================================================

namespace {

void check_inertia(const mechanism_description& m, const std::string& label) {
  derived& d = derived_for(m);
  const gen::ir_function& fi = d.ir("inertia_noc_full", gen::emission_mode::inertia);
  const gen::ir_function& fib = d.ir("inertia_noc_base", gen::emission_mode::inertia);
  double asym = 0.0, min_eig_ratio = 1e300, base_diff = 0.0, imax = 0.0;
  profile_error accel;
  const auto states = random_states(m, 200, 8642u, false).states;
  for (const auto& s0 : states) {
    std::vector<std::vector<double>> out, outb;
    REQUIRE(fi.evaluate(ir_inputs(fi, s0, &d.chi, &d.chi_base), out) == 0);
    REQUIRE(fib.evaluate(ir_inputs(fib, s0, &d.chi, &d.chi_base), outb) == 0);
    const auto flat = output(fi, out, "inertia");
    const auto flatb = output(fib, outb, "inertia");
    REQUIRE(flat.size() == 36u);
    const Eigen::Matrix<double, 6, 6> I = Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(flat.data());
    const Eigen::Matrix<double, 6, 6> Ib = Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(flatb.data());
    const double scale = I.cwiseAbs().maxCoeff();
    imax = std::max(imax, scale);
    asym = std::max(asym, (I - I.transpose()).cwiseAbs().maxCoeff() / scale);
    base_diff = std::max(base_diff, (Ib - I).cwiseAbs().maxCoeff() / scale);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(0.5 * (I + I.transpose()));
    min_eig_ratio = std::min(min_eig_ratio, eig.eigenvalues()[0] / eig.eigenvalues()[5]);

    // At rest (platform twist 0, so every joint rate is 0), lambda = I_M qddot_A - lambda_g:
    // I_M qddot_A = lambda(q, 0, qddot) - lambda(q, 0, 0).
    platform_state ps = s0.platform;
    ps.v = ps.omega = {0, 0, 0};
    const mechanism_state s = runtime::solve_kinematics(m, ps);
    platform_state ps_static = ps;
    ps_static.vdot = ps_static.omegadot = {0, 0, 0};
    const mechanism_state st = runtime::solve_kinematics(m, ps_static);
    const vec6 l = ir_lambda(d, "idm_ki_full", gen::emission_mode::inertia, s);
    const vec6 lg = ir_lambda(d, "idm_ki_full", gen::emission_mode::inertia, st);
    Eigen::Matrix<double, 6, 1> qdd_a;
    for (int i = 0; i < 3; ++i) {
      qdd_a[2 * i] = s.legs[i].qdd[0];
      qdd_a[2 * i + 1] = s.legs[i].qdd[1];
    }
    const Eigen::Matrix<double, 6, 1> iq = I * qdd_a;
    vec6 diff;
    for (int k = 0; k < 6; ++k) diff[k] = l[k] - lg[k];
    accel.add(to_vec6(iq), diff);
  }
  report(label + ": I_M max |I - I^T| / max |I|", asym);
  report(label + ": I_M min eigenvalue / max eigenvalue (min over states)", min_eig_ratio);
  report(label + ": inertia_noc_base(chi_base) vs inertia_noc_full(chi)", base_diff);
  report(label + ": I_M qddot_A vs lambda(qd=0) - lambda(qd=0, qdd=0)", accel.worst());
  CHECK(asym < 1e-12);
  CHECK(min_eig_ratio > 0.0);
  CHECK(base_diff < 1e-10);
  CHECK(accel.worst() < 1e-10);
}

}  // namespace

TEST_CASE("MEPaM: I_M is symmetric positive definite and I_M qddot_A is the inertial part of lambda",
          "[dynamics][inertia]") {
  check_inertia(mepam_config(), "mepam");
}

TEST_CASE("perturbed config: I_M is symmetric positive definite and I_M qddot_A is the inertial part of lambda",
          "[dynamics][inertia][perturbed]") {
  check_inertia(perturbed(), "perturbed");
}

// ===================================================================================
// No false parallel singularity where J_M^-1 is well conditioned
// ===================================================================================
//
// The generated code solves with (J_M^-1)^T by a straight-line LU whose pivot
// order is fixed at generation time (gen::compute_reference_values: complete
// pivoting at the home pose). In that order the fourth pivot of MEPaM's
// (J_M^-1)^T changes sign inside the paper's workspace: it vanishes on a surface
// where J_M^-1 is perfectly conditioned (cond 8.3, |sin beta_b| > 0.58). On it
// every generated function returns status_parallel_singular (-3); close to it
// the results lose accuracy as the pivot shrinks (idm_noc_full_dense against
// MuJoCo: ~1e-12 at |pivot| 1e-3, ~1e-9 at 1e-5, 1.6e-6 at 4.3e-6 and 7.7e-6 at
// 1.4e-6, just above the guard threshold 1.04e-6; KI and the NOC projection
// stay near 1e-12). MuJoCo is unaffected there. These
// poses were found by bisection between random states with opposite signs of
// that pivot (2 of 20000 random states in the box lie on the other side).

namespace {

struct pinned_pose {
  const char* what;
  std::array<double, 6> x;
};

}  // namespace

TEST_CASE("MEPaM: no false parallel singularity and full accuracy where J_M^-1 is well conditioned",
          "[dynamics][singularity]") {
  const auto& m = mepam_config();
  reference::mujoco_reference mj(m);
  const std::vector<pinned_pose> poses = {
      {"on the fixed-order pivot's zero surface",
       {0.048118377079942529, -0.017934359624776963, 0.32598808084567849, 0.69026391144222943, 0.34818503720640087,
        -0.59936783203604849}},
      {"|fixed-order pivot| 1.4e-6 (above the guard)",
       {0.048118292806713731, -0.017934374717542827, 0.32598805025136135, 0.69026319958665616, 0.34818441128733285,
        -0.59936737791592509}},
      {"|fixed-order pivot| 4.3e-6",
       {0.048118124260256155, -0.017934404903074557, 0.32598798906272708, 0.69026177587550941, 0.34818315944919681,
        -0.59936646967567819}}};
  for (const auto& pose : poses) {
    pose_coordinates c;
    c.x = pose.x;
    c.xd = {0.05, -0.03, 0.04, 0.3, -0.2, 0.5};
    c.xdd = {0.1, 0.1, -0.2, 1, -0.5, 0.7};
    const platform_state ps = platform_state_from_coordinates(c);
    const runtime::kinematic_margins mg = runtime::margins(m, ps);
    INFO("pose " << pose.what << ": cond(J_M^-1) " << mg.jm_condition << ", min |sin beta_b| "
                 << mg.branch_margin);
    // The premise: the pose is inside the paper's box and far from any singularity.
    const std::array<double, 6> amp = {0.05, 0.04, 0.07, pi / 4, pi / 6, pi / 5};
    for (int k = 0; k < 6; ++k) REQUIRE(std::abs(pose.x[k] - (*m.home)[k]) <= amp[k]);
    REQUIRE(mg.jm_condition < 10.0);
    REQUIRE(mg.branch_margin > 0.5);
    const mechanism_state s = runtime::solve_kinematics(m, ps);
    const vec6 ref = to_vec6(mj.inverse_dynamics(s.platform, s.wrench));
    for (const auto& [name, f] : compiled_idm()) {
      const flat_state x = flatten(s);
      vec6 l{};
      const int status = f(x.q.data(), x.qd.data(), x.qdd.data(), x.R.data(), x.p.data(), x.v.data(), x.omega.data(),
                           x.vdot.data(), x.omegadot.data(), x.wrench.data(), l.data());
      INFO(name);
      CHECK(status == 0);
      if (status == 0) {
        profile_error e;
        e.add(l, ref);
        report(std::string("pinned pose, ") + pose.what + ": " + name + " vs MuJoCo", e.worst());
        CHECK(e.worst() < 1e-8);
      }
    }
    for (const auto& [name, f] : compiled_pipelines()) {
      pipeline_result r;
      const vec6 wrench{};
      const int status = f(ps.R.data(), ps.p.data(), ps.v.data(), ps.omega.data(), ps.vdot.data(), ps.omegadot.data(),
                           wrench.data(), r.q.data(), r.lambda.data(), r.tau.data());
      INFO(name);
      CHECK(status == 0);
      if (status == 0) {
        profile_error e;
        e.add(r.lambda, ref);
        report(std::string("pinned pose, ") + pose.what + ": " + name + " vs MuJoCo", e.worst());
        CHECK(e.worst() < 1e-8);
      }
    }
  }
}
