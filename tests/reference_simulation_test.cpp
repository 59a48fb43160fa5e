// MuJoCo forward simulation of the reference model (reference_simulation.hpp),
// driven in open loop by the GENERATED inverse dynamics (fixed mode,
// idm_ki_full): it must follow paper trajectory A, and fall without torques.
// This checks the generated model against MuJoCo's own forward dynamics, with
// nothing of the reference's inverse-dynamics solve in between.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>

#include "mepam_fixed.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/reference_simulation.hpp"
#include "pkmdyn/trajectory.hpp"

using namespace pkmdyn;
using pkmdyn::reference::integrator_kind;
using pkmdyn::reference::reference_simulation;
using pkmdyn::reference::simulation_options;
using vector6 = Eigen::Matrix<double, 6, 1>;

namespace {

const mechanism_description& mepam_config() {
  static const mechanism_description m = gen::load_mechanism(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
  return m;
}

// lambda(t) (N m, active joints) of the generated KI model on trajectory `tr`'s
// state at t (runtime::solve_kinematics): open loop, blind to the simulation.
vector6 generated_lambda(const trajectory_description& tr, double t) {
  const mechanism_state s = runtime::solve_kinematics(mepam_config(), evaluate(tr, t));
  double q[9], qd[9], qdd[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      q[3 * i + j] = s.legs[static_cast<std::size_t>(i)].q[static_cast<std::size_t>(j)];
      qd[3 * i + j] = s.legs[static_cast<std::size_t>(i)].qd[static_cast<std::size_t>(j)];
      qdd[3 * i + j] = s.legs[static_cast<std::size_t>(i)].qdd[static_cast<std::size_t>(j)];
    }
  const auto& p = s.platform;
  vector6 lambda;
  const int status = mepam::fixed::idm_ki_full<double>(q, qd, qdd, p.R.data(), p.p.data(), p.v.data(),
                                                       p.omega.data(), p.vdot.data(), p.omegadot.data(),
                                                       s.wrench.data(), lambda.data());
  REQUIRE(status == 0);
  return lambda;
}

struct drift {
  double position = 0;     // max_t |p_sim - p_traj|, m
  double orientation = 0;  // max_t angle(R_traj^T R_sim), rad
  double loop = 0;         // max_t loop violation, m
  double seconds = 0;      // wall time of the run
};

drift simulate(const simulation_options& o, double duration, bool torques) {
  const trajectory_description tr = paper_trajectory('A');
  const mechanism_state initial = runtime::solve_kinematics(mepam_config(), evaluate(tr, 0.0));
  reference_simulation sim(mepam_config(), initial, o);
  const auto start = std::chrono::steady_clock::now();
  const auto samples = sim.run(
      duration, [&](double t) { return torques ? generated_lambda(tr, t) : vector6(vector6::Zero()); },
      std::max(1, static_cast<int>(0.01 / o.timestep + 0.5)));  // every 10 ms
  drift d;
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& s : samples) {
    const platform_state ref = evaluate(tr, s.t);
    d.position = std::max(d.position, (s.p - runtime::to_vector(ref.p)).norm());
    d.orientation =
        std::max(d.orientation, Eigen::AngleAxisd(runtime::rotation_matrix(ref.R).transpose() * s.R).angle());
    d.loop = std::max(d.loop, s.loop_violation);
  }
  REQUIRE(samples.back().t == Approx(duration).epsilon(1e-9));
  return d;
}

simulation_options setting(double timestep, integrator_kind integrator, double timeconst) {
  simulation_options o;
  o.timestep = timestep;
  o.integrator = integrator;
  o.solref = {timeconst, 1.0};
  return o;
}

void print(const char* label, const drift& d) {
  std::printf("%-34s drift %.3e m, %.3e rad; loop violation %.3e m; %.2f s\n", label, d.position, d.orientation,
              d.loop, d.seconds);
}

}  // namespace

// The settings compared (run with the tag to see them; not part of the default run).
TEST_CASE("simulation: drift per setting", "[.][simulation][settings]") {
  struct row {
    const char* label;
    simulation_options o;
  };
  const row rows[] = {
      {"RK4 h=1e-4 timeconst 2e-3", setting(1e-4, integrator_kind::rk4, 2e-3)},
      {"RK4 h=1e-4 timeconst 2e-4", setting(1e-4, integrator_kind::rk4, 2e-4)},
      {"RK4 h=5e-5 timeconst 1e-4", setting(5e-5, integrator_kind::rk4, 1e-4)},
      {"RK4 h=2e-5 timeconst 4e-5", setting(2e-5, integrator_kind::rk4, 4e-5)},
      {"RK4 h=5e-4 timeconst 1e-3", setting(5e-4, integrator_kind::rk4, 1e-3)},
      {"RK4 h=1e-3 timeconst 2e-3", setting(1e-3, integrator_kind::rk4, 2e-3)},
      {"Euler h=1e-4 timeconst 2e-3", setting(1e-4, integrator_kind::euler, 2e-3)},
      {"Euler h=1e-5 timeconst 2e-4", setting(1e-5, integrator_kind::euler, 2e-4)},
  };
  for (const auto& r : rows) print(r.label, simulate(r.o, 1.0, true));
}

TEST_CASE("simulation: the generated inverse model drives MuJoCo along trajectory A", "[simulation]") {
  // Chosen setting: RK4, h = 5e-5 s, connect solref (1e-4 s, 1), solimp 0.9999
  // (simulation_options' defaults). Measured over 1 s (Release, 1.4 s of wall time):
  //   RK4   h=1e-4 tc=2e-3: 5.4e-5 m, 7.3e-3 rad, loops 8.2e-7 m
  //   RK4   h=1e-4 tc=2e-4: 2.1e-6 m, 1.8e-4 rad, loops 8.3e-9 m
  //   RK4   h=5e-5 tc=1e-4: 5.2e-7 m, 4.5e-5 rad, loops 2.1e-9 m   <- chosen
  //   RK4   h=2e-5 tc=4e-5: 8.4e-8 m, 7.1e-6 rad, loops 3.3e-10 m (3.6 s)
  //   Euler h=1e-4 tc=2e-3: 9.9e-3 m, 0.60 rad;  Euler h=1e-5 tc=2e-4: 1.0e-3 m, 5.6e-2 rad
  // The drift falls as tc^2: it is the constraints' softness, not a model
  // mismatch. So the test compares the chosen setting with one of twice the
  // step and twice the time constant (RK4's h^4 error is far below either):
  // drift = C tc^2 + E, E what does not fall with the softness (a model
  // mismatch), gives ratio = (4 C tc^2 + E) / (C tc^2 + E). The ratio lies in
  // [3.25, 4.75] exactly when |E| < C tc^2 / 4 (Richardson): the generated
  // model's share of the drift is below a quarter of the softness's. The bounds
  // follow from that law, not from this machine's figures.
  const simulation_options chosen;
  REQUIRE(chosen.timestep == 5e-5);
  REQUIRE(chosen.solref[0] == 1e-4);
  const drift d = simulate(chosen, 1.0, true);
  print("chosen (RK4 h=5e-5 tc=1e-4)", d);
  const drift soft = simulate(setting(2 * chosen.timestep, integrator_kind::rk4, 2 * chosen.solref[0]), 1.0, true);
  print("softer (RK4 h=1e-4 tc=2e-4)", soft);
  for (const auto& [what, fine, coarse] : {std::tuple<const char*, double, double>{"position", d.position, soft.position},
                                           {"orientation", d.orientation, soft.orientation},
                                           {"loop violation", d.loop, soft.loop}}) {
    INFO(what << ": " << coarse << " at 2 tc, " << fine << " at tc, ratio " << coarse / fine);
    CHECK(coarse / fine > 3.25);
    CHECK(coarse / fine < 4.75);
  }
  // Absolute, against a gross failure: MuJoCo's soft constraint (solref tc,
  // damping ratio 1) relaxes a violation like a critically damped spring of
  // period ~tc, so the violation is about a tc^2 for a loop acceleration demand
  // a; a < 100 m/s^2 (light legs, 0.1 N m torques) and tc = 1e-4 s give 1e-6 m.
  // The position and orientation bounds (1e-5 m, 1e-3 rad) are 1e-4 of the
  // trajectory's amplitudes (5 cm, pi/4), far above the softness's drift and
  // far below a wrong model's (lambda = 0 moves it 0.14 m, below).
  CHECK(d.loop < 1e-6);
  CHECK(d.position < 1e-5);
  CHECK(d.orientation < 1e-3);
}

TEST_CASE("simulation: without torques the platform falls", "[simulation]") {
  const drift d = simulate(simulation_options{}, 0.3, false);
  print("lambda = 0 for 0.3 s", d);
  // Free fall alone moves it g t^2 / 2 = 0.44 m in 0.3 s; the legs' dynamics
  // slow it, but a hundredth of that is far above any drift of the driven run.
  CHECK(d.position > 1e-2);
}

TEST_CASE("simulation: refuses bad options and keeps its initial state", "[simulation]") {
  const trajectory_description tr = paper_trajectory('A');
  const mechanism_state initial = runtime::solve_kinematics(mepam_config(), evaluate(tr, 0.0));
  simulation_options o;
  o.solref = {o.timestep, 1.0};  // below 2 timesteps: MuJoCo would silently clamp it
  CHECK_THROWS_AS([&] { reference_simulation bad(mepam_config(), initial, o); }(), std::invalid_argument);
  o = simulation_options{};
  o.solimp[0] = 1.0;
  CHECK_THROWS_AS([&] { reference_simulation bad(mepam_config(), initial, o); }(), std::invalid_argument);

  reference_simulation sim(mepam_config(), initial);
  const auto s0 = sim.sample();
  CHECK(s0.t == 0.0);
  CHECK((s0.p - runtime::to_vector(initial.platform.p)).norm() < 1e-15);
  CHECK(s0.loop_violation < 1e-12);  // assembled at the initial state
  const mechanism_state back = sim.state();
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      CHECK(back.legs[i].q[j] == initial.legs[i].q[j]);
      CHECK(back.legs[i].qd[j] == Approx(initial.legs[i].qd[j]).margin(1e-14));
    }
  for (std::size_t k = 0; k < 3; ++k)
    CHECK(back.platform.omega[k] == Approx(initial.platform.omega[k]).margin(1e-14));
  for (int k = 0; k < 10; ++k) sim.step(generated_lambda(tr, sim.time() + 2.5e-5));
  CHECK(sim.time() == Approx(10 * 5e-5));
  sim.reset();
  CHECK(sim.time() == 0.0);
  CHECK((sim.sample().p - s0.p).norm() == 0.0);
}
