// The checked-in generated code (generated/mepam: the C++ backend's
// mepam_{fixed,inertia,geometry}.hpp and the C99 backend's c/), compiled,
// against the generator's own interpreter of the same IR, against itself
// across modes, backends and scalar types, on non-finite inputs, and
// re-counted on a counting scalar (interfaces.md section 4).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "pkmdyn/description.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/kk.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/trajectory.hpp"
#include "support/counting_scalar.hpp"

// The counting instantiations only count: compile them without optimisation
// (the double and float ones are the library's: the headers declare them extern).
#pragma GCC push_options
#pragma GCC optimize("O0")
#include "mepam_fixed.hpp"
#include "mepam_geometry.hpp"
#include "mepam_inertia.hpp"
#pragma GCC pop_options
#include "c/mepam_fixed.h"
#include "c/mepam_geometry.h"
#include "c/mepam_inertia.h"
#include "mepam_fixed_capi.h"
#include "support/state_arrays.hpp"

// Every function of generated/, in emission order. The first test checks the
// list against gen::function_names, so a new function cannot go untested.
#define PKMDYN_MEPAM_FUNCTIONS(X, mode) \
  X(mode, igm)                          \
  X(mode, kinematics)                   \
  X(mode, jm_lu)                        \
  X(mode, idm_ki_full)                  \
  X(mode, idm_noc_full)                 \
  X(mode, idm_noc_full_dense)           \
  X(mode, inertia_noc_full)             \
  X(mode, regressor_full)               \
  X(mode, idm_ki_full_lu)               \
  X(mode, inertia_ki_full)              \
  X(mode, pipeline_ki_full)             \
  X(mode, pipeline_noc_full)            \
  X(mode, ddm_ki_full)                  \
  X(mode, ddm_noc_full)                 \
  X(mode, idm_ki_base)                  \
  X(mode, idm_noc_base)                 \
  X(mode, idm_noc_base_dense)           \
  X(mode, inertia_noc_base)             \
  X(mode, regressor_base)               \
  X(mode, idm_ki_base_lu)               \
  X(mode, inertia_ki_base)              \
  X(mode, pipeline_ki_base)             \
  X(mode, pipeline_noc_base)            \
  X(mode, ddm_ki_base)                  \
  X(mode, ddm_noc_base)

using namespace pkmdyn;
using test::counting;

namespace {

// --- calling a generated function with its arrays in a vector -------------------

template <class T>
using invoker = std::function<int(const std::vector<T*>&)>;

template <class T, class... A, std::size_t... I>
int call_with(int (*fn)(A...), const std::vector<T*>& args, std::index_sequence<I...>) {
  return fn(args[I]...);
}

template <class T, class... A>
invoker<T> make_invoker(int (*fn)(A...)) {
  return [fn](const std::vector<T*>& args) {
    if (args.size() != sizeof...(A)) throw std::logic_error("wrong number of arrays");
    return call_with<T>(fn, args, std::index_sequence_for<A...>{});
  };
}

template <class... A>
constexpr std::size_t input_count(int (*)(A...)) {
  return (std::size_t(0) + ... + (std::is_const_v<std::remove_pointer_t<A>> ? 1 : 0));
}
template <class... A>
constexpr std::size_t arity(int (*)(A...)) {
  return sizeof...(A);
}

// The arrays a function's constexpr signature (or its C metadata) declares.
struct arrays_info {
  std::vector<std::string> name_in, name_out;
  std::vector<int> size_in, size_out;
  bool operator==(const arrays_info& o) const {
    return name_in == o.name_in && name_out == o.name_out && size_in == o.size_in && size_out == o.size_out;
  }
};

template <class S>
arrays_info arrays_of() {
  arrays_info a;
  for (int i = 0; i < S::n_in; ++i) {
    a.name_in.push_back(S::name_in[i]);
    a.size_in.push_back(S::size_in[i]);
  }
  for (int i = 0; i < S::n_out; ++i) {
    a.name_out.push_back(S::name_out[i]);
    a.size_out.push_back(S::size_out[i]);
  }
  return a;
}

struct compiled {
  std::string name;
  std::size_t inputs = 0, arrays = 0;  // as compiled
  invoker<double> as_double;
  invoker<float> as_float;
  invoker<counting> as_counting;
  invoker<double> as_c99;       // the C99 backend, _d
  invoker<float> as_c99_float;  // and _f
  arrays_info signature;        // <function>_signature
  invoker<double> as_c;         // the C++ backend's extern "C" entry points, fixed mode only
  invoker<float> as_c_float;
  arrays_info c_metadata;       // through its _n_in, _name_in, ... entry points
};

// The arrays as the extern "C" metadata entry points give them; reading one
// past the end must give NULL and -1.
arrays_info arrays_through_c(int (*n_in)(), int (*n_out)(), const char* (*name_in)(int), const char* (*name_out)(int),
                             int (*size_in)(int), int (*size_out)(int)) {
  arrays_info a;
  for (int i = 0; i < n_in(); ++i) {
    a.name_in.push_back(name_in(i));
    a.size_in.push_back(size_in(i));
  }
  for (int i = 0; i < n_out(); ++i) {
    a.name_out.push_back(name_out(i));
    a.size_out.push_back(size_out(i));
  }
  if (name_in(n_in()) != nullptr || name_out(-1) != nullptr || size_in(-1) != -1 || size_out(n_out()) != -1)
    a.name_in.push_back("(out of range not refused)");
  return a;
}

#define PKMDYN_ENTRY(mode, fn)                                                                              \
  compiled{#fn,                                                                                             \
           input_count(&pkmdyn::mepam::mode::fn<double>),                                                   \
           arity(&pkmdyn::mepam::mode::fn<double>),                                                         \
           make_invoker<double>(&pkmdyn::mepam::mode::fn<double>),                                          \
           make_invoker<float>(&pkmdyn::mepam::mode::fn<float>),                                            \
           make_invoker<counting>(&pkmdyn::mepam::mode::fn<counting>),                                      \
           make_invoker<double>(&mepam_##mode##_##fn##_d),                                                  \
           make_invoker<float>(&mepam_##mode##_##fn##_f),                                                   \
           arrays_of<pkmdyn::mepam::mode::fn##_signature>(),                                                \
           {},                                                                                              \
           {},                                                                                              \
           {}},
#define PKMDYN_C_ENTRY(mode, fn)                                                                              \
  t[k].as_c = make_invoker<double>(&pkmdyn_mepam_##fn);                                                     \
  t[k].as_c_float = make_invoker<float>(&pkmdyn_mepam_##fn##_f);                                            \
  t[k++].c_metadata = arrays_through_c(&pkmdyn_mepam_##fn##_n_in, &pkmdyn_mepam_##fn##_n_out,                 \
                                       &pkmdyn_mepam_##fn##_name_in, &pkmdyn_mepam_##fn##_name_out,           \
                                       &pkmdyn_mepam_##fn##_size_in, &pkmdyn_mepam_##fn##_size_out);

const std::vector<compiled>& compiled_functions(gen::emission_mode mode) {
  static const std::vector<compiled> fixed = [] {
    std::vector<compiled> t = {PKMDYN_MEPAM_FUNCTIONS(PKMDYN_ENTRY, fixed)};
    std::size_t k = 0;
    PKMDYN_MEPAM_FUNCTIONS(PKMDYN_C_ENTRY, fixed)
    return t;
  }();
  static const std::vector<compiled> inertia = {PKMDYN_MEPAM_FUNCTIONS(PKMDYN_ENTRY, inertia)};
  static const std::vector<compiled> geometry = {PKMDYN_MEPAM_FUNCTIONS(PKMDYN_ENTRY, geometry)};
  switch (mode) {
    case gen::emission_mode::fixed: return fixed;
    case gen::emission_mode::inertia: return inertia;
    case gen::emission_mode::geometry: break;
  }
  return geometry;
}

const gen::emission_mode all_modes[] = {gen::emission_mode::fixed, gen::emission_mode::inertia,
                                        gen::emission_mode::geometry};

// --- the generator's side, derived once ----------------------------------------------

struct fixture {
  mechanism_description mech;
  gen::reference_values ref;
  gen::base_placement placement;
  std::vector<double> chi, chi_base, geometry;
  std::vector<std::string> names;
  std::map<std::pair<int, std::string>, gen::model_function> functions;

  const gen::model_function& function(gen::emission_mode mode, const std::string& name) {
    const auto key = std::make_pair(static_cast<int>(mode), name);
    auto it = functions.find(key);
    if (it == functions.end()) it = functions.emplace(key, gen::build_function(mech, name, mode, ref, &placement)).first;
    return it->second;
  }
};

fixture& the_fixture() {
  static fixture f = [] {
    fixture x;
    x.mech = gen::load_mechanism("configs/mepam.yaml");
    x.ref = gen::compute_reference_values(x.mech);
    const gen::base_parameter_set set = gen::base_parameters_by_rules(x.mech);
    x.placement = gen::placement_of(set);
    x.chi = set.standard_values;
    x.chi_base = set.base_values(set.standard_values);
    x.geometry = gen::geometry_values(x.mech);
    x.names = gen::function_names(x.mech, true);
    return x;
  }();
  return f;
}

// --- states ----------------------------------------------------------------------------

std::vector<mechanism_state> random_states(const mechanism_description& m, int count, unsigned seed) {
  std::mt19937 rng(seed);
  auto u = [&](double a) { return std::uniform_real_distribution<double>(-a, a)(rng); };
  std::vector<mechanism_state> states;
  while (static_cast<int>(states.size()) < count) {
    pose_coordinates c;
    c.x = {u(0.03), u(0.03), 0.26 + u(0.03), u(0.3), u(0.25), u(0.25)};
    platform_state ps = platform_state_from_coordinates(c);
    for (int k = 0; k < 3; ++k) {
      ps.v[k] = u(0.2);
      ps.omega[k] = u(1.0);
      ps.vdot[k] = u(2.0);
      ps.omegadot[k] = u(5.0);
    }
    mechanism_state s;
    try {
      s = runtime::solve_kinematics(m, ps);
    } catch (const std::exception&) {
      continue;  // outside the workspace: draw again
    }
    for (int k = 0; k < 3; ++k) {
      s.wrench[k] = u(5.0);
      s.wrench[3 + k] = u(0.5);
    }
    states.push_back(s);
  }
  return states;
}

std::vector<mechanism_state> trajectory_states(const mechanism_description& m, char which, int stride) {
  const trajectory_description tr = paper_trajectory(which);
  std::vector<mechanism_state> states;
  for (int s = 0; s < tr.samples; s += stride) states.push_back(runtime::solve_kinematics(m, evaluate(tr, tr.time(s))));
  return states;
}

// The unreachable pose of the status tests: the platform 1 m above the base.
mechanism_state unreachable_state(std::size_t legs) {
  mechanism_state s;
  s.platform.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  s.platform.p = {0, 0, 1};
  s.legs.resize(legs);
  return s;
}

// The input arrays of `f`, by name, in its order.
std::vector<std::vector<double>> inputs_for(const gen::ir_function& f, const mechanism_state& s, fixture& fx,
                                            gen::emission_mode mode) {
  std::vector<std::vector<double>> in;
  for (const auto& a : f.inputs) {
    std::vector<double> v;
    if (const auto state = test::state_array(a.name, s)) {
      v = *state;
    } else if (a.name == "chi") {
      v = fx.chi;
    } else if (a.name == "chi_base") {
      v = fx.chi_base;
    } else if (a.name == "geometry") {
      v = fx.geometry;
    } else if (a.name == "jm_lu" && f.name != "jm_lu") {
      // The factors of J_M^-1 the *_lu functions take: jm_lu's, by the interpreter.
      const auto& lu = fx.function(mode, "jm_lu").ir;
      std::vector<std::vector<double>> out;
      if (lu.evaluate(inputs_for(lu, s, fx, mode), out) != 0) throw std::logic_error("jm_lu failed");
      v = out.at(0);
    } else {
      throw std::logic_error(f.name + ": no test values for input " + a.name);
    }
    if (v.size() != a.size)
      throw std::logic_error(f.name + ": input " + a.name + " has " + std::to_string(a.size) + " values, the test " +
                             std::to_string(v.size()));
    in.push_back(v);
  }
  return in;
}

constexpr double sentinel = 12345.678;

// Runs the compiled function (scalar T) on `in`; the outputs are prefilled with
// the sentinel and returned whatever the status.
template <class T>
int run_compiled(const invoker<T>& fn, const gen::ir_function& f, const std::vector<std::vector<double>>& in,
                 std::vector<std::vector<double>>& out) {
  std::vector<std::vector<T>> ins, outs;
  for (const auto& a : in) {
    std::vector<T> v;
    for (double x : a) v.push_back(T(x));
    ins.push_back(v);
  }
  for (const auto& o : f.outputs) outs.emplace_back(o.size, T(sentinel));
  std::vector<T*> args;
  for (auto& a : ins) args.push_back(a.data());
  for (auto& o : outs) args.push_back(o.data());
  const int status = fn(args);
  out.clear();
  for (const auto& o : outs) {
    std::vector<double> v;
    for (const T& x : o) {
      if constexpr (std::is_same_v<T, counting>)
        v.push_back(x.value());
      else
        v.push_back(static_cast<double>(x));
    }
    out.push_back(v);
  }
  return status;
}

// max |got - want| / max |want| (absolute when want is all zero); NaN anywhere is infinite.
double relative_error(const std::vector<double>& got, const std::vector<double>& want) {
  if (got.size() != want.size()) return std::numeric_limits<double>::infinity();
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < want.size(); ++k) {
    if (!std::isfinite(got[k]) || !std::isfinite(want[k])) return std::numeric_limits<double>::infinity();
    num = std::max(num, std::abs(got[k] - want[k]));
    den = std::max(den, std::abs(want[k]));
  }
  return den > 0 ? num / den : num;
}

bool all_sentinel(const std::vector<std::vector<double>>& out) {
  for (const auto& o : out)
    for (double x : o)
      if (x != static_cast<double>(static_cast<float>(sentinel)) && x != sentinel) return false;
  return true;
}

std::vector<mechanism_state> comparison_states() {
  auto& fx = the_fixture();
  std::vector<mechanism_state> states = random_states(fx.mech, 25, 20240611u);
  const auto traj = trajectory_states(fx.mech, 'A', 10);
  states.insert(states.end(), traj.begin(), traj.end());
  return states;
}

// --- counts as the header comments and opcounts.json give them --------------------------

gen::op_counts parse_counts(const std::string& text) {
  // "mul 35, div 0, add 45, acos 3, atan2 6, sqrt 3"
  gen::op_counts c;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::stringstream is(item);
    std::string key;
    long n = -1;
    is >> key >> n;
    if (key == "mul")
      c.mul = n;
    else if (key == "div")
      c.div = n;
    else if (key == "add")
      c.add = n;
    else
      c.calls[key] = n;
  }
  return c;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string generated_dir = std::string(PKMDYN_SOURCE_DIR) + "/generated/mepam/";

// name -> counts of the "// Operations:" comment of each function in its header
// (C++ backend, <mode>/<function>.hpp) or in the mode's header (C99 backend).
std::map<std::string, gen::op_counts> header_counts(const std::string& path) {
  std::stringstream in(read_text(path));
  std::map<std::string, gen::op_counts> r;
  const std::regex heading(R"(^// ([a-z_]+): .*)"), ops(R"(^// Operations: (.*)\.$)");
  std::string line, current;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, ops)) {
      if (!current.empty()) r[current] = parse_counts(m[1]);
      current.clear();
    } else if (line.rfind("//   ", 0) != 0 && std::regex_match(line, m, heading)) {
      current = m[1];
    }
  }
  return r;
}

// (mode, name) -> counts of generated/opcounts.json (one function per line).
std::map<std::pair<std::string, std::string>, gen::op_counts> json_counts() {
  std::stringstream in(read_text(generated_dir + "opcounts.json"));
  std::map<std::pair<std::string, std::string>, gen::op_counts> r;
  const std::regex entry(
      R"re("name": "([^"]+)".*"mode": "([^"]+)".*"mul": (\d+), "div": (\d+), "add": (\d+), "calls": \{([^}]*)\})re");
  const std::regex call(R"re("([^"]+)": (\d+))re");
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!std::regex_search(line, m, entry)) continue;
    gen::op_counts c;
    c.mul = std::stol(m[3]);
    c.div = std::stol(m[4]);
    c.add = std::stol(m[5]);
    const std::string calls = m[6];
    for (std::sregex_iterator i(calls.begin(), calls.end(), call), e; i != e; ++i)
      c.calls[(*i)[1]] = std::stol((*i)[2]);
    r[{m[2], m[1]}] = c;
  }
  return r;
}

std::string to_string(const gen::op_counts& c) {
  std::string s = "mul " + std::to_string(c.mul) + ", div " + std::to_string(c.div) + ", add " + std::to_string(c.add);
  for (const auto& [fn, n] : c.calls) s += ", " + fn + " " + std::to_string(n);
  return s;
}

gen::op_counts from_tally(const test::operation_tally& t) {
  gen::op_counts c;
  c.mul = t.mul;
  c.div = t.div;
  c.add = t.add;
  for (const auto& [fn, n] : t.calls)
    if (n) c.calls[fn] = n;
  return c;
}

bool reads_pose_only(const gen::ir_function& f) {
  bool pose = false, joints = false;
  for (const auto& a : f.inputs) {
    pose |= a.name == "p";
    joints |= a.name == "q";
  }
  return pose && !joints;
}

}  // namespace

TEST_CASE("generated code holds exactly the generator's functions") {
  auto& fx = the_fixture();
  for (auto mode : all_modes) {
    std::vector<std::string> compiled_names;
    for (const auto& c : compiled_functions(mode)) compiled_names.push_back(c.name);
    INFO("mode " << gen::mode_name(mode));
    CHECK(compiled_names == fx.names);
  }
  CHECK(std::string(mepam::geometry::structure_hash) == structure_hash(fx.mech));
  CHECK(std::string(mepam::fixed::structure_hash) == structure_hash(fx.mech));
}

TEST_CASE("both backends' double code equals the generator's interpreter in every mode") {
  auto& fx = the_fixture();
  const auto states = comparison_states();
  for (auto mode : all_modes) {
    for (const auto& c : compiled_functions(mode)) {
      const auto& f = fx.function(mode, c.name).ir;
      REQUIRE(c.inputs == f.inputs.size());
      REQUIRE(c.arrays == f.inputs.size() + f.outputs.size());
      for (const auto& [backend, fn] : {std::make_pair("C++", c.as_double), std::make_pair("C99", c.as_c99)}) {
        INFO("mode " << gen::mode_name(mode) << ", function " << c.name << ", " << backend << " backend");
        std::vector<double> worst(f.outputs.size(), 0.0);
        int bad_status = 0;
        for (const auto& s : states) {
          const auto in = inputs_for(f, s, fx, mode);
          std::vector<std::vector<double>> want, got;
          const int ws = f.evaluate(in, want);
          const int gs = run_compiled(fn, f, in, got);
          if (ws != 0 || gs != 0) {
            ++bad_status;
            continue;
          }
          for (std::size_t o = 0; o < f.outputs.size(); ++o)
            worst[o] = std::max(worst[o], relative_error(got[o], want[o]));
        }
        CHECK(bad_status == 0);
        for (std::size_t o = 0; o < f.outputs.size(); ++o) {
          INFO("output " << f.outputs[o].name);
          const double in_1e14 = worst[o] / 1e-14;  // in units of the tolerance, readable in the report
          CHECK(in_1e14 <= 1.0);
        }
      }
    }
  }
}

TEST_CASE("fixed, inertia and geometry modes agree") {
  auto& fx = the_fixture();
  const auto states = comparison_states();
  const auto& fixed = compiled_functions(gen::emission_mode::fixed);
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const auto& f0 = fx.function(gen::emission_mode::fixed, fixed[k].name).ir;
    for (auto mode : {gen::emission_mode::inertia, gen::emission_mode::geometry}) {
      const auto& c = compiled_functions(mode)[k];
      const auto& f = fx.function(mode, c.name).ir;
      INFO("function " << c.name << ": fixed against " << gen::mode_name(mode));
      REQUIRE(f.outputs.size() == f0.outputs.size());
      std::vector<double> worst(f.outputs.size(), 0.0);
      for (const auto& s : states) {
        std::vector<std::vector<double>> want, got;
        REQUIRE(run_compiled(fixed[k].as_double, f0, inputs_for(f0, s, fx, gen::emission_mode::fixed), want) == 0);
        REQUIRE(run_compiled(c.as_double, f, inputs_for(f, s, fx, mode), got) == 0);
        for (std::size_t o = 0; o < f.outputs.size(); ++o) worst[o] = std::max(worst[o], relative_error(got[o], want[o]));
      }
      for (std::size_t o = 0; o < f.outputs.size(); ++o) {
        INFO("output " << f.outputs[o].name);
        const double in_1e12 = worst[o] / 1e-12;  // in units of the tolerance, readable in the report
        CHECK(in_1e12 <= 1.0);
      }
    }
  }
}

TEST_CASE("the float instantiation stays within 1e-4 of double on trajectory A") {
  auto& fx = the_fixture();
  const auto states = trajectory_states(fx.mech, 'A', 1);
  for (auto mode : all_modes) {
    for (const auto& c : compiled_functions(mode)) {
      const auto& f = fx.function(mode, c.name).ir;
      std::size_t lambda = 0;
      while (lambda < f.outputs.size() && f.outputs[lambda].name != "lambda") ++lambda;
      if (lambda == f.outputs.size()) continue;
      INFO("mode " << gen::mode_name(mode) << ", function " << c.name);
      // Columns over the trajectory, as interfaces.md section 3 compares torques.
      std::vector<std::vector<double>> got(f.outputs[lambda].size), want(f.outputs[lambda].size);
      for (const auto& s : states) {
        const auto in = inputs_for(f, s, fx, mode);
        std::vector<std::vector<double>> d, fl;
        REQUIRE(run_compiled(c.as_double, f, in, d) == 0);
        REQUIRE(run_compiled(c.as_float, f, in, fl) == 0);
        for (std::size_t j = 0; j < got.size(); ++j) {
          got[j].push_back(fl[lambda][j]);
          want[j].push_back(d[lambda][j]);
        }
      }
      for (std::size_t j = 0; j < got.size(); ++j) {
        INFO("lambda[" << j << "]");
        const double in_1e4 = relative_error(got[j], want[j]) / 1e-4;
        CHECK(in_1e4 <= 1.0);
      }
    }
  }
}

TEST_CASE("the extern \"C\" entry points equal the double and float templates") {
  auto& fx = the_fixture();
  const auto states = comparison_states();
  for (const auto& c : compiled_functions(gen::emission_mode::fixed)) {
    REQUIRE(c.as_c);
    REQUIRE(c.as_c_float);
    const auto& f = fx.function(gen::emission_mode::fixed, c.name).ir;
    INFO("function " << c.name);
    for (const auto& s : states) {
      const auto in = inputs_for(f, s, fx, gen::emission_mode::fixed);
      std::vector<std::vector<double>> t, ce;
      CHECK(run_compiled(c.as_double, f, in, t) == run_compiled(c.as_c, f, in, ce));
      CHECK(t == ce);  // the same instantiation: bit for bit
      CHECK(run_compiled(c.as_float, f, in, t) == run_compiled(c.as_c_float, f, in, ce));
      CHECK(t == ce);
    }
  }
}

TEST_CASE("every function's arrays, as constexpr data and through the C entry points, are the IR's") {
  auto& fx = the_fixture();
  for (auto mode : all_modes) {
    for (const auto& c : compiled_functions(mode)) {
      const auto& f = fx.function(mode, c.name).ir;
      INFO("mode " << gen::mode_name(mode) << ", function " << c.name);
      arrays_info want;
      for (const auto& a : f.inputs) {
        want.name_in.push_back(a.name);
        want.size_in.push_back(static_cast<int>(a.size));
      }
      for (const auto& a : f.outputs) {
        want.name_out.push_back(a.name);
        want.size_out.push_back(static_cast<int>(a.size));
      }
      CHECK(c.signature == want);
      if (mode == gen::emission_mode::fixed) CHECK(c.c_metadata == want);
    }
  }
}

TEST_CASE("the float code of both backends stays within 1e-5 of the interpreter along trajectory A") {
  auto& fx = the_fixture();
  const auto states = trajectory_states(fx.mech, 'A', 1);
  for (auto mode : all_modes) {
    for (const auto& c : compiled_functions(mode)) {
      const auto& f = fx.function(mode, c.name).ir;
      for (const auto& [backend, fn] : {std::make_pair("C++", c.as_float), std::make_pair("C99", c.as_c99_float)}) {
        INFO("mode " << gen::mode_name(mode) << ", function " << c.name << ", " << backend << " backend");
        // Element by element over the trajectory, as interfaces.md section 3 compares
        // torques. A regressor is compared through the torques it stands for, D chi:
        // its single entries cancel (D[197] of regressor_full loses 1.4e-5 in float
        // along A) while D chi keeps float's accuracy.
        const bool regressor = c.name.rfind("regressor_", 0) == 0;
        const std::vector<double>& chi = c.name == "regressor_base" ? fx.chi_base : fx.chi;
        auto compared = [&](std::vector<std::vector<double>> out) {
          if (!regressor) return out;
          std::vector<double> torque(6, 0.0);
          for (std::size_t r = 0; r < 6; ++r)
            for (std::size_t k = 0; k < chi.size(); ++k) torque[r] += out[0][r * chi.size() + k] * chi[k];
          return std::vector<std::vector<double>>{torque};
        };
        std::vector<std::vector<std::vector<double>>> got, want;
        for (const auto& s : states) {
          const auto in = inputs_for(f, s, fx, mode);
          std::vector<std::vector<double>> d, fl;
          REQUIRE(f.evaluate(in, d) == 0);
          REQUIRE(run_compiled(fn, f, in, fl) == 0);
          d = compared(d);
          fl = compared(fl);
          got.resize(d.size());
          want.resize(d.size());
          for (std::size_t o = 0; o < d.size(); ++o) {
            got[o].resize(d[o].size());
            want[o].resize(d[o].size());
            for (std::size_t j = 0; j < d[o].size(); ++j) {
              got[o][j].push_back(fl[o][j]);
              want[o][j].push_back(d[o][j]);
            }
          }
        }
        double worst = 0.0;
        std::string where;
        for (std::size_t o = 0; o < got.size(); ++o)
          for (std::size_t j = 0; j < got[o].size(); ++j) {
            const double e = relative_error(got[o][j], want[o][j]);
            if (e > worst) {
              worst = e;
              where = (regressor ? std::string("D chi") : f.outputs[o].name) + "[" + std::to_string(j) + "]";
            }
          }
        INFO("worst element " << where);
        const double in_1e5 = worst / 1e-5;
        CHECK(in_1e5 <= 1.0);
      }
    }
  }
}

TEST_CASE("a NaN or infinite input element gives status_non_finite and writes nothing, in every function") {
  auto& fx = the_fixture();
  const mechanism_state s = trajectory_states(fx.mech, 'A', 50).front();
  REQUIRE(static_cast<int>(mepam::fixed::status_non_finite) == static_cast<int>(gen::status_non_finite));
  REQUIRE(static_cast<int>(mepam_fixed_status_non_finite) == static_cast<int>(gen::status_non_finite));
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  long calls = 0;
  for (auto mode : all_modes) {
    for (const auto& c : compiled_functions(mode)) {
      const auto& f = fx.function(mode, c.name).ir;
      const auto good = inputs_for(f, s, fx, mode);
      for (std::size_t a = 0; a < f.inputs.size(); ++a)
        for (std::size_t e = 0; e < f.inputs[a].size; ++e)
          for (double x : bad) {
            INFO("mode " << gen::mode_name(mode) << ", function " << c.name << ", " << f.inputs[a].name << "[" << e
                         << "] = " << x);
            auto in = good;
            in[a][e] = x;
            std::vector<std::vector<double>> out = {{sentinel}};
            CHECK(f.evaluate(in, out) == gen::status_non_finite);
            CHECK(out == std::vector<std::vector<double>>{{sentinel}});
            CHECK(run_compiled(c.as_double, f, in, out) == gen::status_non_finite);
            CHECK(all_sentinel(out));
            CHECK(run_compiled(c.as_float, f, in, out) == gen::status_non_finite);
            CHECK(all_sentinel(out));
            CHECK(run_compiled(c.as_c99, f, in, out) == gen::status_non_finite);
            CHECK(all_sentinel(out));
            CHECK(run_compiled(c.as_c99_float, f, in, out) == gen::status_non_finite);
            CHECK(all_sentinel(out));
            if (c.as_c) {
              CHECK(run_compiled(c.as_c, f, in, out) == gen::status_non_finite);
              CHECK(all_sentinel(out));
              CHECK(run_compiled(c.as_c_float, f, in, out) == gen::status_non_finite);
              CHECK(all_sentinel(out));
            }
            ++calls;
          }
      // The unpoisoned state succeeds, so the status above is the poison's.
      std::vector<std::vector<double>> out;
      CHECK(run_compiled(c.as_double, f, good, out) == 0);
    }
  }
  CHECK(calls > 0);
}

TEST_CASE("an unreachable pose returns status_unreachable and writes nothing") {
  auto& fx = the_fixture();
  const mechanism_state s = unreachable_state(fx.mech.legs.size());
  REQUIRE(mepam::fixed::status_unreachable == -1);
  REQUIRE(mepam::inertia::status_unreachable == -1);
  REQUIRE(mepam::geometry::status_unreachable == -1);
  int tested = 0;
  for (auto mode : all_modes) {
    for (const auto& c : compiled_functions(mode)) {
      const auto& f = fx.function(mode, c.name).ir;
      if (!reads_pose_only(f)) continue;  // igm, kinematics, pipelines
      INFO("mode " << gen::mode_name(mode) << ", function " << c.name);
      ++tested;
      const auto in = inputs_for(f, s, fx, mode);
      std::vector<std::vector<double>> out;
      CHECK(f.evaluate(in, out) == gen::status_unreachable);
      CHECK(run_compiled(c.as_double, f, in, out) == gen::status_unreachable);
      CHECK(all_sentinel(out));
      CHECK(run_compiled(c.as_float, f, in, out) == gen::status_unreachable);
      CHECK(all_sentinel(out));
      CHECK(run_compiled(c.as_c99, f, in, out) == gen::status_unreachable);
      CHECK(all_sentinel(out));
      CHECK(run_compiled(c.as_c99_float, f, in, out) == gen::status_unreachable);
      CHECK(all_sentinel(out));
      if (c.as_c) {
        CHECK(run_compiled(c.as_c, f, in, out) == gen::status_unreachable);
        CHECK(all_sentinel(out));
      }
    }
  }
  // igm, kinematics, four pipelines and four direct models, in three modes.
  CHECK(tested == 3 * 10);
}

TEST_CASE("the regressor times the inertial parameters is the inverse dynamics") {
  auto& fx = the_fixture();
  auto states = random_states(fx.mech, 10, 99u);
  for (auto& s : states) s.wrench = {};  // the regressor has no wrench term
  for (auto mode : all_modes) {
    const auto& table = compiled_functions(mode);
    auto find = [&](const std::string& name) -> const compiled& {
      for (const auto& c : table)
        if (c.name == name) return c;
      throw std::logic_error("no compiled " + name);
    };
    for (const char* params : {"full", "base"}) {
      const std::string reg = std::string("regressor_") + params, idm = std::string("idm_ki_") + params;
      const auto& fr = fx.function(mode, reg).ir;
      const auto& fi = fx.function(mode, idm).ir;
      const std::vector<double>& chi = std::string(params) == "full" ? fx.chi : fx.chi_base;
      INFO("mode " << gen::mode_name(mode) << ", " << reg << " against " << idm);
      REQUIRE(fr.outputs.size() == 1);
      REQUIRE(fr.outputs[0].size == 6 * chi.size());
      for (const auto& s : states) {
        std::vector<std::vector<double>> D, lambda;
        REQUIRE(run_compiled(find(reg).as_double, fr, inputs_for(fr, s, fx, mode), D) == 0);
        REQUIRE(run_compiled(find(idm).as_double, fi, inputs_for(fi, s, fx, mode), lambda) == 0);
        std::vector<double> Dchi(6, 0.0);
        for (std::size_t r = 0; r < 6; ++r)
          for (std::size_t k = 0; k < chi.size(); ++k) Dchi[r] += D[0][r * chi.size() + k] * chi[k];
        CHECK(relative_error(Dchi, lambda[0]) <= 1e-10);
      }
    }
  }
}

TEST_CASE("operation counts re-counted on a counting scalar equal the IR's, the comments and opcounts.json") {
  auto& fx = the_fixture();
  const mechanism_state s = random_states(fx.mech, 1, 7u).front();
  const auto json = json_counts();
  for (auto mode : all_modes) {
    const auto c_comments = header_counts(generated_dir + "c/mepam_" + gen::mode_name(mode) + ".h");
    for (const auto& c : compiled_functions(mode)) {
      const auto comments = header_counts(generated_dir + gen::mode_name(mode) + "/" + c.name + ".hpp");
      const auto& f = fx.function(mode, c.name).ir;
      INFO("mode " << gen::mode_name(mode) << ", function " << c.name);
      const auto in = inputs_for(f, s, fx, mode);
      std::vector<std::vector<double>> counted, plain;
      test::tally().reset();
      REQUIRE(run_compiled(c.as_counting, f, in, counted) == 0);
      const gen::op_counts recount = from_tally(test::tally());
      // The counting run computed the same values as the double one.
      REQUIRE(run_compiled(c.as_double, f, in, plain) == 0);
      CHECK(counted == plain);

      // The IR is derived again in this process. It must be the IR that
      // `pkmdyn generate` emitted; where it is not, the lowering depends on
      // GiNaC's hash order (see emit_cpp_test, "the sign GiNaC gives a sum
      // inside a product ...") or generated/ is stale (generated_golden).
      const gen::op_counts ir = f.counts();
      INFO("recounted: " << to_string(recount) << "\nIR:        " << to_string(ir) << " (derived in this process)");
      CHECK(recount == ir);
      REQUIRE(comments.count(c.name) == 1);
      INFO("comment:   " << to_string(comments.at(c.name)));
      CHECK(comments.at(c.name) == recount);
      REQUIRE(c_comments.count(c.name) == 1);
      CHECK(c_comments.at(c.name) == recount);
      const auto j = json.find({gen::mode_name(mode), c.name});
      REQUIRE(j != json.end());
      INFO("json:      " << to_string(j->second));
      CHECK(j->second == recount);
    }
  }
}
