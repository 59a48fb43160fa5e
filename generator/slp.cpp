#include "pkmdyn/generator/slp.hpp"

#include <cmath>
#include <stdexcept>

namespace pkmdyn::gen {

using namespace GiNaC;

std::vector<ex> program::input(const std::string& name, std::size_t n, const std::string& doc) {
  slp_input in{name, doc, {}};
  for (std::size_t k = 0; k < n; ++k) in.symbols.push_back(symbol(name + "_" + std::to_string(k)));
  inputs_.push_back(in);
  return in.symbols;
}

namespace {
bool is_trivial(const ex& e) {
  if (is_a<numeric>(e) || is_a<symbol>(e)) return true;
  // An exact constant (sqrt(3)/2 of a rotation by pi/6) stays exact, so that
  // products of such constants fold.
  bool constant = true;
  for (auto it = e.preorder_begin(); constant && it != e.preorder_end(); ++it)
    if (is_a<symbol>(*it)) constant = false;
  if (constant) return true;
  // A number times a symbol folds into whatever consumes it.
  return is_a<GiNaC::mul>(e) && e.nops() == 2 &&
         ((is_a<numeric>(e.op(0)) && is_a<symbol>(e.op(1))) ||
          (is_a<symbol>(e.op(0)) && is_a<numeric>(e.op(1))));
}
}  // namespace

ex program::name(const ex& e) {
  if (is_trivial(e)) return e;
  return intern(e);
}

ex program::intern(const ex& e) {
  auto it = memo_.find(e);
  if (it != memo_.end()) return it->second;
  const ex s = symbol("t" + std::to_string(temps_.size()));
  temps_.push_back({s, e});
  memo_.emplace(e, s);
  temp_index_.emplace(s, temps_.size() - 1);
  return s;
}

vec3 program::name(const vec3& v) { return {name(v[0]), name(v[1]), name(v[2])}; }

mat3 program::name(const mat3& m) {
  mat3 r;
  for (int k = 0; k < 9; ++k) r[k] = name(m[k]);
  return r;
}

void program::set_sin_cos(const ex& angle, const ex& sine, const ex& cosine) {
  sin_cos_.insert_or_assign(angle, std::pair<ex, ex>{sine, cosine});
}

ex program::trig_value(const ex& angle, bool is_sin) {
  const auto it = sin_cos_.find(angle);
  if (it == sin_cos_.end()) return name(is_sin ? GiNaC::sin(angle) : GiNaC::cos(angle));
  const ex v = name(is_sin ? it->second.first : it->second.second);
  if (is_temporary(v)) trig_.emplace(v, trig_of{angle, is_sin});
  return v;
}

ex program::sin_of(const ex& angle) { return trig_value(angle, true); }
ex program::cos_of(const ex& angle) { return trig_value(angle, false); }

void program::output(const std::string& name, std::vector<ex> values, const std::string& doc) {
  outputs_.push_back({name, doc, std::move(values)});
}

void program::guard(const ex& value, bool at_least, guard_threshold threshold, int status, const std::string& reason,
                    bool absolute, const ex& protects, const ex& scale) {
  // A derivation repeated on shared temporaries (regressor columns) asks for the same check again.
  for (const auto& g : guards_)
    if (g.at_least == at_least && g.threshold == threshold && g.status == status && g.absolute == absolute && (g.value - value).is_zero() && (g.scale - scale).is_zero())
      return;
  guards_.push_back({value, at_least, threshold, status, reason, absolute, protects, scale});
}

bool program::is_temporary(const ex& s) const { return temp_index_.count(s) != 0; }

std::optional<double> program::constant_value(const ex& e) const {
  exmap values;
  for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
    if (!is_a<symbol>(*it) || values.count(*it)) continue;
    const auto t = temp_index_.find(*it);
    if (t == temp_index_.end()) return std::nullopt;  // an input
    const auto v = constant_value(temps_[t->second].definition);
    if (!v) return std::nullopt;
    values[*it] = *v;
  }
  const ex n = e.subs(values).evalf();
  if (!is_a<numeric>(n) || !ex_to<numeric>(n).is_real()) return std::nullopt;
  return ex_to<numeric>(n).to_double();
}

namespace {
bool is_linear_term(const ex& t) {
  if (is_a<numeric>(t) || is_a<symbol>(t)) return true;
  return is_a<GiNaC::mul>(t) && t.nops() == 2 && is_a<symbol>(t.op(0)) && is_a<numeric>(t.op(1));
}
}  // namespace

std::optional<ex> program::linear_form(const ex& e, std::size_t max_terms) const {
  exmap forms;
  for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
    if (!is_a<symbol>(*it) || forms.count(*it)) continue;
    const auto t = temp_index_.find(*it);
    if (t == temp_index_.end()) continue;  // an input
    const auto f = linear_form(temps_[t->second].definition, max_terms);
    if (!f) return std::nullopt;
    forms[*it] = *f;
  }
  const ex r = e.subs(forms).expand();
  if (is_a<add>(r)) {
    if (r.nops() > max_terms) return std::nullopt;
    for (std::size_t i = 0; i < r.nops(); ++i)
      if (!is_linear_term(r.op(i))) return std::nullopt;
    return r;
  }
  if (!is_linear_term(r)) return std::nullopt;
  return r;
}

void program::set_derivative(const ex& s, const ex& d) { derivative_[s] = d; }

ex program::dt(const ex& e) {
  if (is_a<numeric>(e)) return 0;
  if (is_a<symbol>(e)) {
    auto it = derivative_.find(e);
    if (it != derivative_.end()) return it->second;
    const auto tr = trig_.find(e);
    if (tr != trig_.end()) {
      const trig_of t = tr->second;
      const ex d = name(t.is_sin ? cos_of(t.angle) * dt(t.angle) : -sin_of(t.angle) * dt(t.angle));
      derivative_[e] = d;
      return d;
    }
    auto ti = temp_index_.find(e);
    if (ti == temp_index_.end())
      throw std::logic_error("program::dt: no time derivative declared for input " + ex_to<symbol>(e).get_name());
    // Copy: the recursion below may grow temps_.
    const ex def = temps_[ti->second].definition;
    const ex d = name(dt(def));
    derivative_[e] = d;
    return d;
  }
  // Chain rule over the symbols of a one-step expression.
  exset symbols;
  for (const_preorder_iterator i = e.preorder_begin(); i != e.preorder_end(); ++i)
    if (is_a<symbol>(*i)) symbols.insert(*i);
  ex sum = 0;
  for (const ex& s : symbols) {
    const ex ds = dt(s);
    if (ds.is_zero()) continue;
    sum += e.diff(ex_to<symbol>(s)) * ds;
  }
  return sum;
}

vec3 operator+(const vec3& a, const vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
vec3 operator-(const vec3& a, const vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
vec3 operator*(const ex& s, const vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
vec3 cross(const vec3& a, const vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
ex dot(const vec3& a, const vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
vec3 mul(const mat3& m, const vec3& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}
vec3 mul_t(const mat3& m, const vec3& v) {
  return {m[0] * v[0] + m[3] * v[1] + m[6] * v[2], m[1] * v[0] + m[4] * v[1] + m[7] * v[2],
          m[2] * v[0] + m[5] * v[1] + m[8] * v[2]};
}
mat3 mul(const mat3& a, const mat3& b) {
  mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  return r;
}
vec3 column(const mat3& m, int c) { return {m[c], m[3 + c], m[6 + c]}; }
mat3 identity3() { return {1, 0, 0, 0, 1, 0, 0, 0, 1}; }

ex number(double v) {
  if (v == 0.0) return 0;
  if (std::nearbyint(v) == v && std::fabs(v) < 1e9) return numeric(static_cast<long>(v));
  return numeric(v);
}

}  // namespace pkmdyn::gen
