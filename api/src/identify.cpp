// api::identify with the interpreted regressor when no other one is given.
#include "pkmdyn/api.hpp"

namespace pkmdyn::api {

ident::regressor_model regressor(const mechanism& m, std::shared_ptr<const evaluator> f) {
  const std::size_t d = f->output_index("D");
  const gen::base_placement& base = m.base_placement();
  std::size_t joints = 0;
  for (const auto& leg : m.description().legs) joints += leg.active_count();
  if (f->outputs()[d].size != joints * base.names.size())
    throw input_error(f->name() + ": output D has " + std::to_string(f->outputs()[d].size) +
                      " values, a base regressor of " + m.name() + " has " + std::to_string(joints) + " x " +
                      std::to_string(base.names.size()));
  ident::regressor_model r;
  r.names = base.names;
  r.values = base.values;
  r.evaluate = [f, d](const mechanism_state& st, double* D) {
    std::vector<std::vector<double>> out;
    const int status = f->evaluate(state_inputs(*f, st), out);
    if (status == 0) std::copy(out[d].begin(), out[d].end(), D);
    return status;
  };
  return r;
}

ident::regressor_model interpreted_regressor(const mechanism& m) {
  const function_spec spec{gen::function_scope::regressor, gen::function_method::ki, gen::parameter_set::base,
                           emission_mode::inertia};
  return regressor(m, std::make_shared<model>(derive(m, spec)));
}

ident::identification_result identify(const mechanism& m, const trajectory_description& tr,
                                      const io::sample_table& data, const identify_options& options,
                                      const ident::regressor_model* regressor) {
  ident::regressor_model own;
  if (!regressor) {
    own = interpreted_regressor(m);
    regressor = &own;
  }
  const ident::linear_system sys = ident::stack_regressor(m.description(), *regressor, tr, data, options.stack);
  return ident::solve(sys, options.solve, data.source);
}

}  // namespace pkmdyn::api
