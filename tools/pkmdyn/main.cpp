// pkmdyn: symbolic inverse dynamics of parallel robots, and the tools around it.
#include <iostream>

#ifdef __linux__
#include <sys/personality.h>
#include <unistd.h>
#endif

#include "cli_common.hpp"
#include "pkmdyn/errors.hpp"

namespace {
// GiNaC seeds the hashes of its classes with addresses (of type_info names), so
// its term order, and with it the form of some sums and products, follows the
// address-space layout. Generation is byte-identical only without
// randomisation: re-execute once with it off.
void fix_address_space_layout(char** argv) {
#ifdef __linux__
  const int current = personality(0xffffffff);
  if (current == -1 || (current & ADDR_NO_RANDOMIZE)) return;
  if (personality(static_cast<unsigned long>(current | ADDR_NO_RANDOMIZE)) == -1) return;
  execv("/proc/self/exe", argv);  // returns only on failure: go on as we are
#else
  (void)argv;
#endif
}
}  // namespace

int main(int argc, char** argv) {
  fix_address_space_layout(argv);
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
