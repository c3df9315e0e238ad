#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/scene_options.h"

#include <cstdio>

namespace sc::app {
namespace {

class ListCommand : public Command {
public:
  explicit ListCommand(CLI::App& parent) {
    m_sub = parent.add_subcommand("list", "List the gallery surfaces with their degrees");
  }

  int run() override {
    std::printf("%-28s %6s  %s\n", "name", "degree", "title");
    for (const std::string& file : galleryFiles()) {
      const Scene s = loadScene(file);
      std::string degree = "?";
      try {
        degree = std::to_string(compileScene(s).degree);
      } catch (const UserError&) {
        degree = "error";
      }
      std::printf("%-28s %6s  %s\n", s.name.c_str(), degree.c_str(), s.title.c_str());
    }
    return kExitOk;
  }
};

} // namespace

std::unique_ptr<Command> makeListCommand(CLI::App& parent) { return std::make_unique<ListCommand>(parent); }

} // namespace sc::app
