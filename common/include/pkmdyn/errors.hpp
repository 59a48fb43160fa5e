// Error types shared by every stage. Messages are complete sentences that name
// where the problem is (file:line: key, sample time, leg).
#pragma once

#include <stdexcept>
#include <string>

namespace pkmdyn {

// Bad input: a config, trajectory, data file or flag. what() = "file:line: key: reason".
struct input_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A pose the mechanism cannot take or must not be driven through.
enum class kinematic_failure {
  unreachable,
  out_of_range,
  leg_singular,
  parallel_singular,
  no_convergence,
  inertia_singular,  // I_M not positive definite
  non_finite_input,  // NaN or infinity in an input
};

struct kinematics_error : std::runtime_error {
  kinematics_error(kinematic_failure kind_, int leg_, const std::string& what)
      : std::runtime_error(what), kind(kind_), leg(leg_) {}
  kinematic_failure kind;
  int leg;  // 0-based leg index, -1 when the whole mechanism is concerned
};

}  // namespace pkmdyn
