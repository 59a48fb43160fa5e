// pkmdyn: symbolic inverse dynamics of parallel robots, and the tools around it.
#include <iostream>

#include "cli_common.hpp"
#include "pkmdyn/errors.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pkmdyn: closed-form inverse dynamics of parallel robots, generated as flattened C++"};
  app.require_subcommand(1);
  pkmdyn::cli::add_generate(app);
  pkmdyn::cli::add_report(app);
  pkmdyn::cli::add_torques(app);
  pkmdyn::cli::add_baseparams(app);
  pkmdyn::cli::add_kinematics(app);
  pkmdyn::cli::add_identify(app);
  pkmdyn::cli::add_export_mjcf(app);
  pkmdyn::cli::add_simulate(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is a success; every misuse of the flags is bad input (2).
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const pkmdyn::input_error& e) {
    std::cerr << "pkmdyn: " << e.what() << "\n";
    return 2;
  } catch (const pkmdyn::api::stopped_early& e) {
    std::cerr << "pkmdyn: " << e.what() << "\n";
    return 4;
  } catch (const pkmdyn::kinematics_error& e) {
    std::cerr << "pkmdyn: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "pkmdyn: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
