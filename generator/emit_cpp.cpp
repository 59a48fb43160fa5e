#include "pkmdyn/generator/emit_cpp.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "../templates/cpp_templates.hpp"

namespace pkmdyn::gen {

namespace {

std::string substitute(std::string text, const std::vector<std::pair<std::string, std::string>>& values) {
  for (const auto& [key, value] : values) {
    const std::string mark = "{{" + key + "}}";
    for (std::size_t pos = text.find(mark); pos != std::string::npos; pos = text.find(mark, pos + value.size()))
      text.replace(pos, mark.size(), value);
  }
  return text;
}

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

const char* mode_doc(emission_mode m) {
  switch (m) {
    case emission_mode::fixed: return "Geometry and inertial parameters folded in as constants.";
    case emission_mode::inertia: return "Geometry folded in; inertial parameters are the input chi (or chi_base).";
    case emission_mode::geometry:
      return "Lengths, vertex coordinates and inertial parameters are inputs; joint types and angles are fixed.";
  }
  return "";
}

class body_printer {
 public:
  explicit body_printer(const ir_function& f) : f_(f), names_(f.nodes.size()) {}

  std::string run() {
    std::vector<std::vector<const ir_guard*>> guards_at(f_.nodes.size());
    for (const auto& g : f_.guards) guards_at[g.node].push_back(&g);
    int next = 0;
    for (std::size_t k = 0; k < f_.nodes.size(); ++k) {
      const ir_node& n = f_.nodes[k];
      if (n.op == op_kind::input) {
        names_[k] = f_.inputs[n.array].name + "[" + std::to_string(n.slot) + "]";
      } else if (n.op == op_kind::constant) {
        names_[k] = "T(" + print_constant(n.value) + ")";
      } else {
        names_[k] = "t" + std::to_string(next++);
        out_ += "  const T " + names_[k] + " = " + expression(n) + ";\n";
      }
      for (const ir_guard* g : guards_at[k]) {
        const std::string v = g->absolute ? "abs(" + names_[k] + ")" : names_[k];
        out_ += "  if (!(" + v + (g->at_least ? " >= " : " <= ") + "T(" + print_constant(g->threshold) +
                "))) return " + std::to_string(g->status) + ";  // " + g->reason + "\n";
      }
    }
    for (const auto& o : f_.outputs)
      for (std::size_t k = 0; k < o.values.size(); ++k) {
        const ir_ref& r = o.values[k];
        out_ += "  " + o.name + "[" + std::to_string(k) + "] = " + (r.negated ? "-" : "") + names_[r.node] + ";\n";
      }
    return out_;
  }

 private:
  std::string expression(const ir_node& n) const {
    const std::string& a = n.a >= 0 ? names_[n.a] : empty_;
    const std::string& b = n.b >= 0 ? names_[n.b] : empty_;
    switch (n.op) {
      case op_kind::add: return a + " + " + b;
      case op_kind::sub: return a + " - " + b;
      case op_kind::neg: return "-" + a;
      case op_kind::mul: return a + " * " + b;
      case op_kind::div: return a + " / " + b;
      case op_kind::atan2: return "atan2(" + a + ", " + b + ")";
      case op_kind::input:
      case op_kind::constant: break;
      default: return std::string(op_name(n.op)) + "(" + a + ")";
    }
    throw std::logic_error("print: unexpected node");
  }

  const ir_function& f_;
  std::vector<std::string> names_;
  std::string out_;
  const std::string empty_;
};

std::string counts_comment(const op_counts& c) {
  std::string s = "mul " + std::to_string(c.mul) + ", div " + std::to_string(c.div) + ", add " + std::to_string(c.add);
  for (const auto& [fn, n] : c.calls) s += ", " + fn + " " + std::to_string(n);
  return s;
}

}  // namespace

std::string print_constant(double v) {
  if (!std::isfinite(v)) throw std::logic_error("print: non-finite constant");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string print_body(const ir_function& f) { return body_printer(f).run(); }

std::string print_signature(const ir_function& f, const std::string& scalar, const std::string& name) {
  std::string s = "int " + name + "(";
  bool first = true;
  for (const auto& in : f.inputs) {
    s += (first ? "" : ", ") + std::string("const ") + scalar + "* " + in.name;
    first = false;
  }
  for (const auto& o : f.outputs) {
    s += (first ? "" : ", ") + scalar + "* " + o.name;
    first = false;
  }
  return s + ")";
}

std::string print_function(const ir_function& f) {
  std::string s = "// " + f.name + ": " + f.doc + "\n";
  s += "// Inputs:\n";
  for (const auto& in : f.inputs) s += "//   " + in.name + "[" + std::to_string(in.size) + "]: " + in.doc + "\n";
  s += "// Outputs:\n";
  for (const auto& o : f.outputs) s += "//   " + o.name + "[" + std::to_string(o.size) + "]: " + o.doc + "\n";
  s += "// Operations: " + counts_comment(f.counts()) + ".\n";
  s += "template <class T>\n" + print_signature(f, "T", f.name) + " {\n";
  s += "  using std::abs;\n  using std::acos;\n  using std::asin;\n  using std::atan2;\n  using std::cos;\n"
       "  using std::sin;\n  using std::sqrt;\n  using std::tan;\n";
  s += print_body(f);
  s += "  return 0;\n}\n";
  return s;
}

emitted_files emit_files(const std::vector<model_function>& functions, const emit_options& o) {
  emitted_files files;
  const std::string stem = o.mechanism + "_" + mode_name(o.mode);
  files.header_name = stem + ".hpp";
  files.source_name = stem + ".cpp";
  const std::string banner = substitute(templates::banner, {{"mechanism", o.mechanism}});
  std::string bodies, inst, c_api;
  for (const auto& f : functions) {
    bodies += print_function(f.ir) + "\n";
    for (const char* scalar : {"double", "float"})
      inst += "template " + print_signature(f.ir, scalar, f.name + "<" + scalar + ">") + ";\n";
    if (o.extern_c) {
      std::string call = "pkmdyn::" + o.mechanism + "::" + mode_name(o.mode) + "::" + f.name + "<double>(";
      bool first = true;
      for (const auto& in : f.ir.inputs) {
        call += (first ? "" : ", ") + in.name;
        first = false;
      }
      for (const auto& out : f.ir.outputs) {
        call += (first ? "" : ", ") + out.name;
        first = false;
      }
      c_api += print_signature(f.ir, "double", "pkmdyn_" + o.mechanism + "_" + f.name) + " {\n  return " + call +
               ");\n}\n";
    }
  }
  files.header = substitute(templates::header, {{"banner", banner},
                                                {"mode", mode_name(o.mode)},
                                                {"mode_doc", mode_doc(o.mode)},
                                                {"structure", o.structure},
                                                {"guard", upper(stem)},
                                                {"mechanism", o.mechanism},
                                                {"functions", bodies}});
  std::string ext;
  if (o.extern_c) ext = "\nextern \"C\" {\n\n" + c_api + "\n}  // extern \"C\"\n";
  files.source = substitute(templates::source, {{"banner", banner},
                                                {"c_note", o.extern_c ? ", and C entry points (double)" : ""},
                                                {"header_name", files.header_name},
                                                {"mechanism", o.mechanism},
                                                {"mode", mode_name(o.mode)},
                                                {"instantiations", inst},
                                                {"extern_c", ext}});
  return files;
}

}  // namespace pkmdyn::gen
