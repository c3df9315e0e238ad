// surfcast view [NAME | --formula EXPR | --scene FILE | FILE.jsurf] [--script FILE]
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/scene_options.h"
#include "app/viewer/viewer.h"

#include <cstdlib>

namespace sc::app {
namespace {

class ViewCommand : public Command {
public:
  explicit ViewCommand(CLI::App& parent) {
    m_sub = parent.add_subcommand("view", "Explore a surface in a window (needs a display)");
    m_scene.addTo(*m_sub);
    m_sub->add_option("--script", m_options.script, "Replay timed events from FILE, then quit (tests, demos)");
    m_sub->add_option("--window", m_window, "Window size WxH")->capture_default_str();
  }

  int run() override {
    const auto set = [](const char* name) {
      const char* v = std::getenv(name);
      return v && *v;
    };
    if (!set("DISPLAY") && !set("WAYLAND_DISPLAY"))
      throw UserError{kExitNoRenderer, "no display (DISPLAY is not set): surfcast view needs a window; "
                                       "use surfcast render for headless images"};
    m_options.scene = m_scene.resolve();
    SceneOptions size;
    size.size = m_window;
    size.imageSize(m_options.width, m_options.height);
    return runViewer(m_options);
  }

private:
  SceneOptions m_scene;
  ViewerOptions m_options;
  std::string m_window = "1280x800";
};

} // namespace

std::unique_ptr<Command> makeViewCommand(CLI::App& parent) { return std::make_unique<ViewCommand>(parent); }

} // namespace sc::app
