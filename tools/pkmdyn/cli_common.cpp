#include "cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <Eigen/Dense>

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
  return gen::placement_of(gen::base_parameters_by_rules(m));
}

void plot_csv(const std::string& csv_text, const std::vector<int>& columns, const std::vector<std::string>& titles,
              const std::string& ylabel, const std::string& title, const std::string& png) {
  plot_panels(csv_text, {plot_panel{columns, titles, ylabel, 1.0}}, title, png);
}

namespace {

// Runs a gnuplot script over a data file, both temporary, into png.
void run_gnuplot(const std::string& data_text, const std::string& script_body, const std::string& png) {
  const fs::path target(png);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw input_error(png + ": directory " + dir.string() + " does not exist");
  const std::string base = (dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()))).string();
  const std::string data = base + ".csv", script = base + ".gp", image = base + ".png";
  write_atomically(data, data_text);
  std::string body = script_body;
  for (std::size_t at; (at = body.find("@DATA@")) != std::string::npos;) body.replace(at, 6, data);
  // The terminal first (the body's first line), then the output file.
  const std::size_t eol = body.find('\n') + 1;
  write_atomically(script, body.substr(0, eol) + "set output '" + image + "'\n" + body.substr(eol));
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

}  // namespace

void plot_estimates(const ident::identification_result& r, const std::string& title, const std::string& png) {
  std::string data, left_out;
  int n = 0;
  for (const auto& p : r.parameters) {
    if (!std::isfinite(p.config_value) || p.config_value == 0.0) {
      left_out += (left_out.empty() ? "" : " ") + p.name;
      continue;
    }
    const double scale = std::fabs(p.config_value);
    // Ratios off the axis (-1 .. 3) are drawn at its edge, marked apart.
    const double ratio = p.estimate / p.config_value, shown = std::clamp(ratio, -1.0, 3.0);
    const char* kind = shown != ratio ? "2" : p.poorly_excited ? "1" : "0";
    data += std::to_string(n++) + "," + p.name + "," + number_text(shown) + "," +
            number_text(shown != ratio ? 0.0 : 3 * p.std_dev / scale) + "," + kind + "\n";
  }
  if (n == 0) throw input_error(png + ": no parameter has a nonzero config value to compare with");
  std::string gp = "set terminal pngcairo size " + std::to_string(std::max(800, 40 * n + 200)) +
                   ",650 noenhanced\nset datafile separator ','\nset grid ytics\nset key below\n"
                   "set title \"" + title + (left_out.empty() ? "" : "\\nnot shown (config value 0): " + left_out) +
                   "\"\nset ylabel 'estimate / config value (3-sigma bars)'\nset yrange [-1:3]\nset xrange [-1:" +
                   std::to_string(n) + "]\nset xtics rotate by 90 right\n"
                   "plot 1 with lines lc rgb 'gray' title 'config value', "
                   "'@DATA@' using 1:($5 == 0 ? $3 : 1/0):4:xtic(2) with yerrorbars pt 7 lc rgb '#1f77b4' "
                   "title 'well excited', "
                   "'@DATA@' using 1:($5 == 1 ? $3 : 1/0):4 with yerrorbars pt 6 lc rgb '#d62728' "
                   "title 'poorly excited (relative sd > 10%)', "
                   "'@DATA@' using 1:($5 == 2 ? $3 : 1/0) with points pt 9 ps 1.5 lc rgb '#ff7f0e' "
                   "title 'off the axis (drawn at its edge)'\n";
  run_gnuplot(data, gp, png);
}

void plot_panels(const std::string& csv_text, const std::vector<plot_panel>& panels, const std::string& title,
                 const std::string& png) {
  const std::size_t n = panels.size();
  std::string gp = "set terminal pngcairo size 1000," + std::to_string(n == 1 ? 600 : 330 * n) +
                   " noenhanced\nset datafile separator ','\nset key outside right\nset grid\nset xlabel 't (s)'\n";
  if (n > 1) gp += "set multiplot layout " + std::to_string(n) + ",1 title '" + title + "'\n";
  for (const plot_panel& panel : panels) {
    if (n == 1) gp += "set title '" + title + "'\n";
    gp += "set ylabel '" + panel.ylabel + "'\nplot ";
    for (std::size_t k = 0; k < panel.columns.size(); ++k)
      gp += (k ? ", " : "") + std::string("'@DATA@' every ::1 using 1:($") + std::to_string(panel.columns[k] + 1) +
            "*" + number_text(panel.scale) + ") with lines lw 2 title '" + panel.titles[k] + "'";
    gp += "\n";
  }
  if (n > 1) gp += "unset multiplot\n";
  run_gnuplot(csv_text, gp, png);
}

std::vector<double> motor_torques(const mechanism_description& m, const std::vector<double>& lambda) {
  std::vector<double> tau;
  std::size_t offset = 0;
  for (const auto& leg : m.legs) {
    const auto n = static_cast<Eigen::Index>(leg.active_count());
    // tau = A^-T lambda: solve A^T tau = lambda (A is small; Eigen does it).
    Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
    if (leg.motors.size() == static_cast<std::size_t>(n * n))
      for (Eigen::Index r = 0; r < n; ++r)
        for (Eigen::Index c = 0; c < n; ++c) A(r, c) = leg.motors[static_cast<std::size_t>(r * n + c)];
    const Eigen::VectorXd l = Eigen::Map<const Eigen::VectorXd>(lambda.data() + offset, n);
    const Eigen::VectorXd t = A.transpose().fullPivLu().solve(l);
    tau.insert(tau.end(), t.data(), t.data() + n);
    offset += static_cast<std::size_t>(n);
  }
  return tau;
}

const char* status_text(int status) {
  switch (status) {
    case gen::status_unreachable: return "a vertex is out of reach";
    case gen::status_leg_singular: return "a leg is singular";
    case gen::status_parallel_singular: return "parallel singularity";
    case gen::status_out_of_range: return "a joint is out of its range";
    case gen::status_inertia_singular: return "the generalised inertia matrix is not positive definite";
    case gen::status_non_finite: return "an input is not finite (NaN or infinite)";
  }
  return "unknown failure";
}

interpreted_function::interpreted_function(gen::model_function f) : f_(std::move(f)) {
  for (const auto& a : f_.ir.inputs) in_.emplace_back(a.size, 0.0);
}

void interpreted_function::set(const std::string& name, const double* values) {
  for (std::size_t k = 0; k < f_.ir.inputs.size(); ++k)
    if (f_.ir.inputs[k].name == name) in_[k].assign(values, values + f_.ir.inputs[k].size);
}

const std::vector<std::vector<double>>& interpreted_function::run(const std::string& where) {
  const int status = f_.ir.evaluate(in_, out_);
  if (status == gen::status_non_finite)
    for (std::size_t k = 0; k < in_.size(); ++k)
      for (std::size_t i = 0; i < in_[k].size(); ++i)
        if (!std::isfinite(in_[k][i]))
          throw input_error(where + ": " + f_.name + ": input " + f_.ir.inputs[k].name + "[" + std::to_string(i) +
                            "] is not finite (" + number_text(in_[k][i]) + ")");
  if (status != 0)
    throw kinematics_error(status == gen::status_unreachable ? kinematic_failure::unreachable
                                                             : kinematic_failure::parallel_singular,
                           -1, where + ": " + f_.name + ": " + status_text(status));
  return out_;
}

const std::vector<double>& interpreted_function::output(const std::string& name) const {
  for (std::size_t k = 0; k < f_.ir.outputs.size(); ++k)
    if (f_.ir.outputs[k].name == name) return out_.at(k);
  throw std::logic_error(f_.name + " has no output " + name);
}

}  // namespace pkmdyn::cli
