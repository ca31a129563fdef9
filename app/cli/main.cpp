// latentwalk: the command-line tool. Wiring only: every algorithm lives in planner/.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "process_setup.h"
#include "commands.h"
#include "interrupt.h"

int main(int argc, char** argv) {
  lw::app::keepFreedMemoryForReuse();
  lw::app::sendMujocoWarningsToStderr();
  CLI::App app{"LatentWalk: latent-space control with semantic constraints for quadrupeds (Mitchell et al., IROS 2020); ANYmal C, ANYmal B, Go1 or yours (docs/robots.md)",
               "latentwalk"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "latentwalk 0.1.0");
  lw::app::addGenerateCommand(app);
  lw::app::addTrainCommand(app);
  lw::app::addEvaluateCommand(app);
  lw::app::addWalkCommand(app);
  lw::app::addRenderCommand(app);
  lw::app::addSimulateCommand(app);
  lw::app::addPushCommand(app);
  lw::app::addReproduceCommand(app);
  lw::app::addBenchCommand(app);
  lw::app::addStudioCommand(app);
  lw::app::installInterruptHandler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "latentwalk: error: %s (see latentwalk --help)\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nlatentwalk: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
