// PNG plots through gnuplot (tools/setup installs gnuplot-nox).
#pragma once

#include <string>
#include <vector>

#include "pkmdyn/description.hpp"

namespace pkmdyn::io {

// One panel: columns (0-based) of a CSV drawn against its first column, times `scale`.
struct plot_panel {
  std::vector<int> columns;
  std::vector<std::string> titles;
  std::string ylabel;
  double scale = 1.0;
};
// The panel of a table's `tau` columns, labelled with their unit: N m for
// revolute active joints, N for prismatic ones (both where the legs mix them).
plot_panel motor_panel(const mechanism_description& m, const std::vector<std::string>& columns);
// Several panels stacked in one PNG. Throws input_error when gnuplot fails.
void plot_panels(const std::string& csv_text, const std::vector<plot_panel>& panels, const std::string& title,
                 const std::string& png);

// One identified parameter beside its config value.
struct estimate_bar {
  std::string name;
  double estimate = 0.0, std_dev = 0.0, config_value = 0.0;
  bool poorly_excited = false;
};
// Estimates over their config values with 3-sigma error bars (config value
// zero or missing: left out and named in the title); poorly excited ones in a
// second colour.
void plot_estimates(const std::vector<estimate_bar>& bars, const std::string& title, const std::string& png);

}  // namespace pkmdyn::io
