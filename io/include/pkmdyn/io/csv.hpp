// The CSV schema of `pkmdyn torques` and `pkmdyn simulate` (interfaces.md
// section 3) and the reading of measured samples in it: one module, so the
// writer and the reader cannot disagree on a column.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "pkmdyn/description.hpp"
#include "pkmdyn/errors.hpp"

namespace pkmdyn::io {

// A number with 17 significant digits, as every CSV and report prints it.
std::string number_text(double v);
// A number in a message: 15 significant digits, so 0.1 reads 0.1.
std::string message_number(double v);

// Column names of the `pkmdyn torques` CSV for this mechanism, in its order:
// t, px..phi3, the joint values leg by leg (MEPaM's beta_ia, beta_ib, l_i, or
// q<leg>_<joint>), lambda of the active joints, tau of the motors.
std::vector<std::string> torque_columns(const mechanism_description& m);
// The names of the motors (the tau columns without "tau_"/"tau"), e.g. "1a".
std::vector<std::string> motor_names(const mechanism_description& m);
// The columns of `pkmdyn simulate`: t, the pose, its error e_px..e_rz, the
// active joint values, lambda, tau, dgm_iterations, then `status`: 0, except
// on the last sample of a simulation that stopped early, where it is
// stop_code of the reason the next step failed.
std::vector<std::string> simulation_columns(const mechanism_description& m);
// 1 unreachable, 2 out of range, 3 leg singular, 4 parallel singular, 5 no
// convergence of the direct geometry, 6 inertia not positive definite, 7 non-finite input.
int stop_code(kinematic_failure kind);

// A table of numbers under named columns, written as CSV text.
struct table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // each columns.size() long
};
std::string csv_text(const table& t);

// Measured samples in the `pkmdyn torques` layout.
struct sample_table {
  std::string source;                       // file name, for messages
  std::vector<int> line;                    // 1-based line of each sample in the file
  std::vector<double> t;                    // s
  std::vector<std::array<double, 6>> pose;  // px py pz (m) phi1 phi2 phi3 (rad)
  std::vector<std::vector<double>> q;       // joint values, leg by leg in KK order (3 per leg; rad, m)
  std::vector<std::vector<double>> tau;     // measured motor torques, one per motor (N m, N)
  std::size_t size() const { return t.size(); }
};

// Parses `text` (the contents of `source`): header required, columns found by
// name (lambda_* may be absent, unknown columns are ignored). Throws
// input_error "source:line: column NAME: reason": empty file, no header, a
// missing or duplicated column, a short or long row, a cell that is not a
// number, NaN or infinity.
sample_table parse_samples(const std::string& text, const std::string& source, const mechanism_description& m);
// Reads and parses a file.
sample_table read_samples(const std::string& path, const mechanism_description& m);
// The samples of a table in the torques layout (rows from a program, not a
// file: `source` names it, lines count from 2 as if it had a header).
sample_table samples_from_table(const table& t, const std::string& source, const mechanism_description& m);

}  // namespace pkmdyn::io
