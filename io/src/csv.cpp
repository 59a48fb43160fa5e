#include "pkmdyn/io/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/legs/leg_type.hpp"

namespace pkmdyn::io {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

// Parses a whole cell as a number; false when it is not one.
bool parse_number(const std::string& cell, double& value) {
  if (cell.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

std::string at(const std::string& source, int line) { return source + ":" + std::to_string(line) + ": "; }

std::string joined(const std::vector<std::string>& cells) {
  std::string s;
  for (std::size_t k = 0; k < cells.size(); ++k) s += (k ? "," : "") + cells[k];
  return s;
}

// The required columns (all but lambda) and where each sits in `header`.
std::vector<std::size_t> locate(const std::vector<std::string>& header, const std::vector<std::string>& required,
                                const std::string& expected, const std::string& source) {
  std::map<std::string, std::size_t> index;
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k].empty()) continue;
    if (!index.emplace(header[k], k).second)
      throw input_error(at(source, 1) + "column " + header[k] + ": appears twice in the header");
  }
  std::vector<std::size_t> where;
  for (const auto& c : required) {
    const auto it = index.find(c);
    if (it == index.end())
      throw input_error(at(source, 1) + "column " + c + ": missing from the header (the `pkmdyn torques` layout: " +
                        expected + "; lambda columns are optional)");
    where.push_back(it->second);
  }
  return where;
}

// One sample from the required values in column order.
void append_sample(sample_table& s, int line, const std::vector<double>& v, std::size_t n_joint) {
  const std::size_t n_tau = v.size() - 7 - n_joint;
  s.line.push_back(line);
  s.t.push_back(v[0]);
  std::array<double, 6> pose{};
  std::copy(v.begin() + 1, v.begin() + 7, pose.begin());
  s.pose.push_back(pose);
  s.q.emplace_back(v.begin() + 7, v.begin() + 7 + static_cast<long>(n_joint));
  s.tau.emplace_back(v.begin() + 7 + static_cast<long>(n_joint), v.begin() + 7 + static_cast<long>(n_joint + n_tau));
}

std::vector<std::string> required_columns(const mechanism_description& m) {
  std::vector<std::string> required;
  for (const auto& c : torque_columns(m))
    if (c.rfind("lambda", 0) != 0) required.push_back(c);
  return required;
}

}  // namespace

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string message_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

std::vector<std::string> torque_columns(const mechanism_description& m) {
  // The layout of `pkmdyn torques` (interfaces.md section 3); names per leg type.
  std::vector<std::string> c = {"t", "px", "py", "pz", "phi1", "phi2", "phi3"};
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto q = legs::joint_columns(m, i);
    c.insert(c.end(), q.begin(), q.end());
  }
  for (const char* kind : {"lambda", "tau"})
    for (std::size_t i = 0; i < m.legs.size(); ++i) {
      const auto a = legs::active_columns(m, i, kind);
      c.insert(c.end(), a.begin(), a.end());
    }
  return c;
}

std::vector<std::string> motor_names(const mechanism_description& m) {
  std::vector<std::string> names;
  for (const auto& c : torque_columns(m))
    if (c.rfind("tau", 0) == 0) names.push_back(c.substr(c[3] == '_' ? 4 : 3));
  return names;
}

std::vector<std::string> simulation_columns(const mechanism_description& m) {
  const auto all = torque_columns(m);
  std::vector<std::string> columns = {"t", "px", "py", "pz", "phi1", "phi2", "phi3",
                                      "e_px", "e_py", "e_pz", "e_rx", "e_ry", "e_rz"};
  std::size_t joint = 7;
  for (const auto& leg : m.legs)
    for (const auto& j : leg.joints) {
      if (j.active) columns.push_back(all[joint]);
      ++joint;
    }
  for (const auto& n : all)
    if (n.rfind("lambda", 0) == 0 || n.rfind("tau", 0) == 0) columns.push_back(n);
  columns.push_back("dgm_iterations");
  columns.push_back("status");
  return columns;
}

int stop_code(kinematic_failure kind) { return static_cast<int>(kind) + 1; }

std::string csv_text(const table& t) {
  std::string csv = joined(t.columns) + "\n";
  for (const auto& row : t.rows) {
    for (std::size_t k = 0; k < row.size(); ++k) csv += (k ? "," : "") + number_text(row[k]);
    csv += "\n";
  }
  return csv;
}

sample_table parse_samples(const std::string& text, const std::string& source, const mechanism_description& m) {
  std::vector<std::string> lines;
  for (std::size_t start = 0; start <= text.size();) {
    const auto nl = text.find('\n', start);
    std::string l = text.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(l);
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  // Trailing blank lines are no rows.
  while (!lines.empty() && trim(lines.back()).empty()) lines.pop_back();
  const std::string expected = joined(torque_columns(m));
  if (lines.empty())
    throw input_error(at(source, 1) + "empty file: expected a header line (" + expected + ") and samples");
  const std::vector<std::string> header = split_commas(lines[0]);
  if (double dummy; parse_number(header[0], dummy))
    throw input_error(at(source, 1) + "no header line: the first line must name the columns (" + expected + ")");
  const std::vector<std::string> required = required_columns(m);
  const std::vector<std::size_t> where = locate(header, required, expected, source);

  sample_table s;
  s.source = source;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    const int line = static_cast<int>(li + 1);
    if (trim(lines[li]).empty()) throw input_error(at(source, line) + "empty line among the samples");
    const std::vector<std::string> cells = split_commas(lines[li]);
    if (cells.size() != header.size()) {
      const std::string kind = cells.size() < header.size() ? "short row" : "long row";
      // Name the first column a short row lacks.
      std::string col;
      if (cells.size() < header.size())
        col = "column " + (header[cells.size()].empty() ? std::to_string(cells.size() + 1) : header[cells.size()]) +
              ": ";
      throw input_error(at(source, line) + col + kind + ": " + std::to_string(cells.size()) +
                        " cells, the header has " + std::to_string(header.size()));
    }
    std::vector<double> v(required.size());
    for (std::size_t k = 0; k < required.size(); ++k) {
      const std::string& cell = cells[where[k]];
      if (cell.empty()) throw input_error(at(source, line) + "column " + required[k] + ": empty cell");
      if (!parse_number(cell, v[k]))
        throw input_error(at(source, line) + "column " + required[k] + ": '" + cell + "' is not a number");
      if (!std::isfinite(v[k]))
        throw input_error(at(source, line) + "column " + required[k] + ": '" + cell +
                          "' is not finite (NaN or infinity)");
    }
    append_sample(s, line, v, 3 * m.legs.size());
  }
  if (s.size() == 0) throw input_error(at(source, 2) + "no samples after the header");
  return s;
}

sample_table read_samples(const std::string& path, const mechanism_description& m) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path + ": cannot open the data file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_samples(ss.str(), path, m);
}

sample_table samples_from_table(const table& t, const std::string& source, const mechanism_description& m) {
  const std::vector<std::string> required = required_columns(m);
  const std::vector<std::size_t> where = locate(t.columns, required, joined(torque_columns(m)), source);
  sample_table s;
  s.source = source;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const int line = static_cast<int>(r + 2);
    if (t.rows[r].size() != t.columns.size())
      throw input_error(at(source, line) + "row " + std::to_string(r) + ": " + std::to_string(t.rows[r].size()) +
                        " values, expected " + std::to_string(t.columns.size()));
    std::vector<double> v(required.size());
    for (std::size_t k = 0; k < required.size(); ++k) {
      v[k] = t.rows[r][where[k]];
      if (!std::isfinite(v[k]))
        throw input_error(at(source, line) + "row " + std::to_string(r) + ": column " + required[k] +
                          ": not finite (NaN or infinity)");
    }
    append_sample(s, line, v, 3 * m.legs.size());
  }
  if (s.size() == 0) throw input_error(source + ": no samples");
  return s;
}

}  // namespace pkmdyn::io
