#include "pkmdyn/generator/regressor.hpp"

#include "pkmdyn/errors.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>

#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::gen {

std::vector<std::vector<double>> numeric_regressor(const ir_function& f, std::vector<std::vector<double>> inputs,
                                                   std::size_t parameter_input) {
  const std::size_t n = f.inputs.at(parameter_input).size;
  std::vector<std::vector<double>> columns;
  for (std::size_t k = 0; k < n; ++k) {
    inputs[parameter_input].assign(n, 0.0);
    inputs[parameter_input][k] = 1.0;
    std::vector<std::vector<double>> out;
    if (f.evaluate(inputs, out) != 0) throw std::runtime_error(f.name + ": singular state in the regressor");
    columns.push_back(out.at(0));
  }
  return columns;
}

namespace {

// Singular values of D with its non-zero columns scaled to unit norm.
Eigen::VectorXd scaled_singular_values(Eigen::MatrixXd S) {
  for (int c = 0; c < S.cols(); ++c) {
    const double nrm = S.col(c).norm();
    if (nrm > 0) S.col(c) /= nrm;
  }
  return Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues();
}

int rank_of(const Eigen::VectorXd& sv, double tolerance) {
  int r = 0;
  for (int k = 0; k < sv.size(); ++k)
    if (sv(k) >= tolerance * sv(0)) ++r;
  return r;
}

}  // namespace

rank_report check_minimality(const mechanism_description& m, const base_parameter_set& set, int states,
                             unsigned seed) {
  const reference_values ref = compute_reference_values(m);
  if (!ref.pose) throw input_error(m.source + ": the rank test needs a reference pose (legs with a closed-form inverse geometry)");
  const model_function kin = build_function(m, "kinematics", emission_mode::fixed, ref);
  const model_function idm = build_function(m, "idm_ki_full", emission_mode::inertia, ref);
  const std::size_t n_std = set.standard_names.size();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double pi = 3.14159265358979323846;
  const std::array<double, 6> reach = {0.05, 0.04, 0.07, pi / 4, pi / 6, pi / 5};
  std::vector<std::vector<double>> rows;  // stacked regressor rows
  int accepted = 0, tries = 0;
  while (accepted < states) {
    if (++tries > 50 * states) throw std::runtime_error("rank test: too few reachable random states");
    trajectory_description tr;
    for (int k = 0; k < 6; ++k) {
      tr.offset[k] = (*ref.pose)[k];
      tr.amplitude[k] = reach[k] * u(rng);
      tr.n[k] = 1 + std::floor(6 * u(rng));
      tr.phase[k] = 2 * pi * u(rng);
    }
    tr.duration = 10;
    const platform_state s = evaluate(tr, tr.duration * u(rng));
    auto vec = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
    std::vector<std::vector<double>> kout;
    if (kin.ir.evaluate({std::vector<double>(s.R.begin(), s.R.end()), vec(s.p), vec(s.v), vec(s.omega), vec(s.vdot),
                         vec(s.omegadot)},
                        kout) != 0)
      continue;
    std::vector<std::vector<double>> in = {kout[0], kout[1], kout[2], std::vector<double>(s.R.begin(), s.R.end()),
                                           vec(s.p), vec(s.v), vec(s.omega), vec(s.vdot), vec(s.omegadot),
                                           std::vector<double>(6, 0.0), std::vector<double>(n_std, 0.0)};
    const auto cols = numeric_regressor(idm.ir, in, 10);
    for (std::size_t r = 0; r < 6; ++r) {
      std::vector<double> row(n_std);
      for (std::size_t k = 0; k < n_std; ++k) row[k] = cols[k][r];
      rows.push_back(row);
    }
    ++accepted;
  }
  const int R = static_cast<int>(rows.size()), C = static_cast<int>(n_std);
  Eigen::MatrixXd D(R, C);
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) D(r, c) = rows[r][c];
  rank_report rep;
  rep.states = accepted;
  // Base regressor times the grouping matrix against the full regressor.
  const int nb = static_cast<int>(set.parameters.size());
  Eigen::MatrixXd K(nb, C);
  for (int b = 0; b < nb; ++b)
    for (int c = 0; c < C; ++c) K(b, c) = set.grouping.at(b).at(c);
  Eigen::MatrixXd Db(R, nb);
  for (int b = 0; b < nb; ++b) Db.col(b) = D.col(set.parameters[b].standard_index);
  rep.reconstruction_error = (Db * K - D).cwiseAbs().maxCoeff() / D.cwiseAbs().maxCoeff();
  const Eigen::VectorXd sv = scaled_singular_values(D);
  rep.singular_values.assign(sv.data(), sv.data() + sv.size());
  rep.numeric_rank = rank_of(sv, rep.tolerance);
  // Legs sharing one parameter set: leg parameter j of every leg is one column.
  const std::size_t per_leg = m.legs.empty() ? 0 : 10 * m.legs[0].bodies.size();
  bool alike = per_leg > 0;
  for (const auto& leg : m.legs) alike = alike && 10 * leg.bodies.size() == per_leg;
  if (alike) {
    Eigen::MatrixXd Ds = Eigen::MatrixXd::Zero(R, static_cast<int>(per_leg) + 10);
    for (std::size_t i = 0; i < m.legs.size(); ++i)
      for (std::size_t j = 0; j < per_leg; ++j) Ds.col(static_cast<int>(j)) += D.col(static_cast<int>(i * per_leg + j));
    Ds.rightCols(10) = D.rightCols(10);
    rep.shared_legs_rank = rank_of(scaled_singular_values(Ds), rep.tolerance);
  }
  return rep;
}

}  // namespace pkmdyn::gen
