// The GPU renderer: the frustum form in GLSL (ALGORITHM.md §4-6), two fragment passes.
//
// CPU: G from the formula (core/frustum_form.h), uploaded as a float texture; M, N and their
// derivatives as textures, rebuilt only when the size or degree changes.
// Pass 1 (shaders/column.frag): T_pjk = Σ_i M_pi g_ijk per image column, (d+1)^3 per column.
// Pass 2 (shaders/surface.frag): c_k = Σ_j N_qj T_pjk per pixel, (d+1)^2, the first root,
// the exact normal, shading; color, world position/depth and normal to three float targets.
// Programs are built once per degree bucket (MAX_DEGREE 4, 8, 12, 16, 24, 32, 40) with the
// degree a uniform: loops never unroll, so no compile takes seconds; formula and parameter
// changes only re-upload G.
// Needs a current GL 3.3 core context with the entry points loaded (platform/context.h).
#pragma once

#include "core/frustum_form.h"
#include "gl/objects.h"
#include "gl/program.h"
#include "render/render_types.h"

#include <map>

namespace sc {

class GpuRenderer {
public:
  GpuRenderer();
  // Throws gl::GlError (incl. gl::ShaderError) on GL failures, CameraError for a degenerate
  // camera, std::invalid_argument for sizes out of range.
  RenderResult render(const RenderRequest& request);

  // The MAX_DEGREE a program for degree d is compiled with.
  static int degreeBucket(int d);

private:
  struct Target {
    int width = 0, height = 0;
    gl::Framebuffer fbo;
    gl::Texture color, position, normal;
  };

  gl::Program& program(std::map<int, gl::Program>& cache, const char* fragment, int bucket);
  void uploadBases(int width, int height, int degree);
  void ensureTarget(int width, int height);
  void drawPasses(const RenderRequest& req, const FrustumMap& map, int width, int height, RenderStats& stats);
  void setSurfaceUniforms(gl::Program& p, const RenderRequest& req, const FrustumMap& map, int width, int height);
  void readBack(int width, int height, Image* color, SurfaceBuffers* surface);

  FrustumForm m_form;
  std::map<int, gl::Program> m_columnPrograms, m_surfacePrograms;
  gl::VertexArray m_vao;
  gl::Texture m_g, m_m, m_n, m_t;
  gl::Framebuffer m_columnFbo;
  int m_basisWidth = 0, m_basisHeight = 0, m_basisDegree = -1;
  Target m_target;
  int m_maxTextureSize = 0;
};

} // namespace sc
