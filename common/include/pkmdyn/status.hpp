// The status codes every generated function and the interpreter return
// (docs/conventions.md states the criterion behind each), their messages and
// the kinematic_failure each one is.
#pragma once

#include "pkmdyn/errors.hpp"

namespace pkmdyn {

enum model_status : int {
  model_ok = 0,
  model_unreachable = -1,          // a vertex is beyond a leg's reach
  model_leg_singular = -2,         // a leg's Jacobian J_3i is singular
  model_parallel_singular = -3,    // J_M^-1 (or the wrench solve) is singular
  model_out_of_range = -4,         // a joint is outside its range
  model_inertia_singular = -5,     // I_M is not positive definite (direct models)
  model_non_finite_input = -6,     // an input is NaN or infinite
};

// What a nonzero status means, as a phrase ("a leg is singular").
inline const char* status_message(int status) {
  switch (status) {
    case model_unreachable: return "unreachable: a vertex is beyond a leg's reach";
    case model_leg_singular: return "leg singular: a leg's Jacobian J_3i is singular";
    case model_parallel_singular: return "parallel singular: J_M^-1 is singular";
    case model_out_of_range: return "out of range: a joint is outside its range";
    case model_inertia_singular: return "inertia not positive definite: I_M is not positive definite";
    case model_non_finite_input: return "non-finite input: an input is NaN or infinite";
  }
  return "unknown status";
}

inline kinematic_failure failure_of(int status) {
  switch (status) {
    case model_unreachable: return kinematic_failure::unreachable;
    case model_leg_singular: return kinematic_failure::leg_singular;
    case model_out_of_range: return kinematic_failure::out_of_range;
    case model_inertia_singular: return kinematic_failure::inertia_singular;
    case model_non_finite_input: return kinematic_failure::non_finite_input;
  }
  return kinematic_failure::parallel_singular;
}

}  // namespace pkmdyn
