// The guards' thresholds per precision (docs/conventions.md, status list): a
// relative guard's threshold in a precision of machine epsilon eps is
// max(criterion, r) times the guarded quantity's home value, r the root of
// r = 64 eps (64 + b / r), b = 16 for a leg's det J_3i and 0 otherwise: the
// rounding error such a quantity carries, eps |home| (64 + b |home| / |value|),
// is then at most 1/64 of any value the guard lets through.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "pkmdyn/description.hpp"
#include "pkmdyn/generator/base_params.hpp"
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
  std::vector<std::vector<double>> out;  // the outputs, computed on regardless
};

// The IR in S; the guards at threshold_in(epsilon) only set the status.
template <class S>
trace<S> run(const gen::ir_function& f, const std::vector<std::vector<double>>& in, double epsilon) {
  std::vector<std::vector<const gen::ir_guard*>> guards_at(f.nodes.size());
  for (const auto& g : f.guards) guards_at[g.node].push_back(&g);
  std::map<const gen::ir_guard*, double> seen;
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
      const double m = static_cast<double>(g->absolute ? std::fabs(v[k]) : v[k]);
      seen[g] = m;
      const double limit = static_cast<double>(static_cast<S>(g->threshold_in(epsilon)));
      if (g->at_least ? !(m >= limit) : !(m <= limit)) t.status = g->status;
    }
  }
  for (const auto& g : f.guards)
    t.guarded.push_back(seen.count(&g) ? seen[&g] : std::numeric_limits<double>::quiet_NaN());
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

// Poses from home along seeded random directions in pose space towards the
// first pose the double code refuses (bisected), ever closer to it: the
// guarded quantities go through every decade down to their double thresholds.
std::vector<mechanism_state> towards_the_boundary(const fixture& fx, int directions, unsigned seed) {
  const auto& pipeline = fx.function("pipeline_ki_base");
  const auto& ddm = fx.function("ddm_ki_base");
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
    return pipeline.evaluate(inputs_for(fx, pipeline, s), out) != 0 || ddm.evaluate(inputs_for(fx, ddm, s), out) != 0;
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
};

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
            if (part == 0) {
              guards.push_back({std::stoi(m[2]), m[3], std::stod(m[1]), 0.0});
            } else {
              REQUIRE(k < guards.size());
              std::string v = m[1];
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
          const std::string v = m[1];
          printed_guard g{std::stoi(m[2]), m[3], 0.0, 0.0};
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
        CHECK(std::fabs(fl.guarded[g] - d.guarded[g]) <= gen::guard_rounding * eps_f * gd.home);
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
