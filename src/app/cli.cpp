#include "app/commands.h"
#include "app/exit_codes.h"

#include <iostream>
#include <vector>

namespace sc::app {

int runCli(int argc, char** argv) {
  CLI::App app{"Surfcast: ray-casting real algebraic surfaces f(x,y,z) = 0 with the frustum form"};
  app.set_version_flag("--version", "surfcast " SURFCAST_VERSION);
  app.require_subcommand(1);
  // The command table: one entry per subcommand.
  std::vector<std::unique_ptr<Command>> commands;
  for (auto make : {makeRenderCommand, makeViewCommand, makeBenchCommand, makeListCommand, makeExportCommand, makeDiffCommand}) commands.push_back(make(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "surfcast: " << e.what() << " (see surfcast --help)\n";
    return kExitBadInput;
  }
  try {
    for (auto& cmd : commands)
      if (cmd->chosen()) return cmd->run();
  } catch (const UserError& e) {
    std::cerr << "surfcast: " << e.message << "\n";
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "surfcast: internal error: " << e.what() << " (a bug: please report it with the command line)\n";
    return kExitInternal;
  }
  return kExitBadInput;
}

} // namespace sc::app
