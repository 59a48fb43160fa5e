#include "pkmdyn/generator/backends/cpp.hpp"

#include <limits>

#include "options.hpp"
#include "pkmdyn/generator/backends/text.hpp"
#include "templates.hpp"

namespace pkmdyn::gen {

namespace {

class cpp_dialect final : public dialect {
 public:
  std::string scalar() const override { return "T"; }
  std::string literal(double v) const override { return "T(" + print_constant(v) + ")"; }
  std::string call(const std::string& fn) const override { return fn; }
  // A fixed limit is one literal; a relative one names both precisions' and
  // lets common.hpp's guard_threshold pick T's.
  std::string threshold(const ir_guard& g) const override {
    const double d = g.threshold_in(std::numeric_limits<double>::epsilon());
    if (!(g.home > 0.0)) return literal(d);
    return "guard_threshold<T>(" + print_constant(d) + ", " +
           print_float_constant(g.threshold_in(std::numeric_limits<float>::epsilon())) + ")";
  }
};

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& x : items) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string arguments(const ir_function& f) {
  std::vector<std::string> names;
  for (const auto& in : f.inputs) names.push_back(in.name);
  for (const auto& o : f.outputs) names.push_back(o.name);
  return join(names);
}

std::vector<std::pair<std::string, std::string>> signature_values(const ir_function& f) {
  std::vector<std::string> name_in, size_in, name_out, size_out;
  for (const auto& in : f.inputs) {
    name_in.push_back("\"" + in.name + "\"");
    size_in.push_back(std::to_string(in.size));
  }
  for (const auto& o : f.outputs) {
    name_out.push_back("\"" + o.name + "\"");
    size_out.push_back(std::to_string(o.size));
  }
  return {{"n_in", std::to_string(f.inputs.size())}, {"name_in", join(name_in)}, {"size_in", join(size_in)},
          {"n_out", std::to_string(f.outputs.size())}, {"name_out", join(name_out)}, {"size_out", join(size_out)}};
}

class cpp_backend_impl final : public backend {
 public:
  const char* name() const override { return "cpp"; }

  void emit(const std::vector<model_function>& functions, const emit_options& o, file_map& files) const override {
    const std::string mode = mode_name(o.mode);
    const std::string stem = o.mechanism + "_" + mode;
    const std::string banner = substitute(cpp::templates::banner, {{"mechanism", o.mechanism}});
    const std::vector<std::pair<std::string, std::string>> common = {
        {"banner", banner},           {"mode", mode},           {"mode_doc", mode_doc(o.mode)},
        {"structure", o.structure},   {"mechanism", o.mechanism}};
    auto with = [&](std::vector<std::pair<std::string, std::string>> v) {
      v.insert(v.end(), common.begin(), common.end());
      return v;
    };
    files[mode + "/common.hpp"] = substitute(cpp::templates::common, with({{"guard", upper(stem)}}));
    std::string includes, prototypes;
    includes += "#include \"" + mode + "/common.hpp\"\n";
    for (const auto& mf : functions) {
      const ir_function& f = mf.ir;
      const std::string entry = cpp::c_entry(o.mechanism, f.name);
      auto values = with({{"guard", upper(stem + "_" + f.name)},
                          {"function", f.name},
                          {"definition", print_function(f)},
                          {"parameters_double", print_parameters(f, "double")},
                          {"parameters_float", print_parameters(f, "float")},
                          {"arguments", arguments(f)},
                          {"entry", entry}});
      const auto sig = signature_values(f);
      values.insert(values.begin(), sig.begin(), sig.end());
      files[mode + "/" + f.name + ".hpp"] = substitute(cpp::templates::function_header, values);
      // extern_c's own marks first, then the source's.
      const std::string ext = o.extern_c ? substitute(cpp::templates::extern_c, values) : "";
      values.insert(values.begin(), {{"extern_c", ext},
                                     {"c_note", o.extern_c ? ", and its C entry points" : ""},
                                     {"capi_include", o.extern_c ? "#include \"../" + cpp::capi_name(stem) + "\"\n" : ""}});
      files[mode + "/" + f.name + ".cpp"] = substitute(cpp::templates::function_source, values);
      includes += "#include \"" + mode + "/" + f.name + ".hpp\"\n";
      if (o.extern_c) prototypes += substitute(cpp::templates::capi_prototypes, values);
    }
    files[cpp::umbrella_name(stem)] = substitute(cpp::templates::umbrella, with({{"guard", upper(stem)}, {"includes", includes}}));
    if (o.extern_c)
      files[cpp::capi_name(stem)] = substitute(
          cpp::templates::capi_header,
          with({{"guard", upper(stem)}, {"prototypes", prototypes}, {"prefix", cpp::c_entry(o.mechanism, "")}}));
  }
};

}  // namespace

std::string print_body(const ir_function& f) { return print_body(f, cpp_dialect()); }

std::string print_function(const ir_function& f) {
  std::string s = print_doc(f);
  s += "template <class T>\nint " + f.name + "(" + print_parameters(f, "T") + ") {\n";
  s += "  using std::abs;\n  using std::acos;\n  using std::asin;\n  using std::atan2;\n  using std::cos;\n"
       "  using std::isfinite;\n  using std::sin;\n  using std::sqrt;\n  using std::tan;\n";
  s += print_finite_checks(f);
  s += print_body(f);
  s += "  return 0;\n}\n";
  return s;
}

const backend& cpp_backend() {
  static const cpp_backend_impl b;
  return b;
}

}  // namespace pkmdyn::gen
