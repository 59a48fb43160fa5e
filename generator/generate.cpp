#include "pkmdyn/generator/generate.hpp"
#include "pkmdyn/generator/mechanism.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/legs/leg_type.hpp"
#include "pkmdyn/generator/backend.hpp"

namespace pkmdyn::gen {

namespace fs = std::filesystem;

std::string mechanism_identifier(const mechanism_description& m) { return cpp_identifier(m.name); }

std::optional<paper_figure> paper_figure_for(const mechanism_description& m, const model_function& f) {
  // The paper's figures are for MEPaM's structure: three 2R-P legs.
  if (f.mode != emission_mode::inertia || m.legs.size() != 3 || !legs::mepam_structure(m)) return std::nullopt;
  if (f.name == "idm_ki_full") return paper_figure{546, 357};
  if (f.name == "idm_ki_base") return paper_figure{237, 162};
  if (f.name == "idm_noc_full" || f.name == "idm_noc_full_dense") return paper_figure{80172, 79194};
  if (f.name == "idm_noc_base" || f.name == "idm_noc_base_dense") return paper_figure{40266, 39558};
  return std::nullopt;
}

generation generate(const mechanism_description& m, const base_placement* base, const progress_callback& progress) {
  using clock = std::chrono::steady_clock;
  generation g;
  auto stage = [&](const std::string& name, clock::time_point start) {
    const double s = std::chrono::duration<double>(clock::now() - start).count();
    g.stage_seconds.emplace_back(name, s);
    if (progress) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%-28s %7.3f s", name.c_str(), s);
      progress(buf);
    }
  };
  auto t = clock::now();
  const reference_values ref = compute_reference_values(m);
  stage("reference pose", t);
  const std::string id = mechanism_identifier(m);
  const auto names = function_names(m, base != nullptr);
  for (emission_mode mode : {emission_mode::fixed, emission_mode::inertia, emission_mode::geometry}) {
    t = clock::now();
    std::vector<model_function> fs;
    for (const auto& n : names) fs.push_back(build_function(m, n, mode, ref, base));
    stage(std::string("derive ") + mode_name(mode) + " (" + std::to_string(fs.size()) + " functions)", t);
    t = clock::now();
    const emit_options o{id, mode, structure_hash(m), mode == emission_mode::fixed};
    for (const backend* b : backends()) b->emit(fs, o, g.files);
    g.functions.insert(g.functions.end(), fs.begin(), fs.end());
    stage(std::string("emit ") + mode_name(mode), t);
  }
  g.files["opcounts.json"] = opcounts_json(m, g.functions);
  g.files["report.md"] = report_markdown(m, g.functions);
  return g;
}

std::string json_string(const std::string& s) {
  std::string r = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    r += c;
  }
  return r + "\"";
}

std::string opcounts_json(const mechanism_description& m, const std::vector<model_function>& functions) {
  std::string s = "{\"functions\": [\n";
  for (std::size_t k = 0; k < functions.size(); ++k) {
    const auto& f = functions[k];
    const op_counts c = f.ir.counts();
    s += "  {\"name\": " + json_string(f.name) + ", \"method\": " + json_string(f.method) +
         ", \"params\": " + json_string(f.params) + ", \"mode\": " + json_string(mode_name(f.mode)) + ", \"inputs\": [";
    for (std::size_t i = 0; i < f.ir.inputs.size(); ++i) s += (i ? ", " : "") + json_string(f.ir.inputs[i].name);
    s += "], \"mul\": " + std::to_string(c.mul) + ", \"div\": " + std::to_string(c.div) +
         ", \"add\": " + std::to_string(c.add) + ", \"calls\": {";
    bool first = true;
    for (const auto& [fn, n] : c.calls) {
      s += (first ? "" : ", ") + json_string(fn) + ": " + std::to_string(n);
      first = false;
    }
    s += "}, \"paper\": ";
    const auto paper = paper_figure_for(m, f);
    s += paper ? "{\"mul\": " + std::to_string(paper->mul) + ", \"add\": " + std::to_string(paper->add) + "}" : "null";
    s += k + 1 < functions.size() ? "},\n" : "}\n";
  }
  return s + "]}\n";
}

std::string report_markdown(const mechanism_description& m, const std::vector<model_function>& functions) {
  std::string s = "# Operation counts: " + m.name + "\n\n";
  if (mechanism_identifier(m) != m.name)
    s += "The generated code names this mechanism `" + mechanism_identifier(m) + "` (a C++ identifier made from `" +
         m.name + "`).\n\n";
  s += "Counted on the emitted code by the rules of interfaces.md section 4 (mul: multiplications, div: divisions, "
       "add: additions and subtractions, standalone negations included; calls per function). The paper's figures "
       "(Abeywardena & Chen 2016, Sect. 6.2) stand beside the `inertia`-mode models, the mode comparable with them; "
       "our counts include everything from the inputs listed (joint states and platform motion), the 6x6 solve "
       "J_M^T y among it.\n\n";
  s += "| function | mode | inputs | mul | div | add | calls | paper mul | paper add | (mul+div)/paper |\n";
  s += "|---|---|---|---:|---:|---:|---|---:|---:|---:|\n";
  for (const auto& f : functions) {
    const op_counts c = f.ir.counts();
    std::string inputs, calls;
    for (std::size_t i = 0; i < f.ir.inputs.size(); ++i) inputs += (i ? ", " : "") + f.ir.inputs[i].name;
    for (const auto& [fn, n] : c.calls) calls += (calls.empty() ? "" : ", ") + fn + " " + std::to_string(n);
    const auto paper = paper_figure_for(m, f);
    char ratio[32] = "";
    if (paper) std::snprintf(ratio, sizeof ratio, "%.3f", double(c.mul + c.div) / double(paper->mul));
    s += "| " + f.name + " | " + mode_name(f.mode) + " | " + inputs + " | " + std::to_string(c.mul) + " | " +
         std::to_string(c.div) + " | " + std::to_string(c.add) + " | " + calls + " | " +
         (paper ? std::to_string(paper->mul) : "") + " | " + (paper ? std::to_string(paper->add) : "") + " | " +
         ratio + " |\n";
  }
  // The cut from the full to the base parameters, inertia mode (in fixed mode
  // the two are the same function).
  auto find = [&](const std::string& name) -> const model_function* {
    for (const auto& f : functions)
      if (f.name == name && f.mode == emission_mode::inertia) return &f;
    return nullptr;
  };
  std::string rows;
  for (const char* family : {"idm_ki", "idm_noc", "idm_noc_dense"}) {
    const std::string stem = family;
    const bool dense = stem == "idm_noc_dense";
    const model_function* full = find(dense ? "idm_noc_full_dense" : stem + "_full");
    const model_function* base = find(dense ? "idm_noc_base_dense" : stem + "_base");
    if (!full || !base) continue;
    const op_counts cf = full->ir.counts(), cb = base->ir.counts();
    const double nf = double(cf.mul + cf.div), nb = double(cb.mul + cb.div);
    const auto pf = paper_figure_for(m, *full), pb = paper_figure_for(m, *base);
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %.0f | %.0f | %.0f%% | ", stem.c_str(), nf, nb, 100.0 * (1.0 - nb / nf));
    rows += line;
    if (pf && pb) {
      std::snprintf(line, sizeof line, "%ld | %ld | %.0f%% |\n", pf->mul, pb->mul,
                    100.0 * (1.0 - double(pb->mul) / double(pf->mul)));
      rows += line;
    } else {
      rows += " |  |  |\n";
    }
  }
  if (!rows.empty()) {
    s += "\n## From the full to the base parameters (inertia mode, mul+div)\n\n";
    s += "| model | full | base | cut | paper full | paper base | paper cut |\n|---|---:|---:|---:|---:|---:|---:|\n";
    s += rows;
  }
  return s;
}

void write_files(const std::string& dir, const std::map<std::string, std::string>& files) {
  const fs::path target(dir);
  std::error_code ec;
  fs::create_directories(target, ec);
  if (ec) throw input_error(dir + ": cannot create the output directory: " + ec.message());
  const fs::path tmp = target / (".pkmdyn-tmp-" + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  fs::create_directory(tmp, ec);
  if (ec) throw input_error(dir + ": cannot write into the output directory: " + ec.message());
  try {
    for (const auto& [name, text] : files) {
      fs::create_directories((tmp / name).parent_path());
      std::ofstream out(tmp / name, std::ios::binary);
      out << text;
      out.close();
      if (!out) throw input_error((target / name).string() + ": cannot write");
    }
    for (const auto& [name, text] : files) {
      fs::create_directories((target / name).parent_path());
      fs::rename(tmp / name, target / name);
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::remove_all(tmp, ec);
}

}  // namespace pkmdyn::gen
