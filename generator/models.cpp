#include "pkmdyn/generator/models.hpp"

#include <cmath>
#include <stdexcept>

#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/direct_dynamics.hpp"
#include "pkmdyn/generator/jm_transpose.hpp"
#include "pkmdyn/generator/khalil_ibrahim.hpp"
#include "pkmdyn/generator/noc.hpp"
#include "pkmdyn/generator/reference_pose.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::gen {

using namespace GiNaC;

namespace {

bool all_closed_form(const sym_mechanism& s) {
  for (const auto& leg : s.legs)
    if (!has_closed_form_igm(leg)) return false;
  return true;
}

std::vector<ex> flatten(const std::vector<joint_values>& v) {
  std::vector<ex> r;
  for (const auto& a : v) r.insert(r.end(), a.begin(), a.end());
  return r;
}

// Inverse of a small numeric matrix (row-major), Gauss–Jordan with pivoting.
std::vector<double> invert(std::vector<double> A, std::size_t n) {
  std::vector<double> I(n * n, 0.0);
  for (std::size_t k = 0; k < n; ++k) I[k * n + k] = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t piv = k;
    for (std::size_t i = k + 1; i < n; ++i)
      if (std::fabs(A[i * n + k]) > std::fabs(A[piv * n + k])) piv = i;
    if (A[piv * n + k] == 0.0) throw std::invalid_argument("motors matrix is singular");
    for (std::size_t j = 0; j < n; ++j) {
      std::swap(A[k * n + j], A[piv * n + j]);
      std::swap(I[k * n + j], I[piv * n + j]);
    }
    const double d = A[k * n + k];
    for (std::size_t j = 0; j < n; ++j) {
      A[k * n + j] /= d;
      I[k * n + j] /= d;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (i == k) continue;
      const double f = A[i * n + k];
      for (std::size_t j = 0; j < n; ++j) {
        A[i * n + j] -= f * A[k * n + j];
        I[i * n + j] -= f * I[k * n + j];
      }
    }
  }
  return I;
}

const char* lambda_doc = "virtual joint forces on the active joints, legs in order, KK order (N m for R, N for P)";

}  // namespace

std::vector<ex> motor_torques(const mechanism_description& m, const std::vector<ex>& lambda) {
  std::vector<ex> tau;
  std::size_t offset = 0;
  for (const auto& leg : m.legs) {
    const std::size_t n = leg.active_count();
    std::vector<double> A = leg.motors;
    if (A.size() != n * n) {
      A.assign(n * n, 0.0);
      for (std::size_t k = 0; k < n; ++k) A[k * n + k] = 1.0;
    }
    const std::vector<double> Ai = invert(A, n);
    // tau = A^-T lambda: tau_r = sum_c Ai[c][r] lambda_c.
    for (std::size_t r = 0; r < n; ++r) {
      ex s = 0;
      for (std::size_t c = 0; c < n; ++c) s += number(Ai[c * n + r]) * lambda.at(offset + c);
      tau.push_back(s);
    }
    offset += n;
  }
  return tau;
}

namespace {

// I_M at the home pose, from its joint values, numerically.
std::array<guard_threshold, 6> home_inertia_thresholds(const mechanism_description& m, const reference_values& ref,
                                              const platform_state& home) {
  program p;
  mechanism_motion x;
  x.platform = declare_platform_inputs(p, platform_inputs::pose, nullptr);
  const sym_mechanism s = make_symbolic(m, emission_mode::fixed, p);
  for (std::size_t i = 0; i < s.legs.size(); ++i) {
    const vec3 rho = vertex_offset(p, x.platform, s.legs[i]);
    x.q.push_back(leg_inverse_geometry(p, s.legs[i], p.name(x.platform.p + rho), static_cast<int>(i)));
  }
  p.output("inertia", noc_inertia(p, s, x, ref), "");
  std::vector<std::vector<double>> out;
  if (lower(p, "reference_inertia", "").evaluate({std::vector<double>(home.R.begin(), home.R.end()),
                                                  std::vector<double>(home.p.begin(), home.p.end())},
                                                 out) != 0)
    throw input_error(m.source + ": I_M cannot be evaluated at the home pose");
  std::array<guard_threshold, 6> t{};
  const std::array<double, 6> d = ldlt_pivots(out[0]);
  for (int k = 0; k < 6; ++k) t[k] = {std::fabs(d[k]) * 1e-12, std::fabs(d[k])};
  return t;
}

}  // namespace

reference_values compute_reference_values(const mechanism_description& m) {
  reference_values ref;
  ref.pivots.length_scale = m.length_scale();
  ref.det_threshold.assign(m.legs.size(), guard_threshold{});
  program p;
  const sym_mechanism s = make_symbolic(m, emission_mode::fixed, p);
  if (!all_closed_form(s)) return ref;
  // Without a home the thresholds come from a pose found numerically.
  ref.pose_automatic = !m.home;
  ref.pose = m.home ? *m.home : automatic_reference_pose(m).pose;
  const std::string where = m.source + (m.home ? ": home: " : ": ");
  const std::string pose_name = m.home ? "the home pose" : "the automatic reference pose";
  const platform_motion x = declare_platform_inputs(p, platform_inputs::pose, nullptr);
  std::vector<ex> dets;
  std::vector<leg_inverse> inv;
  std::vector<vec3> rho;
  std::vector<mat3> J;
  std::vector<axis_jacobian> J_axis;
  for (std::size_t i = 0; i < s.legs.size(); ++i) {
    rho.push_back(vertex_offset(p, x, s.legs[i]));
    const joint_values q = leg_inverse_geometry(p, s.legs[i], p.name(x.p + rho.back()), static_cast<int>(i));
    const leg_frames f = leg_geometry(p, s.legs[i], q);
    J.push_back(leg_jacobian(p, s.legs[i], f));
    J_axis.push_back(leg_jacobian_in_axis_frame(p, s.legs[i], q));
    inv.push_back(invert_leg_jacobian(p, J.back(), std::nullopt, static_cast<int>(i)));
    dets.push_back(inv.back().det);
  }
  p.output("det", dets, "");
  p.output("jm_inverse", inverse_manipulator_jacobian(p, s, inv, rho), "");
  const auto structured = structured_jm_transpose::build(p, s, J_axis, rho, 0.0);
  p.output("wrench_det", {structured ? structured->det() : ex(0)}, "");
  const ir_function f = lower(p, "reference", "");
  const auto& h = *ref.pose;
  pose_coordinates c;
  for (int k = 0; k < 6; ++k) c.x[k] = h[k];
  const platform_state st = platform_state_from_coordinates(c);
  std::vector<std::vector<double>> out;
  const int status = f.evaluate({std::vector<double>(st.R.begin(), st.R.end()), {h[0], h[1], h[2]}}, out);
  if (status != 0) throw input_error(where + pose_name + " is not assembled (status " + std::to_string(status) + ")");
  for (std::size_t i = 0; i < m.legs.size(); ++i)
    ref.det_threshold[i] = {std::fabs(out[0][i]) * m.limits.leg_condition, std::fabs(out[0][i]),
                            reference_values::leg_det_amplification};
  ref.pivots = choose_pivots(out[1], m.limits.parallel_condition, m.length_scale());
  ref.wrench_det_threshold = {std::fabs(out[2][0]) / m.limits.parallel_condition, std::fabs(out[2][0])};
  // Thresholds are fractions of their home values: a singular home pose would
  // leave a guard at zero, which no state fails.
  for (std::size_t i = 0; i < m.legs.size(); ++i)
    if (!(ref.det_threshold[i].value > 0.0))
      throw input_error(where + "leg " + m.legs[i].name + " is singular at " + pose_name + " (det J_3i = " +
                        std::to_string(out[0][i]) + ")");
  for (const guard_threshold& t : ref.pivots.threshold)
    if (!(t.value > 0.0)) throw input_error(where + pose_name + " is parallel singular (J_M^-1 is rank deficient)");
  if (structured && !(ref.wrench_det_threshold.value > 0.0))
    throw input_error(where + pose_name + " is parallel singular (the J_M^T solve's determinant is 0)");
  ref.inertia_threshold = home_inertia_thresholds(m, ref, st);
  return ref;
}

std::vector<std::string> function_names(const mechanism_description& m, bool with_base) {
  program p;
  const bool closed = all_closed_form(make_symbolic(m, emission_mode::fixed, p));
  std::vector<std::string> names;
  if (closed) names = {"igm", "kinematics"};
  names.push_back("jm_lu");
  std::vector<std::string> params = {"full"};
  if (with_base) params.push_back("base");
  for (const auto& par : params) {
    names.push_back("idm_ki_" + par);
    names.push_back("idm_noc_" + par);
    names.push_back("idm_noc_" + par + "_dense");
    names.push_back("inertia_noc_" + par);
    names.push_back("regressor_" + par);
    names.push_back("idm_ki_" + par + "_lu");
    names.push_back("inertia_ki_" + par);
    if (closed) {
      names.push_back("pipeline_ki_" + par);
      names.push_back("pipeline_noc_" + par);
      names.push_back("ddm_ki_" + par);
      names.push_back("ddm_noc_" + par);
    }
  }
  return names;
}

namespace {

// Replaces the standard parameters by the base ones in their slots (others
// zero): the full model evaluated there is the base model. In fixed mode the
// numbers of the full set already give the same function.
void use_base_parameters(program& p, sym_mechanism& s, const base_placement& base, emission_mode mode) {
  std::vector<ex> placed(s.standard_parameters().size(), 0);
  if (mode == emission_mode::fixed) {
    // The base values as numbers: the same model as the full one at the
    // config's parameters, with the grouped zeros folded.
    if (base.values.size() != base.slot.size()) return;
    for (std::size_t k = 0; k < base.slot.size(); ++k) placed.at(base.slot[k]) = number(base.values[k]);
    s.set_standard_parameters(placed);
    return;
  }
  std::string doc = "base inertial parameters, in the order of `pkmdyn baseparams`:";
  for (const auto& n : base.names) doc += " " + n;
  auto b = p.input("chi_base", base.slot.size(), doc);
  for (std::size_t k = 0; k < base.slot.size(); ++k) {
    p.set_constant(b[k]);
    placed.at(base.slot[k]) = b[k];
  }
  s.set_standard_parameters(placed);
}

// One argument order for every function of one kind: `geometry` before `chi`
// (as it already is before `chi_base`). The arrays are declared the other way
// round; only their order in the signature moves, the program is unchanged.
void geometry_before_parameters(ir_function& f) {
  auto find = [&](const char* name) {
    for (std::size_t k = 0; k < f.inputs.size(); ++k)
      if (f.inputs[k].name == name) return static_cast<int>(k);
    return -1;
  };
  const int chi = find("chi"), geometry = find("geometry");
  if (chi < 0 || geometry < 0 || geometry < chi) return;
  std::vector<int> moved(f.inputs.size());
  for (std::size_t k = 0; k < moved.size(); ++k) moved[k] = static_cast<int>(k);
  f.inputs.insert(f.inputs.begin() + chi, f.inputs[geometry]);
  f.inputs.erase(f.inputs.begin() + geometry + 1);
  for (int k = chi; k < geometry; ++k) moved[k] = k + 1;
  moved[geometry] = chi;
  for (auto& n : f.nodes)
    if (n.op == op_kind::input) n.array = moved[n.array];
}

}  // namespace

base_placement placement_of(const base_parameter_set& set) {
  base_placement b;
  for (const auto& p : set.parameters) {
    b.slot.push_back(p.standard_index);
    b.names.push_back(p.name);
  }
  b.values = set.base_values(set.standard_values);
  return b;
}

model_function build_function(const mechanism_description& m, const std::string& name, emission_mode mode,
                              const reference_values& ref, const base_placement* base) {
  return build_function(m, function_spec::from_name(name, mode), ref, base);
}

model_function build_function(const mechanism_description& m, const function_spec& spec, const reference_values& ref,
                              const base_placement* base) {
  using fs = function_scope;
  model_function f;
  const std::string name = spec.name();
  const emission_mode mode = spec.mode;
  f.name = name;
  f.mode = mode;
  f.method = method_name(spec.method);
  f.params = params_name(spec.params);
  const bool is_base = spec.params == parameter_set::base;
  if (is_base && !base) throw std::logic_error(name + ": needs the base-parameter placement");
  program p;
  std::string doc;
  const bool pipeline = spec.scope == fs::pipeline;
  const bool ki = spec.method == function_method::ki;
  if (spec.scope == fs::igm) {
    const platform_motion x = declare_platform_inputs(p, platform_inputs::pose, nullptr);
    sym_mechanism s = make_symbolic(m, mode, p, false);
    std::vector<ex> q;
    for (std::size_t i = 0; i < s.legs.size(); ++i) {
      const vec3 rho = vertex_offset(p, x, s.legs[i]);
      const auto qi = leg_inverse_geometry(p, s.legs[i], p.name(x.p + rho), static_cast<int>(i));
      q.insert(q.end(), qi.begin(), qi.end());
    }
    p.output("q", q, "joint positions, leg by leg in KK order (rad for R, m for P)");
    doc = "Inverse geometric model: joint positions of every leg for the platform pose.";
  } else if (spec.scope == fs::kinematics || pipeline) {
    std::array<ex, 6> wrench;
    const platform_motion x = declare_platform_inputs(p, platform_inputs::pose_twist_acceleration, pipeline ? &wrench : nullptr);
    sym_mechanism s = make_symbolic(m, mode, p, pipeline && !is_base);
    if (is_base) use_base_parameters(p, s, *base, mode);
    const solved_kinematics k = solve_kinematics(p, s, x, wrench, ref);
    p.output("q", flatten(k.motion.q), "joint positions, leg by leg in KK order (rad for R, m for P)");
    if (!pipeline) {
      p.output("qd", flatten(k.motion.qd), "joint rates, same order (rad/s, m/s)");
      p.output("qdd", flatten(k.motion.qdd), "joint accelerations, same order (rad/s^2, m/s^2)");
      doc = "Kinematics: joint positions, rates and accelerations imposed by the platform motion.";
    } else {
      const std::vector<ex> lambda = ki ? ki_lambda(p, s, k.motion, ref) : noc_lambda(p, s, k.motion, ref);
      p.output("lambda", lambda, lambda_doc);
      p.output("tau", motor_torques(m, lambda), "motor torques tau = A^-T lambda, leg by leg (N m)");
      doc = "Fused pipeline: inverse geometry, kinematics and the " + std::string(ki ? "Khalil-Ibrahim" : "NOC projection") +
            " inverse dynamics from the platform motion.";
    }
  } else if (spec.scope == fs::ddm) {
    const platform_motion x = declare_platform_inputs(p, platform_inputs::pose_twist, nullptr);
    const auto lambda_in = p.input("lambda", 6, lambda_doc);
    std::array<ex, 6> lambda;
    for (int k = 0; k < 6; ++k) {
      lambda[k] = lambda_in[k];
      p.set_constant(lambda_in[k]);
    }
    const std::array<ex, 6> wrench = declare_wrench_input(p);
    sym_mechanism s = make_symbolic(m, mode, p, !is_base);
    if (is_base) use_base_parameters(p, s, *base, mode);
    const solved_kinematics k = solve_kinematics(p, s, x, wrench, ref);
    const direct_dynamics_result r = direct_dynamics(p, s, k, lambda, f.method, ref);
    p.output("qdd", std::vector<ex>(r.qdd_active.begin(), r.qdd_active.end()),
             "active joint accelerations, legs in order, KK order (rad/s^2 for R, m/s^2 for P)");
    p.output("platform_acceleration",
             std::vector<ex>(r.platform_acceleration.begin(), r.platform_acceleration.end()),
             "[vdot; omegadot], acceleration of P's origin and angular acceleration of the platform, in B (m/s^2, "
             "rad/s^2)");
    doc = std::string("Direct dynamic model: qddot_A = I_M^-1 (lambda - C_M qdot_A + lambda_g + J_M^T w_ext) from the "
                      "platform pose and twist, I_M and the velocity terms by ") +
          (ki ? "Khalil-Ibrahim" : "the NOC") + ", I_M solved by a straight-line LDL^T.";
  } else if (spec.scope == fs::jm_lu) {
    const mechanism_motion x = declare_motion_inputs(p, m.legs.size(), false);
    sym_mechanism s = make_symbolic(m, mode, p, false);
    const leg_jacobians jac = jacobians_from_joints(p, s, x, ref);
    p.output("jm_lu", lu_output(lu_factor(p, jac.jm_inverse, ref.pivots, true)),
             "J_M^-1 (36, row-major), the LDL^T factor L of J_M^-1 J_M^-T (36, strictly lower part), then the 6 "
             "inverse pivots 1/d_k");
    doc = "J_M^-1 and the LDL^T factorisation of its Gram matrix from the joint positions and the platform pose: the "
          "solve the idm_ki_*_lu functions take as an input.";
  } else if (spec.scope == fs::regressor) {
    // lambda is linear in the parameters: column k is the model at chi = e_k.
    const mechanism_motion x = declare_motion_inputs(p, m.legs.size(), true, false);
    sym_mechanism s = make_symbolic(m, mode == emission_mode::geometry ? mode : emission_mode::fixed, p, false);
    std::vector<int> slots;
    const std::size_t n_std = s.standard_parameters().size();
    if (is_base) {
      slots = base->slot;
    } else {
      for (std::size_t k = 0; k < n_std; ++k) slots.push_back(static_cast<int>(k));
    }
    std::vector<std::vector<ex>> columns;
    for (int slot : slots) {
      std::vector<ex> chi(n_std, 0);
      chi[slot] = 1;
      s.set_standard_parameters(chi);
      columns.push_back(ki_lambda(p, s, x, ref));
    }
    std::vector<ex> D;
    for (std::size_t r = 0; r < 6; ++r)
      for (const auto& c : columns) D.push_back(c[r]);
    p.output("D", D,
             "regressor, 6 x " + std::to_string(slots.size()) + " row-major: lambda = D chi" +
                 (is_base ? "_base (base parameters in the order of `pkmdyn baseparams`)" : " (standard order)"));
    doc = std::string("Regressor form (Eq. 43) of the inverse dynamics in the ") + (is_base ? "base" : "standard") +
          " inertial parameters.";
  } else {
    const bool inertia = spec.scope == fs::inertia;
    const mechanism_motion x = declare_motion_inputs(p, m.legs.size(), !inertia);
    sym_mechanism s = make_symbolic(m, mode, p, !is_base);
    if (is_base) use_base_parameters(p, s, *base, mode);
    if (inertia) {
      p.output("inertia", ki ? ki_inertia(p, s, x, ref) : noc_inertia(p, s, x, ref),
               "generalised inertia matrix I_M in the active joint rates, 6 x 6 row-major");
      doc = ki ? "Generalised inertia matrix I_M by Khalil-Ibrahim with unit active accelerations, at rest, without gravity."
               : "Generalised inertia matrix I_M = S^T M S (NOC).";
    } else {
      std::vector<ex> lambda;
      if (spec.scope == fs::idm_lu) {
        const lu_factors given = declare_lu_input(p, ref);
        lambda = ki_lambda(p, s, x, ref, &given);
        doc = "Inverse dynamics by Khalil-Ibrahim (Eq. 40) with the factorisation of (J_M^-1)^T given (jm_lu): the "
              "scope without the Jacobian solve.";
      } else if (ki) {
        lambda = ki_lambda(p, s, x, ref);
        doc = "Inverse dynamics by Khalil-Ibrahim (Eq. 40): free legs by recursive Newton-Euler, the platform wrench, J_M^T.";
      } else if (spec.scope == fs::idm_dense) {
        lambda = noc_dense_lambda(p, s, x, ref);
        doc = "Inverse dynamics by the NOC, dense form: I_M qddot_A + C_M qdot_A - lambda_g, the paper's way.";
      } else {
        lambda = noc_lambda(p, s, x, ref);
        doc = "Inverse dynamics by the NOC projection lambda = sum_b S_b^T w_b.";
      }
      p.output("lambda", lambda, lambda_doc);
    }
  }
  f.ir = lower(p, name, doc);
  geometry_before_parameters(f.ir);
  return f;
}

}  // namespace pkmdyn::gen
