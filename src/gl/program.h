// Shader programs assembled from shader files, with glslViewer-grade error reports.
//
// Each stage's source is a list of strings: first "#version", then one "#define NAME VALUE"
// per define, then the target's prelude (shaders/target/core.glsl, or es.glsl in an ES
// context) and each file, each preceded by "#line 1 N" (N = the file's index + 1, the prelude 1). A driver
// message "N:LINE(COL): error" or "N(LINE) : error" therefore names the file and line; the
// report prints file:line, the message, the offending line with two lines of context, the
// GLSL version and the active defines.
#pragma once

#include "gl/gl_api.h"
#include "gl/objects.h"
#include "gl/shader_files.h"

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sc::gl {

inline constexpr const char* kGlslVersion = "330 core";
inline constexpr const char* kGlslVersionDouble = "400 core"; // double precision arithmetic
inline constexpr const char* kGlslVersionEs = "300 es";       // OpenGL ES 3.0, WebGL2 (Api::es)

class ShaderError : public GlError {
public:
  using GlError::GlError;
};

using Defines = std::vector<std::pair<std::string, std::string>>;

struct StageSource {
  GLenum type;                    // GL_VERTEX_SHADER, GL_FRAGMENT_SHADER
  std::vector<std::string> files; // names under shaders/, in order
};

class Program {
public:
  Program() = default;
  // Throws ShaderError with the full report on a compile or link failure.
  static Program build(const std::vector<StageSource>& stages, const Defines& defines,
                       const char* version = kGlslVersion);

  void use() const { gl.UseProgram(m_handle.id()); }
  GLint uniform(const char* name); // -1 if unused (optimised away)
  // Binds the uniform block `name` to binding point `binding`; false if the program has no
  // such (active) block.
  bool bindUniformBlock(const char* name, GLuint binding);
  explicit operator bool() const { return static_cast<bool>(m_handle); }

private:
  ProgramHandle m_handle;
  std::map<std::string, GLint, std::less<>> m_uniforms;
};

// The report for a driver log (exposed for tests): file:line, message, context lines.
std::string describeShaderLog(const std::string& log, const std::vector<const ShaderFile*>& files,
                              const Defines& defines, const char* stage, const char* version = kGlslVersion);

} // namespace sc::gl
