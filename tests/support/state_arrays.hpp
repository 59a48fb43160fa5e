// The input arrays a generated function takes from a mechanism state, by the
// argument names of interfaces.md section 4 (q, qd, qdd, R, p, v, omega,
// vdot, omegadot, wrench) and the test value of the direct models' `lambda`;
// the tests that feed every function of a mode add their own `chi`, `jm_lu`, ...
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "pkmdyn/state.hpp"

namespace pkmdyn::test {

// Active joint forces of the direct models: a spread of signs and sizes (N m).
inline const std::vector<double> direct_model_lambda = {0.31, -0.12, 0.05, 0.27, -0.22, 0.09};

// The array named `name` of state `s`; nullopt for a name the state does not give.
inline std::optional<std::vector<double>> state_array(const std::string& name, const mechanism_state& s) {
  auto vec = [](const auto& a) { return std::vector<double>(a.begin(), a.end()); };
  if (name == "q" || name == "qd" || name == "qdd") {
    std::vector<double> v;
    for (const auto& leg : s.legs) {
      const auto& a = name == "q" ? leg.q : name == "qd" ? leg.qd : leg.qdd;
      v.insert(v.end(), a.begin(), a.end());
    }
    return v;
  }
  if (name == "R") return vec(s.platform.R);
  if (name == "p") return vec(s.platform.p);
  if (name == "v") return vec(s.platform.v);
  if (name == "omega") return vec(s.platform.omega);
  if (name == "vdot") return vec(s.platform.vdot);
  if (name == "omegadot") return vec(s.platform.omegadot);
  if (name == "wrench") return vec(s.wrench);
  if (name == "lambda") return direct_model_lambda;
  return std::nullopt;
}

}  // namespace pkmdyn::test
