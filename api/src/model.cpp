// api::model: a derived function, its arguments, counts and interpreter.
#include "pkmdyn/api.hpp"

#include <cmath>

#include "pkmdyn/status.hpp"

namespace pkmdyn::api {

namespace {
std::vector<argument> arguments(const std::vector<gen::ir_array>& a) {
  std::vector<argument> r;
  for (const auto& x : a) r.push_back({x.name, x.size, x.doc});
  return r;
}
}  // namespace

model::model(gen::model_function f)
    : f_(std::move(f)),
      spec_(function_spec::from_name(f_.name, f_.mode)),
      inputs_(arguments(f_.ir.inputs)),
      outputs_(arguments(f_.ir.outputs)) {}

const std::string& model::name() const { return f_.name; }
long model::mul() const { return f_.ir.counts().mul; }
long model::div() const { return f_.ir.counts().div; }
long model::add() const { return f_.ir.counts().add; }
std::map<std::string, long> model::calls() const { return f_.ir.counts().calls; }

int model::evaluate(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const {
  if (in.size() != inputs_.size())
    throw input_error(name() + ": " + std::to_string(in.size()) + " inputs given, it takes " +
                      std::to_string(inputs_.size()));
  for (std::size_t k = 0; k < in.size(); ++k)
    if (in[k].size() != inputs_[k].size)
      throw input_error(name() + ": input " + inputs_[k].name + ": " + std::to_string(in[k].size()) +
                        " values, it takes " + std::to_string(inputs_[k].size));
  return f_.ir.evaluate(in, out);
}

kinematics_error model::failure(int status, const std::vector<std::vector<double>>& in,
                                const std::string& where) const {
  std::string what = where + name() + ": " + status_message(status);
  if (status == model_non_finite_input)
    for (std::size_t k = 0; k < in.size() && k < inputs_.size(); ++k)
      for (std::size_t i = 0; i < in[k].size(); ++i)
        if (!std::isfinite(in[k][i]))
          return kinematics_error(failure_of(status), -1,
                                  what + " (" + inputs_[k].name + "[" + std::to_string(i) + "] = " +
                                      std::to_string(in[k][i]) + ")");
  return kinematics_error(failure_of(status), -1, what);
}

void model::evaluate_rows(std::size_t n, const std::vector<const double*>& in, const std::vector<double*>& out,
                          int* status) const {
  if (in.size() != inputs_.size() || out.size() != outputs_.size())
    throw input_error(name() + ": " + std::to_string(in.size()) + " input and " + std::to_string(out.size()) +
                      " output arrays given, it takes " + std::to_string(inputs_.size()) + " and " +
                      std::to_string(outputs_.size()));
  std::vector<std::vector<double>> a(in.size()), r;
  for (std::size_t k = 0; k < in.size(); ++k) a[k].resize(inputs_[k].size);
  for (std::size_t row = 0; row < n; ++row) {
    for (std::size_t k = 0; k < in.size(); ++k)
      std::copy(in[k] + row * inputs_[k].size, in[k] + (row + 1) * inputs_[k].size, a[k].begin());
    status[row] = f_.ir.evaluate(a, r);
    for (std::size_t k = 0; k < out.size(); ++k)
      for (std::size_t j = 0; j < outputs_[k].size; ++j)
        out[k][row * outputs_[k].size + j] = k < r.size() && j < r[k].size() ? r[k][j] : 0.0;
  }
}

std::size_t model::input_index(const std::string& n) const {
  for (std::size_t k = 0; k < inputs_.size(); ++k)
    if (inputs_[k].name == n) return k;
  throw input_error(name() + " has no input '" + n + "'");
}

std::size_t model::output_index(const std::string& n) const {
  for (std::size_t k = 0; k < outputs_.size(); ++k)
    if (outputs_[k].name == n) return k;
  throw input_error(name() + " has no output '" + n + "'");
}

model derive(const mechanism& m, const function_spec& spec) {
  const gen::base_placement* base = spec.params == gen::parameter_set::base ? &m.base_placement() : nullptr;
  return model(gen::build_function(m.description(), spec, m.reference(), base));
}

std::vector<std::vector<double>> state_inputs(const model& f, const mechanism_state& st,
                                              const std::vector<double>& chi) {
  std::vector<double> q, qd, qdd;
  for (const auto& leg : st.legs) {
    q.insert(q.end(), leg.q.begin(), leg.q.end());
    qd.insert(qd.end(), leg.qd.begin(), leg.qd.end());
    qdd.insert(qdd.end(), leg.qdd.begin(), leg.qdd.end());
  }
  const platform_state& ps = st.platform;
  auto vec = [](const auto& a) { return std::vector<double>(a.begin(), a.end()); };
  const std::map<std::string, std::vector<double>> by_name = {
      {"q", q},           {"qd", qd},         {"qdd", qdd},         {"R", vec(ps.R)},
      {"p", vec(ps.p)},   {"v", vec(ps.v)},   {"omega", vec(ps.omega)}, {"vdot", vec(ps.vdot)},
      {"omegadot", vec(ps.omegadot)},          {"wrench", vec(st.wrench)}, {"chi", chi}, {"chi_base", chi}};
  std::vector<std::vector<double>> in;
  for (const auto& a : f.inputs()) {
    const auto it = by_name.find(a.name);
    if (it == by_name.end()) throw input_error(f.name() + ": input " + a.name + " is not part of a mechanism state");
    in.push_back(it->second);
  }
  return in;
}

}  // namespace pkmdyn::api
