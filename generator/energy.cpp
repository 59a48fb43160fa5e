// Energy functions (mepam-model.md section 6) and exact identity tests.
#include "pkmdyn/generator/energy.hpp"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace pkmdyn::gen {

using GiNaC::ex;
using GiNaC::matrix;
using namespace inertial;

const std::array<std::string, 10>& inertial_names() {
  static const std::array<std::string, 10> names{"XX", "XY", "XZ", "YY", "YZ",
                                                 "ZZ", "MX", "MY", "MZ", "M"};
  return names;
}

matrix rot_x(const ex& a) {
  const ex c = GiNaC::cos(a), s = GiNaC::sin(a);
  return matrix{{1, 0, 0}, {0, c, -s}, {0, s, c}};
}

matrix rot_z(const ex& a) {
  const ex c = GiNaC::cos(a), s = GiNaC::sin(a);
  return matrix{{c, -s, 0}, {s, c, 0}, {0, 0, 1}};
}

matrix hat(const matrix& a) {
  return matrix{{0, -a(2, 0), a(1, 0)}, {a(2, 0), 0, -a(0, 0)}, {-a(1, 0), a(0, 0), 0}};
}

namespace {

matrix expanded(const matrix& m) {
  matrix out(m.rows(), m.cols());
  for (unsigned i = 0; i < m.rows(); ++i) {
    for (unsigned j = 0; j < m.cols(); ++j) out(i, j) = m(i, j).expand();
  }
  return out;
}

bool has_symbol(const ex& e) {
  for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
    if (GiNaC::is_a<GiNaC::symbol>(*it)) return true;
  }
  return false;
}

bool is_trig(const ex& e) {
  return (GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) &&
         has_symbol(e.op(0));
}

std::vector<ex> terms_of(const ex& e) {
  std::vector<ex> out;
  if (GiNaC::is_a<GiNaC::add>(e)) {
    for (std::size_t i = 0; i < e.nops(); ++i) out.push_back(e.op(i));
  } else if (!e.is_zero()) {
    out.push_back(e);
  }
  return out;
}

// Splits a product into its symbol-free factor (numbers, radicals, Pi) and
// the rest, so that coefficients of equal monomials can be summed.
void split_term(const ex& t, ex& coefficient, ex& monomial) {
  coefficient = 1;
  monomial = 1;
  if (GiNaC::is_a<GiNaC::mul>(t)) {
    for (std::size_t i = 0; i < t.nops(); ++i) {
      if (has_symbol(t.op(i))) {
        monomial *= t.op(i);
      } else {
        coefficient *= t.op(i);
      }
    }
  } else if (has_symbol(t)) {
    monomial = t;
  } else {
    coefficient = t;
  }
}

// Zero test of an already reduced, expanded polynomial: exact first, then per
// monomial on the numeric value of its (exact, algebraic) coefficient, which
// catches radical identities GiNaC does not apply by itself.
bool reduced_is_zero(const ex& r) {
  if (r.is_zero()) return true;
  std::map<ex, std::pair<double, double>, GiNaC::ex_is_less> sums;  // monomial -> (sum, sum of |.|)
  for (const ex& t : terms_of(r)) {
    ex coefficient, monomial;
    split_term(t, coefficient, monomial);
    const ex value = coefficient.evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(value)) return false;
    const GiNaC::numeric n = GiNaC::ex_to<GiNaC::numeric>(value);
    if (!n.is_real()) return false;
    const double x = n.to_double();
    auto& s = sums[monomial];
    s.first += x;
    s.second += std::fabs(x);
  }
  for (const auto& entry : sums) {
    if (std::fabs(entry.second.first) > 1e-13 * entry.second.second) return false;
  }
  return true;
}

}  // namespace

ex trig_reduce(const ex& e) {
  ex x = e.expand();
  std::set<ex, GiNaC::ex_is_less> arguments;
  for (auto it = x.preorder_begin(); it != x.preorder_end(); ++it) {
    if (is_trig(*it)) arguments.insert(it->op(0));
  }
  if (arguments.empty()) return x;
  // Work with plain symbols s, c so that degree/coeff apply; map back at the end.
  GiNaC::exmap to_symbols, back;
  std::vector<std::pair<GiNaC::symbol, GiNaC::symbol>> pairs;
  for (const ex& a : arguments) {
    GiNaC::symbol s("s_"), c("c_");
    to_symbols[GiNaC::sin(a)] = s;
    to_symbols[GiNaC::cos(a)] = c;
    back[s] = GiNaC::sin(a);
    back[c] = GiNaC::cos(a);
    pairs.emplace_back(s, c);
  }
  x = x.subs(to_symbols, GiNaC::subs_options::no_pattern).expand();
  for (const auto& [s, c] : pairs) {
    const int degree = x.degree(s);
    if (degree < 2) continue;
    ex y = 0;
    for (int k = 0; k <= degree; ++k) {
      y += x.coeff(s, k) * (k % 2 ? ex(s) : ex(1)) * GiNaC::pow(1 - c * c, k / 2);
    }
    x = y.expand();
  }
  return x.subs(back, GiNaC::subs_options::no_pattern);
}

bool is_identically_zero(const ex& e) { return reduced_is_zero(trig_reduce(e)); }

bool is_constant_on_chain(const ex& e, const chain_kinematics& k) {
  const ex r = trig_reduce(e);
  // Keep the terms that involve the state; the function is constant iff they vanish.
  ex varying = 0;
  for (const ex& t : terms_of(r)) {
    bool depends = false;
    for (std::size_t j = 0; j < k.q.size() && !depends; ++j) {
      depends = t.has(k.q[j]) || t.has(k.qd[j]);
    }
    if (depends) varying += t;
  }
  return reduced_is_zero(varying);
}

void kk_rotation_origin(const kk_row& row, const ex& q, matrix& R, matrix& P) {
  const bool revolute = row.type == joint_type::revolute;
  const ex theta = revolute ? q : row.theta;
  const ex r = revolute ? row.r : q;
  const matrix Rg = rot_z(row.gamma), Ra = rot_x(row.alpha);
  R = expanded(Rg.mul(Ra).mul(rot_z(theta)));
  // Rz(theta) leaves the Tz(r) offset on z, so it drops out of the origin.
  const matrix local = matrix{{0}, {0}, {row.b}}.add(Ra.mul(matrix{{row.d}, {0}, {r}}));
  P = expanded(Rg.mul(local));
}

chain_kinematics chain_kinematics_of(const std::vector<kk_row>& rows, const std::string& tag) {
  chain_kinematics k;
  k.rows = rows;
  matrix T = GiNaC::ex_to<matrix>(GiNaC::unit_matrix(4));
  matrix omega_prev(3, 1), v_prev(3, 1);  // base at rest
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const std::string n = std::to_string(j + 1) + tag;
    k.q.emplace_back("q" + n);
    k.qd.emplace_back("qd" + n);
    matrix R(3, 3), P(3, 1);
    kk_rotation_origin(rows[j], k.q[j], R, P);
    matrix local(4, 4);
    for (unsigned a = 0; a < 3; ++a) {
      for (unsigned b = 0; b < 3; ++b) local(a, b) = R(a, b);
      local(a, 3) = P(a, 0);
    }
    local(3, 3) = 1;
    T = expanded(T.mul(local));
    const matrix Rt = R.transpose();
    const matrix axis_rate = matrix{{0}, {0}, {k.qd[j]}};
    matrix omega = Rt.mul(omega_prev);
    matrix v = Rt.mul(v_prev.add(hat(omega_prev).mul(P)));
    if (rows[j].type == joint_type::revolute) {
      omega = omega.add(axis_rate);
    } else {
      v = v.add(axis_rate);
    }
    omega = expanded(omega);
    v = expanded(v);
    k.transform.push_back(T);
    k.omega.push_back(omega);
    k.v.push_back(v);
    omega_prev = omega;
    v_prev = v;
  }
  return k;
}

std::array<ex, 10> energy_functions(const matrix& B_T, const matrix& v, const matrix& omega,
                                    const matrix& gravity) {
  // g . (column c of B_T): the component of gravity along an axis, or g . p.
  auto g_dot = [&](unsigned c) {
    return (gravity(0, 0) * B_T(0, c) + gravity(1, 0) * B_T(1, c) + gravity(2, 0) * B_T(2, c)).expand();
  };
  const ex wx = omega(0, 0), wy = omega(1, 0), wz = omega(2, 0);
  const ex vx = v(0, 0), vy = v(1, 0), vz = v(2, 0);
  std::array<ex, 10> e;
  e[XX] = (wx * wx / 2).expand();
  e[XY] = (wx * wy).expand();
  e[XZ] = (wx * wz).expand();
  e[YY] = (wy * wy / 2).expand();
  e[YZ] = (wy * wz).expand();
  e[ZZ] = (wz * wz / 2).expand();
  e[MX] = (wz * vy - wy * vz - g_dot(0)).expand();
  e[MY] = (wx * vz - wz * vx - g_dot(1)).expand();
  e[MZ] = (wy * vx - wx * vy - g_dot(2)).expand();
  e[M] = ((vx * vx + vy * vy + vz * vz) / 2 - g_dot(3)).expand();
  return e;
}

std::array<ex, 10> energy_functions(const chain_kinematics& k, std::size_t j, const matrix& gravity) {
  return energy_functions(k.transform.at(j), k.v.at(j), k.omega.at(j), gravity);
}

namespace {

double value_of(const ex& e, const GiNaC::exmap& geometry) {
  const ex v = e.subs(geometry, GiNaC::subs_options::no_pattern).evalf();
  if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real()) {
    throw std::invalid_argument("energy_values: a KK entry has a symbol without a value");
  }
  return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
}

using m3 = std::array<std::array<double, 3>, 3>;
using v3 = std::array<double, 3>;

m3 mul(const m3& a, const m3& b) {
  m3 c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
    }
  }
  return c;
}
v3 mul(const m3& a, const v3& x) {
  return {a[0][0] * x[0] + a[0][1] * x[1] + a[0][2] * x[2], a[1][0] * x[0] + a[1][1] * x[1] + a[1][2] * x[2],
          a[2][0] * x[0] + a[2][1] * x[1] + a[2][2] * x[2]};
}
v3 mul_t(const m3& a, const v3& x) {  // a^T x
  return {a[0][0] * x[0] + a[1][0] * x[1] + a[2][0] * x[2], a[0][1] * x[0] + a[1][1] * x[1] + a[2][1] * x[2],
          a[0][2] * x[0] + a[1][2] * x[1] + a[2][2] * x[2]};
}
v3 cross(const v3& a, const v3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
m3 rz(double t) { return m3{{{std::cos(t), -std::sin(t), 0}, {std::sin(t), std::cos(t), 0}, {0, 0, 1}}}; }
m3 rx(double t) { return m3{{{1, 0, 0}, {0, std::cos(t), -std::sin(t)}, {0, std::sin(t), std::cos(t)}}}; }

}  // namespace

std::vector<std::array<double, 10>> energy_values(const std::vector<kk_row>& rows, const GiNaC::exmap& geometry,
                                                  const std::array<double, 3>& gravity, const std::vector<double>& q,
                                                  const std::vector<double>& qd) {
  if (q.size() != rows.size() || qd.size() != rows.size()) {
    throw std::invalid_argument("energy_values: one q and one qd per joint needed");
  }
  std::vector<std::array<double, 10>> out;
  m3 B_R{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  v3 p{0, 0, 0}, w{0, 0, 0}, v{0, 0, 0};
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const kk_row& row = rows[j];
    const bool revolute = row.type == joint_type::revolute;
    const double gamma = value_of(row.gamma, geometry), b = value_of(row.b, geometry);
    const double alpha = value_of(row.alpha, geometry), d = value_of(row.d, geometry);
    const double theta = revolute ? q[j] : value_of(row.theta, geometry);
    const double r = revolute ? value_of(row.r, geometry) : q[j];
    const m3 Rg = rz(gamma), Ra = rx(alpha);
    const m3 R = mul(mul(Rg, Ra), rz(theta));
    const v3 ra = mul(Ra, v3{d, 0, r});
    const v3 P = mul(Rg, v3{ra[0], ra[1], ra[2] + b});
    // Twist in frame j from the twist of frame j-1 (base at rest).
    const v3 vp = cross(w, P);
    v = mul_t(R, v3{v[0] + vp[0], v[1] + vp[1], v[2] + vp[2]});
    w = mul_t(R, w);
    (revolute ? w : v)[2] += qd[j];
    const v3 dp = mul(B_R, P);
    p = {p[0] + dp[0], p[1] + dp[1], p[2] + dp[2]};
    B_R = mul(B_R, R);
    auto g_dot = [&](int c) { return gravity[0] * B_R[0][c] + gravity[1] * B_R[1][c] + gravity[2] * B_R[2][c]; };
    std::array<double, 10> e{};
    e[XX] = w[0] * w[0] / 2;
    e[XY] = w[0] * w[1];
    e[XZ] = w[0] * w[2];
    e[YY] = w[1] * w[1] / 2;
    e[YZ] = w[1] * w[2];
    e[ZZ] = w[2] * w[2] / 2;
    e[MX] = w[2] * v[1] - w[1] * v[2] - g_dot(0);
    e[MY] = w[0] * v[2] - w[2] * v[0] - g_dot(1);
    e[MZ] = w[1] * v[0] - w[0] * v[1] - g_dot(2);
    e[M] = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / 2 -
           (gravity[0] * p[0] + gravity[1] * p[1] + gravity[2] * p[2]);
    out.push_back(e);
  }
  return out;
}

bool omega_parallel_to_z(const chain_kinematics& k, std::size_t j) {
  const matrix& w = k.omega.at(j);
  // omega x z = (w_y, -w_x, 0)
  return is_identically_zero(w(0, 0)) && is_identically_zero(w(1, 0));
}

}  // namespace pkmdyn::gen
