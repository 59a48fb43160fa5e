// Mechanism loader: YAML (interfaces.md section 1) -> pkmdyn::mechanism_description.
// Every number goes through the expression grammar; angles keep their exact
// multiple of pi when there is one, so structural zeros survive into the
// generator.
#include "pkmdyn/generator/mechanism.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "pkmdyn/legs/leg_type.hpp"
#include "yaml_fields.hpp"

namespace pkmdyn::gen {

namespace {

using yaml_fields::child;
using yaml_fields::index;
using yaml_fields::kind_of;
using yaml_fields::reader;

constexpr double pi_d = 3.14159265358979323846;

// A multiple of pi with a denominator up to this is kept exactly.
constexpr long max_pi_denominator = 1000;
constexpr long max_pi_numerator = 1000000;
// A numeric angle this close to a multiple of pi/2 is snapped to it.
constexpr double angle_snap = 1e-12;
// A length this close to zero is zero.
constexpr double length_snap = 1e-15;
// Relative tolerance of the inertia checks.
constexpr double inertia_tol = 1e-9;

// An upper bound on the number of terms GiNaC::expand makes of `e` (it
// multiplies out products and integer powers of sums, function arguments
// included), saturating at `cap`. (sqrt(2)+sqrt(3))*(sqrt(5)+sqrt(7))*... in a
// config field would otherwise expand to 2^k terms.
double expanded_terms(const GiNaC::ex& e, double cap) {
  double n = 1;
  if (GiNaC::is_a<GiNaC::add>(e)) {
    n = 0;
    for (const GiNaC::ex& op : e) n += expanded_terms(op, cap);
  } else if (GiNaC::is_a<GiNaC::mul>(e)) {
    for (const GiNaC::ex& op : e) n *= expanded_terms(op, cap);
  } else if (GiNaC::is_a<GiNaC::power>(e)) {
    n = expanded_terms(e.op(0), cap);
    const GiNaC::ex k = e.op(1);
    if (GiNaC::is_a<GiNaC::numeric>(k) && GiNaC::ex_to<GiNaC::numeric>(k).is_integer()) {
      n = std::pow(n, std::abs(GiNaC::ex_to<GiNaC::numeric>(k).to_double()));
    }
  } else if (GiNaC::is_a<GiNaC::function>(e)) {
    for (const GiNaC::ex& op : e) n = std::max(n, expanded_terms(op, cap));
  }
  return std::isfinite(n) ? std::min(n, cap) : cap;
}

// Above this many terms the exact multiple of pi is not looked for (the angle
// is still snapped numerically to a multiple of pi/2).
constexpr double max_expanded_terms = 4096;

pkmdyn::angle make_angle(const GiNaC::ex& e) {
  pkmdyn::angle a;
  const GiNaC::ex q =
      expanded_terms(e, max_expanded_terms) < max_expanded_terms ? GiNaC::expand(e / GiNaC::Pi) : e / GiNaC::Pi;
  if (GiNaC::is_a<GiNaC::numeric>(q)) {
    const GiNaC::numeric n = GiNaC::ex_to<GiNaC::numeric>(q);
    if (n.is_rational() && n.denom() <= max_pi_denominator && GiNaC::abs(n.numer()) <= max_pi_numerator) {
      a.exact = true;
      a.pi_num = n.numer().to_long();
      a.pi_den = n.denom().to_long();
      a.value = to_double(e);
      return a;
    }
  }
  const double v = to_double(e);
  const double k = std::round(v / (pi_d / 2));
  if (std::abs(k) <= 2.0 * max_pi_numerator && std::abs(v - k * pi_d / 2) <= angle_snap) {
    long num = static_cast<long>(k), den = 2;
    if (num % 2 == 0) {
      num /= 2;
      den = 1;
    }
    a.exact = true;
    a.pi_num = num;
    a.pi_den = den;
    a.value = to_double(GiNaC::numeric(num, den) * GiNaC::Pi);
    return a;
  }
  a.exact = false;
  a.value = v;
  a.pi_num = 0;
  a.pi_den = 1;
  return a;
}

double snap_length(double v) { return std::abs(v) <= length_snap ? 0.0 : v; }

// Eigenvalues of a symmetric 3x3 matrix by cyclic Jacobi rotations (robust,
// and three by three needs no library).
std::array<double, 3> symmetric_eigenvalues(std::array<double, 9> a) {
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
    const double diag = a[0] * a[0] + a[4] * a[4] + a[8] * a[8];
    if (off <= 1e-32 * diag || off == 0.0) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        const double apq = a[3 * p + q];
        if (apq == 0.0) continue;
        const double app = a[3 * p + p], aqq = a[3 * q + q];
        const double theta = (aqq - app) / (2.0 * apq);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        // A <- G^T A G with the rotation G in the (p, q) plane.
        for (int k = 0; k < 3; ++k) {
          const double akp = a[3 * k + p], akq = a[3 * k + q];
          a[3 * k + p] = c * akp - s * akq;
          a[3 * k + q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          const double apk = a[3 * p + k], aqk = a[3 * q + k];
          a[3 * p + k] = c * apk - s * aqk;
          a[3 * q + k] = s * apk + c * aqk;
        }
      }
    }
  }
  return {a[0], a[4], a[8]};
}

std::string fmt_g(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Determinant test with partial pivoting: refuses a matrix whose smallest
// pivot is negligible against its largest entry.
bool invertible(std::vector<double> a, std::size_t n) {
  double scale = 0.0;
  for (double v : a) scale = std::max(scale, std::abs(v));
  if (n == 0) return true;
  if (scale == 0.0) return false;
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t piv = col;
    for (std::size_t r = col + 1; r < n; ++r) {
      if (std::abs(a[r * n + col]) > std::abs(a[piv * n + col])) piv = r;
    }
    if (std::abs(a[piv * n + col]) <= 1e-12 * scale) return false;
    for (std::size_t k = 0; k < n; ++k) std::swap(a[col * n + k], a[piv * n + k]);
    for (std::size_t r = col + 1; r < n; ++r) {
      const double f = a[r * n + col] / a[col * n + col];
      for (std::size_t k = col; k < n; ++k) a[r * n + k] -= f * a[col * n + k];
    }
  }
  return true;
}

bool is_cpp_keyword(const std::string& s) {
  static const std::set<std::string> words = {
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch", "char",
      "char16_t", "char32_t", "class", "compl", "const", "constexpr", "const_cast", "continue", "decltype", "default",
      "delete", "do", "double", "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float", "for",
      "friend", "goto", "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
      "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register", "reinterpret_cast", "return",
      "short", "signed", "sizeof", "static", "static_assert", "static_cast", "struct", "switch", "template", "this",
      "thread_local", "throw", "true", "try", "typedef", "typeid", "typename", "union", "unsigned", "using", "virtual",
      "void", "volatile", "wchar_t", "while", "xor", "xor_eq",
      // Namespaces the generated code sits beside.
      "std", "pkmdyn"};
  return words.count(s) != 0;
}

}  // namespace

std::string cpp_identifier(const std::string& name) {
  std::string id;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) && u < 128)
      id += static_cast<char>(std::tolower(u));
    else if (!id.empty() && id.back() != '_')
      id += '_';  // one underscore for a run: "__" is reserved in C++
  }
  while (!id.empty() && id.back() == '_') id.pop_back();
  if (id.empty()) return id;
  if (std::isdigit(static_cast<unsigned char>(id[0]))) id = "m_" + id;
  if (is_cpp_keyword(id)) id += "_m";
  return id;
}

namespace {

class mechanism_parser {
 public:
  mechanism_parser(const std::string& source, leg_types legs) : rd_(source), legs_(legs) {}

  pkmdyn::mechanism_description parse(const std::string& text) {
    const YAML::Node root = rd_.load(text);
    if (root.IsNull() || !root.IsDefined()) rd_.fail_at_line(1, "", "the mechanism file is empty");
    rd_.expect_map(root, "", "a mechanism description");
    rd_.check_keys(root, "", {"name", "gravity", "constants", "limits", "legs", "platform", "home"});

    pkmdyn::mechanism_description m;
    m.source = rd_.source();

    const YAML::Node name = rd_.require(root, "", "name");
    if (!name.IsScalar()) rd_.fail(name, "name", "expected a name, got " + kind_of(name));
    m.name = name.Scalar();
    // Any name will do; the generated code uses the identifier made from it.
    if (cpp_identifier(m.name).empty())
      rd_.fail(name, "name",
               "'" + m.name + "' has no letter or digit to make the C++ identifier of the generated code from");

    if (const YAML::Node c = root["constants"]; c.IsDefined()) parse_constants(c);
    if (const YAML::Node g = root["gravity"]; g.IsDefined()) m.gravity = rd_.vector<3>(g, "gravity", constants_);
    if (const YAML::Node l = root["limits"]; l.IsDefined()) m.limits = parse_limits(l);

    const YAML::Node legs = rd_.require(root, "", "legs");
    rd_.expect_sequence(legs, "legs", -1, "a sequence of legs");
    if (legs.size() == 0) rd_.fail(legs, "legs", "a mechanism needs at least one leg");
    std::set<std::string> leg_names;
    std::size_t active = 0;
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const std::string path = index("legs", i);
      m.legs.push_back(parse_leg(legs[i], path, i));
      if (!leg_names.insert(m.legs.back().name).second) {
        rd_.fail(legs[i], child(path, "name"), "leg name '" + m.legs.back().name + "' is used twice");
      }
      active += m.legs.back().active_count();
    }
    if (active != 6) {
      rd_.fail(legs, "legs",
               "mechanism outside the supported class: it needs exactly 6 active joints in all, these legs have " +
                   std::to_string(active));
    }

    const YAML::Node platform = rd_.require(root, "", "platform");
    rd_.expect_map(platform, "platform", "the platform");
    rd_.check_keys(platform, "platform", {"vertices", "body"});
    const YAML::Node vertices = rd_.require(platform, "platform", "vertices");
    rd_.expect_sequence(vertices, "platform.vertices", -1, "a sequence of vertices");
    if (vertices.size() != m.legs.size()) {
      rd_.fail(vertices, "platform.vertices",
               "expected one vertex per leg (" + std::to_string(m.legs.size()) + "), got " +
                   std::to_string(vertices.size()));
    }
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      auto v = rd_.vector<3>(vertices[i], index("platform.vertices", i), constants_);
      for (double& x : v) x = snap_length(x);
      m.vertices.push_back(v);
    }
    m.platform = parse_body(rd_.require(platform, "platform", "body"), "platform.body");

    if (const YAML::Node h = root["home"]; h.IsDefined()) {
      m.home = rd_.vector<6>(h, "home", constants_, "a pose [px, py, pz, phi1, phi2, phi3]");
    }
    return m;
  }

 private:
  void parse_constants(const YAML::Node& c) {
    rd_.expect_map(c, "constants", "named values");
    rd_.check_keys(c, "constants", {}, true);
    // In document order, so that a constant may use the ones before it.
    for (const auto& kv : c) {
      const YAML::Node key = kv.first, value_node = kv.second;
      const std::string name = key.Scalar();
      const std::string path = child("constants", name);
      if (!is_identifier(name)) rd_.fail(key, path, "a constant name must be letters, digits and _");
      if (is_reserved_name(name)) rd_.fail(key, path, "'" + name + "' is reserved (pi and function names)");
      const GiNaC::ex value = rd_.expression(value_node, path, constants_);
      try {
        to_double(value);
      } catch (const expression_error& e) {
        rd_.fail(value_node, path, e.what());
      }
      constants_[name] = value;
    }
  }

  pkmdyn::limits_description parse_limits(const YAML::Node& l) {
    rd_.expect_map(l, "limits", "the limits");
    rd_.check_keys(l, "limits", {"leg_condition", "parallel_condition", "length_scale"});
    pkmdyn::limits_description out;
    if (const YAML::Node n = l["leg_condition"]; n.IsDefined()) {
      out.leg_condition = rd_.number(n, "limits.leg_condition", constants_);
      if (!(out.leg_condition > 0.0 && out.leg_condition < 1.0)) {
        rd_.fail(n, "limits.leg_condition", "must lie in (0, 1), got " + fmt_g(out.leg_condition));
      }
    }
    if (const YAML::Node n = l["parallel_condition"]; n.IsDefined()) {
      out.parallel_condition = rd_.number(n, "limits.parallel_condition", constants_);
      if (!(out.parallel_condition > 1.0)) {
        rd_.fail(n, "limits.parallel_condition", "must be above 1, got " + fmt_g(out.parallel_condition));
      }
    }
    if (const YAML::Node n = l["length_scale"]; n.IsDefined()) {
      out.length_scale = rd_.number(n, "limits.length_scale", constants_);
      if (!(*out.length_scale > 0.0))
        rd_.fail(n, "limits.length_scale", "must be positive, got " + fmt_g(*out.length_scale));
    }
    return out;
  }

  pkmdyn::leg_description parse_leg(const YAML::Node& n, const std::string& path, std::size_t i) {
    rd_.expect_map(n, path, "a leg");
    rd_.check_keys(n, path, {"name", "elbow", "motors", "joints", "bodies", "tip"});
    pkmdyn::leg_description leg;
    leg.name = std::to_string(i + 1);
    if (const YAML::Node name = n["name"]; name.IsDefined()) {
      if (!name.IsScalar() || name.Scalar().empty())
        rd_.fail(name, child(path, "name"), "expected a name, got " + kind_of(name));
      leg.name = name.Scalar();
      // Leg names go into CSV column names and generated identifiers.
      for (char c : leg.name) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
          rd_.fail(name, child(path, "name"), "'" + leg.name + "': a leg name may hold letters, digits and _ only");
        }
      }
    }
    if (const YAML::Node e = n["elbow"]; e.IsDefined()) {
      const double v = rd_.number(e, child(path, "elbow"), constants_);
      if (v != 1.0 && v != -1.0) rd_.fail(e, child(path, "elbow"), "must be 1 or -1, got " + fmt_g(v));
      leg.elbow = static_cast<int>(v);
    }

    const YAML::Node joints = rd_.require(n, path, "joints");
    const std::string jpath = child(path, "joints");
    rd_.expect_sequence(joints, jpath, -1, "a sequence of joints");
    if (joints.size() != 3) {
      rd_.fail(joints, jpath,
               "mechanism outside the supported class: a leg must be a chain of exactly 3 joints (R or P) ending at "
               "a spherical joint, got " +
                   std::to_string(joints.size()));
    }
    for (std::size_t j = 0; j < joints.size(); ++j) leg.joints.push_back(parse_joint(joints[j], index(jpath, j)));

    const YAML::Node bodies = rd_.require(n, path, "bodies");
    const std::string bpath = child(path, "bodies");
    rd_.expect_sequence(bodies, bpath, -1, "a sequence of bodies");
    if (bodies.size() != leg.joints.size()) {
      rd_.fail(bodies, bpath,
               "expected one body per joint (" + std::to_string(leg.joints.size()) + "), got " +
                   std::to_string(bodies.size()));
    }
    for (std::size_t j = 0; j < bodies.size(); ++j) leg.bodies.push_back(parse_leg_body(bodies[j], index(bpath, j)));
    if (const YAML::Node t = n["tip"]; t.IsDefined()) {
      leg.tip = rd_.vector<3>(t, child(path, "tip"), constants_);
      for (double& c : leg.tip) c = snap_length(c);
    }

    const pkmdyn::legs::recognition kind = pkmdyn::legs::recognise(leg);
    if (!kind.type && legs_ == leg_types::known_only)
      rd_.fail(n, path, "leg " + leg.name + " is of no known leg type: " + kind.reason);
    if (const YAML::Node e = n["elbow"]; e.IsDefined() && kind.type && !pkmdyn::legs::takes_elbow(*kind.type)) {
      rd_.fail(e, child(path, "elbow"),
               "leg " + leg.name + " is a " + pkmdyn::legs::type_name(*kind.type) +
                   " leg, whose inverse geometry has one root: it takes no elbow");
    }

    const std::size_t na = leg.active_count();
    if (const YAML::Node a = n["motors"]; a.IsDefined()) {
      const std::string mpath = child(path, "motors");
      if (na == 0 && a.IsSequence() && a.size() == 0) {
        // A leg without active joints has an empty motor map.
      } else {
        leg.motors = rd_.matrix(a, mpath, na, na, constants_);
        if (!invertible(leg.motors, na)) rd_.fail(a, mpath, "the motor matrix must be invertible");
      }
    } else {
      leg.motors.assign(na * na, 0.0);
      for (std::size_t k = 0; k < na; ++k) leg.motors[k * na + k] = 1.0;
    }
    return leg;
  }

  pkmdyn::joint_description parse_joint(const YAML::Node& n, const std::string& path) {
    rd_.expect_map(n, path, "a joint");
    rd_.check_keys(n, path, {"type", "active", "gamma", "b", "alpha", "d", "theta", "r", "range"});
    pkmdyn::joint_description j;

    const YAML::Node type = rd_.require(n, path, "type");
    const std::string tpath = child(path, "type");
    if (!type.IsScalar()) rd_.fail(type, tpath, "expected R or P, got " + kind_of(type));
    if (type.Scalar() == "R") {
      j.type = pkmdyn::joint_type::revolute;
    } else if (type.Scalar() == "P") {
      j.type = pkmdyn::joint_type::prismatic;
    } else {
      rd_.fail(type, tpath,
               "mechanism outside the supported class: joint type '" + type.Scalar() +
                   "' (only R, revolute, and P, prismatic)");
    }

    const YAML::Node active = rd_.require(n, path, "active");
    const std::string s = active.IsScalar() ? active.Scalar() : "";
    if (s == "true" || s == "True" || s == "TRUE") {
      j.active = true;
    } else if (s == "false" || s == "False" || s == "FALSE") {
      j.active = false;
    } else {
      rd_.fail(active, child(path, "active"), "expected true or false, got " + kind_of(active));
    }

    const bool revolute = j.type == pkmdyn::joint_type::revolute;
    const char* variable = revolute ? "theta" : "r";
    if (const YAML::Node v = n[variable]; v.IsDefined()) {
      rd_.fail(v, child(path, variable),
               std::string(variable) + " is the joint variable of a " + (revolute ? "revolute" : "prismatic") +
                   " joint and must not be given");
    }
    auto angle_field = [&](const char* key, pkmdyn::angle& out) {
      if (const YAML::Node v = n[key]; v.IsDefined()) {
        const GiNaC::ex e = rd_.expression(v, child(path, key), constants_);
        try {
          out = make_angle(e);
        } catch (const expression_error& err) {
          rd_.fail(v, child(path, key), err.what());
        }
      }
    };
    auto length_field = [&](const char* key, double& out) {
      if (const YAML::Node v = n[key]; v.IsDefined()) out = snap_length(rd_.number(v, child(path, key), constants_));
    };
    angle_field("gamma", j.gamma);
    angle_field("alpha", j.alpha);
    length_field("b", j.b);
    length_field("d", j.d);
    if (revolute) {
      length_field("r", j.r);
    } else {
      angle_field("theta", j.theta);
    }
    if (const YAML::Node r = n["range"]; r.IsDefined()) {
      const std::string rpath = child(path, "range");
      const auto lim = rd_.vector<2>(r, rpath, constants_, "a range [lo, hi]");
      if (!(lim[0] < lim[1]))
        rd_.fail(r, rpath, "expected lo < hi, got [" + fmt_g(lim[0]) + ", " + fmt_g(lim[1]) + "]");
      j.range = lim;
    }
    return j;
  }

  // A leg body may be massless: `null`, or `{m: 0}` with J and ms absent or zero.
  pkmdyn::body_description parse_leg_body(const YAML::Node& n, const std::string& path) {
    if (n.IsNull()) return {};
    rd_.expect_map(n, path, "a body {J, ms, m}, or null for a massless body");
    const YAML::Node m = rd_.require(n, path, "m");
    if (rd_.number(m, child(path, "m"), constants_) != 0.0) return parse_body(n, path);
    rd_.check_keys(n, path, {"J", "ms", "m"});
    pkmdyn::body_description b;
    if (const YAML::Node J = n["J"]; J.IsDefined()) {
      const auto Jv = rd_.matrix(J, child(path, "J"), 3, 3, constants_);
      for (double v : Jv)
        if (v != 0.0) rd_.fail(J, child(path, "J"), "a massless body (m: 0) must have no inertia, got J entry " + fmt_g(v));
    }
    if (const YAML::Node ms = n["ms"]; ms.IsDefined()) {
      for (double v : rd_.vector<3>(ms, child(path, "ms"), constants_))
        if (v != 0.0) rd_.fail(ms, child(path, "ms"), "a massless body (m: 0) must have no first moment, got " + fmt_g(v));
    }
    return b;
  }

  pkmdyn::body_description parse_body(const YAML::Node& n, const std::string& path) {
    rd_.expect_map(n, path, "a body {J, ms, m}");
    rd_.check_keys(n, path, {"J", "ms", "m"});
    pkmdyn::body_description b;
    const YAML::Node J = rd_.require(n, path, "J");
    const auto Jv = rd_.matrix(J, child(path, "J"), 3, 3, constants_);
    std::copy(Jv.begin(), Jv.end(), b.J.begin());
    const YAML::Node ms = rd_.require(n, path, "ms");
    b.ms = rd_.vector<3>(ms, child(path, "ms"), constants_);
    const YAML::Node m = rd_.require(n, path, "m");
    b.m = rd_.number(m, child(path, "m"), constants_);
    if (!(b.m > 0.0)) rd_.fail(m, child(path, "m"), "the mass must be positive, got " + fmt_g(b.m));
    const std::string why = check_body(b);
    if (!why.empty()) rd_.fail(J, child(path, "J"), why);
    return b;
  }

  reader rd_;
  leg_types legs_;
  constant_table constants_;
};

}  // namespace

std::string check_body(const pkmdyn::body_description& body) {
  if (!(body.m > 0.0)) return "the mass must be positive, got " + fmt_g(body.m);
  const double m = body.m;
  const std::array<double, 3> s{body.ms[0] / m, body.ms[1] / m, body.ms[2] / m};
  const double s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
  // Tolerances are relative to the largest entry of the terms being subtracted,
  // since Jc can be far smaller than J (a point mass has Jc = 0).
  double scale = 0.0;
  std::array<double, 9> jc{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const double shift = m * ((r == c ? s2 : 0.0) - s[r] * s[c]);
      jc[3 * r + c] = body.J[3 * r + c] - shift;
      scale = std::max({scale, std::abs(body.J[3 * r + c]), std::abs(shift)});
    }
  }
  // A centre of mass so far out that the shift overflows (ms = 1e300) makes
  // every test below compare NaN, which passes them.
  if (!std::isfinite(s2) || !std::all_of(jc.begin(), jc.end(), [](double x) { return std::isfinite(x); }))
    return "the centre of mass ms / m = (" + fmt_g(s[0]) + ", " + fmt_g(s[1]) + ", " + fmt_g(s[2]) +
           ") m is so far from the frame origin that the inertia about it is not finite";
  const double tol = inertia_tol * scale;
  for (int r = 0; r < 3; ++r) {
    for (int c = r + 1; c < 3; ++c) {
      if (std::abs(jc[3 * r + c] - jc[3 * c + r]) > tol) {
        return "the inertia tensor is not symmetric (entries (" + std::to_string(r + 1) + "," + std::to_string(c + 1) +
               ") and (" + std::to_string(c + 1) + "," + std::to_string(r + 1) + ") differ)";
      }
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = r + 1; c < 3; ++c) jc[3 * r + c] = jc[3 * c + r] = 0.5 * (jc[3 * r + c] + jc[3 * c + r]);
  }
  const auto ev = symmetric_eigenvalues(jc);
  const std::string moments = "principal moments about the centre of mass " + fmt_g(ev[0]) + ", " + fmt_g(ev[1]) +
                              ", " + fmt_g(ev[2]) + " kg m^2";
  for (double e : ev) {
    if (e < -tol) return "the inertia tensor about the centre of mass is not positive semi-definite (" + moments + ")";
  }
  for (int k = 0; k < 3; ++k) {
    if (ev[k] > ev[(k + 1) % 3] + ev[(k + 2) % 3] + tol) {
      return "the inertia tensor about the centre of mass violates the triangle inequality (" + moments + ")";
    }
  }
  return "";
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw pkmdyn::input_error(path + ": cannot read file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw pkmdyn::input_error(path + ": cannot read file: " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw pkmdyn::input_error(path + ": cannot read file: read error");
  return s.str();
}

pkmdyn::mechanism_description parse_mechanism(const std::string& yaml_text, const std::string& source_name,
                                              leg_types legs) {
  return mechanism_parser(source_name, legs).parse(yaml_text);
}

pkmdyn::mechanism_description load_mechanism(const std::string& path, leg_types legs) {
  return parse_mechanism(read_text_file(path), path, legs);
}

}  // namespace pkmdyn::gen
