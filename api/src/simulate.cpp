// api::simulate: the interpreted direct and inverse models under RK4.
#include <cmath>

#include "pkmdyn/api.hpp"
#include "pkmdyn/io/csv.hpp"
#include "pkmdyn/simulation.hpp"

namespace pkmdyn::api {

namespace {

using io::number_text;

// A pipeline or direct model evaluated at a resolved state, the other inputs set by name.
class state_function {
 public:
  state_function(model f, const std::vector<double>& chi) : f_(std::move(f)) {
    for (const auto& a : f_.inputs()) in_.emplace_back(a.size, 0.0);
    set("chi", chi.data());
  }
  void set(const std::string& name, const double* v) {
    for (std::size_t k = 0; k < in_.size(); ++k)
      if (f_.inputs()[k].name == name) std::copy(v, v + in_[k].size(), in_[k].begin());
  }
  runtime::vector6 run(const runtime::resolved_state& s, const std::string& output) {
    double R[9];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R[3 * i + j] = s.pose.R(i, j);
    set("R", R);
    set("p", s.pose.p.data());
    set("v", s.twist.data());
    set("omega", s.twist.data() + 3);
    const int status = f_.evaluate(in_, out_);
    if (status != 0) throw f_.failure(status, in_);
    return Eigen::Map<const runtime::vector6>(out_[f_.output_index(output)].data());
  }

 private:
  model f_;
  std::vector<std::vector<double>> in_, out_;
};

void check(const simulate_options& o, double duration) {
  if (!(o.dt > 0) || !std::isfinite(o.dt) || o.dt > duration)
    throw input_error("--dt: expected 0 < dt <= duration (" + io::message_number(duration) + " s), got " +
                      io::message_number(o.dt));
  if (o.duration < 0 || !std::isfinite(o.duration))
    throw input_error("--duration: expected a positive number of seconds, got " + io::message_number(o.duration));
  if (!(o.kp >= 0) || !(o.kd >= 0) || !std::isfinite(o.kp) || !std::isfinite(o.kd))
    throw input_error("--kp, --kd: expected finite gains >= 0");
  if (o.controller != "none" && o.controller != "computed-torque")
    throw input_error("--controller: expected none or computed-torque, got '" + o.controller + "'");
  if (o.method != "ki" && o.method != "noc") throw input_error("--method: expected ki or noc, got '" + o.method + "'");
  for (double v : o.offset)
    if (!std::isfinite(v)) throw input_error("--offset: every entry must be a finite number");
}

}  // namespace

simulation simulate(const mechanism& m, const trajectory_description& tr, const simulate_options& o) {
  const double duration = o.duration > 0 ? o.duration : tr.duration;
  check(o, duration);
  const double steps_real = std::round(duration / o.dt);
  if (steps_real > 1e7) throw input_error("--dt: " + io::message_number(steps_real) + " steps; at most 1e7");
  const int steps = static_cast<int>(steps_real);
  const mechanism_description& d = m.description();
  const gen::function_method method = o.method == "ki" ? gen::function_method::ki : gen::function_method::noc;
  const std::vector<double> chi = d.standard_parameters();
  auto ddm = std::make_shared<state_function>(
      derive(m, {gen::function_scope::ddm, method, gen::parameter_set::full, emission_mode::inertia}), chi);
  auto idm = std::make_shared<state_function>(
      derive(m, {gen::function_scope::pipeline, method, gen::parameter_set::full, emission_mode::inertia}), chi);
  const runtime::direct_model direct = [ddm](const runtime::resolved_state& s, const runtime::vector6& lambda) {
    ddm->set("lambda", lambda.data());
    return ddm->run(s, "qdd");
  };
  const runtime::inverse_model inverse = [idm](const runtime::resolved_state& s, const runtime::vector6& tdot) {
    idm->set("vdot", tdot.data());
    idm->set("omegadot", tdot.data() + 3);
    return idm->run(s, "lambda");
  };
  const runtime::force_law law = o.controller == "computed-torque"
                                     ? runtime::computed_torque(tr, inverse, o.kp, o.kd)
                                     : runtime::feed_forward(d, tr, inverse);
  pose_coordinates c0 = evaluate_coordinates(tr, 0.0);
  for (int k = 0; k < 6; ++k) c0.x[k] += o.offset[k];
  runtime::initial_state x0;
  try {
    x0 = runtime::state_of(d, platform_state_from_coordinates(c0));
  } catch (const kinematics_error& e) {
    throw kinematics_error(e.kind, e.leg, "initial pose (t = 0 s, with --offset): " + std::string(e.what()));
  }
  simulation r;
  std::vector<runtime::simulation_sample> samples;
  try {
    runtime::simulate_into(samples, d, 0.0, x0.x, x0.s.pose, o.dt, steps, direct, law);
  } catch (const kinematics_error& e) {
    r.stop = e;
  }
  r.table.columns = io::simulation_columns(d);
  for (const auto& s : samples) {
    const std::array<double, 6> x = runtime::pose_coordinates_of(s.s.pose.R, s.s.pose.p);
    const runtime::vector6 e = runtime::pose_error(tr, s.t, s.s);
    const std::vector<double> lambda(s.lambda.data(), s.lambda.data() + 6);
    const std::vector<double> tau = motor_torques(d, lambda);
    std::vector<double> row = {s.t};
    row.insert(row.end(), x.begin(), x.end());
    row.insert(row.end(), e.data(), e.data() + 6);
    row.insert(row.end(), s.x.q.data(), s.x.q.data() + 6);
    row.insert(row.end(), lambda.begin(), lambda.end());
    row.insert(row.end(), tau.begin(), tau.end());
    row.push_back(s.s.pose.iterations);
    row.push_back(0);
    r.table.rows.push_back(std::move(row));
  }
  if (r.stop && !r.table.rows.empty()) r.table.rows.back().back() = io::stop_code(r.stop->kind);
  return r;
}

}  // namespace pkmdyn::api
