// api::identify with the interpreted regressor when no compiled one is given.
#include "pkmdyn/api.hpp"

namespace pkmdyn::api {

ident::regressor_model interpreted_regressor(const mechanism& m) {
  const function_spec spec{gen::function_scope::regressor, gen::function_method::ki, gen::parameter_set::base,
                           emission_mode::inertia};
  auto f = std::make_shared<model>(derive(m, spec));
  const std::size_t d = f->output_index("D");
  ident::regressor_model r;
  r.names = m.base_placement().names;
  r.values = m.base_placement().values;
  r.evaluate = [f, d](const mechanism_state& st, double* D) {
    std::vector<std::vector<double>> out;
    const int status = f->evaluate(state_inputs(*f, st), out);
    if (status == 0) std::copy(out[d].begin(), out[d].end(), D);
    return status;
  };
  return r;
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
