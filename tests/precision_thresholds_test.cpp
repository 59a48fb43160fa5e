// The guards' thresholds per precision (docs/conventions.md, status list): a
// relative guard's threshold in a precision of machine epsilon eps is
// max(criterion, r) times the guarded quantity's home value, r the root of
// r = 64 eps (64 + b / r), b = 16 for a leg's det J_3i and 0 otherwise: the
// rounding error such a quantity carries, eps |home| (64 + b |home| / |value|),
// is then at most 1/64 of any value the guard lets through. An LDL^T pivot
// d_k also has a guard against its diagonal entry, d_k >= r M_kk, r the root of
// r = 64 eps (a + 8 / r), a = 512 (Gram matrix) or 4096 (I_M): its error is at
// most eps M_kk (a + 8 / rho), rho the least d_j / M_jj before it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "pkmdyn/description.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/ldlt.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/trajectory.hpp"
#include "c/mepam_fixed.h"
#include "mepam_fixed.hpp"
#include "support/state_arrays.hpp"

using namespace pkmdyn;

namespace {

constexpr double eps_f = std::numeric_limits<float>::epsilon();
constexpr double eps_d = std::numeric_limits<double>::epsilon();

// --- the IR run in a scalar S, every guarded value recorded, no guard applied --------

template <class S>
struct trace {
  int status = 0;                        // of the first guard that fails at `epsilon`'s thresholds
  std::vector<double> guarded;           // one per guard, |value| where the guard is absolute; NaN past a failure
  std::vector<double> scale;             // one per guard, its scale's value (NaN without one or past a failure)
  std::vector<bool> passed;              // one per guard: checked and passed
  std::vector<std::vector<double>> out;  // the outputs, computed on regardless
};

// An LDL^T pivot's guard against its diagonal entry (ldlt.hpp), the guard with a scale.
bool is_pivot_relative(const gen::ir_guard& g) { return g.scale.node >= 0; }

// The IR in S; the guards at threshold_in(epsilon) only set the status.
// Without `relative_pivots`, the pivots' guards against their diagonal
// (is_pivot_relative) are left out: the code as it was before them.
template <class S>
trace<S> run(const gen::ir_function& f, const std::vector<std::vector<double>>& in, double epsilon,
             bool relative_pivots = true) {
  std::vector<std::vector<const gen::ir_guard*>> guards_at(f.nodes.size());
  for (const auto& g : f.guards) guards_at[g.checked_at()].push_back(&g);
  std::map<const gen::ir_guard*, double> seen, scale;
  std::map<const gen::ir_guard*, bool> passed;
  trace<S> t;
  std::vector<S> v(f.nodes.size());
  for (std::size_t k = 0; k < f.nodes.size(); ++k) {
    const gen::ir_node& n = f.nodes[k];
    const S a = n.a >= 0 ? v[n.a] : S(0), b = n.b >= 0 ? v[n.b] : S(0);
    switch (n.op) {
      case gen::op_kind::input: v[k] = static_cast<S>(in[n.array][n.slot]); break;
      case gen::op_kind::constant: v[k] = static_cast<S>(n.value); break;
      case gen::op_kind::add: v[k] = a + b; break;
      case gen::op_kind::sub: v[k] = a - b; break;
      case gen::op_kind::neg: v[k] = -a; break;
      case gen::op_kind::mul: v[k] = a * b; break;
      case gen::op_kind::div: v[k] = a / b; break;
      case gen::op_kind::sin: v[k] = std::sin(a); break;
      case gen::op_kind::cos: v[k] = std::cos(a); break;
      case gen::op_kind::tan: v[k] = std::tan(a); break;
      case gen::op_kind::sqrt: v[k] = std::sqrt(a); break;
      case gen::op_kind::atan2: v[k] = std::atan2(a, b); break;
      case gen::op_kind::acos: v[k] = std::acos(a); break;
      case gen::op_kind::asin: v[k] = std::asin(a); break;
    }
    for (const gen::ir_guard* g : guards_at[k]) {
      if (t.status != 0) break;
      const S x = g->absolute ? S(std::fabs(v[g->node])) : v[g->node];
      seen[g] = static_cast<double>(x);
      S limit = static_cast<S>(g->threshold_in(epsilon));
      if (is_pivot_relative(*g)) {
        const S m = g->scale.negated ? -v[g->scale.node] : v[g->scale.node];
        scale[g] = static_cast<double>(m);
        if (!relative_pivots) {
          passed[g] = true;
          continue;
        }
        limit = limit * m;
      }
      if (g->at_least ? !(x >= limit) : !(x <= limit))
        t.status = g->status;
      else
        passed[g] = true;
    }
  }
  for (const auto& g : f.guards) {
    t.guarded.push_back(seen.count(&g) ? seen[&g] : std::numeric_limits<double>::quiet_NaN());
    t.scale.push_back(scale.count(&g) ? scale[&g] : std::numeric_limits<double>::quiet_NaN());
    t.passed.push_back(passed.count(&g) != 0);
  }
  for (const auto& o : f.outputs) {
    t.out.emplace_back();
    for (const auto& r : o.values) t.out.back().push_back(static_cast<double>(r.negated ? -v[r.node] : v[r.node]));
  }
  return t;
}

// --- MEPaM's fixed-mode functions and their inputs ---------------------------------

struct fixture {
  mechanism_description mech;
  gen::reference_values ref;
  gen::base_placement placement;
  std::vector<gen::model_function> functions;

  const gen::ir_function& function(const std::string& name) const {
    for (const auto& f : functions)
      if (f.name == name) return f.ir;
    throw std::logic_error("no function " + name);
  }
};

const fixture& mepam_fixture() {
  static const fixture f = [] {
    fixture x;
    x.mech = gen::load_mechanism("configs/mepam.yaml");
    x.ref = gen::compute_reference_values(x.mech);
    x.placement = gen::placement_of(gen::base_parameters_by_rules(x.mech));
    for (const auto& name : gen::function_names(x.mech, true))
      x.functions.push_back(gen::build_function(x.mech, name, gen::emission_mode::fixed, x.ref, &x.placement));
    return x;
  }();
  return f;
}

// The input arrays of f at state s; none where jm_lu refuses s.
std::vector<std::vector<double>> inputs_for(const fixture& fx, const gen::ir_function& f, const mechanism_state& s) {
  std::vector<std::vector<double>> in;
  for (const auto& a : f.inputs) {
    std::vector<double> v;
    if (const auto state = test::state_array(a.name, s)) {
      v = *state;
    } else if (a.name == "jm_lu") {
      const auto& lu = fx.function("jm_lu");
      std::vector<std::vector<double>> out;
      if (lu.evaluate(inputs_for(fx, lu, s), out) != 0) return {};
      v = out.at(0);
    } else {
      throw std::logic_error(f.name + ": no test values for input " + a.name);
    }
    in.push_back(v);
  }
  return in;
}

mechanism_state pose_state(const std::array<double, 6>& x) {
  pose_coordinates c;
  for (int k = 0; k < 6; ++k) c.x[k] = x[k];
  mechanism_state s;
  s.platform = platform_state_from_coordinates(c);
  s.platform.v = {0.05, -0.02, 0.03};
  s.platform.omega = {0.2, -0.1, 0.3};
  s.platform.vdot = {0.5, 0.3, -0.4};
  s.platform.omegadot = {1.0, -2.0, 0.5};
  return s;
}

// The leg states of s from the double kinematics IR (false where it refuses s).
bool with_legs(const fixture& fx, mechanism_state& s) {
  const auto& k = fx.function("kinematics");
  std::vector<std::vector<double>> out;
  if (k.evaluate(inputs_for(fx, k, s), out) != 0) return false;
  s.legs.resize(3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      s.legs[i].q[j] = out[0][3 * i + j];
      s.legs[i].qd[j] = out[1][3 * i + j];
      s.legs[i].qdd[j] = out[2][3 * i + j];
    }
  return true;
}


// Poses from home along seeded random directions in pose space towards the
// first pose the double code refuses (bisected), ever closer to it: the
// guarded quantities go through every decade down to their double thresholds.
// `refusing`: the functions whose refusal bounds the search.
std::vector<mechanism_state> towards_the_boundary(const fixture& fx, int directions, unsigned seed,
                                                  const std::vector<std::string>& refusing = {"pipeline_ki_base",
                                                                                              "ddm_ki_base"}) {
  const auto& h = *fx.mech.home;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const std::array<double, 6> scale = {0.05, 0.05, 0.05, 0.5, 0.5, 0.5};
  auto at = [&](const std::array<double, 6>& d, double t) {
    std::array<double, 6> x;
    for (int j = 0; j < 6; ++j) x[j] = h[j] + t * d[j];
    return pose_state(x);
  };
  auto refused = [&](const mechanism_state& s) {
    std::vector<std::vector<double>> out;
    mechanism_state legs = s;
    if (!with_legs(fx, legs)) return true;
    for (const auto& name : refusing) {
      const auto& f = fx.function(name);
      const auto in = inputs_for(fx, f, legs);
      if (in.empty() || f.evaluate(in, out) != 0) return true;
    }
    return false;
  };
  std::vector<mechanism_state> states;
  for (int k = 0; k < directions; ++k) {
    std::array<double, 6> d;
    for (int j = 0; j < 6; ++j) d[j] = scale[j] * n(rng);
    double lo = 0.0, hi = 1.0;
    while (!refused(at(d, hi)) && hi < 64) hi *= 2;
    if (hi >= 64) continue;
    for (int b = 0; b < 60; ++b) (refused(at(d, 0.5 * (lo + hi))) ? hi : lo) = 0.5 * (lo + hi);
    for (int e = 1; e <= 40; ++e) states.push_back(at(d, lo * (1.0 - std::ldexp(1.0, -e))));
  }
  return states;
}

// States of trajectories A and B, a sample in five.
std::vector<mechanism_state> trajectory_states(const fixture& fx) {
  std::vector<mechanism_state> states;
  for (char which : {'A', 'B'}) {
    const trajectory_description tr = paper_trajectory(which);
    for (int k = 0; k < tr.samples; k += 5) states.push_back(runtime::solve_kinematics(fx.mech, evaluate(tr, tr.time(k))));
  }
  return states;
}

// Float-rounded inputs: the float code's exact inputs, so that the double run
// of the same numbers leaves only the float code's own rounding error.
std::vector<std::vector<double>> rounded_to_float(std::vector<std::vector<double>> in) {
  for (auto& a : in)
    for (auto& x : a) x = static_cast<float>(x);
  return in;
}

bool is_leg_det(const gen::ir_guard& g) { return g.status == gen::status_leg_singular; }
bool is_structured_det(const gen::ir_guard& g) {
  return g.status == gen::status_parallel_singular && g.reason.find("forces cannot balance") != std::string::npos;
}

// --- the rule as docs/conventions.md states it, for the printed thresholds -------------

// The least ratio to the home value a relative guard keeps in a precision.
double floor_ratio(double epsilon, bool leg_det) {
  const double a = 64.0 * 64.0 * epsilon, b = leg_det ? 64.0 * 16.0 * epsilon : 0.0;
  return 0.5 * (a + std::sqrt(a * a + 4.0 * b));
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct printed_guard {
  int status = 0;
  std::string reason;
  double in_double = 0.0, in_float = 0.0;
  bool scaled = false;  // "threshold * t<k>": an LDL^T pivot against its diagonal
};

// The factor of a pivot's diagonal its guard keeps in a precision (ldlt.hpp):
// the root of r = 64 eps (a + 8 / r), a = 512 for the Gram matrix, 4096 for I_M.
double pivot_ratio(double epsilon, int status) {
  const double a = 64.0 * (status == gen::status_inertia_singular ? 4096.0 : 512.0) * epsilon, b = 64.0 * 8.0 * epsilon;
  return 0.5 * (a + std::sqrt(a * a + 4.0 * b));
}

// A printed threshold "<literal> * t<k>" (or "* -t<k>") is scaled: the literal is left in v.
bool strip_scale(std::string& v) {
  static const std::regex scaled(R"((.*) \* -?t\d+)");
  std::smatch m;
  if (!std::regex_match(v, m, scaled)) return false;
  v = m[1];
  return true;
}

// The criterion each status's threshold is of its home value (conventions.md);
// 0 for the fixed limits.
double criterion(const printed_guard& g, const limits_description& l) {
  if (g.status == gen::status_leg_singular) return l.leg_condition;
  if (g.status == gen::status_parallel_singular)
    return g.reason.find("Gram") != std::string::npos ? 1.0 / (l.parallel_condition * l.parallel_condition)
                                                        : 1.0 / l.parallel_condition;
  if (g.status == gen::status_inertia_singular) return 1e-12;
  return 0.0;
}

void check_rule(const std::vector<printed_guard>& guards, const limits_description& l, const std::string& where) {
  for (const auto& g : guards) {
    INFO(where << ": status " << g.status << ", " << g.reason << ", double " << g.in_double << ", float " << g.in_float);
    if (g.scaled) {
      CHECK((g.status == gen::status_parallel_singular || g.status == gen::status_inertia_singular));
      CHECK(g.reason.find("small against its diagonal") != std::string::npos);
      CHECK(std::fabs(g.in_double - pivot_ratio(eps_d, g.status)) <= 1e-12 * pivot_ratio(eps_d, g.status));
      CHECK(std::fabs(g.in_float - static_cast<float>(pivot_ratio(eps_f, g.status))) <=
            1e-6 * pivot_ratio(eps_f, g.status));
      continue;
    }
    const double c = criterion(g, l);
    double want = static_cast<float>(g.in_double);
    if (c > 0.0) {
      const double home = g.in_double / c;
      CHECK(g.in_double >= floor_ratio(eps_d, g.status == gen::status_leg_singular) * home * (1 - 1e-12));
      want = static_cast<float>(std::max(g.in_double, floor_ratio(eps_f, g.status == gen::status_leg_singular) * home));
    }
    CHECK(std::fabs(g.in_float - want) <= 1e-6 * want);
  }
}

}  // namespace

TEST_CASE("every float guard of both backends has the threshold of the documented rule") {
  const std::regex guard_line(R"(if \(!\((?:fabsf?\(|abs\()?t\d+\)? [<>]= (.*)\)\) return (-\d);  // (.*))");
  const std::regex per_precision(R"(guard_threshold<T>\(([^,]+), ([^f]+)f\))");
  const std::regex fixed_limit(R"(T\((.*)\))");
  for (const auto& [config, folder] : {std::make_pair("configs/mepam.yaml", "mepam"),
                                       std::make_pair("configs/gough-stewart.yaml", "gough_stewart")}) {
    const limits_description l = gen::load_mechanism(config).limits;
    std::size_t relative = 0;
    for (const std::string mode : {"fixed", "inertia", "geometry"}) {
      for (const auto& name : gen::function_names(gen::load_mechanism(config), true)) {
        // C99: the _d and _f variants, guard by guard in the same order.
        const std::string c_path = std::string("generated/") + folder + "/c/" + folder + "_" + mode + "_" + name + ".c";
        const std::string c = read(c_path);
        REQUIRE(!c.empty());
        const std::size_t split = c.find(name + "_f(");
        REQUIRE(split != std::string::npos);
        std::vector<std::string> d_lines, f_lines;
        std::vector<printed_guard> guards;
        for (int part = 0; part < 2; ++part) {
          std::istringstream in(part == 0 ? c.substr(0, split) : c.substr(split));
          std::string line;
          std::size_t k = 0;
          while (std::getline(in, line)) {
            std::smatch m;
            if (!std::regex_search(line, m, guard_line)) continue;
            std::string v = m[1];
            const bool scaled = strip_scale(v);
            if (part == 0) {
              guards.push_back({std::stoi(m[2]), m[3], std::stod(v), 0.0, scaled});
            } else {
              REQUIRE(k < guards.size());
              REQUIRE(scaled == guards[k].scaled);
              REQUIRE(v.back() == 'f');
              guards[k++].in_float = std::stod(v.substr(0, v.size() - 1));
            }
          }
          if (part == 1) REQUIRE(k == guards.size());
        }
        check_rule(guards, l, c_path);
        // C++: one template, both thresholds of a relative guard in guard_threshold<T>.
        const std::string cpp_path = std::string("generated/") + folder + "/" + mode + "/" + name + ".hpp";
        std::istringstream in(read(cpp_path));
        std::string line;
        std::vector<printed_guard> cpp;
        while (std::getline(in, line)) {
          std::smatch m, t;
          if (!std::regex_search(line, m, guard_line)) continue;
          std::string v = m[1];
          printed_guard g{std::stoi(m[2]), m[3], 0.0, 0.0, strip_scale(v)};
          if (std::regex_match(v, t, per_precision)) {
            g.in_double = std::stod(t[1]);
            g.in_float = std::stod(t[2]);
            ++relative;
          } else {
            REQUIRE(std::regex_match(v, t, fixed_limit));
            g.in_double = g.in_float = static_cast<float>(std::stod(t[1]));
            CHECK(criterion(g, l) == 0.0);  // a relative guard names both precisions
          }
          cpp.push_back(g);
        }
        CHECK(cpp.size() == guards.size());
        check_rule(cpp, l, cpp_path);
      }
    }
    CHECK(relative > 0);
  }
}

TEST_CASE("in float, a leg or structured determinant the code lets through carries at most 1/64 of its value in rounding error") {
  const fixture& fx = mepam_fixture();
  std::vector<mechanism_state> states = trajectory_states(fx);
  for (auto s : towards_the_boundary(fx, 200, 5))
    if (with_legs(fx, s)) states.push_back(s);
  std::size_t near = 0, refused = 0, accepted = 0;
  for (const auto& f : fx.functions) {
    const auto& ir = f.ir;
    for (const auto& s : states) {
      const auto in = rounded_to_float(inputs_for(fx, ir, s));
      if (in.empty()) continue;
      const auto d = run<double>(ir, in, eps_d);
      if (d.status != 0) continue;
      const auto fl = run<float>(ir, in, eps_f);
      if (fl.status != 0) ++refused;
      for (std::size_t g = 0; g < ir.guards.size(); ++g) {
        const auto& gd = ir.guards[g];
        if (!(is_leg_det(gd) || is_structured_det(gd)) || std::isnan(fl.guarded[g])) continue;
        const double limit = static_cast<float>(gd.threshold_in(eps_f));
        if (!(fl.guarded[g] >= limit)) continue;
        ++accepted;
        if (fl.guarded[g] < 2 * limit) ++near;
        INFO(f.name << ", " << gd.reason << ": float " << fl.guarded[g] << ", double " << d.guarded[g]
                    << ", float threshold " << limit);
        CHECK(std::fabs(fl.guarded[g] - d.guarded[g]) <= std::fabs(d.guarded[g]) / 64);
      }
    }
  }
  // The states reach the float thresholds: some are refused, some let through just above.
  CHECK(refused > 0);
  CHECK(near > 0);
  CHECK(accepted > near);
}

TEST_CASE("the rounding error of each guarded quantity stays within the rule's terms") {
  const fixture& fx = mepam_fixture();
  // Along A and B (well inside the workspace): at most guard_rounding epsilons of the home value.
  for (const auto& f : fx.functions) {
    for (const auto& s : trajectory_states(fx)) {
      const auto in = rounded_to_float(inputs_for(fx, f.ir, s));
      const auto d = run<double>(f.ir, in, eps_d);
      const auto fl = run<float>(f.ir, in, eps_f);
      REQUIRE(d.status == 0);
      REQUIRE(fl.status == 0);
      for (std::size_t g = 0; g < f.ir.guards.size(); ++g) {
        const auto& gd = f.ir.guards[g];
        if (!(gd.home > 0.0)) continue;
        INFO(f.name << ", " << gd.reason);
        // A pivot against its diagonal: within pivot_rounding epsilons of that diagonal entry.
        const double home = is_pivot_relative(gd) ? d.scale[g] : gd.home;
        CHECK(std::fabs(fl.guarded[g] - d.guarded[g]) <= gd.rounding * eps_f * home);
      }
    }
  }
  // Towards the boundary, a leg's det: within eps home (guard_rounding + amplification home / |det|).
  const auto& k = fx.function("kinematics");
  std::size_t amplified = 0;
  for (const auto& s : towards_the_boundary(fx, 200, 11)) {
    const auto in = rounded_to_float(inputs_for(fx, k, s));
    const auto d = run<double>(k, in, eps_d);
    if (d.status != 0) continue;
    const auto fl = run<float>(k, in, eps_f);
    for (std::size_t g = 0; g < k.guards.size(); ++g) {
      const auto& gd = k.guards[g];
      if (!is_leg_det(gd) || std::isnan(fl.guarded[g])) continue;
      const double r = d.guarded[g] / gd.home, e = std::fabs(fl.guarded[g] - d.guarded[g]) / (eps_f * gd.home);
      if (e > gen::guard_rounding) ++amplified;
      INFO(gd.reason << ": |det| / home " << r << ", error " << e << " eps home");
      CHECK(e <= gen::guard_rounding + gd.amplification / r);
    }
  }
  CHECK(amplified > 0);  // the amplified term is needed, not only allowed
}

TEST_CASE("near a leg singularity both backends' float code returns leg singular where double goes on") {
  const fixture& fx = mepam_fixture();
  const auto& ir = fx.function("pipeline_ki_base");
  // A state the double code accepts with a leg's |det J_3i| between 1e-5 and 1e-3 of home, where
  // float code at the double thresholds would also go on, with torques off by more than 1/64.
  bool found = false;
  mechanism_state state;
  for (const auto& s : towards_the_boundary(fx, 200, 23)) {
    const auto in = rounded_to_float(inputs_for(fx, ir, s));
    const auto d = run<double>(ir, in, eps_d);
    const auto old = run<float>(ir, in, eps_d);
    if (d.status != 0 || old.status != 0) continue;
    bool close = false;
    for (std::size_t g = 0; g < ir.guards.size(); ++g)
      if (is_leg_det(ir.guards[g])) {
        const double r = d.guarded[g] / ir.guards[g].home;
        close = close || (r > 1e-5 && r < 1e-3);
      }
    double worst = 0.0, size = 0.0;
    for (std::size_t j = 0; j < 6; ++j) {
      worst = std::max(worst, std::fabs(old.out[2][j] - d.out[2][j]));
      size = std::max(size, std::fabs(d.out[2][j]));
    }
    if (close && worst > size / 64) {
      state = s;
      found = true;
      break;
    }
  }
  REQUIRE(found);
  const auto in = rounded_to_float(inputs_for(fx, ir, state));
  std::vector<std::vector<float>> f_in;
  for (const auto& a : in) f_in.emplace_back(a.begin(), a.end());
  double q[9], lambda[6], tau[6];
  float qf[9], lambdaf[6], tauf[6];
  CHECK(pkmdyn::mepam::fixed::pipeline_ki_base<double>(in[0].data(), in[1].data(), in[2].data(), in[3].data(),
                                                        in[4].data(), in[5].data(), in[6].data(), q, lambda, tau) == 0);
  CHECK(mepam_fixed_pipeline_ki_base_d(in[0].data(), in[1].data(), in[2].data(), in[3].data(), in[4].data(),
                                       in[5].data(), in[6].data(), q, lambda, tau) == 0);
  CHECK(pkmdyn::mepam::fixed::pipeline_ki_base<float>(f_in[0].data(), f_in[1].data(), f_in[2].data(), f_in[3].data(),
                                                       f_in[4].data(), f_in[5].data(), f_in[6].data(), qf, lambdaf,
                                                       tauf) == gen::status_leg_singular);
  CHECK(mepam_fixed_pipeline_ki_base_f(f_in[0].data(), f_in[1].data(), f_in[2].data(), f_in[3].data(), f_in[4].data(),
                                       f_in[5].data(), f_in[6].data(), qf, lambdaf, tauf) == gen::status_leg_singular);
}

namespace {

// --- LDL^T pivots (ldlt.hpp): the guards against their diagonal entries -------------

// The pivots' guards of f by LDL^T (the Gram matrix's, I_M's) and pivot (1..6),
// each pivot's guards in the order f lists them.
std::map<std::pair<int, int>, std::vector<std::size_t>> pivot_guards(const gen::ir_function& f) {
  static const std::regex pivot(R"(, pivot (\d))");
  std::map<std::pair<int, int>, std::vector<std::size_t>> by;
  for (std::size_t g = 0; g < f.guards.size(); ++g) {
    std::smatch m;
    const auto& gd = f.guards[g];
    if ((gd.status == gen::status_inertia_singular || gd.reason.find("Gram") != std::string::npos) &&
        std::regex_search(gd.reason, m, pivot))
      by[{gd.status, std::stoi(m[1])}].push_back(g);
  }
  return by;
}

// States towards the reach and leg boundaries, towards where I_M degenerates
// (the boundary of ddm_ki_base) and towards where J_M^-1 loses rank (jm_lu's).
std::vector<mechanism_state> pivot_states(const fixture& fx) {
  std::vector<mechanism_state> states = trajectory_states(fx);
  for (auto s : towards_the_boundary(fx, 200, 5)) states.push_back(s);
  for (auto s : towards_the_boundary(fx, 100, 31, {"ddm_ki_base"})) states.push_back(s);
  for (auto s : towards_the_boundary(fx, 100, 37, {"jm_lu"})) states.push_back(s);
  std::vector<mechanism_state> with;
  for (auto s : states)
    if (with_legs(fx, s)) with.push_back(s);
  return with;
}

}  // namespace

TEST_CASE("the rounding error of an LDL^T pivot stays within eps M_kk (a + 8 / rho), rho the least d_j / M_jj before it") {
  const fixture& fx = mepam_fixture();
  const std::vector<mechanism_state> states = pivot_states(fx);
  std::size_t amplified = 0, checked = 0;
  std::map<int, double> worst_rounding, worst_amplified;  // per matrix: e where rho >= 1/4, e rho where rho < 1/4
  for (const auto& f : fx.functions) {
    const auto by = pivot_guards(f.ir);
    if (by.empty()) continue;
    for (const auto& s : states) {
      const auto in = rounded_to_float(inputs_for(fx, f.ir, s));
      if (in.empty()) continue;
      const auto d = run<double>(f.ir, in, eps_d);
      if (d.status != 0) continue;
      const auto fl = run<float>(f.ir, in, eps_f, false);  // every pivot the old guards let through
      std::map<int, double> rho;                          // per matrix (status): least d_j / M_jj so far
      for (const auto& [key, guards] : by) {
        if (!rho.count(key.first)) rho[key.first] = 1.0;
        for (std::size_t g : guards) {
          const auto& gd = f.ir.guards[g];
          if (!is_pivot_relative(gd) || std::isnan(fl.scale[g])) continue;
          const double e = std::fabs(fl.guarded[g] - d.guarded[g]) / (eps_f * d.scale[g]);
          INFO(f.name << ", " << gd.reason << ": error " << e << " eps M_kk, rho " << rho[key.first]);
          CHECK(e <= gd.rounding + gd.amplification / rho[key.first]);
          ++checked;
          if (e > gd.rounding) ++amplified;
          double& w = rho[key.first] >= 0.25 ? worst_rounding[key.first] : worst_amplified[key.first];
          w = std::max(w, rho[key.first] >= 0.25 ? e : (e - gd.rounding) * rho[key.first]);
          rho[key.first] = std::min(rho[key.first], d.guarded[g] / d.scale[g]);
        }
      }
    }
  }
  std::cout << "LDL^T pivots, float against double: " << checked << " checked, " << amplified << " beyond a eps M_kk\n";
  for (const auto& [status, e] : worst_rounding)
    std::cout << "  status " << status << ": at most " << e << " eps M_kk where rho >= 1/4; (error - a) rho at most "
              << worst_amplified[status] << " eps M_kk where rho < 1/4\n";
  CHECK(checked > 0);
  CHECK(amplified > 0);  // the amplified term is needed, not only allowed
}

TEST_CASE("in float, an LDL^T pivot the code lets through carries at most 1/64 of its value in rounding error") {
  const fixture& fx = mepam_fixture();
  const std::vector<mechanism_state> states = pivot_states(fx);
  std::size_t near = 0, refused = 0, accepted = 0;
  double worst_old = 0.0, worst = 0.0;
  for (const auto& f : fx.functions) {
    const auto by = pivot_guards(f.ir);
    if (by.empty()) continue;
    for (const auto& s : states) {
      const auto in = rounded_to_float(inputs_for(fx, f.ir, s));
      if (in.empty()) continue;
      const auto d = run<double>(f.ir, in, eps_d);
      if (d.status != 0) continue;
      const auto fl = run<float>(f.ir, in, eps_f);
      const auto old = run<float>(f.ir, in, eps_f, false);
      for (const auto& [key, guards] : by) {
        const std::size_t first = guards.front();
        if (std::isnan(old.guarded[first])) continue;
        const double err = std::fabs(old.guarded[first] - d.guarded[first]) / std::fabs(d.guarded[first]);
        bool old_through = true, through = true;
        for (std::size_t g : guards) {
          old_through = old_through && old.passed[g];
          through = through && fl.passed[g];
        }
        if (old_through) worst_old = std::max(worst_old, err);
        if (old_through && !through) ++refused;
        if (!through) continue;
        ++accepted;
        worst = std::max(worst, err);
        for (std::size_t g : guards) {
          const auto& gd = f.ir.guards[g];
          if (is_pivot_relative(gd) && fl.guarded[g] < 2 * static_cast<float>(gd.threshold_in(eps_f)) * fl.scale[g])
            ++near;
        }
        INFO(f.name << ", " << f.ir.guards[first].reason << ": float " << fl.guarded[first] << ", double "
                    << d.guarded[first]);
        CHECK(err <= 1.0 / 64);
      }
    }
  }
  std::cout << "LDL^T pivots the float code lets through: worst relative error " << worst_old
            << " without the guards against the diagonal, " << worst << " with them (" << accepted << " pivots, "
            << refused << " refused by them, " << near << " within twice their threshold)\n";
  // The states reach the new thresholds: some pivots are refused, some let through just above.
  CHECK(worst_old > 1.0 / 64);
  CHECK(refused > 0);
  CHECK(near > 0);
  CHECK(accepted > near);
}

namespace {

// Largest |a - b| over largest |b|.
double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double diff = 0.0, size = 0.0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    diff = std::max(diff, std::fabs(a[k] - b[k]));
    size = std::max(size, std::fabs(b[k]));
  }
  return diff / size;
}

std::vector<std::vector<float>> as_float(const std::vector<std::vector<double>>& in) {
  std::vector<std::vector<float>> f;
  for (const auto& a : in) f.emplace_back(a.begin(), a.end());
  return f;
}

}  // namespace

TEST_CASE("towards a parallel singularity or a degenerate I_M both backends' float code returns the singular status where the old guards let garbage through") {
  const fixture& fx = mepam_fixture();
  const auto& lu = fx.function("jm_lu");
  const auto& idm = fx.function("idm_ki_base_lu");
  const auto& ddm = fx.function("ddm_ki_base");
  std::size_t jm_slot = 0;
  while (idm.inputs[jm_slot].name != "jm_lu") ++jm_slot;
  // A state the double code accepts where the float code at the old guards also goes on, with
  // lambda (through jm_lu's factors) or the accelerations off by more than 1/64, and the guards
  // against the diagonal refuse it.
  std::optional<std::vector<std::vector<double>>> parallel, inertia;
  for (const auto& s : pivot_states(fx)) {
    if (!parallel) {
      const auto in = rounded_to_float(inputs_for(fx, lu, s));
      const auto d = run<double>(lu, in, eps_d);
      const auto old = run<float>(lu, in, eps_f, false);
      if (d.status == 0 && old.status == 0 && run<float>(lu, in, eps_f).status == gen::status_parallel_singular) {
        auto idm_in = rounded_to_float(inputs_for(fx, idm, s));
        idm_in[jm_slot] = d.out[0];
        const auto idm_d = run<double>(idm, idm_in, eps_d);
        idm_in[jm_slot] = old.out[0];
        const auto idm_old = run<float>(idm, idm_in, eps_f, false);
        if (idm_d.status == 0 && idm_old.status == 0 && relative_difference(idm_old.out[0], idm_d.out[0]) > 1.0 / 64)
          parallel = in;
      }
    }
    if (!inertia) {
      const auto in = rounded_to_float(inputs_for(fx, ddm, s));
      const auto d = run<double>(ddm, in, eps_d);
      const auto old = run<float>(ddm, in, eps_f, false);
      if (d.status == 0 && old.status == 0 && relative_difference(old.out[0], d.out[0]) > 1.0 / 64 &&
          run<float>(ddm, in, eps_f).status == gen::status_inertia_singular)
        inertia = in;
    }
  }
  REQUIRE(parallel);
  REQUIRE(inertia);
  {
    const auto& in = *parallel;
    const auto f_in = as_float(in);
    double out[78];
    float outf[78];
    CHECK(pkmdyn::mepam::fixed::jm_lu<double>(in[0].data(), in[1].data(), in[2].data(), out) == 0);
    CHECK(mepam_fixed_jm_lu_d(in[0].data(), in[1].data(), in[2].data(), out) == 0);
    CHECK(pkmdyn::mepam::fixed::jm_lu<float>(f_in[0].data(), f_in[1].data(), f_in[2].data(), outf) ==
          gen::status_parallel_singular);
    CHECK(mepam_fixed_jm_lu_f(f_in[0].data(), f_in[1].data(), f_in[2].data(), outf) == gen::status_parallel_singular);
  }
  {
    const auto& in = *inertia;
    const auto f_in = as_float(in);
    double qdd[6], acc[6];
    float qddf[6], accf[6];
    CHECK(pkmdyn::mepam::fixed::ddm_ki_base<double>(in[0].data(), in[1].data(), in[2].data(), in[3].data(),
                                                     in[4].data(), in[5].data(), qdd, acc) == 0);
    CHECK(mepam_fixed_ddm_ki_base_d(in[0].data(), in[1].data(), in[2].data(), in[3].data(), in[4].data(),
                                    in[5].data(), qdd, acc) == 0);
    CHECK(pkmdyn::mepam::fixed::ddm_ki_base<float>(f_in[0].data(), f_in[1].data(), f_in[2].data(), f_in[3].data(),
                                                    f_in[4].data(), f_in[5].data(), qddf, accf) ==
          gen::status_inertia_singular);
    CHECK(mepam_fixed_ddm_ki_base_f(f_in[0].data(), f_in[1].data(), f_in[2].data(), f_in[3].data(), f_in[4].data(),
                                    f_in[5].data(), qddf, accf) == gen::status_inertia_singular);
  }
}
