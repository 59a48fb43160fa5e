#include "pkmdyn/simulation.hpp"

#include "pkmdyn/legs/leg_type.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/kinematics.hpp"

namespace pkmdyn::runtime {

namespace {

std::string time_text(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", t);
  return buf;
}

resolved_state resolve(const mechanism_description& m, const active_state& x, const forward_geometry_result& seed) {
  resolved_state s;
  s.pose = forward_geometry(m, x.q, seed);
  s.twist = platform_twist(m, s.pose.R, s.pose.q, x.qd);
  return s;
}

struct derivative {
  vector6 qd, qdd;
};

}  // namespace

initial_state state_of(const mechanism_description& m, const platform_state& ps, const std::vector<Eigen::Vector3d>& seed) {
  const mechanism_state st = solve_kinematics(m, ps, seed);
  initial_state r;
  r.s.pose.R = rotation_matrix(ps.R);
  r.s.pose.p = to_vector(ps.p);
  std::vector<Eigen::Vector3d> qd;
  for (const auto& leg : st.legs) {
    r.s.pose.q.emplace_back(leg.q[0], leg.q[1], leg.q[2]);
    qd.emplace_back(leg.qd[0], leg.qd[1], leg.qd[2]);
  }
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto type = legs::type_of(m.legs[i]);
    const Eigen::Vector3d& q = r.s.pose.q[i];
    r.s.pose.elbow.push_back(type ? legs::branch_of(*type, m.legs[i], {q[0], q[1], q[2]}) : 0);
  }
  r.x.q = active_joints(m, r.s.pose.q);
  r.x.qd = active_joints(m, qd);
  r.s.twist << to_vector(ps.v), to_vector(ps.omega);
  return r;
}

std::vector<simulation_sample> simulate(const mechanism_description& m, double t0, const active_state& x0,
                                        const forward_geometry_result& seed, double dt, int steps,
                                        const direct_model& f, const force_law& u) {
  std::vector<simulation_sample> out;
  simulate_into(out, m, t0, x0, seed, dt, steps, f, u);
  return out;
}

void simulate_into(std::vector<simulation_sample>& out, const mechanism_description& m, double t0,
                   const active_state& x0, const forward_geometry_result& seed, double dt, int steps,
                   const direct_model& f, const force_law& u) {
  out.clear();
  out.reserve(static_cast<std::size_t>(steps) + 1);
  forward_geometry_result last = seed;
  double t = t0;
  active_state x = x0;
  // The state's derivative at (t, x), the pose seeded from the last accepted step.
  auto eval = [&](double te, const active_state& xe, simulation_sample* record) {
    try {
      const resolved_state s = resolve(m, xe, last);
      const vector6 lambda = u(te, s);
      const vector6 qdd = f(s, lambda);
      if (!qdd.allFinite())
        throw kinematics_error(kinematic_failure::parallel_singular, -1, "the direct model gave a non-finite acceleration");
      if (record) {
        record->t = te;
        record->x = xe;
        record->s = s;
        record->lambda = lambda;
      }
      return derivative{xe.qd, qdd};
    } catch (const kinematics_error& e) {
      throw kinematics_error(e.kind, e.leg, "t = " + time_text(te) + " s: " + e.what());
    }
  };
  for (int k = 0;; ++k) {
    simulation_sample sample;
    const derivative k1 = eval(t, x, &sample);
    last = sample.s.pose;
    out.push_back(sample);
    if (k == steps) break;
    auto advance = [&](const derivative& d, double h) {
      active_state y;
      y.q = x.q + h * d.qd;
      y.qd = x.qd + h * d.qdd;
      return y;
    };
    const derivative k2 = eval(t + dt / 2, advance(k1, dt / 2), nullptr);
    const derivative k3 = eval(t + dt / 2, advance(k2, dt / 2), nullptr);
    const derivative k4 = eval(t + dt, advance(k3, dt), nullptr);
    x.q += dt / 6 * (k1.qd + 2 * k2.qd + 2 * k3.qd + k4.qd);
    x.qd += dt / 6 * (k1.qdd + 2 * k2.qdd + 2 * k3.qdd + k4.qdd);
    t = t0 + (k + 1) * dt;
  }
}

std::array<double, 6> pose_coordinates_of(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  // R = Rz(phi1) Ry(phi2) Rx(phi3): R(2,0) = -sin phi2.
  const double phi2 = std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2)));
  const double phi1 = std::atan2(R(1, 0), R(0, 0));
  const double phi3 = std::atan2(R(2, 1), R(2, 2));
  return {p[0], p[1], p[2], phi1, phi2, phi3};
}

vector6 pose_error(const trajectory_description& tr, double t, const resolved_state& s) {
  const platform_state d = evaluate(tr, t);
  vector6 e;
  e.head<3>() = s.pose.p - to_vector(d.p);
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(s.pose.R * rotation_matrix(d.R).transpose()));
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

force_law computed_torque(const trajectory_description& tr, inverse_model idm, double kp, double kd) {
  return [tr, idm = std::move(idm), kp, kd](double t, const resolved_state& s) {
    const platform_state d = evaluate(tr, t);
    vector6 td, tdd;
    td << to_vector(d.v), to_vector(d.omega);
    tdd << to_vector(d.vdot), to_vector(d.omegadot);
    const vector6 e = pose_error(tr, t, s);
    return idm(s, tdd + kd * (td - s.twist) - kp * e);
  };
}

force_law feed_forward(const mechanism_description& m, const trajectory_description& tr, inverse_model idm) {
  return [m, tr, idm = std::move(idm)](double t, const resolved_state&) {
    const platform_state d = evaluate(tr, t);
    const initial_state s = state_of(m, d);
    vector6 tdd;
    tdd << to_vector(d.vdot), to_vector(d.omegadot);
    return idm(s.s, tdd);
  };
}

}  // namespace pkmdyn::runtime
