// The GPU renderer's per-frame choices, apart from its passes and GL-free (unit-tested in
// tests/frame_plan_test.cpp): in which precision a frame is certified, whether its programs carry
// a bound per coefficient, and whether root.frag searches the band windows' halves alone.
// GpuRenderer asks beginFrame for a frame's choices, draws what they say, and hands the frame's
// counts to endFrame, which the next frames' choices weigh.
#pragma once

namespace sc {

// The shaders' working precision (shaders/lib/precision.glsl). Auto: certified at every degree
// (lib/certified_root.glsl; the rays it cannot decide are redone by the CPU's certified double
// and double-double trace), in float, or in double where the GL has fp64 and it is as fast as
// float (software rasterizers); Float: plain float, Double: plain double (GLSL 4.00), both
// uncertified, for comparison and benchmarks.
enum class GpuPrecision { Auto, Float, Double };

// What a frame's choices depend on.
struct FrameRequest {
  bool frameOfSequence = false; // RenderRequest::frameOfSequence: a turntable's, an animation's, the viewer's
  bool compositing = false;     // several or translucent surfaces (their own passes)
  int degree = 1;
  // The scene, by what it draws: the formula's values at two points (a formula's address may be
  // reused by the next one), the degree and the sizes. A new one starts the choices afresh.
  struct Key {
    double probe0 = 0.0, probe1 = 0.0;
    int degree = -1, width = 0, height = 0, supersampling = 0;
    bool operator==(const Key&) const = default;
  } scene;
};

// What endFrame weighs: the rays the CPU redid, and those decided on the halves of their band
// window after the whole (RenderStats::repaired, halves), of width x height.
struct FrameCounts {
  long long repaired = 0, halves = 0;
  int width = 0, height = 0;
};

class CertifiedFramePlan {
public:
  // Every degree (40): with the halves in double-double from degree 32 (column_bands.h,
  // kHalvesInDoubleDoubleFrom) the bound per coefficient decides more rays than one for all at
  // 38-40 too, in less time (docs/benchmarks.md, "High degrees: the halves in double-double").
  static constexpr int kLocalBoundsMaxDegree = 40;
  // root.frag says why the halves alone from degree 13.
  static constexpr int kHalvesFirstMinDegree = 13;

  // fastDouble: the GL has fp64 as fast as float (a software rasterizer).
  CertifiedFramePlan(GpuPrecision precision, bool fastDouble) : m_precision(precision), m_fastDouble(fastDouble) {}

  // A frame begins: its precision and whether it searches the halves alone.
  void beginFrame(const FrameRequest& frame);
  // From this degree a certified frame is float whatever fp64 offers: the double path takes one
  // bound for all coefficients (localBounds is float's), and from here on it leaves the CPU a
  // share of the rays that grows with the degree where float leaves almost none
  // (docs/benchmarks.md, "Behind the code").
  static constexpr int kFloatFromDegree = 26;

  // Auto, zoomed in (a view whose bands are deep even on half the depth) or from
  // kFloatFromDegree: this frame in certified float, whatever fp64 offers; the double path has
  // no local form, and there it redoes more rays than float does (docs/benchmarks.md, "Deep
  // zoom").
  bool prefersFloat(int degree, bool deepView) const;
  void preferFloat() { m_frameDouble = false; }
  // The frame's counts (after its repair); counted only where countsHalves says.
  void endFrame(const FrameCounts& counts);

  bool certified() const { return m_precision == GpuPrecision::Auto; }
  // Whether degree d renders in double (Auto: this frame's choice).
  bool usesDouble() const;
  // Whether the certified programs of degree d carry a bound per coefficient (LOCAL_BOUNDS).
  bool localBounds(int d) const { return !usesDouble() && d <= kLocalBoundsMaxDegree; }
  // Whether root.frag searches the halves without trying the whole (HALVES_FIRST): from degree 13
  // always, below it in the frames beginFrame picks.
  bool halvesFirst(int d) const { return localBounds(d) && (d >= kHalvesFirstMinDegree || m_frameHalvesFirst); }
  // Whether this frame's rays decided on the halves are to be counted (FrameCounts::halves):
  // where the next frames weigh them, or always if setCountHalves.
  bool countsHalves() const;
  void setCountHalves(bool on) { m_countHalves = on; }

private:
  // Whether the precision's choice applies to the frame (certified, fast fp64, one surface, a
  // frame of a sequence); elsewhere a frame is in double where the GL has fast fp64.
  bool weighsPrecision(const FrameRequest& frame) const;
  // Whether the halves' choice applies (certified float below degree 13, a frame of a sequence).
  bool adaptsHalves(const FrameRequest& frame) const;
  void enterScene(const FrameRequest& frame);

  GpuPrecision m_precision;
  bool m_fastDouble;
  bool m_countHalves = false;
  FrameRequest m_frame; // the frame begun last
  FrameRequest::Key m_scene;
  int m_sceneFrames = 0;       // frames of m_scene so far
  bool m_frameDouble = true;   // this frame certified in double (with fast fp64)
  int m_doubleFrames = 0;      // frames left in double before float is tried again
  bool m_frameHalvesFirst = false;
  int m_halvesFirstFrames = 0; // frames left on the halves alone before the whole is tried again
};

} // namespace sc
