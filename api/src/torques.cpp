// api::torques: an inverse dynamic model, interpreted or compiled, along a trajectory.
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "pkmdyn/api.hpp"
#include "pkmdyn/io/csv.hpp"
#include "pkmdyn/kinematics.hpp"

namespace pkmdyn::api {

namespace {

gen::function_method method_of(const std::string& s) {
  if (s == "ki") return gen::function_method::ki;
  if (s == "noc") return gen::function_method::noc;
  throw input_error("--method: expected ki or noc, got '" + s + "'");
}

gen::parameter_set params_of(const std::string& s) {
  if (s == "full") return gen::parameter_set::full;
  if (s == "base") return gen::parameter_set::base;
  throw input_error("--params: expected full or base, got '" + s + "'");
}

void check_noise(double noise) {
  if (!(noise >= 0) || !std::isfinite(noise))
    throw input_error("--noise: expected a fraction >= 0, got " + io::message_number(noise));
}

std::string at_time(double t) { return "t = " + io::number_text(t) + " s: "; }

// Noise on the motor torques only, scaled per motor by its RMS along the trajectory.
void add_noise(io::table& t, double fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t k = 0; k < t.columns.size(); ++k) {
    if (t.columns[k].rfind("tau", 0) != 0) continue;
    double rms = 0;
    for (const auto& r : t.rows) rms += r[k] * r[k];
    rms = std::sqrt(rms / static_cast<double>(t.rows.size()));
    for (auto& r : t.rows) r[k] += fraction * rms * gauss(rng);
  }
}

}  // namespace

std::vector<double> motor_torques(const mechanism_description& m, const std::vector<double>& lambda) {
  std::vector<double> tau;
  std::size_t offset = 0;
  for (const auto& leg : m.legs) {
    const auto n = static_cast<Eigen::Index>(leg.active_count());
    // tau = A^-T lambda: solve A^T tau = lambda (A is small; Eigen does it).
    Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
    if (leg.motors.size() == static_cast<std::size_t>(n * n))
      for (Eigen::Index r = 0; r < n; ++r)
        for (Eigen::Index c = 0; c < n; ++c) A(r, c) = leg.motors[static_cast<std::size_t>(r * n + c)];
    const Eigen::VectorXd l = Eigen::Map<const Eigen::VectorXd>(lambda.data() + offset, n);
    const Eigen::VectorXd t = A.transpose().fullPivLu().solve(l);
    tau.insert(tau.end(), t.data(), t.data() + n);
    offset += static_cast<std::size_t>(n);
  }
  return tau;
}

io::table torques(const mechanism& m, const trajectory_description& tr, const torque_options& o) {
  check_noise(o.noise);  // before the derivation, which takes a while
  const function_spec spec{gen::function_scope::idm, method_of(o.method), params_of(o.params), emission_mode::inertia};
  return torques(m, tr, derive(m, spec), o.noise, o.seed);
}

io::table torques(const mechanism& m, const trajectory_description& tr, const evaluator& f, double noise,
                  unsigned seed) {
  check_noise(noise);
  const mechanism_description& d = m.description();
  std::vector<double> chi = d.standard_parameters();
  if (f.spec().params == gen::parameter_set::base) chi = m.base_placement().values;
  const std::size_t lambda_index = f.output_index("lambda");
  io::table t{io::torque_columns(d), {}};
  std::vector<Eigen::Vector3d> ik_seed;
  std::vector<std::vector<double>> out;
  for (int s = 0; s < tr.samples; ++s) {
    const double time = tr.time(s);
    const pose_coordinates pc = evaluate_coordinates(tr, time);
    mechanism_state st;
    try {
      st = runtime::solve_kinematics(d, platform_state_from_coordinates(pc), ik_seed);
    } catch (const kinematics_error& e) {
      throw kinematics_error(e.kind, e.leg, at_time(time) + e.what());
    }
    ik_seed.clear();
    std::vector<double> row = {time};
    row.insert(row.end(), pc.x.begin(), pc.x.end());
    for (const auto& leg : st.legs) {
      row.insert(row.end(), leg.q.begin(), leg.q.end());
      ik_seed.emplace_back(leg.q[0], leg.q[1], leg.q[2]);
    }
    const auto in = state_inputs(f, st, chi);
    if (const int status = f.evaluate(in, out); status != 0) throw f.failure(status, in, at_time(time));
    const std::vector<double>& lambda = out[lambda_index];
    const std::vector<double> tau = motor_torques(d, lambda);
    row.insert(row.end(), lambda.begin(), lambda.end());
    row.insert(row.end(), tau.begin(), tau.end());
    for (std::size_t k = 0; k < row.size(); ++k)
      if (!std::isfinite(row[k]))
        // The guards passed, so a non-finite value comes from a near-singular solve.
        throw kinematics_error(kinematic_failure::parallel_singular, -1,
                               at_time(time) + t.columns[k] + " is not finite");
    t.rows.push_back(std::move(row));
  }
  if (noise > 0) add_noise(t, noise, seed);
  return t;
}

}  // namespace pkmdyn::api
