// Numeric description of a mechanism: what the YAML loader fills and what the
// generator, the runtime and the numeric reference all read. Plain doubles, no
// GiNaC, no Eigen, so that every target can include it.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pkmdyn {

enum class joint_type { revolute, prismatic };

// An angle of the KK table. When the config's value is a rational multiple of
// pi (exactly, or within 1e-12 rad of a multiple of pi/2), `pi_num / pi_den`
// holds that multiple so the generator can fold sin/cos exactly.
struct angle {
  double value = 0.0;
  bool exact = true;  // value == pi_num / pi_den * pi
  long pi_num = 0;
  long pi_den = 1;
};

// One joint of a leg, KK transform from the antecedent frame:
// T = Rz(gamma) Tz(b) Rx(alpha) Tx(d) Rz(theta) Tz(r). The joint variable is
// theta (revolute) or r (prismatic); the other of the two is a constant.
struct joint_description {
  joint_type type = joint_type::revolute;
  bool active = false;
  angle gamma, alpha, theta;  // theta: constant part, used for prismatic joints
  double b = 0.0, d = 0.0, r = 0.0;  // m; r is the constant part for revolute joints
  std::optional<std::array<double, 2>> range;  // joint-variable limits (rad or m)
};

// Standard inertial parameters of a body about its own frame origin, in its
// frame: J (kg m^2, row-major, tensor about the origin), ms (kg m), m (kg).
struct body_description {
  std::array<double, 9> J{};
  std::array<double, 3> ms{};
  double m = 0.0;
  // [XX XY XZ YY YZ ZZ MX MY MZ M], the order of Eq. 42.
  std::array<double, 10> chi() const {
    return {J[0], J[1], J[2], J[4], J[5], J[8], ms[0], ms[1], ms[2], m};
  }
  // A leg body with no mass and no inertia (a universal joint's cross);
  // the loader refuses m = 0 with a non-zero J or ms.
  bool massless() const { return m == 0.0; }
};

struct leg_description {
  std::string name;
  int elbow = 1;  // assembly mode of a planar 2R pair: sign of sin of its second angle
  std::vector<joint_description> joints;  // base outward, exactly three
  std::vector<body_description> bodies;   // one per joint
  // Centre of the spherical joint in the frame of the last joint (m); the
  // vertex is B_T_3 tip. Zero: the origin of frame 3 (MEPaM).
  std::array<double, 3> tip{};
  // motor rates = motors * active joint rates, row-major n_active x n_active
  std::vector<double> motors;
  std::size_t active_count() const {
    std::size_t n = 0;
    for (const auto& j : joints) n += j.active ? 1 : 0;
    return n;
  }
};

struct limits_description {
  double leg_condition = 1e-6;       // sigma_min / sigma_max of J_3i below this: leg singular
  double parallel_condition = 1e6;   // cond of scaled J_M^-1 above this: parallel singular
  std::optional<double> length_scale;  // m; default: mean vertex radius
};

struct mechanism_description {
  std::string name;
  std::string source;  // file it came from, for messages
  std::array<double, 3> gravity{0.0, 0.0, -9.81};
  limits_description limits;
  std::vector<leg_description> legs;
  std::vector<std::array<double, 3>> vertices;  // in P, one per leg
  body_description platform;
  // Optional reference pose [px py pz phi1 phi2 phi3] (m, rad; ZYX Euler angles),
  // assembled and away from singularities: MEPaM's is (0, 0, 0.26, 0, 0, 0).
  std::optional<std::array<double, 6>> home;

  // Inertial parameters of every body in the standard order (leg 1 links
  // 1..3, leg 2, ..., platform), each [XX XY XZ YY YZ ZZ MX MY MZ M].
  std::vector<double> standard_parameters() const {
    std::vector<double> chi;
    for (const auto& leg : legs)
      for (const auto& b : leg.bodies) {
        const auto c = b.chi();
        chi.insert(chi.end(), c.begin(), c.end());
      }
    const auto c = platform.chi();
    chi.insert(chi.end(), c.begin(), c.end());
    return chi;
  }

  double length_scale() const {
    if (limits.length_scale) return *limits.length_scale;
    double sum = 0.0;
    for (const auto& v : vertices) {
      sum += std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    return vertices.empty() ? 1.0 : sum / static_cast<double>(vertices.size());
  }
};

// The structure a `geometry`-mode emission is for: joint types, activity,
// the angles and which lengths are structural zeros. FNV-1a 64 of a
// canonical text, in hex.
inline std::string structure_signature(const mechanism_description& m) {
  std::string s;
  auto ang = [&](const angle& a) {
    s += a.exact ? std::to_string(a.pi_num) + "/" + std::to_string(a.pi_den) + "pi" : std::to_string(a.value);
    s += ",";
  };
  for (const auto& leg : m.legs) {
    s += "leg(";
    for (const auto& j : leg.joints) {
      s += j.type == joint_type::revolute ? "R" : "P";
      s += j.active ? "a:" : "p:";
      ang(j.gamma);
      ang(j.alpha);
      if (j.type == joint_type::prismatic) ang(j.theta);
      s += j.b == 0.0 ? "b0" : "b";
      s += j.d == 0.0 ? "d0" : "d";
      s += (j.type == joint_type::revolute && j.r == 0.0) ? "r0;" : "r;";
    }
    s += "elbow" + std::to_string(leg.elbow) + ")";
  }
  for (const auto& v : m.vertices)
    for (double c : v) s += c == 0.0 ? "0" : "x";
  return s;
}

inline std::string structure_hash(const mechanism_description& m) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : structure_signature(m)) {
    h ^= c;
    h *= 1099511628211ull;
  }
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int k = 15; k >= 0; --k, h >>= 4) out[static_cast<std::size_t>(k)] = digits[h & 15u];
  return out;
}

}  // namespace pkmdyn
