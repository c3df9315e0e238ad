// Timed event scripts for the viewer (surfcast view --script FILE): one command per line,
//   wait SECONDS | drag DX DY | pan DX DY | wheel STEPS [X Y] | doubleclick X Y | formula TEXT
//   | param NAME VALUE
//   range NAME MIN MAX | key R|S|F|SPACE|PAGEUP|PAGEDOWN | size W H | screenshot PATH
//   | windowshot PATH | load SCENE.toml|.jsurf | save SCENE.toml | gallery (opens the gallery
//   section) | singular on|off|wait | quit
// '#' starts a comment. Each command runs on its own frame; the view refines between them only
// when a wait gives it time, as it would for a person.
#include "app/exit_codes.h"
#include "app/viewer/viewer_state.h"

#include <GLFW/glfw3.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace sc::app::viewer {
namespace {

double number(const ScriptEvent& e, std::size_t i) {
  if (i >= e.args.size())
    throw UserError{kExitBadInput,
                    "script line " + std::to_string(e.line) + ": " + e.command + " needs more arguments"};
  char* end = nullptr;
  const double v = std::strtod(e.args[i].c_str(), &end);
  if (end == e.args[i].c_str() || *end != '\0')
    throw UserError{kExitBadInput, "script line " + std::to_string(e.line) + ": '" + e.args[i] + "' is not a number"};
  return v;
}

std::string rest(const ScriptEvent& e, std::size_t from) {
  std::string out;
  for (std::size_t i = from; i < e.args.size(); ++i) out += (i > from ? " " : "") + e.args[i];
  return out;
}

} // namespace

std::vector<ScriptEvent> loadScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UserError{kExitIo, "cannot read script " + path};
  static const std::set<std::string> kCommands{"wait",  "drag",    "pan",  "wheel",      "formula",    "param",
                                               "range", "key",     "size", "screenshot", "windowshot", "load",
                                               "save",  "gallery", "quit", "surface", "doubleclick", "singular"};
  std::vector<ScriptEvent> events;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    ScriptEvent e;
    e.line = n;
    if (!(words >> e.command)) continue;
    if (!kCommands.count(e.command))
      throw UserError{kExitBadInput, path + ":" + std::to_string(n) + ": unknown script command '" + e.command + "'"};
    for (std::string w; words >> w;) e.args.push_back(w);
    events.push_back(e);
  }
  return events;
}

void runScript(State& s) {
  if (Clock::now() < s.scriptWaitUntil) return;
  if (s.scriptNext >= s.script.size()) {
    s.quit = true;
    return;
  }
  const ScriptEvent& e = s.script[s.scriptNext++];
  int x, y, w, h;
  viewRect(s, x, y, w, h);
  if (e.command == "wait") {
    s.scriptWaitUntil = Clock::now() + std::chrono::milliseconds(static_cast<long>(1000 * number(e, 0)));
  } else if (e.command == "drag") {
    s.orbit.rotate(number(e, 0), number(e, 1), h);
    s.changed();
  } else if (e.command == "pan") {
    s.orbit.pan(number(e, 0), number(e, 1), h);
    s.changed();
  } else if (e.command == "wheel") { // wheel STEPS [X Y]: toward the surface at view pixel (X, Y)
    if (e.args.size() >= 3) zoomToward(s, number(e, 1) / std::max(1, w), number(e, 2) / std::max(1, h), number(e, 0));
    else {
      s.orbit.zoom(number(e, 0));
      s.changed();
    }
  } else if (e.command == "doubleclick") { // doubleclick X Y: centre on the surface there
    recentreOn(s, number(e, 0) / std::max(1, w), number(e, 1) / std::max(1, h));
  } else if (e.command == "formula") {
    s.formulaText = rest(e, 0);
    applyFormula(s, s.formulaText);
  } else if (e.command == "param") {
    setParameter(s, e.args.empty() ? "" : e.args[0], number(e, 1));
  } else if (e.command == "range") {
    setParameterRange(s, e.args.empty() ? "" : e.args[0], number(e, 1), number(e, 2));
  } else if (e.command == "load") {
    loadSceneFileIntoViewer(s, rest(e, 0));
  } else if (e.command == "save") {
    saveSceneFile(s, rest(e, 0));
  } else if (e.command == "key") {
    const std::string k = e.args.empty() ? "" : e.args[0];
    if (k == "R") {
      s.orbit.reset(s.scene.effectiveCamera(), s.scene.clip.radius, s.scene.clip.center);
      s.changed();
    } else if (k == "F") {
      s.overlay = !s.overlay;
    } else if (k == "SPACE") {
      s.animation.playing = !s.animation.playing && !s.scene.parametersOf(s.selected).empty();
    } else if (k == "S") {
      takeScreenshot(s, "surfcast-view-script.png");
    } else if (k == "PAGEDOWN" || k == "PAGEUP") {
      stepGallery(s, k == "PAGEDOWN" ? 1 : -1);
    }
  } else if (e.command == "size") {
    glfwSetWindowSize(s.window->window(), static_cast<int>(number(e, 0)), static_cast<int>(number(e, 1)));
    s.changed();
  } else if (e.command == "screenshot") {
    takeScreenshot(s, e.args.empty() ? "surfcast-view-script.png" : e.args[0]);
  } else if (e.command == "gallery") {
    s.showGallery = true;
  } else if (e.command == "windowshot") {
    s.pendingWindowShot = e.args.empty() ? "surfcast-window.png" : e.args[0];
  } else if (e.command ==
             "surface") { // surface add | remove N | select N | hide N | show N | opacity N A | lines on|off
    const std::string what = e.args.empty() ? "" : e.args[0];
    const int n = e.args.size() > 1 ? static_cast<int>(number(e, 1)) - 1 : s.selected;
    if (what == "add") addSurface(s);
    else if (what == "remove") removeSurface(s, n);
    else if (what == "select") selectSurface(s, n);
    else if (what == "hide" || what == "show") setSurfaceVisible(s, n, what == "show");
    else if (what == "opacity") setSurfaceOpacity(s, n, number(e, 2));
    else if (what == "lines") {
      s.scene.intersectionLines = e.args.size() > 1 && e.args[1] == "on";
      s.changed();
    } else
      notify(s, "script line " + std::to_string(e.line) +
                    ": surface add|remove N|select N|hide N|show N|opacity N A|lines on|off");
  } else if (e.command == "singular") { // singular on | off | wait (until the search is done)
    const std::string what = e.args.empty() ? "" : e.args[0];
    if (what == "on" || what == "off") {
      s.showSingular = what == "on";
      s.singularStatus.clear();
    } else if (what == "wait") {
      if (s.showSingular && s.singularStatus.find("singular points") == std::string::npos &&
          s.singularStatus.find("no search") == std::string::npos)
        --s.scriptNext; // again on the next frame
    } else {
      notify(s, "script line " + std::to_string(e.line) + ": singular on|off|wait");
    }
  } else if (e.command == "quit") {
    s.quit = true;
  }
}

} // namespace sc::app::viewer
