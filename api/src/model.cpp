// api::model: a derived function, its counts and interpreter.
#include "pkmdyn/api.hpp"

#include <algorithm>

namespace pkmdyn::api {

namespace {
std::vector<argument> arguments(const std::vector<gen::ir_array>& a) {
  std::vector<argument> r;
  for (const auto& x : a) r.push_back({x.name, x.size, x.doc});
  return r;
}
}  // namespace

model::model(gen::model_function f)
    : evaluator(function_spec::from_name(f.name, f.mode), f.name, arguments(f.ir.inputs), arguments(f.ir.outputs)),
      f_(std::move(f)) {}

long model::mul() const { return f_.ir.counts().mul; }
long model::div() const { return f_.ir.counts().div; }
long model::add() const { return f_.ir.counts().add; }
std::map<std::string, long> model::calls() const { return f_.ir.counts().calls; }

int model::run(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const {
  return f_.ir.evaluate(in, out);
}

void model::run_rows(std::size_t n, const std::vector<const double*>& in, const std::vector<double*>& out,
                     int* status) const {
  const auto& inputs = this->inputs();
  const auto& outputs = this->outputs();
  std::vector<std::vector<double>> a(in.size()), r;
  for (std::size_t k = 0; k < in.size(); ++k) a[k].resize(inputs[k].size);
  for (std::size_t row = 0; row < n; ++row) {
    for (std::size_t k = 0; k < in.size(); ++k)
      std::copy(in[k] + row * inputs[k].size, in[k] + (row + 1) * inputs[k].size, a[k].begin());
    status[row] = f_.ir.evaluate(a, r);
    for (std::size_t k = 0; k < out.size(); ++k)
      for (std::size_t j = 0; j < outputs[k].size; ++j)
        out[k][row * outputs[k].size + j] = k < r.size() && j < r[k].size() ? r[k][j] : 0.0;
  }
}

model derive(const mechanism& m, const function_spec& spec) {
  const gen::base_placement* base = spec.params == gen::parameter_set::base ? &m.base_placement() : nullptr;
  return model(gen::build_function(m.description(), spec, m.reference(), base));
}

std::vector<std::vector<double>> state_inputs(const evaluator& f, const mechanism_state& st,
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
