#include "pkmdyn/generator/backends/c.hpp"

#include <limits>

#include "options.hpp"
#include "pkmdyn/generator/backends/body.hpp"
#include "pkmdyn/generator/backends/text.hpp"
#include "templates.hpp"

namespace pkmdyn::gen {

namespace {

class c_dialect final : public dialect {
 public:
  explicit c_dialect(bool single) : single_(single) {}
  std::string scalar() const override { return single_ ? "float" : "double"; }
  // A float literal is the float the C++ backend's T(v) makes.
  std::string literal(double v) const override { return single_ ? print_float_constant(v) : print_constant(v); }
  std::string threshold(const ir_guard& g) const override {
    return literal(g.threshold_in(single_ ? std::numeric_limits<float>::epsilon() : std::numeric_limits<double>::epsilon()));
  }
  std::string call(const std::string& fn) const override {
    const std::string name = fn == "abs" ? "fabs" : fn;
    return single_ ? name + "f" : name;
  }

 private:
  bool single_;
};

class c_backend_impl final : public backend {
 public:
  const char* name() const override { return "c"; }

  void emit(const std::vector<model_function>& functions, const emit_options& o, file_map& files) const override {
    const std::string mode = mode_name(o.mode);
    const std::string stem = o.mechanism + "_" + mode;
    const std::string banner = substitute(c::templates::banner, {{"mechanism", o.mechanism}});
    std::string prototypes;
    for (const auto& mf : functions) {
      const ir_function& f = mf.ir;
      const std::string name = c::function_stem(stem, f.name);
      std::string definitions;
      prototypes += print_doc(f);
      for (const auto& p : c::precisions) {
        const c_dialect d(std::string(p.scalar) == "float");
        const std::string signature = "int " + name + p.suffix + "(" + print_parameters(f, p.scalar) + ")";
        prototypes += signature + ";\n";
        definitions += signature + " {\n" + print_finite_checks(f) + print_body(f, d) + "  return 0;\n}\n\n";
      }
      prototypes += "\n";
      files[c::folder + name + ".c"] = substitute(
          c::templates::source,
          {{"banner", banner}, {"function", f.name}, {"name", name}, {"stem", stem}, {"definitions", definitions}});
    }
    files[c::folder + stem + ".h"] = substitute(c::templates::header, {{"banner", banner},
                                                                       {"mode", mode},
                                                                       {"mode_doc", mode_doc(o.mode)},
                                                                       {"structure", o.structure},
                                                                       {"guard", upper(stem)},
                                                                       {"stem", stem},
                                                                       {"prototypes", prototypes}});
  }
};

}  // namespace

const backend& c_backend() {
  static const c_backend_impl b;
  return b;
}

}  // namespace pkmdyn::gen
