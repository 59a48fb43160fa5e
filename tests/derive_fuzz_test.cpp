// Stage 2 of the fuzzing (docs/robustness.md): seeded mutations of a small
// config go through load, reference values, derivation and evaluation. Every
// failure must be a pkmdyn::input_error with a message; what the loader
// accepts must be physical (finite numbers, one vertex per leg, inertias that
// pass check_body, massless bodies with no inertia); and an evaluation that
// returns status 0 must give finite outputs. The libFuzzer targets of
// tests/fuzz cover the parsers alone; this covers what stands behind them.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Positions of the numbers in a YAML text (outside comments).
std::vector<std::pair<std::size_t, std::size_t>> number_spans(const std::string& text) {
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') comment = false;
    if (c == '#') comment = true;
    if (comment) continue;
    const bool starts = (c >= '0' && c <= '9') && (i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) ||
                                                              text[i - 1] == '.' || text[i - 1] == '_'));
    if (!starts) continue;
    std::size_t j = i;
    while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.' || text[j] == 'e' ||
                               ((text[j] == '-' || text[j] == '+') && j > i && text[j - 1] == 'e')))
      ++j;
    spans.emplace_back(i, j - i);
    i = j;
  }
  return spans;
}

// One random edit: a number replaced by an extreme or structural value, a
// joint type swapped, an angle changed, a line dropped or doubled.
std::string mutate(const std::string& text, std::mt19937_64& rng) {
  static const std::vector<std::string> values = {"0",     "-1",  "1e300", "1e-300", "-0.3", "2",   "1e-7",
                                                  ".nan",  ".inf", "pi/2",  "0.5",    "1/0",  "100", "-1e-15"};
  static const std::vector<std::pair<std::string, std::string>> swaps = {
      {"type: R", "type: P"},     {"type: P", "type: R"},   {"alpha: pi/2", "alpha: 0"},
      {"alpha: pi", "alpha: pi/3"}, {"active: true", "active: false"}, {"active: false", "active: true"},
      {"elbow: 1", "elbow: -1"},  {"gamma: pi/2", "gamma: 0"}, {"m: ", "m: 0*"}};
  std::string out = text;
  const int kind = static_cast<int>(rng() % 4);
  if (kind <= 1) {
    const auto spans = number_spans(out);
    const auto [at, len] = spans[rng() % spans.size()];
    out.replace(at, len, values[rng() % values.size()]);
  } else if (kind == 2) {
    const auto& [from, to] = swaps[rng() % swaps.size()];
    std::vector<std::size_t> hits;
    for (std::size_t p = out.find(from); p != std::string::npos; p = out.find(from, p + 1)) hits.push_back(p);
    if (!hits.empty()) out.replace(hits[rng() % hits.size()], from.size(), to);
  } else {
    std::vector<std::size_t> starts = {0};
    for (std::size_t p = 0; p < out.size(); ++p)
      if (out[p] == '\n' && p + 1 < out.size()) starts.push_back(p + 1);
    const std::size_t a = starts[rng() % starts.size()];
    const std::size_t b = out.find('\n', a);
    const std::string line = out.substr(a, b == std::string::npos ? std::string::npos : b - a + 1);
    if (rng() % 2) out.erase(a, line.size());
    else out.insert(a, line);
  }
  return out;
}

// The lines of `text` that are not lines of `seed`: the mutation, for messages.
std::string changed_lines(const std::string& seed, const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (seed.find(line + "\n") == std::string::npos) out += line + "\n";
  return out;
}

bool finite_all(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// What an accepted config must satisfy; "" when it does.
std::string physical(const pkmdyn::mechanism_description& m) {
  if (m.vertices.size() != m.legs.size()) return "vertex count differs from leg count";
  if (!finite_all(m.standard_parameters())) return "non-finite inertial parameter";
  if (!(m.platform.m > 0.0)) return "platform mass not positive";
  for (const auto& leg : m.legs) {
    for (const auto& b : leg.bodies) {
      if (b.massless()) {
        for (double c : b.chi())
          if (c != 0.0) return "leg " + leg.name + ": massless body with inertia";
      } else if (const std::string why = pkmdyn::gen::check_body(b); !why.empty()) {
        return "leg " + leg.name + ": " + why;
      } else if (const double c2 = (b.ms[0] * b.ms[0] + b.ms[1] * b.ms[1] + b.ms[2] * b.ms[2]) / b.m;
                 !std::isfinite(c2)) {
        // m |c|^2, the shift of the inertia to the centre of mass (check_body's own arithmetic is not trusted here).
        return "leg " + leg.name + ": centre of mass too far for a finite inertia about it";
      }
    }
    for (const auto& j : leg.joints) {
      const std::vector<double> kk = {j.gamma.value, j.alpha.value, j.theta.value, j.b, j.d, j.r};
      if (!finite_all(kk)) return "leg " + leg.name + ": non-finite KK value";
    }
  }
  for (const auto& v : m.vertices)
    if (!finite_all({v[0], v[1], v[2]})) return "non-finite vertex";
  if (!finite_all({m.gravity[0], m.gravity[1], m.gravity[2]})) return "non-finite gravity";
  return "";
}

// Inputs of a function at a seeded random state: rotations stay rotations near
// the identity and p is the reference pose's (so pipelines meet reachable poses
// as often as not).
std::vector<std::vector<double>> random_inputs(const pkmdyn::gen::ir_function& f, const pkmdyn::gen::reference_values& ref,
                                               std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::vector<std::vector<double>> in;
  for (const auto& a : f.inputs) {
    std::vector<double> v(a.size);
    for (auto& x : v) x = u(rng);
    if (a.name == "R") v = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (a.name == "p" && ref.pose) v = {(*ref.pose)[0], (*ref.pose)[1], (*ref.pose)[2]};
    in.push_back(v);
  }
  return in;
}

struct fuzz_figures {
  int executions = 0, refused = 0, derived = 0, evaluated_ok = 0, guarded = 0, without_home = 0;
};

// `runs` seeded mutants of `seed_text` through load, reference values,
// derivation and evaluation, with the post-conditions above checked on each.
fuzz_figures fuzz(const std::string& seed_text, std::uint64_t seed, int runs) {
  std::mt19937_64 rng(seed);
  fuzz_figures n;
  for (int run = 0; run < runs; ++run) {
    std::string text = seed_text;
    const int edits = 1 + static_cast<int>(rng() % 2);
    for (int e = 0; e < edits; ++e) text = mutate(text, rng);
    ++n.executions;
    INFO("run " << run << ", mutated lines:\n" << changed_lines(seed_text, text));
    // PKMDYN_FUZZ_DUMP=<dir> keeps every mutant as <dir>/mutant_<seed>_<run>.yaml, to replay one by hand.
    if (const char* dir = std::getenv("PKMDYN_FUZZ_DUMP"))
      std::ofstream(std::string(dir) + "/mutant_" + std::to_string(seed) + "_" + std::to_string(run) + ".yaml") << text;
    pkmdyn::mechanism_description m;
    try {
      m = pkmdyn::gen::parse_mechanism(text, "mutated.yaml");
    } catch (const pkmdyn::input_error& e) {
      CHECK(std::string(e.what()).rfind("mutated.yaml:", 0) == 0);
      ++n.refused;
      continue;
    }
    REQUIRE(physical(m) == "");
    n.without_home += m.home ? 0 : 1;
    try {
      const auto ref = pkmdyn::gen::compute_reference_values(m);
      const auto names = pkmdyn::gen::function_names(m, false);
      // Guards always on: legs with a closed-form IGM (those with `igm`) get
      // thresholds from the home or the automatic pose, never zeros.
      if (std::find(names.begin(), names.end(), "igm") != names.end()) {
        ++n.guarded;
        CHECK(ref.pose.has_value());
        CHECK(ref.pose_automatic == !m.home);
        for (const auto& t : ref.det_threshold) CHECK(t.value > 0.0);
        for (const auto& t : ref.pivots.threshold) CHECK(t.value > 0.0);
      }
      for (const std::string name : {"idm_ki_full", "idm_noc_full", "pipeline_ki_full"}) {
        if (std::find(names.begin(), names.end(), name) == names.end()) continue;
        const auto f = pkmdyn::gen::build_function(m, name, pkmdyn::gen::emission_mode::fixed, ref);
        ++n.derived;
        std::vector<std::vector<double>> out;
        const int status = f.ir.evaluate(random_inputs(f.ir, ref, rng), out);
        if (status == 0) {
          ++n.evaluated_ok;
          for (const auto& o : out) CHECK(finite_all(o));
        }
      }
    } catch (const pkmdyn::input_error& e) {
      CHECK(std::string(e.what()).size() > 0);
      ++n.refused;
    } catch (const std::exception& e) {
      FAIL_CHECK("not an input_error (" << typeid(e).name() << "): " << e.what());
    }
  }
  // The run's own figures (docs/robustness.md quotes them).
  WARN("derive fuzz (seed " << seed << "): " << n.executions << " configs, " << n.refused << " refused, " << n.derived
                            << " functions derived, " << n.evaluated_ok << " evaluations with status 0, "
                            << n.without_home << " loaded without home, " << n.guarded << " with thresholds");
  CHECK(n.executions == runs);
  CHECK(n.refused < n.executions);  // some mutants load, so derivation and evaluation were reached
  return n;
}

}  // namespace

TEST_CASE("mutated configs: every failure is an input_error, accepted ones are physical", "[fuzz]") {
  const std::string seed_text = slurp(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
  REQUIRE(!seed_text.empty());
  fuzz(seed_text, 20261217, 400);
}

TEST_CASE("mutated configs without home: the automatic reference pose, or an input_error", "[fuzz]") {
  std::string seed_text = slurp(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
  const std::size_t at = seed_text.find("\nhome:");
  REQUIRE(at != std::string::npos);
  seed_text.erase(at + 1);
  const fuzz_figures n = fuzz(seed_text, 20261218, 200);
  CHECK(n.guarded > 0);  // the automatic pose was found for some mutants
}

TEST_CASE("an angle that is a multiple of pi GiNaC cannot fold derives like its decimal value", "[fuzz]") {
  // Found by the no-home run above: `alpha: pi/100` left sin(Pi/100) in the
  // expressions, and the lowering threw std::logic_error "unsupported
  // expression node". The decimal angle takes the numeric path throughout.
  const std::string seed_text = slurp(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
  auto with_alpha = [&](const std::string& alpha) {
    std::string text = seed_text;
    const std::string from = "gamma: 7*pi/6, b: wz, alpha: pi/2";
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    return pkmdyn::gen::parse_mechanism(text.replace(at, from.size(), "gamma: 7*pi/6, b: wz, alpha: " + alpha), "x.yaml");
  };
  const auto exact = with_alpha("pi/100"), decimal = with_alpha("0.031415926535897934");
  REQUIRE(exact.legs[1].joints[0].alpha.exact);
  REQUIRE(!decimal.legs[1].joints[0].alpha.exact);
  std::vector<std::vector<double>> a, b;
  for (auto* out : {&a, &b}) {
    const auto& m = out == &a ? exact : decimal;
    const auto ref = pkmdyn::gen::compute_reference_values(m);
    const auto f = pkmdyn::gen::build_function(m, "pipeline_ki_full", pkmdyn::gen::emission_mode::fixed, ref);
    std::mt19937_64 rng(3);
    REQUIRE(f.ir.evaluate(random_inputs(f.ir, ref, rng), *out) == 0);
  }
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < a[k].size(); ++i) CHECK(a[k][i] == Approx(b[k][i]).epsilon(1e-12).margin(1e-12));
}
