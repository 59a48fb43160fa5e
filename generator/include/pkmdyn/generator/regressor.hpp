// Regressor form (Eq. 43): every model is linear in the inertial parameters,
// lambda = D chi; the numeric rank test of the base set (Gautier 1991).
#pragma once

#include <vector>

#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/models.hpp"

namespace pkmdyn::gen {

struct rank_report {
  int states = 0;
  int numeric_rank = 0;
  double tolerance = 1e-10;
  std::vector<double> singular_values;  // of the column-scaled stacked standard regressor
  double reconstruction_error = 0.0;    // max |D_b K - D| / max |D|
  // The rank when every leg carries the same inertial parameters (each leg
  // parameter's columns summed over the legs, as identifying one parameter set
  // for identical legs would): 0 when the legs differ in body count.
  int shared_legs_rank = 0;
};

// Stacks the standard regressor over `states` seeded random states of the
// trajectory family and checks the base set's size against its rank.
rank_report check_minimality(const mechanism_description& m, const base_parameter_set& set, int states = 200,
                             unsigned seed = 1991);

// The regressor columns of an inertia-mode model, evaluated numerically:
// lambda is linear in the parameter input, so column k is lambda(e_k).
std::vector<std::vector<double>> numeric_regressor(const ir_function& f, std::vector<std::vector<double>> inputs,
                                                   std::size_t parameter_input);

}  // namespace pkmdyn::gen
