#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/gpu_session.h"
#include "io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <vector>

namespace sc::app {
namespace {

// A message as readable text: control characters (a NUL, an escape, a carriage return from a
// formula or a file) are written as \xHH, all but the newline (a formula error's caret line);
// an input echoed at length (a 10 MB formula) is cut in its middle with "…", so that what is
// wrong (the start) and what to do (the end) both show.
std::string printable(const std::string& message) {
  constexpr std::size_t kHead = 300, kTail = 200;
  const std::string text = message.size() > kHead + kTail + 100
                               ? message.substr(0, kHead) + " … " + message.substr(message.size() - kTail)
                               : message;
  std::string out;
  for (unsigned char c : text) {
    if ((c < 0x20 && c != '\n') || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

int fail(int code, const std::string& message) {
  std::cerr << "surfcast: " << printable(message) << "\n" << std::flush;
  return std::cerr ? code : kExitIo;
}

// What runCli's command printed must have reached standard output (a full disk, a closed pipe):
// else exit 3, not 0.
int checkedExit(int code) {
  errno = 0;
  std::cout.flush();
  if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout) {
    const int error = errno;
    std::fprintf(stderr, "surfcast: cannot write standard output: %s\n",
                 error ? std::strerror(error) : "write failed");
    return kExitIo;
  }
  return code;
}

// An option given an empty value ("--opacity ''", "--eye="): CLI11 would read it as 0 or as not
// given. --formula '' keeps its own message (an empty formula).
std::string emptyValue(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) == 0 && arg.size() > 2 && arg.back() == '=') return arg.substr(0, arg.size() - 1);
    const bool option = arg.size() > 1 && arg[0] == '-' && arg.find('=') == std::string::npos;
    if (option && arg != "--formula" && i + 1 < argc && argv[i + 1][0] == '\0') return arg;
  }
  return "";
}

int runParsed(CLI::App& app, std::vector<std::unique_ptr<Command>>& commands, bool version, bool verbose) {
  if (version) {
    std::cout << "surfcast " SURFCAST_VERSION "\n";
    if (verbose)
      std::cout << "build: " SURFCAST_BUILD_OPTIONS "\n"
                << "renderer: " << describeRenderer() << "\n";
    return kExitOk;
  }
  if (app.get_subcommands().empty())
    return fail(kExitBadInput,
                "a command is required: render, view, bench, list, export or diff (see surfcast --help)");
  try {
    for (auto& cmd : commands)
      if (cmd->chosen()) return cmd->run();
  } catch (const UserError& e) {
    return fail(e.code, e.message);
  } catch (const io::IoError& e) {
    return fail(kExitIo, e.what());
  } catch (const std::bad_alloc&) {
    return fail(kExitBadInput, "out of memory: the render needs more memory than there is; choose a smaller --size, "
                               "--aa, --layers or fewer --aov channels");
  } catch (const std::exception& e) {
    return fail(kExitInternal,
                std::string("internal error: ") + e.what() + " (a bug: please report it with the command line)");
  }
  return kExitBadInput;
}

} // namespace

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
       {makeRenderCommand, makeViewCommand, makeBenchCommand, makeListCommand, makeExportCommand, makeDiffCommand,
        makeSurfCommand, makeSingularCommand})
    commands.push_back(make(app));
  if (const std::string option = emptyValue(argc, argv); !option.empty())
    return fail(kExitBadInput, option + " has an empty value: give one (see surfcast --help)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return checkedExit(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return checkedExit(app.exit(e));
  } catch (const CLI::ParseError& e) {
    return fail(kExitBadInput, std::string(e.what()) + " (see surfcast --help)");
  }
  return checkedExit(runParsed(app, commands, version, verbose));
}

} // namespace sc::app
