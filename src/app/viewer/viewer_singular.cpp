// The viewer's singular points (the panel's toggle): the search (core/singular_scene.h) runs in
// a thread for the surface on screen, restarted (the old one stopped) when the formula, a
// parameter or the clip ball changes, so a slider never waits for it; the panel says how far
// it is. The marks are placed and their visibility traced when the view comes to rest, and
// drawn over the picture (hidden while it moves).
#include "app/viewer/viewer_state.h"

#include "core/number_text.h"
#include "core/singular_marks.h"

#include <imgui.h>

#include <atomic>
#include <thread>

namespace sc::app::viewer {

struct SingularJob {
  std::string key;
  std::atomic<bool> cancel{false};
  std::atomic<long long> boxes{0};
  std::atomic<bool> done{false};
  SingularReport report; // once done
  std::string error;     // once done: why there is no report
  std::thread thread;

  ~SingularJob() {
    cancel = true;
    if (thread.joinable()) thread.join();
  }
};

namespace {

// What the search depends on: the first surface's formula and parameters, and the clip volume.
std::string singularKey(const State& s) {
  const Scene scene = currentScene(s);
  std::string key = scene.formula;
  for (const ParameterRange& p : scene.parameters) key += "|" + p.name + "=" + exactDecimal(p.value);
  const ClipVolume& c = scene.clip;
  key += "|" + std::to_string(static_cast<int>(c.shape)) + exactDecimal(c.center.x) + "," + exactDecimal(c.center.y) +
         "," + exactDecimal(c.center.z) + "," + exactDecimal(c.radius) + "," + exactDecimal(c.halfExtent.x) + "," +
         exactDecimal(c.halfExtent.y) + "," + exactDecimal(c.halfExtent.z);
  return key;
}

void start(State& s, const std::string& key) {
  auto job = std::make_shared<SingularJob>();
  job->key = key;
  SingularJob* j = job.get();
  // The thread's own copies of the formula and the clip (the viewer may change both meanwhile).
  job->thread = std::thread([j, bound = s.compiled->bound, tape = s.compiled->tape, clip = currentScene(s).clip] {
    try {
      if (bound.degree < 2) throw std::invalid_argument("a surface of degree 1 has no singular points");
      const expr::ExpansionResult ex = expr::expandDegree(bound.folded, expr::kBatchExpansionBudget);
      if (!ex.complete) throw std::invalid_argument("the formula is too large to expand for the search");
      SingularOptions options;
      options.tape = &tape;
      options.progress = [j](const SingularProgress& at) {
        j->boxes = at.boxes;
        return !j->cancel.load();
      };
      j->report = singularPointsIn(ex.terms, bound.degree, clip, options);
    } catch (const std::exception& e) {
      j->error = e.what();
    }
    j->done = true;
  });
  if (s.singularJob) { // stopped, and joined once it has seen that (no frame waits for it)
    s.singularJob->cancel = true;
    s.retiredSingularJobs.push_back(std::move(s.singularJob));
  }
  s.singularJob = std::move(job);
  s.singularMarks.clear();
  s.singularMarksFor = -1;
}

} // namespace

void updateSingular(State& s) {
  std::erase_if(s.retiredSingularJobs, [](const std::shared_ptr<SingularJob>& j) { return j->done.load(); });
  if (!s.showSingular || !s.compiled) {
    if (s.singularJob) {
      s.singularJob->cancel = true;
      s.retiredSingularJobs.push_back(std::move(s.singularJob));
    }
    s.singularMarks.clear();
    return;
  }
  const std::string key = singularKey(s);
  // A new search for a changed surface or clip ball, unless a few stopped ones still wind down
  // (the expansion is not interruptible): then on a later frame.
  if ((!s.singularJob || s.singularJob->key != key) && s.retiredSingularJobs.size() < 3) start(s, key);
  if (!s.singularJob) return;
  SingularJob& job = *s.singularJob;
  if (!job.done) {
    s.singularStatus = "computing: " + std::to_string(job.boxes.load()) + " boxes so far";
    return;
  }
  if (!job.error.empty()) {
    s.singularStatus = "no search: " + job.error;
    return;
  }
  const std::string summary = job.report.summary();
  if (s.singularStatus != summary) {
    s.singularStatus = summary;
    notify(s, summary);
  }
  // Placed once a render at rest shows the view they are traced in.
  if (!s.refined || s.singularMarksFor == s.rendersDone) return;
  int x, y, w, h;
  viewRect(s, x, y, w, h);
  if (w < 1 || h < 1) return;
  try {
    const RenderRequest req = viewRequest(s, w, h, 1);
    const ImageView view = imageView(req.camera, w, h);
    const FrustumMap map(view.camera, req.clip, view.aspect);
    s.singularMarks = singularMarks(job.report, s.compiled->tape, map, w, h);
  } catch (const CameraError&) {
    s.singularMarks.clear();
  }
  s.singularMarksFor = s.rendersDone;
}

void drawSingularOverlay(const State& s, ImDrawList* list, float x0, float y0) {
  if (!s.showSingular || !s.refined || s.singularMarksFor != s.rendersDone) return;
  const float r = static_cast<float>(singularMarkRadius(s.internalWidth, s.internalHeight));
  const auto colour = [](SingularKind kind, bool curve, float alpha) {
    const glm::vec3 c = singularColor(kind, curve);
    return ImGui::GetColorU32(ImVec4(c.r, c.g, c.b, alpha));
  };
  const ImU32 dark = ImGui::GetColorU32(ImVec4(0.05f, 0.05f, 0.05f, 1.0f));
  for (const SingularMark& m : s.singularMarks) {
    const ImVec2 at(x0 + static_cast<float>(m.x), y0 + static_cast<float>(m.y));
    if (m.curve) {
      list->AddRectFilled(at, ImVec2(at.x + 1, at.y + 1), colour(m.kind, true, m.visible ? 1.0f : 0.35f));
    } else if (m.visible) {
      list->AddCircleFilled(at, r + 1.0f, dark);
      list->AddCircleFilled(at, r, colour(m.kind, false, 1.0f));
    } else {
      list->AddCircle(at, r, dark, 0, 3.0f);
      list->AddCircle(at, r, colour(m.kind, false, 1.0f), 0, 1.5f);
    }
  }
}

} // namespace sc::app::viewer
