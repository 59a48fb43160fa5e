// Base inertial parameters by the grouping rules (see base_params.hpp).
#include "pkmdyn/generator/base_params.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "pkmdyn/errors.hpp"

namespace pkmdyn::gen {

using GiNaC::ex;
using GiNaC::matrix;
using namespace inertial;

namespace {

constexpr double zero_length = 1e-15;  // interfaces.md section 1: lengths this small are exact 0

enum class slot_state { alive, no_effect, grouped };

// One standard parameter's slot while the rules run.
struct slot {
  ex expr;  // grouped parameter, geometry symbolic
  slot_state state = slot_state::alive;
  std::vector<std::string> rules;  // rules that added into it
  std::string fate;                // why it left the set
  bool grouped_into = false;       // named with R even where the added terms vanish
};
using body_slots = std::array<slot, 10>;

bool alive(const slot& s) { return s.state == slot_state::alive; }

void add_to(slot& s, const ex& term, const std::string& rule) {
  const ex t = term.expand();
  if (t.is_zero()) return;
  s.expr = (s.expr + t).expand();
  if (std::find(s.rules.begin(), s.rules.end(), rule) == s.rules.end()) s.rules.push_back(rule);
}

void leave(slot& s, slot_state state, const std::string& fate) {
  s.state = state;
  s.fate = fate;
}

// Adds to body `to` a pseudo body (tensor J about its origin, first moment ms,
// mass m, in its own frame) whose frame has rotation R and origin P in `to`'s
// frame: J' = R J R^T - hat(P) hat(R ms) - hat(R ms) hat(P) - m hat(P)^2,
// ms' = m P + R ms, m' = m (the parallel-axis theorem with first moments).
void transfer(body_slots& to, const matrix& R, const matrix& P, const matrix& J, const matrix& ms,
              const ex& m, const std::string& rule) {
  const matrix q = R.mul(ms);
  const matrix hP = hat(P), hq = hat(q);
  const matrix Jt = R.mul(J).mul(R.transpose()).sub(hP.mul(hq)).sub(hq.mul(hP)).sub(hP.mul(hP).mul_scalar(m));
  const matrix mst = P.mul_scalar(m).add(q);
  add_to(to[XX], Jt(0, 0), rule);
  add_to(to[XY], Jt(0, 1), rule);
  add_to(to[XZ], Jt(0, 2), rule);
  add_to(to[YY], Jt(1, 1), rule);
  add_to(to[YZ], Jt(1, 2), rule);
  add_to(to[ZZ], Jt(2, 2), rule);
  add_to(to[MX], mst(0, 0), rule);
  add_to(to[MY], mst(1, 0), rule);
  add_to(to[MZ], mst(2, 0), rule);
  add_to(to[M], m, rule);
}

ex alive_expr(const slot& s) { return alive(s) ? s.expr : ex(0); }

// A unit point mass at c in a body's frame, as a direction of its ten
// parameters: (J, ms, m) = (|c|^2 1 - c c^T, c, 1), by transfer's parallel-axis rule.
std::array<ex, 10> point_mass(const matrix& c) {
  body_slots s;
  transfer(s, GiNaC::ex_to<matrix>(GiNaC::unit_matrix(3)), c, matrix(3, 3), matrix(3, 1), 1, "");
  std::array<ex, 10> d;
  for (int k = 0; k < 10; ++k) d[k] = s[k].expr;
  return d;
}

// The closed-loop grouping of one leg: a unit point mass at the tip t of
// body `last` (frame 3) and one at the vertex b of the platform (the last
// body) have the same effect, so n = image(point mass on `last`) -
// image(point mass on the platform) is a null direction of the alive
// parameters (their expressions are linear in the standard symbols). A
// parameter of the leg (bodies leg_first..last) with n_p != 0 leaves the
// set, every other takes -n_s / n_p of it. The pivot: the first, from the last link back and from M
// down to XX, whose n_p is a non-zero number (MEPaM: M_3, n_p = 1), else
// the largest at the geometry's values. False when the leg has no such
// parameter.
bool group_closed_loop(std::vector<body_slots>& bodies, const std::vector<GiNaC::symbol>& symbols,
                       std::size_t leg_first, std::size_t last, const matrix& t, const matrix& b,
                       const std::vector<geometry_value>& geometry) {
  const std::size_t platform = bodies.size() - 1;
  const std::array<ex, 10> on_leg = point_mass(t), on_platform = point_mass(b);
  GiNaC::exmap direction;
  for (const auto& s : symbols) direction[s] = 0;
  for (int k = 0; k < 10; ++k) {
    direction[symbols[10 * last + k]] = on_leg[k];
    direction[symbols[10 * platform + k]] = -on_platform[k];
  }
  GiNaC::exmap values;
  for (const auto& g : geometry) values[g.symbol] = GiNaC::numeric(g.value);
  auto n_of = [&](const slot& s) { return alive(s) ? s.expr.subs(direction).expand() : ex(0); };
  slot* pivot = nullptr;
  ex n_pivot;
  double best = 0.0;
  for (std::size_t j = last + 1; j-- > leg_first && !(pivot && GiNaC::is_a<GiNaC::numeric>(n_pivot));) {
    for (int p = M; p >= XX; --p) {
      const ex n = n_of(bodies[j][static_cast<std::size_t>(p)]);
      if (n.is_zero()) continue;
      if (GiNaC::is_a<GiNaC::numeric>(n)) {
        pivot = &bodies[j][static_cast<std::size_t>(p)];
        n_pivot = n;
        break;
      }
      const ex at = n.subs(values).evalf();
      const double a = GiNaC::is_a<GiNaC::numeric>(at) ? std::fabs(GiNaC::ex_to<GiNaC::numeric>(at).to_double()) : 0.0;
      if (a > best) {
        best = a;
        pivot = &bodies[j][static_cast<std::size_t>(p)];
        n_pivot = n;
      }
    }
  }
  if (!pivot) return false;
  const ex x_pivot = pivot->expr;
  for (auto& body : bodies)
    for (slot& s : body) {
      if (&s == pivot) continue;
      const ex n = n_of(s);
      if (!n.is_zero()) add_to(s, -n / n_pivot * x_pivot, "closed loop");
    }
  leave(*pivot, slot_state::grouped, "grouped (closed loop)");
  return true;
}

// The serial rules on one chain, terminal link first. `links` holds the
// chain's slots (one body per joint); `where` names the chain in notes.
void group_serial(const chain_kinematics& k, const matrix& gravity, std::vector<body_slots>& links,
                  const std::string& where, std::vector<std::string>& notes) {
  const int n = static_cast<int>(k.rows.size());
  for (int j = n - 1; j >= 0; --j) {
    const std::string J = std::to_string(j + 1);
    const kk_row& row = k.rows[j];
    const bool revolute = row.type == joint_type::revolute;
    const bool parallel = !revolute && omega_parallel_to_z(k, j);
    body_slots& link = links[j];

    // Parameters whose energy function is constant have no effect.
    const auto e = energy_functions(k, j, gravity);
    for (int p = 0; p < 10; ++p) {
      if (!alive(link[p]) || !is_constant_on_chain(e[p], k)) continue;
      std::string why = "constant energy";
      if (j == 0 && revolute) why = "base revolute 1";
      if (parallel && p == MZ) why = "parallel prismatic " + J;
      leave(link[p], slot_state::no_effect, "no effect (" + why + ")");
    }

    if (j > 0 && (!row.gamma.is_zero() || !row.b.is_zero())) {
      notes.push_back(where + " joint " + J +
                      ": gamma or b is nonzero; grouped by the general frame transfer "
                      "(the spec's formulas assume gamma = b = 0)");
    }
    matrix R(3, 3), P(3, 1);
    kk_rotation_origin(row, 0, R, P);  // the grouped pseudo bodies do not depend on q_j

    if (revolute) {
      // YY_j diag(1,1,0), MZ_j on z_j and M_j at the origin are invariant under
      // the rotation about z_j: they move with link j-1.
      const ex yy = alive_expr(link[YY]), mz = alive_expr(link[MZ]), m = alive_expr(link[M]);
      const std::string rule = "revolute " + J;
      if (j > 0) {
        transfer(links[j - 1], R, P, matrix{{yy, 0, 0}, {0, yy, 0}, {0, 0, 0}}, matrix{{0}, {0}, {mz}}, m,
                 rule);
      }
      if (alive(link[XX])) add_to(link[XX], -yy, rule);
      for (int p : {YY, MZ, M}) {
        if (!alive(link[p])) continue;
        if (j > 0) {
          leave(link[p], slot_state::grouped, "grouped (" + rule + ")");
        } else {
          leave(link[p], slot_state::no_effect, "no effect (base revolute 1)");  // moves with the base
        }
      }
      continue;
    }

    // Prismatic: the tensor rotates with link j-1.
    if (j > 0) {
      const ex xx = alive_expr(link[XX]), xy = alive_expr(link[XY]), xz = alive_expr(link[XZ]);
      const ex yyv = alive_expr(link[YY]), yz = alive_expr(link[YZ]), zz = alive_expr(link[ZZ]);
      const std::string rule = "prismatic " + J;
      transfer(links[j - 1], R, P, matrix{{xx, xy, xz}, {xy, yyv, yz}, {xz, yz, zz}}, matrix(3, 1), 0, rule);
      for (int p = XX; p <= ZZ; ++p) {
        if (alive(link[p])) leave(link[p], slot_state::grouped, "grouped (" + rule + ")");
      }
    }

    const bool first_moments = alive(link[MX]) || alive(link[MY]) || alive(link[MZ]);
    if (!parallel) {
      if (first_moments) {
        notes.push_back(where + " joint " + J + " (prismatic): omega_" + J + " x z_" + J +
                        " is not identically zero, so the parallel-prismatic rule does not apply; "
                        "MX" + J + ", MY" + J + ", MZ" + J + " are left ungrouped");
      }
      continue;
    }
    // Parallel prismatic (omega_j x z_j = 0 proved): MZ_j has no effect.
    const std::string rule = "parallel prismatic " + J;
    if (alive(link[MZ])) leave(link[MZ], slot_state::no_effect, "no effect (" + rule + ")");
    if (j == 0 || (!alive(link[MX]) && !alive(link[MY]))) continue;
    // Nearest revolute link i before j: omega_i = omega_j, and |omega_j|^2 = 2 e_ZZ_i.
    int i = j - 1;
    while (i >= 0 && k.rows[i].type != joint_type::revolute) --i;
    const matrix& w = k.omega[j];
    const ex w2 = w(0, 0) * w(0, 0) + w(1, 0) * w(1, 0) + w(2, 0) * w(2, 0);
    if (i >= 0 ? !is_identically_zero(w2 - GiNaC::pow(k.omega[i](2, 0), 2)) : !is_identically_zero(w2)) {
      notes.push_back(where + " joint " + J + ": |omega_" + J +
                      "|^2 is not 2 e_ZZ of the nearest revolute link; MX, MY left ungrouped");
      continue;
    }
    const ex mx = alive_expr(link[MX]), my = alive_expr(link[MY]);
    const matrix q = R.mul(matrix{{mx}, {my}, {0}});
    add_to(links[j - 1][MX], q(0, 0), rule);
    add_to(links[j - 1][MY], q(1, 0), rule);
    add_to(links[j - 1][MZ], q(2, 0), rule);
    if (i >= 0) {
      // (omega x P).(omega x q) = e_ZZ_i u^T J' u, u = z_j in frame j-1,
      // u^T J' u = 2 P.q - 2 (u.P)(u.q); independent of r_j since u.q = 0.
      const matrix u = R.mul(matrix{{0}, {0}, {1}});
      auto dot = [](const matrix& a, const matrix& b) {
        return a(0, 0) * b(0, 0) + a(1, 0) * b(1, 0) + a(2, 0) * b(2, 0);
      };
      add_to(links[i][ZZ], 2 * dot(P, q) - 2 * dot(u, P) * dot(u, q), rule);
    }
    for (int p : {MX, MY}) {
      if (alive(link[p])) leave(link[p], slot_state::grouped, "grouped (" + rule + ")");
    }
  }
}

// Uniform numbers in [-1, 1), the same on every platform (the standard
// distributions are implementation-defined).
struct uniform_source {
  std::mt19937 rng{20160506u};
  double next() { return 2.0 * (static_cast<double>(rng()) / 4294967296.0) - 1.0; }
};

// Groups the parameters whose energy functions, after the rules, are still
// linear combinations of others (modulo constants), found numerically over
// random states of the chain. Columns in base order: a column dependent on
// earlier ones is grouped into them, as the rules group tip into base.
void numeric_completion(const chain_kinematics& k, const matrix& gravity, const GiNaC::exmap& geometry,
                        const std::vector<std::string>& tags, std::vector<body_slots>& links,
                        const std::string& where, std::vector<std::string>& notes) {
  struct column {
    std::size_t link;
    int p;
  };
  std::vector<column> cols;
  for (std::size_t j = 0; j < links.size(); ++j) {
    for (int p = 0; p < 10; ++p) {
      if (alive(links[j][p])) cols.push_back({j, p});
    }
  }
  const std::size_t n = cols.size();
  if (n < 2) return;
  const std::size_t n_states = 2 * n + 10;
  uniform_source u;
  std::array<double, 3> g{};
  for (unsigned c = 0; c < 3; ++c) {
    const ex v = gravity(c, 0).subs(geometry, GiNaC::subs_options::no_pattern).evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(v)) throw std::logic_error(where + ": gravity is not numeric");
    g[c] = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  }
  // values[s][j]: the ten energy functions of link j at state s.
  std::vector<std::vector<std::array<double, 10>>> values;
  for (std::size_t s = 0; s <= n_states; ++s) {
    std::vector<double> q(k.q.size()), qd(k.q.size());
    for (std::size_t j = 0; j < k.q.size(); ++j) {
      q[j] = (k.rows[j].type == joint_type::revolute ? 3.14159265358979323846 : 1.0) * u.next();
      qd[j] = u.next();
    }
    values.push_back(energy_values(k.rows, geometry, g, q, qd));
  }
  // Column c: e_c(state_s) - e_c(state_0), scaled to unit norm.
  std::vector<std::vector<double>> A(n, std::vector<double>(n_states));
  std::vector<double> scale(n);
  for (std::size_t c = 0; c < n; ++c) {
    const double e0 = values[0][cols[c].link][cols[c].p];
    double norm = 0.0;
    for (std::size_t s = 0; s < n_states; ++s) {
      A[c][s] = values[s + 1][cols[c].link][cols[c].p] - e0;
      norm += A[c][s] * A[c][s];
    }
    scale[c] = std::sqrt(norm);
    if (scale[c] == 0.0) throw std::logic_error(where + ": an energy function the exact test found varying is constant");
    for (double& x : A[c]) x /= scale[c];
  }
  // Modified Gram-Schmidt, twice, keeping R for the dependent columns.
  std::vector<std::vector<double>> Q, R;  // R[t][i]: coefficient of q_i in kept column t
  std::vector<std::size_t> kept;
  std::vector<std::string> grouped_names;
  const double tolerance = 1e-8;
  for (std::size_t c = 0; c < n; ++c) {
    std::vector<double> r = A[c], y(Q.size(), 0.0);
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t i = 0; i < Q.size(); ++i) {
        double dot = 0.0;
        for (std::size_t s = 0; s < n_states; ++s) dot += Q[i][s] * r[s];
        for (std::size_t s = 0; s < n_states; ++s) r[s] -= dot * Q[i][s];
        y[i] += dot;
      }
    }
    double norm = 0.0;
    for (double x : r) norm += x * x;
    norm = std::sqrt(norm);
    if (norm > tolerance) {
      for (double& x : r) x /= norm;
      Q.push_back(r);
      y.push_back(norm);
      R.push_back(y);
      kept.push_back(c);
      continue;
    }
    // Dependent: solve R beta = y (upper triangular), undo the scaling.
    const std::size_t m = kept.size();
    std::vector<double> beta(m, 0.0);
    for (std::size_t t = m; t-- > 0;) {
      double v = y[t];
      for (std::size_t t2 = t + 1; t2 < m; ++t2) v -= R[t2][t] * beta[t2];
      beta[t] = v / R[t][t];
    }
    slot& dependent = links[cols[c].link][cols[c].p];
    for (std::size_t t = 0; t < m; ++t) {
      double b = beta[t] * scale[c] / scale[kept[t]];
      if (std::fabs(b) < 1e-12) continue;
      if (std::fabs(b - std::round(b)) < 1e-10) b = std::round(b);  // keep 1, -1 ... exact
      add_to(links[cols[kept[t]].link][cols[kept[t]].p], GiNaC::numeric(b) * dependent.expr, "numeric");
    }
    leave(dependent, slot_state::grouped, "grouped (numeric)");
    grouped_names.push_back(inertial_names()[cols[c].p] + tags[cols[c].link]);
  }
  if (!grouped_names.empty()) {
    std::string list;
    for (const auto& name : grouped_names) list += (list.empty() ? "" : ", ") + name;
    notes.push_back(where + ": the rules leave " + std::to_string(grouped_names.size()) +
                    " energy function(s) dependent; grouped numerically: " + list);
  }
}

// ---- printing, deterministic (independent of GiNaC's hash order) ----

std::string str(const ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

bool has_symbol(const ex& e) {
  for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
    if (GiNaC::is_a<GiNaC::symbol>(*it)) return true;
  }
  return false;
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

bool is_negative(const ex& c) {
  const ex v = c.evalf();
  return GiNaC::is_a<GiNaC::numeric>(v) && GiNaC::ex_to<GiNaC::numeric>(v).is_real() &&
         GiNaC::ex_to<GiNaC::numeric>(v).is_negative();
}

// One term as (sign, text without sign).
std::pair<bool, std::string> term_text(const ex& t) {
  ex coefficient = 1;
  std::vector<std::string> factors;
  const std::vector<ex> parts =
      GiNaC::is_a<GiNaC::mul>(t) ? std::vector<ex>(t.begin(), t.end()) : std::vector<ex>{t};
  for (const ex& f : parts) {
    if (has_symbol(f)) {
      factors.push_back(str(f));
    } else {
      coefficient *= f;
    }
  }
  std::sort(factors.begin(), factors.end());
  const bool negative = is_negative(coefficient);
  if (negative) coefficient = -coefficient;
  std::string text;
  if (!(coefficient - 1).is_zero() || factors.empty()) text = str(coefficient);
  for (const auto& f : factors) text += (text.empty() ? "" : "*") + f;
  return {negative, text};
}

// A polynomial as sorted signed terms.
std::vector<std::pair<bool, std::string>> poly_terms(const ex& e) {
  std::vector<std::pair<bool, std::string>> out;
  for (const ex& t : terms_of(e.expand())) out.push_back(term_text(t));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  return out;
}

std::string join_terms(const std::vector<std::pair<bool, std::string>>& terms) {
  std::string s;
  for (const auto& [negative, text] : terms) {
    if (s.empty()) {
      s = (negative ? "-" : "") + text;
    } else {
      s += (negative ? " - " : " + ") + text;
    }
  }
  return s.empty() ? "0" : s;
}

// "ZZ1_1 + d2_1^2*M2_1": standard parameters, each with its geometric
// coefficient.
std::string expression_text(const ex& e, std::size_t own, const std::vector<GiNaC::symbol>& symbols,
                            const std::vector<std::string>& names) {
  std::vector<std::pair<bool, std::string>> terms;
  // The slot's own parameter first, then the others in standard order.
  std::vector<std::size_t> order{own};
  for (std::size_t s = 0; s < symbols.size(); ++s) {
    if (s != own) order.push_back(s);
  }
  for (std::size_t s : order) {
    const ex c = e.coeff(symbols[s], 1).expand();
    if (c.is_zero()) continue;
    auto parts = poly_terms(c);
    if (parts.size() == 1) {
      auto [negative, text] = parts[0];
      terms.emplace_back(negative, text == "1" ? names[s] : text + "*" + names[s]);
    } else {
      terms.emplace_back(false, "(" + join_terms(parts) + ")*" + names[s]);
    }
  }
  return join_terms(terms);
}

// ---- assembly ----

struct geometry_registry {
  std::vector<geometry_value> values;
  // A length or gravity component: exact 0 when negligible, else a symbol.
  ex length(const std::string& name, double x) {
    if (std::fabs(x) <= zero_length) return 0;
    values.push_back({GiNaC::symbol(name), x});
    return values.back().symbol;
  }
  ex angle_of(const std::string& name, const pkmdyn::angle& a) {
    if (a.exact) return GiNaC::Pi * GiNaC::numeric(a.pi_num, a.pi_den);
    values.push_back({GiNaC::symbol(name), a.value});
    return values.back().symbol;
  }
};

base_parameter_set assemble(const std::vector<body_slots>& bodies, const std::vector<std::string>& tags,
                            const std::vector<GiNaC::symbol>& symbols, const std::vector<double>& values,
                            const std::vector<geometry_value>& geometry, std::vector<std::string> notes) {
  base_parameter_set out;
  out.standard_symbols = symbols;
  out.standard_values = values;
  out.geometry = geometry;
  out.notes = std::move(notes);
  for (const auto& s : symbols) out.standard_names.push_back(s.get_name());
  const GiNaC::exmap numeric_geometry = out.geometry_map();
  const std::size_t n_std = symbols.size();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    for (int p = 0; p < 10; ++p) {
      const slot& s = bodies[b][p];
      const int index = static_cast<int>(10 * b + p);
      if (s.state == slot_state::no_effect) out.removed.push_back(index);
      if (s.state == slot_state::grouped) out.grouped.push_back(index);
      if (!alive(s)) {
        out.standard_fate.push_back(s.fate);
        continue;
      }
      out.standard_fate.push_back("base");
      base_parameter bp;
      const bool changed = s.grouped_into || !(s.expr - symbols[index]).expand().is_zero();
      bp.name = inertial_names()[p] + (changed ? "R" : "") + tags[b];
      bp.standard_index = index;
      bp.symbolic_expression = s.expr;
      bp.expression = s.expr.subs(numeric_geometry, GiNaC::subs_options::no_pattern).evalf().expand();
      bp.expression_text = expression_text(s.expr, static_cast<std::size_t>(index), symbols, out.standard_names);
      std::vector<double> row(n_std, 0.0);
      double value = 0.0;
      for (std::size_t k = 0; k < n_std; ++k) {
        const ex c = bp.expression.coeff(symbols[k], 1).evalf();
        if (c.is_zero()) continue;
        if (!GiNaC::is_a<GiNaC::numeric>(c)) {
          throw std::logic_error("base parameter " + bp.name + ": coefficient of " + out.standard_names[k] +
                                 " is not numeric");
        }
        row[k] = GiNaC::ex_to<GiNaC::numeric>(c).to_double();
        value += row[k] * (k < values.size() ? values[k] : 0.0);
      }
      bp.value = value;
      if (s.rules.empty()) {
        bp.rule = "kept";
      } else {
        for (const auto& r : s.rules) bp.rule += (bp.rule.empty() ? "" : ", ") + r;
      }
      out.grouping.push_back(std::move(row));
      out.base_symbols.emplace_back(bp.name);
      out.parameters.push_back(std::move(bp));
    }
  }
  return out;
}

std::vector<body_slots> fresh_slots(const std::vector<GiNaC::symbol>& symbols) {
  std::vector<body_slots> bodies(symbols.size() / 10);
  for (std::size_t i = 0; i < symbols.size(); ++i) bodies[i / 10][i % 10].expr = symbols[i];
  return bodies;
}

std::vector<std::string> body_tags(const mechanism_description& mech) {
  std::vector<std::string> tags;
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    for (std::size_t j = 0; j < mech.legs[i].joints.size(); ++j) {
      tags.push_back(std::to_string(j + 1) + "_" + std::to_string(i + 1));
    }
  }
  tags.push_back("P");
  return tags;
}

}  // namespace

GiNaC::exmap base_parameter_set::geometry_map() const {
  GiNaC::exmap m;
  for (const auto& g : geometry) m[g.symbol] = GiNaC::numeric(g.value);
  return m;
}

std::vector<double> base_parameter_set::base_values(const std::vector<double>& chi) const {
  std::vector<double> out(grouping.size(), 0.0);
  for (std::size_t b = 0; b < grouping.size(); ++b) {
    for (std::size_t k = 0; k < grouping[b].size() && k < chi.size(); ++k) out[b] += grouping[b][k] * chi[k];
  }
  return out;
}

std::vector<double> base_parameter_set::placed(const std::vector<double>& chi_base) const {
  std::vector<double> out(standard_symbols.size(), 0.0);
  for (std::size_t b = 0; b < parameters.size() && b < chi_base.size(); ++b) {
    out[parameters[b].standard_index] = chi_base[b];
  }
  return out;
}

GiNaC::exmap base_parameter_set::placement_map() const {
  GiNaC::exmap m;
  for (const auto& s : standard_symbols) m[s] = 0;
  for (std::size_t b = 0; b < parameters.size(); ++b) {
    m[standard_symbols[parameters[b].standard_index]] = base_symbols[b];
  }
  return m;
}

std::vector<std::string> standard_parameter_names(const mechanism_description& mech) {
  std::vector<std::string> names;
  for (const auto& tag : body_tags(mech)) {
    for (const auto& p : inertial_names()) names.push_back(p + tag);
  }
  return names;
}

base_parameter_set base_parameters_serial(const serial_chain_input& chain, const grouping_options& options) {
  const std::size_t n = chain.rows.size();
  std::vector<std::string> tags = chain.link_tags;
  if (tags.empty()) {
    for (std::size_t j = 0; j < n; ++j) tags.push_back(std::to_string(j + 1));
  }
  if (tags.size() != n) throw std::invalid_argument("base_parameters_serial: one link tag per row needed");
  std::vector<GiNaC::symbol> symbols;
  std::vector<double> values;
  for (std::size_t j = 0; j < n; ++j) {
    for (int p = 0; p < 10; ++p) {
      symbols.emplace_back(inertial_names()[p] + tags[j]);
      values.push_back(j < chain.inertia.size() ? chain.inertia[j][p] : 0.0);
    }
  }
  std::vector<body_slots> bodies = fresh_slots(symbols);
  const chain_kinematics k = chain_kinematics_of(chain.rows);
  const matrix g{{chain.gravity[0]}, {chain.gravity[1]}, {chain.gravity[2]}};
  std::vector<std::string> notes;
  group_serial(k, g, bodies, "chain", notes);
  if (options.numeric_completion) {
    GiNaC::exmap geo;
    for (const auto& v : chain.geometry) geo[v.symbol] = GiNaC::numeric(v.value);
    numeric_completion(k, GiNaC::ex_to<matrix>(g.subs(geo)), geo, tags, bodies, "chain", notes);
  }
  return assemble(bodies, tags, symbols, values, chain.geometry, std::move(notes));
}

base_parameter_set base_parameters_by_rules(const mechanism_description& mech, const grouping_options& options) {
  const std::string where = mech.source.empty() ? mech.name : mech.source;
  if (mech.vertices.size() != mech.legs.size()) {
    throw input_error(where + ": platform: vertices: " + std::to_string(mech.vertices.size()) +
                      " vertices for " + std::to_string(mech.legs.size()) + " legs");
  }
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    const auto& leg = mech.legs[i];
    if (leg.joints.empty() || leg.bodies.size() != leg.joints.size()) {
      throw input_error(where + ": legs: leg " + leg.name + ": needs one body per joint and at least one joint");
    }
  }
  const std::vector<std::string> tags = body_tags(mech);
  std::vector<GiNaC::symbol> symbols;
  std::vector<double> values;
  for (std::size_t b = 0; b < tags.size(); ++b) {
    for (const auto& p : inertial_names()) symbols.emplace_back(p + tags[b]);
  }
  for (const auto& leg : mech.legs) {
    for (const auto& body : leg.bodies) {
      for (double x : body.chi()) values.push_back(x);
    }
  }
  for (double x : mech.platform.chi()) values.push_back(x);

  geometry_registry geo;
  const matrix gravity{{geo.length("g_x", mech.gravity[0])},
                       {geo.length("g_y", mech.gravity[1])},
                       {geo.length("g_z", mech.gravity[2])}};
  std::vector<body_slots> bodies = fresh_slots(symbols);
  body_slots& platform = bodies.back();
  std::vector<std::string> notes;
  std::size_t first = 0;  // first body of the current leg
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    const auto& leg = mech.legs[i];
    const std::string li = "_" + std::to_string(i + 1);
    std::vector<kk_row> rows;
    for (std::size_t j = 0; j < leg.joints.size(); ++j) {
      const auto& jd = leg.joints[j];
      const std::string n = std::to_string(j + 1) + li;
      kk_row row;
      row.type = jd.type;
      row.gamma = geo.angle_of("gamma" + n, jd.gamma);
      row.b = geo.length("b" + n, jd.b);
      row.alpha = geo.angle_of("alpha" + n, jd.alpha);
      row.d = geo.length("d" + n, jd.d);
      // The joint variable replaces theta (R) or r (P); only the other is a constant.
      if (jd.type == joint_type::prismatic) {
        row.theta = geo.angle_of("theta" + n, jd.theta);
      } else {
        row.r = geo.length("r" + n, jd.r);
      }
      rows.push_back(row);
    }
    const chain_kinematics k = chain_kinematics_of(rows, li);
    std::vector<body_slots> links(bodies.begin() + first, bodies.begin() + first + rows.size());
    group_serial(k, gravity, links, "leg " + std::to_string(i + 1), notes);
    if (options.numeric_completion) {
      GiNaC::exmap geo_values;
      for (const auto& v : geo.values) geo_values[v.symbol] = GiNaC::numeric(v.value);
      const std::vector<std::string> leg_tags(tags.begin() + first, tags.begin() + first + rows.size());
      numeric_completion(k, GiNaC::ex_to<matrix>(gravity.subs(geo_values)), geo_values, leg_tags, links,
                         "leg " + std::to_string(i + 1), notes);
    }

    // Closed loop (Appendix C): the vertex b_i is a point of the last link
    // (its tip t) and of the platform, so a point mass there moves with
    // either. One parameter carrying that direction leaves the set.
    const auto& v = mech.vertices[i];
    const matrix b{{geo.length("bx" + li, v[0])}, {geo.length("by" + li, v[1])}, {geo.length("bz" + li, v[2])}};
    const matrix t{{geo.length("tipx" + li, leg.tip[0])},
                   {geo.length("tipy" + li, leg.tip[1])},
                   {geo.length("tipz" + li, leg.tip[2])}};
    std::copy(links.begin(), links.end(), bodies.begin() + first);
    if (group_closed_loop(bodies, symbols, first, first + rows.size() - 1, t, b, geo.values)) {
      // The platform absorbs whole point masses: all ten of its parameters are
      // grouped ones (XXRP .. MRP, as Appendix C names them), also where a
      // vertex coordinate is 0 and a term vanishes.
      for (slot& s : platform) {
        s.grouped_into = true;
        if (std::find(s.rules.begin(), s.rules.end(), "closed loop") == s.rules.end()) s.rules.push_back("closed loop");
      }
    }
    first += rows.size();
  }
  return assemble(bodies, tags, symbols, values, geo.values, std::move(notes));
}

}  // namespace pkmdyn::gen
