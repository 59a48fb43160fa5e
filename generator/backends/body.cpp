#include "pkmdyn/generator/backends/body.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "pkmdyn/generator/slp.hpp"

namespace pkmdyn::gen {

namespace {

class body_printer {
 public:
  body_printer(const ir_function& f, const dialect& d) : f_(f), d_(d), names_(f.nodes.size()) {}

  std::string run() {
    std::vector<std::vector<const ir_guard*>> guards_at(f_.nodes.size());
    for (const auto& g : f_.guards) guards_at[g.checked_at()].push_back(&g);
    const std::string scalar = d_.scalar();
    int next = 0;
    for (std::size_t k = 0; k < f_.nodes.size(); ++k) {
      const ir_node& n = f_.nodes[k];
      if (n.op == op_kind::input) {
        names_[k] = f_.inputs[n.array].name + "[" + std::to_string(n.slot) + "]";
      } else if (n.op == op_kind::constant) {
        names_[k] = d_.literal(n.value);
      } else {
        names_[k] = "t" + std::to_string(next++);
        out_ += "  const " + scalar + " " + names_[k] + " = " + expression(n) + ";\n";
      }
      for (const ir_guard* g : guards_at[k]) {
        const std::string v = g->absolute ? d_.call("abs") + "(" + names_[g->node] + ")" : names_[g->node];
        std::string t = d_.threshold(*g);
        if (g->scale.node >= 0) t += " * " + std::string(g->scale.negated ? "-" : "") + names_[g->scale.node];
        out_ += "  if (!(" + v + (g->at_least ? " >= " : " <= ") + t + ")) return " +
                std::to_string(g->status) + ";  // " + g->reason + "\n";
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
      case op_kind::atan2: return d_.call("atan2") + "(" + a + ", " + b + ")";
      case op_kind::input:
      case op_kind::constant: break;
      default: return d_.call(op_name(n.op)) + "(" + a + ")";
    }
    throw std::logic_error("print: unexpected node");
  }

  const ir_function& f_;
  const dialect& d_;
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

std::string print_float_constant(double v) {
  const float x = static_cast<float>(v);
  if (!std::isfinite(x)) throw std::logic_error("print: constant " + print_constant(v) + " overflows float");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + "f";
}

std::string print_finite_checks(const ir_function& f) {
  std::string s;
  for (const auto& in : f.inputs)
    s += "  for (int k = 0; k < " + std::to_string(in.size) + "; ++k)\n    if (!isfinite(" + in.name +
         "[k])) return " + std::to_string(status_non_finite) + ";  // non-finite input " + in.name + "\n";
  return s;
}

std::string print_body(const ir_function& f, const dialect& d) { return body_printer(f, d).run(); }

std::string print_parameters(const ir_function& f, const std::string& scalar) {
  std::string s;
  for (const auto& in : f.inputs) s += (s.empty() ? "" : ", ") + std::string("const ") + scalar + "* " + in.name;
  for (const auto& o : f.outputs) s += (s.empty() ? "" : ", ") + scalar + "* " + o.name;
  return s;
}

std::string print_doc(const ir_function& f) {
  std::string s = "// " + f.name + ": " + f.doc + "\n";
  s += "// Inputs:\n";
  for (const auto& in : f.inputs) s += "//   " + in.name + "[" + std::to_string(in.size) + "]: " + in.doc + "\n";
  s += "// Outputs:\n";
  for (const auto& o : f.outputs) s += "//   " + o.name + "[" + std::to_string(o.size) + "]: " + o.doc + "\n";
  s += "// Operations: " + counts_comment(f.counts()) + ".\n";
  s += "// Checks first: " + std::to_string(f.input_elements()) + " isfinite on the input elements (not counted).\n";
  return s;
}

}  // namespace pkmdyn::gen
