#include "app/frame_sequence.h"

#include "app/exit_codes.h"

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace sc::app {
namespace {

bool parseInt(const std::string& s, int& out) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  out = std::stoi(s);
  return true;
}

bool parseDouble(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(out);
}

} // namespace

FrameSequence::FrameSequence(const SequenceOptions& o, const std::string& pattern) : m_options(o) {
  m_total = o.turntable > 0 ? o.turntable : o.count;
  if (m_total < 1) throw UserError{kExitBadInput, "--count and --turntable need at least 1 frame"};
  if (!o.animate.empty()) {
    const std::size_t eq = o.animate.find('='), colon = o.animate.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || eq == 0 || colon == std::string::npos ||
        !parseDouble(o.animate.substr(eq + 1, colon - eq - 1), m_from) ||
        !parseDouble(o.animate.substr(colon + 1), m_to))
      throw UserError{kExitBadInput, "--animate '" + o.animate + "': expected PARAM=FROM:TO, e.g. a=0:2"};
    m_parameter = o.animate.substr(0, eq);
  }
  m_last = m_total - 1;
  if (!o.frames.empty()) {
    const std::size_t dash = o.frames.find('-');
    int a = 0, b = 0;
    const bool ok = dash == std::string::npos
                        ? parseInt(o.frames, a) && (b = a, true)
                        : parseInt(o.frames.substr(0, dash), a) && parseInt(o.frames.substr(dash + 1), b);
    if (!ok || a > b || b >= m_total)
      throw UserError{kExitBadInput,
                      "--frames '" + o.frames + "': expected A-B with 0 <= A <= B < " + std::to_string(m_total)};
    m_first = a;
    m_last = b;
  }
  const std::size_t hash = pattern.find('#');
  if (hash != std::string::npos) {
    std::size_t end = hash;
    while (end < pattern.size() && pattern[end] == '#') ++end;
    m_prefix = pattern.substr(0, hash);
    m_suffix = pattern.substr(end);
    m_digits = static_cast<int>(end - hash);
  } else {
    const std::size_t dot = pattern.rfind('.');
    m_prefix = pattern.substr(0, dot) + "_";
    m_suffix = dot == std::string::npos ? "" : pattern.substr(dot);
  }
}

std::string FrameSequence::path(int frame) const {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%0*d", m_digits, frame);
  return m_prefix + digits + m_suffix;
}

Scene FrameSequence::frameScene(const Scene& base, int frame) const {
  Scene s = base;
  const Camera cam = s.effectiveCamera();
  s.camera = m_options.turntable > 0 ? turnedAboutUp(cam, static_cast<double>(frame) / m_total) : cam;
  if (!m_parameter.empty()) {
    const double t = m_total > 1 ? static_cast<double>(frame) / (m_total - 1) : 0.0;
    s.setParameter(m_parameter, m_from + t * (m_to - m_from));
  }
  return s;
}

ProgressBar::ProgressBar(int total) : m_total(total), m_enabled(isatty(STDERR_FILENO) != 0) {}

void ProgressBar::update(int done, double secondsPerFrame) {
  if (!m_enabled) return;
  constexpr int kWidth = 30;
  const int filled = m_total > 0 ? kWidth * done / m_total : kWidth;
  std::fprintf(stderr, "\r[%.*s%.*s] %d/%d frames, %.2f s/frame, %.0f s left ", filled,
               "##############################", kWidth - filled, "..............................", done, m_total,
               secondsPerFrame, secondsPerFrame * (m_total - done));
  std::fflush(stderr);
}

ProgressBar::~ProgressBar() {
  if (m_enabled) std::fprintf(stderr, "\n");
}

} // namespace sc::app
