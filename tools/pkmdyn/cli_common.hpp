// What every subcommand shares: the default config and the library's I/O.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "pkmdyn/api.hpp"
#include "pkmdyn/io/csv.hpp"
#include "pkmdyn/io/files.hpp"
#include "pkmdyn/io/plot.hpp"

namespace pkmdyn::cli {

using io::number_text;
using io::write_atomically;

// The project's configs/mepam.yaml, or the installed copy.
std::string default_config();
// The config `path` (the default when empty).
api::mechanism load_config(const std::string& path);
// The CSV on stdout, or into `out` when given.
void emit(const std::string& csv, const std::string& out);
// Which pose set the singularity thresholds (the config's home or the
// automatic pose), added to a report: a closing line for md, a key
// "thresholds_pose" before the closing brace for json.
std::string with_thresholds_pose(const std::string& text, const api::mechanism& m, bool json);

void add_generate(CLI::App& app);
void add_report(CLI::App& app);
void add_torques(CLI::App& app);
void add_baseparams(CLI::App& app);
void add_kinematics(CLI::App& app);
void add_identify(CLI::App& app);
void add_export_mjcf(CLI::App& app);
void add_simulate(CLI::App& app);

}  // namespace pkmdyn::cli
