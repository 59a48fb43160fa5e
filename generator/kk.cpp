#include "pkmdyn/generator/kk.hpp"

#include <cmath>

namespace pkmdyn::gen {

using namespace GiNaC;

const char* mode_name(emission_mode m) {
  switch (m) {
    case emission_mode::fixed: return "fixed";
    case emission_mode::inertia: return "inertia";
    case emission_mode::geometry: return "geometry";
  }
  return "?";
}

ex angle_value(const angle& a) {
  if (a.exact) {
    // Exact only where GiNaC folds sin and cos to numbers and roots (MEPaM's
    // multiples of pi/2 and pi/6, for instance): sin(pi/100) would stay a
    // function of the constant Pi, which the lowering has no node for.
    const ex x = numeric(a.pi_num, a.pi_den) * Pi;
    if (!ex(sin(x)).has(Pi) && !ex(cos(x)).has(Pi)) return x;
  }
  return number(a.value);
}

std::vector<ex> sym_mechanism::standard_parameters() const {
  std::vector<ex> r;
  for (const auto& leg : legs)
    for (const auto& c : leg.chi) r.insert(r.end(), c.begin(), c.end());
  r.insert(r.end(), platform_chi.begin(), platform_chi.end());
  return r;
}

void sym_mechanism::set_standard_parameters(const std::vector<ex>& chi) {
  std::size_t k = 0;
  for (auto& leg : legs)
    for (auto& c : leg.chi)
      for (auto& e : c) e = chi.at(k++);
  for (auto& e : platform_chi) e = chi.at(k++);
}

namespace {
// The non-zero lengths of the geometry, each with its name and value.
template <class F>
void for_each_length(const mechanism_description& m, F&& f) {
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    const std::string suffix = "_" + std::to_string(i + 1);
    for (std::size_t j = 0; j < leg.joints.size(); ++j) {
      const auto& jd = leg.joints[j];
      const std::string js = std::to_string(j + 1) + suffix;
      if (jd.b != 0.0) f("b" + js, jd.b, i, j, 0);
      if (jd.d != 0.0) f("d" + js, jd.d, i, j, 1);
      if (jd.type == joint_type::revolute && jd.r != 0.0) f("r" + js, jd.r, i, j, 2);
    }
    for (int c = 0; c < 3; ++c)
      if (m.vertices[i][c] != 0.0) f(std::string("b") + "xyz"[c] + suffix, m.vertices[i][c], i, 3, c);
    for (int c = 0; c < 3; ++c)
      if (leg.tip[c] != 0.0) f(std::string("tip") + "xyz"[c] + suffix, leg.tip[c], i, 4, c);
  }
}
}  // namespace

std::vector<std::string> geometry_names(const mechanism_description& m) {
  std::vector<std::string> r;
  for_each_length(m, [&](const std::string& n, double, std::size_t, std::size_t, int) { r.push_back(n); });
  return r;
}

std::vector<double> geometry_values(const mechanism_description& m) {
  std::vector<double> r;
  for_each_length(m, [&](const std::string&, double v, std::size_t, std::size_t, int) { r.push_back(v); });
  return r;
}

sym_mechanism make_symbolic(const mechanism_description& m, emission_mode mode, program& p, bool with_chi) {
  sym_mechanism s;
  s.gravity = {number(m.gravity[0]), number(m.gravity[1]), number(m.gravity[2])};
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    sym_leg sl;
    sl.elbow = leg.elbow;
    sl.type = legs::type_of(leg);
    for (const auto& jd : leg.joints) {
      sym_joint sj;
      sj.type = jd.type;
      sj.active = jd.active;
      sj.gamma = angle_value(jd.gamma);
      sj.alpha = angle_value(jd.alpha);
      sj.theta = jd.type == joint_type::prismatic ? angle_value(jd.theta) : ex(0);
      sj.b = number(jd.b);
      sj.d = number(jd.d);
      sj.r = jd.type == joint_type::revolute ? number(jd.r) : ex(0);
      sj.range = jd.range;
      sl.joints.push_back(sj);
    }
    for (const auto& b : leg.bodies) {
      chi_vector c;
      auto v = b.chi();
      for (int k = 0; k < 10; ++k) c[k] = number(v[k]);
      sl.chi.push_back(c);
    }
    sl.vertex = {number(m.vertices[i][0]), number(m.vertices[i][1]), number(m.vertices[i][2])};
    sl.tip = {number(leg.tip[0]), number(leg.tip[1]), number(leg.tip[2])};
    s.legs.push_back(sl);
  }
  {
    auto v = m.platform.chi();
    for (int k = 0; k < 10; ++k) s.platform_chi[k] = number(v[k]);
  }
  if (mode != emission_mode::fixed && with_chi) {
    const auto names = standard_parameter_names(m);
    auto chi = p.input("chi", names.size(),
                       "standard inertial parameters, body by body (leg 1 links 1..3, leg 2, ..., platform), "
                       "each [XX XY XZ YY YZ ZZ MX MY MZ M] about the body frame origin in the body frame "
                       "(kg m^2, kg m, kg)");
    for (auto& c : chi) p.set_constant(c);
    s.set_standard_parameters(chi);
  }
  if (mode == emission_mode::geometry) {
    const auto names = geometry_names(m);
    std::string doc = "lengths (m), in this order:";
    for (const auto& n : names) doc += " " + n;
    auto g = p.input("geometry", names.size(), doc);
    for (auto& e : g) p.set_constant(e);
    std::size_t k = 0;
    for_each_length(m, [&](const std::string&, double, std::size_t i, std::size_t j, int c) {
      const ex sym = g[k++];
      if (j == 3 || j == 4) {
        (j == 3 ? s.legs[i].vertex : s.legs[i].tip)[c] = sym;
        return;
      }
      auto& sj = s.legs[i].joints[j];
      (c == 0 ? sj.b : c == 1 ? sj.d : sj.r) = sym;
    });
  }
  return s;
}

kk_transform joint_transform(program& p, const sym_joint& j, const ex& q) {
  ex ct, st, r = j.r;
  if (j.type == joint_type::revolute) {
    ct = p.cos_of(q);
    st = p.sin_of(q);
  } else {
    ct = cos(j.theta);
    st = sin(j.theta);
    r = q;
  }
  const ex cg = cos(j.gamma), sg = sin(j.gamma), ca = cos(j.alpha), sa = sin(j.alpha);
  const mat3 Rz_g = {cg, -sg, 0, sg, cg, 0, 0, 0, 1};
  const mat3 Rx_a = {1, 0, 0, 0, ca, -sa, 0, sa, ca};
  const mat3 Rz_t = {ct, -st, 0, st, ct, 0, 0, 0, 1};
  kk_transform t;
  t.R = p.name(mul(mul(Rz_g, Rx_a), Rz_t));
  // Origin: Rz(gamma) [(0, 0, b) + Rx(alpha) ((d, 0, 0) + (0, 0, r))].
  const vec3 local = {j.d, -sa * r, j.b + ca * r};
  t.p = p.name(mul(Rz_g, local));
  return t;
}

}  // namespace pkmdyn::gen
