// Khalil–Kleinfinger transforms and the symbolic view of a mechanism that the
// derivation works on: numbers folded in or symbols, depending on the mode.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pkmdyn/description.hpp"
#include "pkmdyn/legs/leg_type.hpp"
#include "pkmdyn/generator/slp.hpp"

namespace pkmdyn::gen {

// interfaces.md section 4: what is folded in as a constant and what is an input.
enum class emission_mode { fixed, inertia, geometry };
const char* mode_name(emission_mode m);

struct sym_joint {
  joint_type type = joint_type::revolute;
  bool active = false;
  ex gamma, alpha, theta;  // exact angles; theta is the constant part (P joints)
  ex b, d, r;              // lengths; r is the constant part (R joints)
  std::optional<std::array<double, 2>> range;  // of the joint variable
};

using chi_vector = std::array<ex, 10>;  // [XX XY XZ YY YZ ZZ MX MY MZ M]

struct sym_leg {
  std::vector<sym_joint> joints;
  std::vector<chi_vector> chi;  // one per body
  vec3 vertex;                  // b_i in P
  vec3 tip{0, 0, 0};            // the spherical joint's centre in frame 3
  bool has_tip() const { return !(tip[0].is_zero() && tip[1].is_zero() && tip[2].is_zero()); }
  int elbow = 1;
  std::optional<legs::leg_type> type;  // none: no closed-form inverse geometry
};

struct sym_mechanism {
  std::vector<sym_leg> legs;
  chi_vector platform_chi;
  vec3 gravity;
  std::size_t body_count() const { return legs.size() * 3 + 1; }
  // Inertial parameters of all bodies in the standard order, as a flat list.
  std::vector<ex> standard_parameters() const;
  void set_standard_parameters(const std::vector<ex>& chi);
};

// A joint angle of the description as an exact GiNaC number where possible.
ex angle_value(const angle& a);

// Builds the symbolic mechanism. In `inertia` and `geometry` modes the
// inertial parameters become the input array "chi" (standard order); in
// `geometry` mode the non-zero lengths and vertex coordinates become the input
// array "geometry" too (in the order geometry_names lists). Zero lengths stay
// structural zeros in every mode.
sym_mechanism make_symbolic(const mechanism_description& m, emission_mode mode, program& p, bool with_chi = true);
std::vector<std::string> geometry_names(const mechanism_description& m);
std::vector<double> geometry_values(const mechanism_description& m);
// Names in the standard order, "XX1_2" (link 1 of leg 2) .. "MP" (base_params.cpp).
std::vector<std::string> standard_parameter_names(const mechanism_description& m);

// KK transform of one joint for the joint variable q: rotation j-1_R_j and
// the origin of frame j in frame j-1. sin/cos of the joint are computed once.
struct kk_transform {
  mat3 R;
  vec3 p;
};
kk_transform joint_transform(program& p, const sym_joint& j, const ex& q);

}  // namespace pkmdyn::gen
