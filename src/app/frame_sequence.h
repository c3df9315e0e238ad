// Numbered frame sequences: a turntable (the camera once around the target's up axis) and/or a
// parameter animated from one value to another, split into ranges for job schedulers.
//
//   --turntable N          N frames of a full turn (frame f at angle 2π f / N)
//   --animate P=FROM:TO    P from FROM (first frame) to TO (last frame), linearly
//   --count N              frames of an animation without --turntable (default 60)
//   --frames A-B           only frames A..B (0-based, inclusive)
// Output names: the run of '#' in -o (frame_####.png) is the zero-padded frame number; without
// one, _#### goes before the extension.
#pragma once

#include "core/scene.h"

#include <string>

namespace sc::app {

struct SequenceOptions {
  int turntable = 0;
  std::string animate; // P=FROM:TO
  int count = 60;
  std::string frames; // A-B
  bool overwrite = false;

  bool active() const { return turntable > 0 || !animate.empty(); }
};

class FrameSequence {
public:
  // Throws UserError for malformed --animate or --frames.
  FrameSequence(const SequenceOptions& options, const std::string& outputPattern);

  int total() const { return m_total; }
  int first() const { return m_first; }
  int last() const { return m_last; }
  std::string path(int frame) const;
  Scene frameScene(const Scene& base, int frame) const;
  // The parameter --animate names ("" without --animate).
  const std::string& parameter() const { return m_parameter; }

private:
  SequenceOptions m_options;
  std::string m_prefix, m_suffix;
  int m_digits = 4;
  int m_total = 1, m_first = 0, m_last = 0;
  std::string m_parameter;
  double m_from = 0, m_to = 0;
};

// A one-line progress bar on stderr (only when stderr is a terminal).
class ProgressBar {
public:
  explicit ProgressBar(int total);
  void update(int done, double secondsPerFrame);
  ~ProgressBar();

private:
  int m_total;
  bool m_enabled;
};

} // namespace sc::app
