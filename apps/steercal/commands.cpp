#include "steercal/commands.hpp"

#include <iostream>

#include "steercal/common/version.hpp"

namespace steercal::cli {

int runCommandLine(int argc, const char* const* argv) {
  CLI::App app{"steercal: front-suspension kinematics, steering functions and vehicle models "
               "for driving simulators. Values are SI unless they carry a unit (mm, deg)."};
  app.set_version_flag("--version", std::string("steercal ") + kToolVersion);
  app.require_subcommand(1);
  addCheckCommand(app);
  addCornerCommand(app);
  addSweepCommand(app);
  addFitCommand(app);
  addSimulateCommand(app);
  addCompareCommand(app);
  addCrvCommand(app);
  addTuneCommand(app);
  addBenchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    const std::string name = app.get_subcommands().empty() ? "steercal"
                                                           : "steercal " + app.get_subcommands().front()->get_name();
    std::cerr << name << ": error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace steercal::cli
