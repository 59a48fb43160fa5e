#include "pkmdyn/io/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/io/csv.hpp"
#include "pkmdyn/io/files.hpp"

namespace pkmdyn::io {

plot_panel motor_panel(const mechanism_description& m, const std::vector<std::string>& columns) {
  bool revolute = false, prismatic = false;
  for (const auto& leg : m.legs)
    for (const auto& j : leg.joints)
      if (j.active) (j.type == joint_type::revolute ? revolute : prismatic) = true;
  plot_panel tau{{}, {}, revolute && prismatic ? "motor torque (N m) / force (N)"
                         : prismatic          ? "motor force (N)"
                                              : "motor torque (N m)"};
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k].rfind("tau", 0) == 0) {
      tau.columns.push_back(static_cast<int>(k));
      tau.titles.push_back(columns[k]);
    }
  return tau;
}

namespace fs = std::filesystem;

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

void plot_estimates(const std::vector<estimate_bar>& bars, const std::string& title, const std::string& png) {
  std::string data, left_out;
  int n = 0;
  for (const auto& p : bars) {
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

}  // namespace pkmdyn::io
