// pkmdyn generate: derive every model and write the C++ and C sources, opcounts.json and report.md.
#include <chrono>
#include <iostream>

#include "cli_common.hpp"
#include "pkmdyn/generator/generate.hpp"

namespace pkmdyn::cli {

namespace {
struct generate_options {
  std::string config, out;  // out defaults to generated/<mechanism identifier>
};
}  // namespace

void add_generate(CLI::App& app) {
  auto opt = std::make_shared<generate_options>();
  auto* cmd = app.add_subcommand("generate", "derive the models and write the generated C++ and C, opcounts.json, report.md");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--out", opt->out, "output directory (default generated/<mechanism>)");
  cmd->callback([opt] {
    const auto start = std::chrono::steady_clock::now();
    const api::mechanism m = load_config(opt->config);
    std::cerr << "pkmdyn generate: " << m.name() << " (" << m.description().source << "), C++ identifier "
              << m.identifier() << "\n";
    const gen::generation g = api::generate(m, [](const std::string& line) { std::cerr << "  " << line << "\n"; });
    const std::string out = opt->out.empty() ? "generated/" + m.identifier() : opt->out;
    gen::write_files(out, g.files);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "pkmdyn generate: " << g.functions.size() << " functions, " << g.files.size() << " files in "
              << out << ", " << s << " s in all\n";
  });
}

}  // namespace pkmdyn::cli
