#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/gpu_session.h"
#include "io/atomic_file.h"

#include <iostream>
#include <vector>

namespace sc::app {

int runCli(int argc, char** argv) {
  CLI::App app{"Surfcast: ray-casting real algebraic surfaces f(x,y,z) = 0 with the frustum form"};
  // --version by hand rather than CLI11's version flag, so that -v can add to it.
  bool version = false, verbose = false;
  app.add_flag("--version", version, "Print the version (with -v: the build options and the GL renderer found)");
  app.add_flag("-v,--verbose", verbose, "With --version: the build options and the GL renderer found");
  app.require_subcommand(0, 1);
  // The command table: one entry per subcommand.
  std::vector<std::unique_ptr<Command>> commands;
  for (auto make :
       {makeRenderCommand, makeViewCommand, makeBenchCommand, makeListCommand, makeExportCommand, makeDiffCommand})
    commands.push_back(make(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "surfcast: " << e.what() << " (see surfcast --help)\n";
    return kExitBadInput;
  }
  if (version) {
    std::cout << "surfcast " SURFCAST_VERSION "\n";
    if (verbose)
      std::cout << "build: " SURFCAST_BUILD_OPTIONS "\n"
                << "renderer: " << describeRenderer() << "\n";
    return kExitOk;
  }
  if (app.get_subcommands().empty()) {
    std::cerr << "surfcast: a command is required: render, view, bench, list, export or diff (see surfcast --help)\n";
    return kExitBadInput;
  }
  try {
    for (auto& cmd : commands)
      if (cmd->chosen()) return cmd->run();
  } catch (const UserError& e) {
    std::cerr << "surfcast: " << e.message << "\n";
    return e.code;
  } catch (const io::IoError& e) {
    std::cerr << "surfcast: " << e.what() << "\n";
    return kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "surfcast: internal error: " << e.what() << " (a bug: please report it with the command line)\n";
    return kExitInternal;
  }
  return kExitBadInput;
}

} // namespace sc::app
