// Private helpers shared by the YAML loaders (mechanism, trajectory): strict
// key checking and number fields read through the expression grammar, every
// refusal as input_error "file:line: key path: reason".
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/expression.hpp"

namespace pkmdyn::gen::yaml_fields {

inline std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

inline std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

inline std::string kind_of(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "an empty value";
    case YAML::NodeType::Scalar:
      return "the scalar '" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a sequence of " + std::to_string(n.size());
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

// Bound on all the expressions of one file together (MEPaM's hold about 230
// terms), so that the work of loading stays in proportion.
constexpr std::size_t max_file_nodes = 10000;

class reader {
 public:
  explicit reader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  // yaml-cpp lines are 0-based; messages are 1-based.
  static int line_of(const YAML::Node& n) {
    if (!n.IsDefined()) return 0;
    const YAML::Mark m = n.Mark();
    return m.is_null() ? 0 : m.line + 1;
  }

  [[noreturn]] void fail_at_line(int line, const std::string& key, const std::string& reason) const {
    std::string msg = source_ + ":" + std::to_string(line) + ": ";
    if (!key.empty()) msg += key + ": ";
    throw pkmdyn::input_error(msg + reason);
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& reason) const {
    fail_at_line(line_of(at), key, reason);
  }

  // Parses the text; a syntax error is refused at its line.
  YAML::Node load(const std::string& text) const {
    try {
      return YAML::Load(text);
    } catch (const YAML::Exception& e) {
      fail_at_line(e.mark.is_null() ? 0 : e.mark.line + 1, "", "YAML syntax error: " + e.msg);
    }
  }

  void expect_map(const YAML::Node& n, const std::string& path, const std::string& what) const {
    if (!n.IsMap()) fail(n, path, "expected " + what + " (a mapping of keys), got " + kind_of(n));
  }

  // Refuses non-scalar, duplicate and unknown keys (an empty `allowed` accepts any name).
  void check_keys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> allowed,
                  bool any = false) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const YAML::Node key = kv.first;
      if (!key.IsScalar()) fail(key, path, "keys must be plain names, got " + kind_of(key));
      const std::string& name = key.Scalar();
      if (!seen.insert(name).second) fail(key, child(path, name), "duplicate key");
      if (any) continue;
      bool ok = false;
      std::string list;
      for (const char* a : allowed) {
        ok = ok || name == a;
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      if (!ok) fail(key, child(path, name), "unknown key (allowed here: " + list + ")");
    }
  }

  YAML::Node require(const YAML::Node& map, const std::string& path, const std::string& key) const {
    YAML::Node n = map[key];
    if (!n.IsDefined()) fail(map, child(path, key), "missing field");
    return n;
  }

  GiNaC::ex expression(const YAML::Node& n, const std::string& path, const constant_table& constants) const {
    if (!n.IsScalar()) fail(n, path, "expected a number or an expression, got " + kind_of(n));
    GiNaC::ex e;
    try {
      e = parse_expression(n.Scalar(), constants);
    } catch (const expression_error& err) {
      fail(n, path, err.what());
    }
    // Each field costs about its size to evaluate; YAML aliases (*a) and constants
    // let a small file hold many large fields.
    nodes_ += expression_size(e, max_file_nodes);
    if (nodes_ > max_file_nodes) {
      fail(n, path,
           "the file's expressions are too large in all (more than " + std::to_string(max_file_nodes) +
               " terms, named constants and YAML aliases counted at each use)");
    }
    return e;
  }

  double number(const YAML::Node& n, const std::string& path, const constant_table& constants) const {
    GiNaC::ex e = expression(n, path, constants);
    try {
      return to_double(e);
    } catch (const expression_error& err) {
      fail(n, path, err.what());
    }
  }

  // A sequence of exactly `size` elements (any size when size < 0).
  void expect_sequence(const YAML::Node& n, const std::string& path, long size, const std::string& what) const {
    if (!n.IsSequence() || (size >= 0 && static_cast<long>(n.size()) != size)) {
      fail(n, path, "expected " + what + ", got " + kind_of(n));
    }
  }

  template <std::size_t N>
  std::array<double, N> vector(const YAML::Node& n, const std::string& path, const constant_table& constants,
                               const std::string& what = "") const {
    expect_sequence(n, path, static_cast<long>(N),
                    what.empty() ? "a " + std::to_string(N) + "-vector [" + std::to_string(N) + " numbers]" : what);
    std::array<double, N> v{};
    for (std::size_t i = 0; i < N; ++i) v[i] = number(n[i], index(path, i), constants);
    return v;
  }

  // rows x cols, row-major, written as a sequence of rows.
  std::vector<double> matrix(const YAML::Node& n, const std::string& path, std::size_t rows, std::size_t cols,
                             const constant_table& constants) const {
    const std::string what = "a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix (a sequence of " +
                             std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers)";
    expect_sequence(n, path, static_cast<long>(rows), what);
    std::vector<double> m;
    for (std::size_t i = 0; i < rows; ++i) {
      const YAML::Node row = n[i];
      if (!row.IsSequence() || row.size() != cols)
        fail(row, index(path, i), "expected " + what + ", got a row that is " + kind_of(row));
      for (std::size_t j = 0; j < cols; ++j) m.push_back(number(row[j], index(index(path, i), j), constants));
    }
    return m;
  }

 private:
  std::string source_;
  mutable std::size_t nodes_ = 0;  // of the expressions read so far
};

}  // namespace pkmdyn::gen::yaml_fields
