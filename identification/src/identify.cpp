#include "pkmdyn/identification/identify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/status.hpp"

namespace pkmdyn::ident {

namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();
constexpr double two_pi = 6.283185307179586476925286766559;

std::string num(double v, const char* format = "%.6g") {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string yaml_num(double v) {
  if (std::isnan(v)) return "null";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return io::number_text(v);
}

std::string at(const std::string& source, int line) { return source + ":" + std::to_string(line) + ": "; }

Eigen::MatrixXd motors_matrix(const leg_description& leg) {
  const auto n = static_cast<Eigen::Index>(leg.active_count());
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
  if (leg.motors.size() == static_cast<std::size_t>(n * n))
    for (Eigen::Index r = 0; r < n; ++r)
      for (Eigen::Index c = 0; c < n; ++c) A(r, c) = leg.motors[static_cast<std::size_t>(r * n + c)];
  return A;
}

}  // namespace

linear_system stack_regressor(const mechanism_description& m, const regressor_model& model,
                              const trajectory_description& tr, const io::sample_table& data,
                              const stack_options& options) {
  const std::size_t n_legs = m.legs.size();
  const std::vector<std::string> motors = io::motor_names(m);
  const std::size_t n_motor = motors.size();
  const std::size_t n_base = model.names.size();
  const std::size_t n_extra = options.motor_model ? 3 * n_motor : 0;
  const std::size_t n_col = n_base + n_extra;
  const std::size_t n_s = data.size();
  const std::vector<std::string> columns = io::torque_columns(m);
  const std::string& src = data.source;

  if (n_s * n_motor <= n_col) {
    const std::size_t need = n_col / n_motor + 1;
    throw input_error(at(src, data.line.empty() ? 1 : data.line.back()) + "too few samples: " + std::to_string(n_s) +
                      " samples give " + std::to_string(n_s * n_motor) + " equations for " + std::to_string(n_col) +
                      " parameters; at least " + std::to_string(need) + " samples are needed (many more to identify well)");
  }

  // A^-T per leg.
  std::vector<Eigen::MatrixXd> A, AinvT;
  for (std::size_t i = 0; i < n_legs; ++i) {
    A.push_back(motors_matrix(m.legs[i]));
    Eigen::FullPivLU<Eigen::MatrixXd> lu(A.back().transpose());
    if (!lu.isInvertible())
      throw input_error(m.source + ": leg " + m.legs[i].name + ": its motors matrix is singular");
    AinvT.push_back(lu.inverse());
  }

  linear_system sys;
  sys.samples = n_s;
  sys.base_count = n_base;
  sys.motors = motors;
  sys.names = model.names;
  sys.config_values = model.values;
  if (options.motor_model) {
    for (const char* kind : {"IA_", "FV_", "FC_"})
      for (const auto& mo : motors) {
        sys.names.push_back(kind + mo);
        sys.config_values.push_back(nan_value);
      }
  }
  sys.W.resize(static_cast<Eigen::Index>(n_s * n_motor), static_cast<Eigen::Index>(n_col));
  sys.y.resize(static_cast<Eigen::Index>(n_s * n_motor));

  std::vector<double> D(6 * n_base);  // 6 x n_base row-major, rows = active joints

  for (std::size_t s = 0; s < n_s; ++s) {
    const int line = data.line[s];
    const double t = data.t[s];
    const std::string where = at(src, line) + "t = " + num(t, "%.17g") + " s: ";
    const pose_coordinates pc = evaluate_coordinates(tr, t);
    static const char* pose_names[6] = {"px", "py", "pz", "phi1", "phi2", "phi3"};
    for (int k = 0; k < 6; ++k)
      if (!(std::fabs(data.pose[s][static_cast<std::size_t>(k)] - pc.x[static_cast<std::size_t>(k)]) <=
            options.pose_tolerance))
        throw input_error(where + "column " + pose_names[k] + ": " + num(data.pose[s][static_cast<std::size_t>(k)], "%.10g") +
                          " differs from the trajectory's " + num(pc.x[static_cast<std::size_t>(k)], "%.10g") +
                          " by more than " + num(options.pose_tolerance) +
                          " (the data must follow the trajectory given with --trajectory/--paper)");
    const platform_state ps = platform_state_from_coordinates(pc);
    std::vector<Eigen::Vector3d> seed;
    for (std::size_t i = 0; i < n_legs; ++i)
      seed.emplace_back(data.q[s][3 * i], data.q[s][3 * i + 1], data.q[s][3 * i + 2]);
    mechanism_state st;
    try {
      st = runtime::solve_kinematics(m, ps, seed);
    } catch (const kinematics_error& e) {
      throw kinematics_error(e.kind, e.leg, where + e.what());
    }
    for (std::size_t i = 0; i < n_legs; ++i) {
      const auto& leg = st.legs[i];
      for (std::size_t j = 0; j < 3; ++j) {
        double diff = data.q[s][3 * i + j] - leg.q[j];
        if (m.legs[i].joints[j].type == joint_type::revolute) diff = std::remainder(diff, two_pi);
        if (!(std::fabs(diff) <= options.joint_tolerance))
          throw input_error(where + "column " + columns[7 + 3 * i + j] + ": " + num(data.q[s][3 * i + j], "%.10g") +
                            " differs from the config's inverse geometry " + num(leg.q[j], "%.10g") +
                            " (another config or assembly mode?)");
      }
    }
    const int status = model.evaluate(st, D.data());
    if (status != 0)
      throw kinematics_error(failure_of(status), -1, where + "regressor: " + status_message(status));
    // Motor-torque rows A^-T D per leg; motor rates thetadot = A betadot.
    std::size_t offset = 0;
    for (std::size_t i = 0; i < n_legs; ++i) {
      const std::size_t n = m.legs[i].active_count();
      Eigen::MatrixXd Di(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n_base));
      Eigen::VectorXd bd(static_cast<Eigen::Index>(n)), bdd(static_cast<Eigen::Index>(n));
      for (std::size_t r = 0; r < n; ++r)
        for (std::size_t c = 0; c < n_base; ++c)
          Di(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = D[(offset + r) * n_base + c];
      {
        std::size_t r = 0;
        for (std::size_t j = 0; j < 3; ++j)
          if (m.legs[i].joints[j].active) {
            bd(static_cast<Eigen::Index>(r)) = st.legs[i].qd[j];
            bdd(static_cast<Eigen::Index>(r)) = st.legs[i].qdd[j];
            ++r;
          }
      }
      const Eigen::MatrixXd Ti = AinvT[i] * Di;
      const Eigen::VectorXd thd = A[i] * bd, thdd = A[i] * bdd;
      for (std::size_t r = 0; r < n; ++r) {
        const std::size_t motor = offset + r;
        const auto row = static_cast<Eigen::Index>(s * n_motor + motor);
        sys.W.row(row).setZero();
        sys.W.row(row).head(static_cast<Eigen::Index>(n_base)) = Ti.row(static_cast<Eigen::Index>(r));
        if (options.motor_model) {
          const double w = thd(static_cast<Eigen::Index>(r));
          sys.W(row, static_cast<Eigen::Index>(n_base + motor)) = thdd(static_cast<Eigen::Index>(r));
          sys.W(row, static_cast<Eigen::Index>(n_base + n_motor + motor)) = w;
          sys.W(row, static_cast<Eigen::Index>(n_base + 2 * n_motor + motor)) = (w > 0) - (w < 0);
        }
        sys.y(row) = data.tau[s][motor];
        sys.motor_of_row.push_back(static_cast<int>(motor));
      }
      offset += n;
    }
  }

  // Motor-model columns that are combinations of the columns kept before them
  // (MEPaM's rotor inertias group into ZZR1 and ZZR2) cannot be told apart:
  // leave them out and say what absorbs them.
  if (options.motor_model) {
    std::vector<Eigen::Index> keep;
    for (Eigen::Index c = 0; c < static_cast<Eigen::Index>(n_base); ++c) keep.push_back(c);
    for (Eigen::Index c = static_cast<Eigen::Index>(n_base); c < static_cast<Eigen::Index>(n_col); ++c) {
      const Eigen::VectorXd col = sys.W.col(c);
      const double norm = col.norm();
      const std::string& name = sys.names[static_cast<std::size_t>(c)];
      if (norm == 0.0) {
        sys.notes.push_back(name + " is left out: its column is zero along these data (the motor never moves)");
        continue;
      }
      Eigen::MatrixXd K(sys.W.rows(), static_cast<Eigen::Index>(keep.size()));
      Eigen::VectorXd scale(static_cast<Eigen::Index>(keep.size()));
      for (std::size_t k = 0; k < keep.size(); ++k) {
        const double s = sys.W.col(keep[k]).norm();
        scale(static_cast<Eigen::Index>(k)) = s > 0 ? s : 1.0;
        K.col(static_cast<Eigen::Index>(k)) = sys.W.col(keep[k]) / scale(static_cast<Eigen::Index>(k));
      }
      const Eigen::VectorXd xs = K.colPivHouseholderQr().solve(col);
      if ((K * xs - col).norm() > 1e-8 * norm) {
        keep.push_back(c);
        continue;
      }
      std::string terms;
      const Eigen::VectorXd x = xs.cwiseQuotient(scale);
      for (std::size_t k = 0; k < keep.size(); ++k)
        if (std::fabs(xs(static_cast<Eigen::Index>(k))) > 1e-6 * norm)
          terms += (terms.empty() ? (x(static_cast<Eigen::Index>(k)) < 0 ? "-" : "")
                                  : (x(static_cast<Eigen::Index>(k)) < 0 ? " - " : " + ")) +
                   num(std::fabs(x(static_cast<Eigen::Index>(k))), "%.4g") + " " +
                   sys.names[static_cast<std::size_t>(keep[k])];
      sys.notes.push_back(name + " is left out: its regressor column is a combination of the others' (" + terms +
                          "), so the data cannot tell it apart: the estimates of those parameters include it "
                          "with these factors");
    }
    if (keep.size() < n_col) {
      Eigen::MatrixXd W(sys.W.rows(), static_cast<Eigen::Index>(keep.size()));
      std::vector<std::string> names;
      std::vector<double> values;
      for (std::size_t k = 0; k < keep.size(); ++k) {
        W.col(static_cast<Eigen::Index>(k)) = sys.W.col(keep[k]);
        names.push_back(sys.names[static_cast<std::size_t>(keep[k])]);
        values.push_back(sys.config_values[static_cast<std::size_t>(keep[k])]);
      }
      sys.W = std::move(W);
      sys.names = std::move(names);
      sys.config_values = std::move(values);
    }
  }
  return sys;
}

// ---------------------------------------------------------------------------
// Solving

namespace {

struct scaled_svd {
  Eigen::VectorXd scale;    // column norms (1 for a zero column)
  Eigen::MatrixXd U, V;
  Eigen::VectorXd sigma;
  double condition = 0.0;
  int rank = 0;
};

scaled_svd decompose(const Eigen::MatrixXd& W, double rank_tolerance) {
  scaled_svd d;
  d.scale = W.colwise().norm().transpose();
  for (Eigen::Index k = 0; k < d.scale.size(); ++k)
    if (d.scale(k) == 0.0) d.scale(k) = 1.0;
  const Eigen::MatrixXd Ws = W * d.scale.cwiseInverse().asDiagonal();
  Eigen::BDCSVD<Eigen::MatrixXd> svd(Ws, Eigen::ComputeThinU | Eigen::ComputeThinV);
  d.U = svd.matrixU();
  d.V = svd.matrixV();
  d.sigma = svd.singularValues();
  const double smax = d.sigma.size() ? d.sigma(0) : 0.0;
  const double smin = d.sigma.size() ? d.sigma(d.sigma.size() - 1) : 0.0;
  d.condition = smin > 0 ? smax / smin : std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < d.sigma.size(); ++k)
    if (d.sigma(k) > rank_tolerance * smax) ++d.rank;
  return d;
}

void check_excitation(const scaled_svd& d, const linear_system& sys, const solve_options& o,
                      const std::string& source) {
  const auto n = static_cast<int>(d.sigma.size());
  if (d.rank * 2 >= n && d.condition <= o.max_condition) return;
  // Name the parameters the data leave undetermined the most.
  std::vector<double> weight(static_cast<std::size_t>(n), 0.0);
  for (Eigen::Index i = d.rank; i < d.sigma.size(); ++i)
    for (Eigen::Index k = 0; k < n; ++k) weight[static_cast<std::size_t>(k)] += d.V(k, i) * d.V(k, i);
  if (d.rank == n) {
    const Eigen::Index last = d.sigma.size() - 1;
    for (Eigen::Index k = 0; k < n; ++k) weight[static_cast<std::size_t>(k)] = d.V(k, last) * d.V(k, last);
  }
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return weight[static_cast<std::size_t>(a)] > weight[static_cast<std::size_t>(b)]; });
  std::string names;
  for (int k = 0; k < std::min(n, 8); ++k) {
    if (weight[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] < 1e-3) break;
    names += (names.empty() ? "" : ", ") + sys.names[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
  }
  throw input_error(source + ": the data do not excite the parameters enough to identify them: the stacked, "
                    "column-scaled regressor has numeric rank " + std::to_string(d.rank) + " of " +
                    std::to_string(n) + " (condition number " + num(d.condition, "%.3g") +
                    "; refused below rank " + std::to_string((n + 1) / 2) + " or above " +
                    num(o.max_condition, "%.0e") + "). Undetermined: " + names +
                    ". A platform at rest (or a too short or too slow motion) excites gravity only; "
                    "record a trajectory that moves every joint with large accelerations.");
}

}  // namespace

identification_result solve(const linear_system& sys, const solve_options& o, const std::string& source) {
  const Eigen::Index r = sys.W.rows(), c = sys.W.cols();
  if (r <= c)
    throw input_error(source + ": " + std::to_string(r) + " equations for " + std::to_string(c) +
                      " parameters: more samples are needed");
  const double ynorm = sys.y.norm();
  if (ynorm == 0.0) throw input_error(source + ": the measured torques are all zero");
  const std::size_t n_motor = sys.motors.size();

  // 1. Unweighted fit: the noise level of each motor.
  const scaled_svd d0 = decompose(sys.W, o.rank_tolerance);
  check_excitation(d0, sys, o, source);
  auto solve_with = [](const scaled_svd& d, const Eigen::VectorXd& y) {
    Eigen::VectorXd uty = d.U.transpose() * y;
    for (Eigen::Index k = 0; k < uty.size(); ++k) uty(k) = d.sigma(k) > 0 ? uty(k) / d.sigma(k) : 0.0;
    return Eigen::VectorXd((d.V * uty).cwiseQuotient(d.scale));
  };
  const Eigen::VectorXd x0 = solve_with(d0, sys.y);
  const Eigen::VectorXd rho0 = sys.y - sys.W * x0;
  std::vector<double> ss(n_motor, 0.0), yy(n_motor, 0.0);
  std::vector<std::size_t> rows(n_motor, 0);
  for (Eigen::Index i = 0; i < r; ++i) {
    const auto j = static_cast<std::size_t>(sys.motor_of_row[static_cast<std::size_t>(i)]);
    ss[j] += rho0(i) * rho0(i);
    yy[j] += sys.y(i) * sys.y(i);
    ++rows[j];
  }
  const double dof_fraction = static_cast<double>(r - c) / static_cast<double>(r);
  double rms_max = 0.0;
  for (std::size_t j = 0; j < n_motor; ++j)
    rms_max = std::max(rms_max, std::sqrt(yy[j] / static_cast<double>(std::max<std::size_t>(rows[j], 1))));
  identification_result res;
  res.motors = sys.motors;
  res.samples = sys.samples;
  res.equations = static_cast<std::size_t>(r);
  res.notes = sys.notes;
  for (std::size_t j = 0; j < n_motor; ++j) {
    const double dof = std::max(1.0, static_cast<double>(rows[j]) * dof_fraction);
    const double sigma = std::sqrt(ss[j] / dof);
    // Exact (noise-free) data: keep the weights finite.
    res.motor_sigma.push_back(std::max(sigma, std::max(1e-15 * rms_max, std::numeric_limits<double>::min())));
  }

  // 2. Weighted fit.
  Eigen::VectorXd w(r);
  for (Eigen::Index i = 0; i < r; ++i)
    w(i) = 1.0 / res.motor_sigma[static_cast<std::size_t>(sys.motor_of_row[static_cast<std::size_t>(i)])];
  const Eigen::MatrixXd Ww = w.asDiagonal() * sys.W;
  const Eigen::VectorXd yw = w.cwiseProduct(sys.y);
  const scaled_svd d = decompose(Ww, o.rank_tolerance);
  check_excitation(d, sys, o, source);
  const Eigen::VectorXd x = solve_with(d, yw);
  const Eigen::VectorXd rho = sys.y - sys.W * x;
  const Eigen::VectorXd rhow = w.cwiseProduct(rho);
  res.residual_norm = rho.norm();
  res.relative_residual = res.residual_norm / ynorm;
  const double sigma_w2 = rhow.squaredNorm() / static_cast<double>(r - c);
  res.weighted_sigma = std::sqrt(sigma_w2);
  res.condition_number = d.condition;
  res.rank = d.rank;
  res.singular_values.assign(d.sigma.data(), d.sigma.data() + d.sigma.size());

  // Covariance sigma_w^2 (Ww^T Ww)^-1 = sigma_w^2 S^-1 V Sigma^-2 V^T S^-1.
  const Eigen::MatrixXd VS = d.V * d.sigma.cwiseInverse().asDiagonal();
  for (Eigen::Index k = 0; k < c; ++k) {
    parameter_estimate p;
    p.name = sys.names[static_cast<std::size_t>(k)];
    p.estimate = x(k);
    p.std_dev = std::sqrt(sigma_w2 * VS.row(k).squaredNorm()) / d.scale(k);
    p.relative_std = p.estimate != 0.0 ? p.std_dev / std::fabs(p.estimate) : std::numeric_limits<double>::infinity();
    p.config_value = sys.config_values[static_cast<std::size_t>(k)];
    p.relative_difference = std::isnan(p.config_value) || p.config_value == 0.0
                                ? nan_value
                                : (p.estimate - p.config_value) / std::fabs(p.config_value);
    p.poorly_excited = !(p.relative_std <= o.poor_relative_std);
    res.parameters.push_back(p);
  }

  // 3. The directions the data barely excite: the right singular vectors with
  // sigma_i < weak_ratio sigma_max span them. Singular vectors of (nearly) equal
  // singular values mix freely, so the subspace is written in a basis of
  // relations: pivots chosen by a column-pivoted QR of V_w^T, each basis
  // vector 1 on its own pivot and 0 on the other pivots (for MEPaM: one
  // direction per leg instead of three mixtures).
  const double smax = d.sigma(0);
  std::vector<Eigen::Index> weak;
  for (Eigen::Index i = 0; i < d.sigma.size(); ++i)
    if (d.sigma(i) < o.weak_ratio * smax) weak.push_back(i);
  if (!weak.empty()) {
    const auto k = static_cast<Eigen::Index>(weak.size());
    Eigen::MatrixXd Vw(c, k);
    for (Eigen::Index j = 0; j < k; ++j) Vw.col(j) = d.V.col(weak[static_cast<std::size_t>(j)]);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Vw.transpose());
    std::vector<Eigen::Index> pivots;
    for (Eigen::Index j = 0; j < k; ++j) pivots.push_back(qr.colsPermutation().indices()(j));
    Eigen::MatrixXd P(k, k);
    for (Eigen::Index a = 0; a < k; ++a) P.row(a) = Vw.row(pivots[static_cast<std::size_t>(a)]);
    const Eigen::MatrixXd Bs = Vw * P.inverse();  // scaled coordinates, column j: 1 at pivot j
    const Eigen::MatrixXd cov_s = d.V * d.sigma.cwiseAbs2().cwiseInverse().asDiagonal() * d.V.transpose();
    for (Eigen::Index j = 0; j < k; ++j) {
      const Eigen::VectorXd b = Bs.col(j).normalized();
      const Eigen::Index piv = pivots[static_cast<std::size_t>(j)];
      weak_direction wd;
      // ||Ws b|| / sigma_max, with Ws b = U Sigma V^T b.
      wd.singular_ratio = (d.sigma.asDiagonal() * (d.V.transpose() * b)).norm() / smax;
      std::vector<Eigen::Index> order(static_cast<std::size_t>(c));
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index e) {
        if ((a == piv) != (e == piv)) return a == piv;
        return std::fabs(b(a)) > std::fabs(b(e));
      });
      const double unit = b(piv) / d.scale(piv);
      const double biggest = b.cwiseAbs().maxCoeff();
      for (std::size_t t = 0; t < order.size() && static_cast<int>(t) < o.terms_per_direction; ++t) {
        const Eigen::Index e = order[t];
        if (e != piv && std::fabs(b(e)) < o.term_threshold * biggest) break;
        wd.terms.emplace_back(sys.names[static_cast<std::size_t>(e)], (b(e) / d.scale(e)) / unit);
      }
      // Moving x by alpha along the direction moves the scaled estimate by
      // alpha s_piv / b_piv along b: std(alpha) = std(b^T x_s) |b_piv| / s_piv.
      wd.std_along = res.weighted_sigma * std::sqrt(b.dot(cov_s * b)) * std::fabs(b(piv)) / d.scale(piv);
      res.weak_directions.push_back(wd);
    }
    std::sort(res.weak_directions.begin(), res.weak_directions.end(),
              [](const weak_direction& a, const weak_direction& e) { return a.singular_ratio > e.singular_ratio; });
  }
  return res;
}

// ---------------------------------------------------------------------------
// Output

std::string format_report(const identification_result& r, const std::string& mechanism, const std::string& source,
                          const solve_options& o) {
  std::string s;
  s += "# Identification of the base parameters: " + mechanism + "\n\n";
  s += "Data: " + source + ", " + std::to_string(r.samples) + " samples, " + std::to_string(r.equations) +
       " equations, " + std::to_string(r.parameters.size()) + " parameters.\n";
  s += "Weighted least squares (Gautier): noise level per motor from an unweighted fit, rows weighted by 1/sigma_j:";
  for (std::size_t j = 0; j < r.motors.size(); ++j) s += " " + r.motors[j] + " " + num(r.motor_sigma[j], "%.3g");
  s += ".\n";
  s += "Condition number of the stacked, weighted, column-scaled regressor: " + num(r.condition_number, "%.4g") +
       " (numeric rank " + std::to_string(r.rank) + " of " + std::to_string(r.parameters.size()) + ").\n";
  {
    s += "Smallest singular values / sigma_max:";
    const std::size_t n = r.singular_values.size();
    for (std::size_t k = n > 6 ? n - 6 : 0; k < n; ++k) s += " " + num(r.singular_values[k] / r.singular_values[0], "%.3g");
    s += ".\n";
  }
  s += "Residual: ||tau - W x|| = " + num(r.residual_norm, "%.4g") + " (" + num(100 * r.relative_residual, "%.3g") +
       "% of ||tau||); weighted sigma = " + num(r.weighted_sigma, "%.4g") + ".\n";
  for (const auto& n : r.notes) s += "Note: " + n + ".\n";
  s += "\n| # | parameter | estimate | std dev | rel std % | config | rel diff % | |\n"
       "|---:|---|---:|---:|---:|---:|---:|---|\n";
  std::vector<std::string> poor;
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const auto& p = r.parameters[k];
    s += "| " + std::to_string(k + 1) + " | " + p.name + " | " + num(p.estimate, "%.6e") + " | " +
         num(p.std_dev, "%.3e") + " | " + num(100 * p.relative_std, "%.3g") + " | " + num(p.config_value, "%.6e") +
         " | " + num(100 * p.relative_difference, "%.3g") + " | " + (p.poorly_excited ? "poorly excited" : "") + " |\n";
    if (p.poorly_excited) poor.push_back(p.name);
  }
  s += "\n";
  if (poor.empty()) {
    s += "Every parameter is well excited (relative standard deviation at most " + num(100 * o.poor_relative_std) +
         "%).\n";
  } else {
    s += "Poorly excited (relative standard deviation above " + num(100 * o.poor_relative_std) + "%, " +
         std::to_string(poor.size()) + "):";
    for (const auto& n : poor) s += " " + n;
    s += "\n(The rule is relative: a parameter whose value is close to zero, such as a product of inertia or a "
         "first moment the design keeps near zero, is listed even when its standard deviation is as small as its "
         "neighbours'.)\n";
  }
  s += "\n";
  if (r.weak_directions.empty()) {
    s += "No direction below " + num(o.weak_ratio) + " sigma_max: the data excite every combination of parameters.\n";
  } else {
    s += "Directions the data barely excite (right singular vectors of the column-scaled weighted regressor with "
         "sigma_i < " + num(o.weak_ratio) + " sigma_max): moving the estimates along one of them barely changes "
         "the torques. Each is written as a change of the parameters, its pivot term (first) 1:\n\n";
    for (std::size_t k = 0; k < r.weak_directions.size(); ++k) {
      const auto& wd = r.weak_directions[k];
      std::string terms;
      for (std::size_t j = 0; j < wd.terms.size(); ++j) {
        const double c = wd.terms[j].second;
        terms += (j == 0 ? (c < 0 ? "-" : "") : (c < 0 ? " - " : " + ")) +
                 (j == 0 ? std::string() : num(std::fabs(c), "%.4g") + " ") + wd.terms[j].first;
      }
      s += std::to_string(k + 1) + ". sigma_i / sigma_max = " + num(wd.singular_ratio, "%.3g") + ": d(" + terms +
           "), determined only to +-" + num(wd.std_along, "%.3g") + "\n";
    }
  }
  return s;
}

std::string format_yaml(const identification_result& r, const std::string& mechanism, const std::string& source) {
  std::string s = "# pkmdyn identify: base inertial parameters estimated by weighted least squares.\n";
  s += "mechanism: " + mechanism + "\n";
  s += "data: \"" + source + "\"\n";
  s += "samples: " + std::to_string(r.samples) + "\n";
  s += "equations: " + std::to_string(r.equations) + "\n";
  s += "condition_number: " + yaml_num(r.condition_number) + "\n";
  s += "rank: " + std::to_string(r.rank) + "\n";
  s += "residual_norm: " + yaml_num(r.residual_norm) + "\n";
  s += "relative_residual: " + yaml_num(r.relative_residual) + "\n";
  s += "motor_sigma:\n";
  for (std::size_t j = 0; j < r.motors.size(); ++j)
    s += "  \"" + r.motors[j] + "\": " + yaml_num(r.motor_sigma[j]) + "\n";
  s += "parameters:\n";
  for (const auto& p : r.parameters)
    s += "  - {name: " + p.name + ", estimate: " + yaml_num(p.estimate) + ", std: " + yaml_num(p.std_dev) +
         ", relative_std: " + yaml_num(p.relative_std) + ", config: " + yaml_num(p.config_value) +
         ", poorly_excited: " + (p.poorly_excited ? "true" : "false") + "}\n";
  s += "weak_directions:";
  if (r.weak_directions.empty()) s += " []";
  s += "\n";
  for (const auto& wd : r.weak_directions) {
    s += "  - {singular_ratio: " + yaml_num(wd.singular_ratio) + ", std_along: " + yaml_num(wd.std_along) +
         ", direction: {";
    for (std::size_t j = 0; j < wd.terms.size(); ++j)
      s += (j ? ", " : "") + wd.terms[j].first + ": " + yaml_num(wd.terms[j].second);
    s += "}}\n";
  }
  if (!r.notes.empty()) {
    s += "notes:\n";
    for (const auto& n : r.notes) s += "  - \"" + n + "\"\n";
  }
  return s;
}

}  // namespace pkmdyn::ident
