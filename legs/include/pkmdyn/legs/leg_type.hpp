// The leg types pkmdyn knows (general-legs.md section 2), and what a caller
// asks of a leg without knowing its type: which type it is (or why it is
// none), whether it takes an `elbow`, its margins and CSV column names.
//
// Each type is one header (planar_2rp.hpp, ...) providing
//   name, mismatch(leg) (empty when the leg is of the type, else the reason),
//   inverse_geometry(ops, leg, vertex, leg_index) (the closed form and its
//   branch rule, a template on the scalar), margins(leg, q), reach_text,
//   branch_text, branch_of(leg, q).
// `ops` is the instantiating side's policy: `scalar`, name(x) (a temporary
// for the generator, identity for double), cos/sin of a KK angle,
// sqrt/atan2, inverse(x) = 1/x, angle(value, sine, cosine) (a revolute
// joint's value with its sine and cosine in closed form, so the generated
// code needs no sin/cos call; returns value), check_range(value, range, leg,
// joint) and check_cosine(c, leg) (unreachable unless |c| <= 1; returns c).
// docs/legs.md lists the steps to add a type.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pkmdyn/legs/p_u.hpp"
#include "pkmdyn/legs/planar_2rp.hpp"
#include "pkmdyn/legs/r_u.hpp"
#include "pkmdyn/legs/u_p.hpp"

namespace pkmdyn::legs {

enum class leg_type { planar_2rp, u_p, r_u, p_u };

inline const char* type_name(leg_type t) {
  switch (t) {
    case leg_type::planar_2rp: return planar_2rp::name;
    case leg_type::u_p: return u_p::name;
    case leg_type::r_u: return r_u::name;
    case leg_type::p_u: return p_u::name;
  }
  return "";
}

// The four types general-legs.md names, for messages.
inline const char* known_types_text() { return "2R-P, U-P, R-U, P-U"; }

struct recognition {
  std::optional<leg_type> type;
  std::string reason;  // when none: why the leg is of no known type
};

inline recognition recognise(const leg_description& leg) {
  if (leg.joints.size() != 3) return {std::nullopt, "a leg has exactly three joints"};
  const std::pair<leg_type, std::string> why[] = {{leg_type::planar_2rp, planar_2rp::mismatch(leg)},
                                                  {leg_type::u_p, u_p::mismatch(leg)},
                                                  {leg_type::r_u, r_u::mismatch(leg)},
                                                  {leg_type::p_u, p_u::mismatch(leg)}};
  std::string reason;
  for (const auto& [type, text] : why) {
    if (text.empty()) return {type, ""};
    reason += std::string(reason.empty() ? "not " : ", not ") + type_name(type) + " (" + text + ")";
  }
  return {std::nullopt, reason + "; the leg types are " + known_types_text()};
}

inline std::optional<leg_type> type_of(const leg_description& leg) { return recognise(leg).type; }

// Whether the type has two roots that `elbow` chooses between.
inline bool takes_elbow(leg_type t) { return t != leg_type::u_p; }

// The closed form of the leg's type: the one dispatch the generator (ops on
// expressions) and the runtime (ops on doubles) share.
template <class Ops, class Leg>
std::array<typename Ops::scalar, 3> inverse_geometry(leg_type t, Ops& o, const Leg& leg,
                                                     const vec<typename Ops::scalar>& vertex, int leg_index) {
  switch (t) {
    case leg_type::planar_2rp: return planar_2rp::inverse_geometry(o, leg, vertex, leg_index);
    case leg_type::u_p: return u_p::inverse_geometry(o, leg, vertex, leg_index);
    case leg_type::r_u: return r_u::inverse_geometry(o, leg, vertex, leg_index);
    case leg_type::p_u: return p_u::inverse_geometry(o, leg, vertex, leg_index);
  }
  return planar_2rp::inverse_geometry(o, leg, vertex, leg_index);
}

inline leg_margins margins(leg_type t, const leg_description& leg, const std::array<double, 3>& q) {
  switch (t) {
    case leg_type::planar_2rp: return planar_2rp::margins(q);
    case leg_type::u_p: return u_p::margins(q);
    case leg_type::r_u: return r_u::margins(leg, q);
    case leg_type::p_u: return p_u::margins(leg, q);
  }
  return {0, 0};
}
inline const char* reach_text(leg_type t) {
  switch (t) {
    case leg_type::planar_2rp: return planar_2rp::reach_text;
    case leg_type::u_p: return u_p::reach_text;
    case leg_type::r_u: return r_u::reach_text;
    case leg_type::p_u: return p_u::reach_text;
  }
  return "";
}
inline const char* branch_text(leg_type t) {
  switch (t) {
    case leg_type::planar_2rp: return planar_2rp::branch_text;
    case leg_type::u_p: return u_p::branch_text;
    case leg_type::r_u: return r_u::branch_text;
    case leg_type::p_u: return p_u::branch_text;
  }
  return "";
}
inline int branch_of(leg_type t, const leg_description& leg, const std::array<double, 3>& q) {
  switch (t) {
    case leg_type::planar_2rp: return planar_2rp::branch_of(q);
    case leg_type::u_p: return u_p::branch_of(q);
    case leg_type::r_u: return r_u::branch_of(leg, q);
    case leg_type::p_u: return p_u::branch_of(leg, q);
  }
  return 1;
}

// What the reach and branch margins measure on this mechanism's legs: the
// type's formula when every leg is of one type, else "per leg type".
inline std::array<std::string, 2> margin_texts(const mechanism_description& m) {
  std::optional<leg_type> common;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto t = type_of(m.legs[i]);
    if (!t || (i > 0 && t != common)) return {"per leg type", "per leg type"};
    common = t;
  }
  if (!common) return {"", ""};
  return {reach_text(*common), branch_text(*common)};
}

// MEPaM's structure (interfaces.md section 3): every leg R active, R active,
// P passive keeps the names beta_<leg>a, beta_<leg>b, l_<leg>.
inline bool mepam_structure(const mechanism_description& m) {
  for (const auto& leg : m.legs) {
    const auto& j = leg.joints;
    if (j.size() != 3) return false;
    if (!(j[0].type == joint_type::revolute && j[0].active && j[1].type == joint_type::revolute && j[1].active &&
          j[2].type == joint_type::prismatic && !j[2].active))
      return false;
  }
  return true;
}

// CSV column names of leg `i` (0-based): its three joint values, and the
// `kind` ("lambda" or "tau") of each active joint.
inline std::vector<std::string> joint_columns(const mechanism_description& m, std::size_t i) {
  const std::string leg = std::to_string(i + 1);
  if (mepam_structure(m)) return {"beta_" + leg + "a", "beta_" + leg + "b", "l_" + leg};
  std::vector<std::string> c;
  for (std::size_t j = 0; j < 3; ++j) c.push_back("q" + leg + "_" + std::to_string(j + 1));
  return c;
}
inline std::vector<std::string> active_columns(const mechanism_description& m, std::size_t i, const std::string& kind) {
  const std::string leg = std::to_string(i + 1);
  const bool named = mepam_structure(m);
  std::vector<std::string> c;
  const auto& joints = m.legs[i].joints;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (!joints[j].active) continue;
    c.push_back(named ? kind + "_" + leg + (j == 0 ? "a" : "b") : kind + leg + "_" + std::to_string(j + 1));
  }
  return c;
}

}  // namespace pkmdyn::legs
