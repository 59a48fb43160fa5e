// api::compiled_function: the metadata check and the calls through pointers.
#include "pkmdyn/api/compiled_function.hpp"

#include <algorithm>

namespace pkmdyn::api {

namespace {

// The first array of one direction (inputs or outputs) that differs.
void check_arrays(const std::string& function, const char* direction, const std::vector<argument>& want,
                  const std::vector<std::string>& names, const std::vector<long>& sizes) {
  const std::size_t n = std::max(want.size(), names.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::string at = std::string(direction) + " " + std::to_string(k);
    if (k >= want.size())
      throw signature_mismatch(function, names[k],
                               std::string(direction) + " " + names[k] + ": the compiled code takes it (" + at +
                                   "), the model has " + std::to_string(want.size()) + " " + direction + "s");
    if (k >= names.size())
      throw signature_mismatch(function, want[k].name,
                               std::string(direction) + " " + want[k].name + ": the model takes it (" + at +
                                   "), the compiled code has " + std::to_string(names.size()) + " " + direction +
                                   "s");
    if (names[k] != want[k].name)
      throw signature_mismatch(function, want[k].name,
                               std::string(direction) + " " + want[k].name + ": " + at + " is " + want[k].name +
                                   " in the model, " + names[k] + " in the compiled code");
    if (sizes[k] < 0 || static_cast<std::size_t>(sizes[k]) != want[k].size)
      throw signature_mismatch(function, want[k].name,
                               std::string(direction) + " " + want[k].name + ": " + std::to_string(want[k].size) +
                                   " values in the model, " + std::to_string(sizes[k]) + " in the compiled code");
  }
}

}  // namespace

signature_mismatch::signature_mismatch(const std::string& function_, const std::string& argument_,
                                       const std::string& reason)
    : input_error(function_ + ": compiled code: " + reason), function(function_), argument(argument_) {}

compiled_function::compiled_function(const model& f, const compiled_signature& signature, compiled_entry entry)
    : evaluator(f.spec(), f.name(), f.inputs(), f.outputs()), entry_(std::move(entry)) {
  const std::string& e = signature.entry;
  const std::string suffix = "_" + name();
  if (!e.empty() && e != name() &&
      (e.size() < suffix.size() || e.compare(e.size() - suffix.size(), suffix.size(), suffix) != 0))
    throw signature_mismatch(name(), "", "the entry point " + e + " is not " + name() + "'s");
  check_arrays(name(), "input", inputs(), signature.name_in, signature.size_in);
  check_arrays(name(), "output", outputs(), signature.name_out, signature.size_out);
  if (!entry_) throw signature_mismatch(name(), "", "no entry point given");
}

int compiled_function::run(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const {
  std::vector<const double*> a(in.size());
  for (std::size_t k = 0; k < in.size(); ++k) a[k] = in[k].data();
  out.resize(outputs().size());
  std::vector<double*> r(out.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].assign(outputs()[k].size, 0.0);
    r[k] = out[k].data();
  }
  return entry_(a.data(), r.data());
}

void compiled_function::run_rows(std::size_t n, const std::vector<const double*>& in, const std::vector<double*>& out,
                                 int* status) const {
  std::vector<const double*> a(in.size());
  std::vector<double*> r(out.size());
  for (std::size_t row = 0; row < n; ++row) {
    for (std::size_t k = 0; k < in.size(); ++k) a[k] = in[k] + row * inputs()[k].size;
    for (std::size_t k = 0; k < out.size(); ++k) r[k] = out[k] + row * outputs()[k].size;
    status[row] = entry_(a.data(), r.data());
  }
}

compiled_signature signature_of(const c_metadata& meta) {
  compiled_signature s;
  for (int i = 0; i < meta.n_in(); ++i) {
    const char* name = meta.name_in(i);
    s.name_in.emplace_back(name ? name : "");
    s.size_in.push_back(meta.size_in(i));
  }
  for (int i = 0; i < meta.n_out(); ++i) {
    const char* name = meta.name_out(i);
    s.name_out.emplace_back(name ? name : "");
    s.size_out.push_back(meta.size_out(i));
  }
  if (meta.entry) s.entry = meta.entry;
  return s;
}

namespace detail {

void check_arity(const std::string& function, std::size_t inputs, std::size_t outputs,
                 const compiled_signature& signature) {
  if (inputs != signature.name_in.size() || outputs != signature.name_out.size())
    throw signature_mismatch(function, "",
                             "the entry point takes " + std::to_string(inputs) + " input and " +
                                 std::to_string(outputs) + " output arrays, its metadata declare " +
                                 std::to_string(signature.name_in.size()) + " and " +
                                 std::to_string(signature.name_out.size()));
}

}  // namespace detail

}  // namespace pkmdyn::api
