// `import pkmdyn`: the library (api/pkmdyn/api.hpp) with NumPy arrays in and
// out. Errors are Python exceptions carrying the CLI's messages.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>

#include "pkmdyn/api.hpp"
#include "pkmdyn/generator/generate.hpp"
#include "pkmdyn/io/files.hpp"

#ifdef PKMDYN_HAVE_COMPILED_MEPAM
#include "mepam_fixed_capi.h"
#include "pkmdyn/api/compiled_function.hpp"
#endif

namespace py = pybind11;
using namespace pkmdyn;

namespace {

using array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A table as the CLI writes it: columns (the CSV header) and values (rows x columns).
struct result_table {
  std::vector<std::string> columns;
  array values;
  std::optional<std::string> stop;  // simulate: why it stopped early, when it did
};

array to_array(const io::table& t) {
  array a({t.rows.size(), t.columns.size()});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t c = 0; c < t.columns.size(); ++c) v(r, c) = t.rows[r][c];
  return a;
}

io::table from_array(const array& values, const std::vector<std::string>& columns, const std::string& what) {
  if (values.ndim() != 2 || static_cast<std::size_t>(values.shape(1)) != columns.size())
    throw input_error(what + ": expected an array of shape (samples, " + std::to_string(columns.size()) +
                      ") in the columns " + columns.front() + ".." + columns.back());
  io::table t{columns, {}};
  auto v = values.unchecked<2>();
  for (py::ssize_t r = 0; r < values.shape(0); ++r) {
    std::vector<double> row(columns.size());
    for (std::size_t c = 0; c < columns.size(); ++c) row[c] = v(r, static_cast<py::ssize_t>(c));
    t.rows.push_back(std::move(row));
  }
  return t;
}

// (k,) or (N, k) for an argument of size k: N rows (1 for a single state).
std::size_t rows_of(const array& a, const api::argument& arg, const std::string& function) {
  const auto k = static_cast<py::ssize_t>(arg.size);
  if (a.ndim() == 1 && a.shape(0) == k) return 1;
  if (a.ndim() == 2 && a.shape(1) == k) return static_cast<std::size_t>(a.shape(0));
  throw input_error(function + ": input " + arg.name + ": expected shape (" + std::to_string(k) + ",) or (N, " +
                    std::to_string(k) + ")");
}

// Evaluates a model over arrays by input name; outputs and `status` by name.
py::dict evaluate_arrays(const api::evaluator& f, const py::kwargs& kwargs) {
  std::vector<array> in;
  std::size_t n = 0;
  bool batch = false;
  for (const auto& arg : f.inputs()) {
    if (!kwargs.contains(arg.name.c_str())) throw input_error(f.name() + ": input " + arg.name + " is missing");
    in.push_back(kwargs[arg.name.c_str()].cast<array>());
    const std::size_t r = rows_of(in.back(), arg, f.name());
    batch = batch || in.back().ndim() == 2;
    if (n != 0 && r != n && r != 1 && n != 1)
      throw input_error(f.name() + ": input " + arg.name + ": " + std::to_string(r) + " rows, others have " +
                        std::to_string(n));
    n = std::max(n, r);
  }
  for (const auto& item : kwargs) {
    const std::string k = item.first.cast<std::string>();
    bool known = false;
    for (const auto& arg : f.inputs()) known = known || arg.name == k;
    if (!known) throw input_error(f.name() + " has no input '" + k + "'");
  }
  // A single-row input broadcasts over the rows of the others.
  std::vector<std::vector<double>> broadcast(in.size());
  std::vector<const double*> ptr;
  for (std::size_t k = 0; k < in.size(); ++k) {
    const std::size_t r = in[k].ndim() == 1 ? 1 : static_cast<std::size_t>(in[k].shape(0));
    if (r == n) {
      ptr.push_back(in[k].data());
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) broadcast[k].insert(broadcast[k].end(), in[k].data(), in[k].data() + f.inputs()[k].size);
    ptr.push_back(broadcast[k].data());
  }
  std::vector<array> out;
  std::vector<double*> optr;
  for (const auto& arg : f.outputs()) {
    const auto size = static_cast<py::ssize_t>(arg.size);
    out.push_back(batch ? array({static_cast<py::ssize_t>(n), size}) : array({size}));
    optr.push_back(out.back().mutable_data());
  }
  py::array_t<int> status(batch ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)} : std::vector<py::ssize_t>{});
  {
    py::gil_scoped_release release;
    f.evaluate_rows(n, ptr, optr, status.mutable_data());
  }
  py::dict r;
  for (std::size_t k = 0; k < out.size(); ++k) r[f.outputs()[k].name.c_str()] = out[k];
  r["status"] = status;
  return r;
}

py::list base_parameters(const api::mechanism& m) {
  py::list l;
  for (const auto& p : m.base_parameters()) {
    py::dict d;
    d["name"] = p.name;
    d["expression"] = p.expression;
    d["value"] = p.value;
    d["rule"] = p.rule;
    l.append(d);
  }
  return l;
}

py::dict identification(const ident::identification_result& r) {
  py::list params;
  for (const auto& p : r.parameters) {
    py::dict d;
    d["name"] = p.name;
    d["estimate"] = p.estimate;
    d["std"] = p.std_dev;
    d["relative_std"] = p.relative_std;
    d["config"] = p.config_value;
    d["poorly_excited"] = p.poorly_excited;
    params.append(d);
  }
  py::dict d;
  d["parameters"] = params;
  d["condition_number"] = r.condition_number;
  d["rank"] = r.rank;
  d["relative_residual"] = r.relative_residual;
  d["motor_sigma"] = r.motor_sigma;
  d["singular_values"] = r.singular_values;
  d["weak_directions"] = static_cast<int>(r.weak_directions.size());
  d["notes"] = r.notes;
  return d;
}

trajectory_description paper(const std::string& which) {
  if (which != "A" && which != "B") throw input_error("paper_trajectory: expected 'A' or 'B', got '" + which + "'");
  return paper_trajectory(which[0]);
}

#ifdef PKMDYN_HAVE_COMPILED_MEPAM
// The compiled fixed-mode pipeline_ki_base of MEPaM over N rows.
py::dict compiled_pipeline(const array& R, const array& p, const array& v, const array& omega, const array& vdot,
                           const array& omegadot, const array& wrench) {
  const std::vector<std::pair<const array*, std::size_t>> in = {{&R, 9},    {&p, 3},        {&v, 3},     {&omega, 3},
                                                                {&vdot, 3}, {&omegadot, 3}, {&wrench, 6}};
  static const char* names[] = {"R", "p", "v", "omega", "vdot", "omegadot", "wrench"};
  const py::ssize_t n = R.ndim() == 2 ? R.shape(0) : 0;
  for (std::size_t k = 0; k < in.size(); ++k)
    if (in[k].first->ndim() != 2 || in[k].first->shape(0) != n ||
        in[k].first->shape(1) != static_cast<py::ssize_t>(in[k].second))
      throw input_error(std::string("pipeline_ki_base: input ") + names[k] + ": expected shape (N, " +
                        std::to_string(in[k].second) + ") with the N of R");
  array q({n, py::ssize_t{9}}), lambda({n, py::ssize_t{6}}), tau({n, py::ssize_t{6}});
  py::array_t<int> status(n);
  const double *r = R.data(), *pp = p.data(), *vv = v.data(), *w = omega.data(), *a = vdot.data(),
               *al = omegadot.data(), *f = wrench.data();
  double *qo = q.mutable_data(), *lo = lambda.mutable_data(), *to = tau.mutable_data();
  int* so = status.mutable_data();
  double seconds = 0;
  {
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    for (py::ssize_t i = 0; i < n; ++i)
      so[i] = pkmdyn_mepam_pipeline_ki_base(r + 9 * i, pp + 3 * i, vv + 3 * i, w + 3 * i, a + 3 * i, al + 3 * i,
                                            f + 6 * i, qo + 9 * i, lo + 6 * i, to + 6 * i);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  py::dict d;
  d["cpp_seconds"] = seconds;
  d["q"] = q;
  d["lambda"] = lambda;
  d["tau"] = tau;
  d["status"] = status;
  return d;
}

// MEPaM's compiled fixed-mode function of f's name, checked against f.
api::compiled_function compiled_mepam(const api::model& f) {
#define PKMDYN_MEPAM_ENTRY(fn) \
  if (f.name() == #fn) return PKMDYN_COMPILE_C(f, pkmdyn_mepam_##fn);
  PKMDYN_MEPAM_ENTRY(igm)
  PKMDYN_MEPAM_ENTRY(kinematics)
  PKMDYN_MEPAM_ENTRY(jm_lu)
  PKMDYN_MEPAM_ENTRY(idm_ki_full)
  PKMDYN_MEPAM_ENTRY(idm_noc_full)
  PKMDYN_MEPAM_ENTRY(idm_noc_full_dense)
  PKMDYN_MEPAM_ENTRY(inertia_noc_full)
  PKMDYN_MEPAM_ENTRY(regressor_full)
  PKMDYN_MEPAM_ENTRY(idm_ki_full_lu)
  PKMDYN_MEPAM_ENTRY(inertia_ki_full)
  PKMDYN_MEPAM_ENTRY(pipeline_ki_full)
  PKMDYN_MEPAM_ENTRY(pipeline_noc_full)
  PKMDYN_MEPAM_ENTRY(ddm_ki_full)
  PKMDYN_MEPAM_ENTRY(ddm_noc_full)
  PKMDYN_MEPAM_ENTRY(idm_ki_base)
  PKMDYN_MEPAM_ENTRY(idm_noc_base)
  PKMDYN_MEPAM_ENTRY(idm_noc_base_dense)
  PKMDYN_MEPAM_ENTRY(inertia_noc_base)
  PKMDYN_MEPAM_ENTRY(regressor_base)
  PKMDYN_MEPAM_ENTRY(idm_ki_base_lu)
  PKMDYN_MEPAM_ENTRY(inertia_ki_base)
  PKMDYN_MEPAM_ENTRY(pipeline_ki_base)
  PKMDYN_MEPAM_ENTRY(pipeline_noc_base)
  PKMDYN_MEPAM_ENTRY(ddm_ki_base)
  PKMDYN_MEPAM_ENTRY(ddm_noc_base)
#undef PKMDYN_MEPAM_ENTRY
  throw input_error(f.name() + ": MEPaM's compiled code has no such function");
}
#endif

}  // namespace

PYBIND11_MODULE(pkmdyn, mod) {
  mod.doc() =
      "pkmdyn: inverse and direct dynamics of parallel robots (Khalil-Ibrahim and NOC), derived symbolically.\n"
      "Frames: B the base, P the platform; units m, rad, s, N, N m. Errors raise pkmdyn.InputError (bad input) and\n"
      "pkmdyn.KinematicsError (a state the mechanism cannot take), with the messages of the pkmdyn command line.";
  auto input_exc = py::register_exception<input_error>(mod, "InputError", PyExc_ValueError);
  auto kin_exc = py::register_exception<kinematics_error>(mod, "KinematicsError", PyExc_RuntimeError);
  (void)input_exc;
  (void)kin_exc;

  py::class_<trajectory_description>(mod, "Trajectory",
                                     "x_k(t) = offset_k + amplitude_k sin(n_k pi t / duration + phase_k) for k over "
                                     "(px, py, pz, phi1, phi2, phi3) (m, rad); interfaces.md section 2.")
      .def_readwrite("duration", &trajectory_description::duration, "duration (s)")
      .def_readwrite("samples", &trajectory_description::samples, "number of samples, at least 2")
      .def_readwrite("offset", &trajectory_description::offset)
      .def_readwrite("amplitude", &trajectory_description::amplitude)
      .def_readwrite("n", &trajectory_description::n)
      .def_readwrite("phase", &trajectory_description::phase)
      .def(
          "times", [](const trajectory_description& t) {
            array a({static_cast<py::ssize_t>(t.samples)});
            for (int s = 0; s < t.samples; ++s) a.mutable_at(s) = t.time(s);
            return a;
          },
          "sample times, shape (samples,) (s)");

  py::class_<result_table>(mod, "Table", "rows of numbers under the columns of the CLI's CSV")
      .def_readonly("columns", &result_table::columns, "list of str: the CSV header, in order")
      .def_readonly("values", &result_table::values, "numpy.ndarray (samples, len(columns)), float64")
      .def_readonly("stop", &result_table::stop, "simulate: why it stopped early (None when it ran to the end)")
      .def(
          "to_csv",
          [](const result_table& t, const std::string& path) {
            io::table x{t.columns, from_array(t.values, t.columns, "to_csv").rows};
            io::write_atomically(path, io::csv_text(x));
          },
          py::arg("path"), "writes the CSV the CLI writes (17 significant digits), whole or not at all");

  py::class_<api::evaluator>(mod, "Function",
                             "a generated function, interpreted (Model) or compiled (CompiledFunction); inputs and "
                             "outputs are named arrays (their docs give frames and units)")
      .def_property_readonly("name", &api::evaluator::name)
      .def_property_readonly("inputs",
                             [](const api::evaluator& f) {
                               py::list l;
                               for (const auto& a : f.inputs()) l.append(py::make_tuple(a.name, a.size, a.doc));
                               return l;
                             },
                             "list of (name, size, doc)")
      .def_property_readonly("outputs",
                             [](const api::evaluator& f) {
                               py::list l;
                               for (const auto& a : f.outputs()) l.append(py::make_tuple(a.name, a.size, a.doc));
                               return l;
                             },
                             "list of (name, size, doc)")
      .def("evaluate", &evaluate_arrays,
           "evaluate(**inputs) -> dict: each input by name, shape (k,) for one state or (N, k) for N states (a (k,) "
           "input broadcasts); returns each output, shape (m,) or (N, m), and 'status' (int, or (N,) ints; 0 ok, "
           "negative codes of docs/conventions.md)");

  py::class_<api::model, api::evaluator>(mod, "Model", "a derived function, interpreted")
      .def_property_readonly("counts",
                             [](const api::model& f) {
                               py::dict d;
                               d["mul"] = f.mul();
                               d["div"] = f.div();
                               d["add"] = f.add();
                               d["calls"] = f.calls();
                               return d;
                             },
                             "operation counts of the emitted code: mul, div, add, calls");

  py::class_<api::mechanism>(mod, "Mechanism", "a mechanism loaded from a YAML config (interfaces.md section 1)")
      .def_property_readonly("name", &api::mechanism::name, "the config's name")
      .def_property_readonly("identifier", &api::mechanism::identifier, "the C++ identifier of its generated code")
      .def_property_readonly("source", [](const api::mechanism& m) { return m.description().source; })
      .def_property_readonly("standard_parameters",
                             [](const api::mechanism& m) { return m.description().standard_parameters(); },
                             "the 10 inertial parameters of every body, legs then platform")
      .def(
          "torques",
          [](const api::mechanism& m, const trajectory_description& tr, const std::string& method,
             const std::string& params, double noise, unsigned seed) {
            const io::table t = api::torques(m, tr, {method, params, noise, seed});
            return result_table{t.columns, to_array(t), std::nullopt};
          },
          py::arg("trajectory"), py::arg("method") = "ki", py::arg("params") = "full", py::arg("noise") = 0.0,
          py::arg("seed") = 1u,
          "the computation of `pkmdyn torques`: a Table with the CLI's columns (t, pose, joint values, lambda, "
          "tau) and values (samples, columns)")
      .def("base_parameters", &base_parameters,
           "list of dicts {name, expression, value, rule}: the order and values of `pkmdyn baseparams`")
      .def(
          "derive",
          [](const api::mechanism& m, const std::string& name, const std::string& mode) {
            const gen::emission_mode e = mode == "fixed"      ? gen::emission_mode::fixed
                                         : mode == "geometry" ? gen::emission_mode::geometry
                                         : mode == "inertia"
                                             ? gen::emission_mode::inertia
                                             : throw input_error("mode: expected fixed, inertia or geometry, got '" +
                                                                 mode + "'");
            return api::derive(m, gen::function_spec::from_name(name, e));
          },
          py::arg("name"), py::arg("mode") = "inertia",
          "derive(name, mode='inertia') -> Model: one function of interfaces.md section 4 (e.g. 'idm_ki_base')")
      .def(
          "identify",
          [](const api::mechanism& m, const trajectory_description& tr, const array& values, bool motor_model) {
            const auto columns = io::torque_columns(m.description());
            const io::sample_table data =
                io::samples_from_table(from_array(values, columns, "identify"), "array", m.description());
            api::identify_options o;
            o.stack.motor_model = motor_model;
            return identification(api::identify(m, tr, data, o));
          },
          py::arg("trajectory"), py::arg("values"), py::arg("motor_model") = false,
          "identify(trajectory, values) -> dict: base parameters from measured samples, values of shape (samples, "
          "columns) in the columns of torques() (lambda ignored, tau measured): estimates with std, condition "
          "number, rank")
      .def(
          "simulate",
          [](const api::mechanism& m, const trajectory_description& tr, const std::string& controller,
             const std::string& method, double kp, double kd, double dt, double duration,
             std::array<double, 6> offset) {
            const api::simulation s = api::simulate(m, tr, {controller, method, kp, kd, dt, duration, offset});
            return result_table{s.table.columns, to_array(s.table),
                                s.stop ? std::optional<std::string>(s.stop->what()) : std::nullopt};
          },
          py::arg("trajectory"), py::arg("controller") = "none", py::arg("method") = "noc", py::arg("kp") = 100.0,
          py::arg("kd") = 20.0, py::arg("dt") = 1e-3, py::arg("duration") = 0.0,
          py::arg("offset") = std::array<double, 6>{},
          "the computation of `pkmdyn simulate`: a Table (columns of the CLI's CSV); .stop says why it stopped "
          "early when it did")
      .def(
          "generate",
          [](const api::mechanism& m, const std::string& out) {
            const gen::generation g = api::generate(m);
            if (!out.empty()) gen::write_files(out, g.files);
            return g.files;
          },
          py::arg("out") = "",
          "generate(out='') -> dict file name -> text: what `pkmdyn generate` writes (into out when given)");

  mod.def("load", &api::mechanism::load, py::arg("path"), "load(path) -> Mechanism; errors raise InputError");
  mod.def("load_trajectory", &api::load_trajectory, py::arg("path"), "load_trajectory(path) -> Trajectory");
  mod.def("paper_trajectory", &paper, py::arg("which"), "paper_trajectory('A' | 'B') -> Trajectory");
#ifdef PKMDYN_HAVE_COMPILED_MEPAM
  auto compiled = mod.def_submodule("compiled", "MEPaM's generated fixed-mode code, compiled");
  py::class_<api::compiled_function, api::evaluator>(compiled, "CompiledFunction",
                                                     "a generated function evaluated through its compiled code");
  compiled.def("function", &compiled_mepam, py::arg("model"),
               "function(model) -> CompiledFunction: MEPaM's compiled fixed-mode function of the model's name, its "
               "arrays checked against the model's (InputError naming the function and the array when they differ: "
               "derive it with mode='fixed' from configs/mepam.yaml); evaluate() as the Model's");
  compiled.def("pipeline_ki_base", &compiled_pipeline, py::arg("R"), py::arg("p"), py::arg("v"), py::arg("omega"),
               py::arg("vdot"), py::arg("omegadot"), py::arg("wrench"),
               "pipeline_ki_base(R (N,9) row-major B_R_P, p, v, omega, vdot, omegadot (N,3) in B, wrench (N,6)) -> "
               "dict q (N,9), lambda (N,6), tau (N,6), status (N,), and cpp_seconds: the time of the C++ loop of calls "
               "alone, without the binding");
#endif
}
