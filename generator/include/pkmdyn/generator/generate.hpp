// `pkmdyn generate`: every function in every mode, the emitted sources, the
// operation counts (opcounts.json) and the report (report.md), written so that
// nothing partial is ever left in the output directory.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pkmdyn/generator/models.hpp"

namespace pkmdyn::gen {

struct generation {
  std::vector<model_function> functions;       // all modes
  std::map<std::string, std::string> files;    // file name -> content
  std::vector<std::pair<std::string, double>> stage_seconds;
};

using progress_callback = std::function<void(const std::string&)>;

// Derives and emits everything. `base` may be null (no *_base functions).
generation generate(const mechanism_description& m, const base_placement* base, const progress_callback& progress);

// Paper figures (Sect. 6.2) for the inertia-mode functions that have one, on a
// mechanism of MEPaM's structure (none elsewhere).
struct paper_figure {
  long mul, add;
};
std::optional<paper_figure> paper_figure_for(const mechanism_description& m, const model_function& f);

std::string opcounts_json(const mechanism_description& m, const std::vector<model_function>& functions);
std::string report_markdown(const mechanism_description& m, const std::vector<model_function>& functions);

// Writes every file into a fresh temporary directory beside `dir`, then
// renames each into place; on any failure nothing in `dir` changes.
void write_files(const std::string& dir, const std::map<std::string, std::string>& files);

// s as a JSON string literal (quotes and backslashes escaped).
std::string json_string(const std::string& s);

// A C++ identifier for the mechanism's namespace and file names.
std::string mechanism_identifier(const mechanism_description& m);

}  // namespace pkmdyn::gen
