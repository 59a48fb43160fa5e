// api::compiled_function: MEPaM's compiled fixed-mode code (generated/mepam,
// library generated_mepam) behind the API, through both adaptors (the constexpr
// <function>_signature with the C++ template, and the extern "C" entry points
// with their _n_in/_name_in/... metadata), against the interpreted api::model
// of the same function derived from configs/mepam.yaml; and the typed error
// when the metadata disagree with the model.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "mepam_fixed.hpp"
#include "mepam_fixed_capi.h"
#include "pkmdyn/api.hpp"
#include "pkmdyn/api/compiled_function.hpp"
#include "pkmdyn/generator/models.hpp"
#include "support/random_states.hpp"
#include "support/state_arrays.hpp"

// Every fixed-mode function of generated/mepam; the first test checks the list
// against the generator's, so a function cannot be left out.
#define PKMDYN_MEPAM_FIXED(X) \
  X(igm)                      \
  X(kinematics)               \
  X(jm_lu)                    \
  X(idm_ki_full)              \
  X(idm_noc_full)             \
  X(idm_noc_full_dense)       \
  X(inertia_noc_full)         \
  X(regressor_full)           \
  X(idm_ki_full_lu)           \
  X(inertia_ki_full)          \
  X(pipeline_ki_full)         \
  X(pipeline_noc_full)        \
  X(ddm_ki_full)              \
  X(ddm_noc_full)             \
  X(idm_ki_base)              \
  X(idm_noc_base)             \
  X(idm_noc_base_dense)       \
  X(inertia_noc_base)         \
  X(regressor_base)           \
  X(idm_ki_base_lu)           \
  X(inertia_ki_base)          \
  X(pipeline_ki_base)         \
  X(pipeline_noc_base)        \
  X(ddm_ki_base)              \
  X(ddm_noc_base)

using namespace pkmdyn;

namespace {

struct fixture {
  api::mechanism m = api::mechanism::load("configs/mepam.yaml");
  std::vector<std::string> names;
  std::vector<api::model> models;  // fixed mode, in the order of names
  std::vector<api::compiled_function> cpp, c;  // through the signature and through the C metadata

  fixture() {
#define PKMDYN_NAME(fn) names.push_back(#fn);
    PKMDYN_MEPAM_FIXED(PKMDYN_NAME)
#undef PKMDYN_NAME
    for (const auto& n : names) models.push_back(api::derive(m, api::function_spec::from_name(n, api::emission_mode::fixed)));
    std::size_t k = 0;
#define PKMDYN_ADAPT(fn)                                                \
  cpp.push_back(PKMDYN_COMPILE_CPP(models[k], pkmdyn::mepam::fixed, fn)); \
  c.push_back(PKMDYN_COMPILE_C(models[k], pkmdyn_mepam_##fn));            \
  ++k;
    PKMDYN_MEPAM_FIXED(PKMDYN_ADAPT)
#undef PKMDYN_ADAPT
  }
  const api::model& model(const std::string& name) const {
    return models[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin())];
  }
};

fixture& fx() {
  static fixture f;
  return f;
}

// The inputs of f at state s, by name: the state's arrays; lambda (the direct
// models' active joint forces, N m) a spread of signs and sizes; jm_lu (the
// *_lu functions' factors of J_M^-1) from the interpreted jm_lu.
std::vector<std::vector<double>> inputs_at(const api::evaluator& f, const mechanism_state& s) {
  std::vector<std::vector<double>> in;
  for (const auto& a : f.inputs()) {
    std::vector<double> v;
    if (const auto state = test::state_array(a.name, s)) {
      v = *state;
    } else if (a.name == "jm_lu") {
      const api::model& lu = fx().model("jm_lu");
      std::vector<std::vector<double>> out;
      REQUIRE(lu.evaluate(inputs_at(lu, s), out) == 0);
      v = out.at(0);
    } else {
      FAIL(f.name() << ": no test values for input " << a.name);
    }
    in.push_back(v);
  }
  return in;
}

// max |got - want| / max |want| over one output array (inf for a non-finite element).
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

std::vector<mechanism_state> states() {
  const auto& d = fx().m.description();
  std::vector<mechanism_state> s = test::random_states(d, 20, 20261217u, true).states;
  const trajectory_description a = paper_trajectory('A');
  for (int k = 0; k < a.samples; k += 25) s.push_back(runtime::solve_kinematics(d, evaluate(a, a.time(k))));
  return s;
}

}  // namespace

TEST_CASE("the list of compiled functions is the generator's", "[compiled]") {
  CHECK(fx().names == gen::function_names(fx().m.description(), true));
}

TEST_CASE("compiled evaluation equals interpreted evaluation for every fixed-mode MEPaM function", "[compiled]") {
  const auto ss = states();
  double overall = 0.0;
  for (std::size_t k = 0; k < fx().names.size(); ++k) {
    const api::model& f = fx().models[k];
    for (const auto* via : {&fx().cpp[k], &fx().c[k]}) {
      INFO(f.name() << " through the " << (via == &fx().cpp[k] ? "C++ signature" : "C metadata"));
      REQUIRE(via->name() == f.name());
      REQUIRE(via->inputs().size() == f.inputs().size());
      REQUIRE(via->outputs().size() == f.outputs().size());
      std::vector<double> worst(f.outputs().size(), 0.0);
      int failed = 0;
      for (const auto& s : ss) {
        const auto in = inputs_at(f, s);
        std::vector<std::vector<double>> want, got;
        const int ws = f.evaluate(in, want), gs = via->evaluate(in, got);
        CHECK(gs == ws);
        if (ws != 0 || gs != 0) {
          ++failed;
          continue;
        }
        for (std::size_t o = 0; o < want.size(); ++o) worst[o] = std::max(worst[o], relative_error(got[o], want[o]));
      }
      CHECK(failed == 0);
      for (std::size_t o = 0; o < worst.size(); ++o) {
        INFO("output " << f.outputs()[o].name << ": worst relative difference " << worst[o]);
        CHECK(worst[o] <= 1e-14);
        overall = std::max(overall, worst[o]);
      }
    }
  }
  std::printf("compiled against interpreted, %zu functions x %zu states x 2 adaptors: worst relative difference %.2e\n",
              fx().names.size(), ss.size(), overall);
}

TEST_CASE("compiled evaluate_rows equals row-by-row interpreted evaluation", "[compiled]") {
  const auto ss = states();
  for (std::size_t k = 0; k < fx().names.size(); ++k) {
    const api::model& f = fx().models[k];
    const api::compiled_function& g = fx().c[k];
    INFO(f.name());
    const std::size_t n = ss.size();
    std::vector<std::vector<double>> in(f.inputs().size()), out(f.outputs().size());
    for (const auto& s : ss) {
      const auto row = inputs_at(f, s);
      for (std::size_t a = 0; a < row.size(); ++a) in[a].insert(in[a].end(), row[a].begin(), row[a].end());
    }
    std::vector<const double*> ip;
    std::vector<double*> op;
    for (auto& a : in) ip.push_back(a.data());
    for (std::size_t o = 0; o < out.size(); ++o) {
      out[o].assign(n * f.outputs()[o].size, std::numeric_limits<double>::quiet_NaN());
      op.push_back(out[o].data());
    }
    std::vector<int> status(n, 99);
    g.evaluate_rows(n, ip, op, status.data());
    for (std::size_t r = 0; r < n; ++r) {
      std::vector<std::vector<double>> one, want;
      for (std::size_t a = 0; a < in.size(); ++a) {
        const std::size_t size = f.inputs()[a].size;
        one.emplace_back(in[a].begin() + static_cast<long>(r * size), in[a].begin() + static_cast<long>((r + 1) * size));
      }
      REQUIRE(f.evaluate(one, want) == 0);
      CHECK(status[r] == 0);
      for (std::size_t o = 0; o < want.size(); ++o) {
        const std::size_t size = f.outputs()[o].size;
        const std::vector<double> got(out[o].begin() + static_cast<long>(r * size),
                                      out[o].begin() + static_cast<long>((r + 1) * size));
        INFO("row " << r << ", output " << f.outputs()[o].name);
        CHECK(relative_error(got, want[o]) <= 1e-14);
      }
    }
  }
}

TEST_CASE("compiled code reports the interpreter's status on an unreachable pose", "[compiled]") {
  mechanism_state s;
  s.platform.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  s.platform.p = {0, 0, 1};  // 1 m above the base, out of every leg's reach
  s.legs.resize(fx().m.description().legs.size());
  const api::model& f = fx().model("igm");
  const api::compiled_function& g = fx().c[0];
  REQUIRE(g.name() == "igm");
  std::vector<std::vector<double>> want, got;
  const auto in = inputs_at(f, s);
  const int ws = f.evaluate(in, want);
  CHECK(ws == gen::status_unreachable);
  CHECK(g.evaluate(in, got) == ws);
  CHECK(std::string(g.failure(ws, in).what()) == f.failure(ws, in).what());
}

TEST_CASE("compiled code whose metadata disagree with the model raises signature_mismatch", "[compiled]") {
  const api::model& full = fx().model("regressor_full");
  SECTION("an output of another size: regressor_base's code for regressor_full") {
    try {
      api::compile<mepam::fixed::regressor_base_signature>(full, &mepam::fixed::regressor_base<double>);
      FAIL("no error");
    } catch (const api::signature_mismatch& e) {
      CHECK(e.function == "regressor_full");
      CHECK(e.argument == "D");
      CHECK(std::string(e.what()) ==
            "regressor_full: compiled code: output D: " + std::to_string(full.outputs()[0].size) +
                " values in the model, 168 in the compiled code");
    }
  }
  SECTION("an input the fixed-mode code does not take: the inertia-mode model") {
    const api::model inertia = api::derive(
        fx().m, api::function_spec::from_name("idm_ki_base", api::emission_mode::inertia));
    try {
      api::compile(inertia, &pkmdyn_mepam_idm_ki_base, PKMDYN_C_METADATA(pkmdyn_mepam_idm_ki_base));
      FAIL("no error");
    } catch (const api::signature_mismatch& e) {
      CHECK(e.function == "idm_ki_base");
      CHECK(e.argument == "chi_base");
      CHECK_THAT(e.what(), Catch::Contains("input chi_base: the model takes it"));
    }
  }
  SECTION("an input of another name, through the general constructor") {
    api::compiled_signature s = api::signature_of(PKMDYN_C_METADATA(pkmdyn_mepam_regressor_full));
    s.name_in[3] = "B_R_P";
    try {
      api::compiled_function(full, s, [](const double* const*, double* const*) { return 0; });
      FAIL("no error");
    } catch (const api::signature_mismatch& e) {
      CHECK(e.argument == "R");
      CHECK(std::string(e.what()) ==
            "regressor_full: compiled code: input R: input 3 is R in the model, B_R_P in the compiled code");
    }
  }
  SECTION("an entry point whose parameters disagree with the metadata given with it") {
    const api::model& igm = fx().model("igm");
    try {
      api::compile(igm, &pkmdyn_mepam_igm, PKMDYN_C_METADATA(pkmdyn_mepam_kinematics));
      FAIL("no error");
    } catch (const api::signature_mismatch& e) {
      CHECK(e.function == "igm");
      CHECK(e.argument.empty());
      CHECK(std::string(e.what()) ==
            "igm: compiled code: the entry point takes 2 input and 1 output arrays, its metadata declare 6 and 3");
    }
  }
  SECTION("the entry point of another function with the same arrays") {
    const api::model& noc = fx().model("pipeline_noc_full");
    const std::string want = "pipeline_noc_full: compiled code: the entry point ";
    try {
      PKMDYN_COMPILE_CPP(noc, pkmdyn::mepam::fixed, pipeline_ki_base);
      FAIL("no error");
    } catch (const api::signature_mismatch& e) {
      CHECK(e.argument.empty());
      CHECK(std::string(e.what()) == want + "pipeline_ki_base is not pipeline_noc_full's");
    }
    try {
      PKMDYN_COMPILE_C(noc, pkmdyn_mepam_pipeline_ki_base);
      FAIL("no error");
    } catch (const api::signature_mismatch& e) {
      CHECK(std::string(e.what()) == want + "pkmdyn_mepam_pipeline_ki_base is not pipeline_noc_full's");
    }
    // pipeline_noc_full_lu does not exist, so a suffix match is no match.
    api::compiled_signature s = api::signature_of(PKMDYN_C_METADATA(pkmdyn_mepam_pipeline_noc_full));
    s.entry = "pkmdyn_mepam_pipeline_noc_full_lu";
    CHECK_THROWS_AS(api::compiled_function(noc, s, [](const double* const*, double* const*) { return 0; }),
                    api::signature_mismatch);
  }
  SECTION("the error is an input_error") {
    CHECK_THROWS_AS(api::compile<mepam::fixed::regressor_base_signature>(full, &mepam::fixed::regressor_base<double>),
                    input_error);
  }
}

TEST_CASE("torques along trajectory A through compiled code equal the interpreted ones", "[compiled]") {
  const trajectory_description a = paper_trajectory('A');
  const io::table want = api::torques(fx().m, a, {"ki", "base"});  // interpreted, inertia mode, K chi as input
  const io::table got = api::torques(fx().m, a, fx().c[static_cast<std::size_t>(
                                                    std::find(fx().names.begin(), fx().names.end(), "idm_ki_base") -
                                                    fx().names.begin())]);
  REQUIRE(got.columns == want.columns);
  REQUIRE(got.rows.size() == want.rows.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < want.columns.size(); ++k) {
    std::vector<double> g, w;
    for (std::size_t r = 0; r < want.rows.size(); ++r) {
      g.push_back(got.rows[r][k]);
      w.push_back(want.rows[r][k]);
    }
    INFO("column " << want.columns[k]);
    // Fixed mode folds K chi into constants, inertia mode multiplies by it: rounding apart.
    CHECK(relative_error(g, w) <= 1e-12);
    worst = std::max(worst, relative_error(g, w));
  }
  std::printf("torques along A, compiled fixed idm_ki_base against interpreted inertia: worst column %.2e\n", worst);
}
