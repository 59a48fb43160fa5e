#include "cli_common.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"

namespace pkmdyn::cli {

namespace fs = std::filesystem;

std::string default_config() {
  if (fs::exists(PKMDYN_SOURCE_CONFIG)) return PKMDYN_SOURCE_CONFIG;
  return PKMDYN_INSTALLED_CONFIG;
}

mechanism_description load_config(const std::string& path) { return gen::load_mechanism(path); }

trajectory_description load_motion(const std::string& trajectory_file, const std::string& paper, int samples) {
  if (trajectory_file.empty() == paper.empty())
    throw input_error("give exactly one of --trajectory FILE and --paper A|B");
  trajectory_description tr;
  if (!paper.empty()) {
    if (paper != "A" && paper != "B") throw input_error("--paper: expected A or B, got '" + paper + "'");
    tr = paper_trajectory(paper[0]);
  } else {
    tr = gen::load_trajectory(trajectory_file);
  }
  if (samples != 0) {
    if (samples < 2) throw input_error("--samples: at least 2, got " + std::to_string(samples));
    tr.samples = samples;
  }
  return tr;
}

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void write_atomically(const std::string& path, const std::string& text) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw input_error(path + ": directory " + dir.string() + " does not exist");
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw input_error(path + ": cannot write");
    }
  }
  fs::rename(tmp, target);
}

gen::base_placement base_placement_for(const mechanism_description& m) {
  const gen::base_parameter_set set = gen::base_parameters_by_rules(m);
  gen::base_placement b;
  for (const auto& p : set.parameters) {
    b.slot.push_back(p.standard_index);
    b.names.push_back(p.name);
  }
  return b;
}

void plot_csv(const std::string& csv_text, const std::vector<int>& columns, const std::vector<std::string>& titles,
              const std::string& ylabel, const std::string& title, const std::string& png) {
  const fs::path target(png);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw input_error(png + ": directory " + dir.string() + " does not exist");
  const std::string base = (dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()))).string();
  const std::string data = base + ".csv", script = base + ".gp", image = base + ".png";
  write_atomically(data, csv_text);
  std::string gp = "set terminal pngcairo size 1000,600 noenhanced\nset output '" + image +
                   "'\nset datafile separator ','\nset key outside right\nset grid\nset title '" + title +
                   "'\nset xlabel 't (s)'\nset ylabel '" + ylabel + "'\nplot ";
  for (std::size_t k = 0; k < columns.size(); ++k)
    gp += (k ? ", " : "") + std::string("'") + data + "' every ::1 using 1:" + std::to_string(columns[k] + 1) +
          " with lines lw 2 title '" + titles[k] + "'";
  gp += "\n";
  write_atomically(script, gp);
  const std::string cmd = "gnuplot '" + script + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  fs::remove(data, ec);
  fs::remove(script, ec);
  if (rc != 0 || !fs::exists(image)) {
    fs::remove(image, ec);
    throw input_error(png + ": gnuplot failed (is gnuplot installed? tools/setup installs it)");
  }
  fs::rename(image, target);
}

}  // namespace pkmdyn::cli
