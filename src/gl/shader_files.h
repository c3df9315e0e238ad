// The shader files of shaders/, embedded at build time (cmake/embed_shaders.cmake).
#pragma once

#include <string>
#include <vector>

namespace sc::gl {

struct ShaderFile {
  std::string name; // "shaders/lib/bernstein.glsl"
  std::string text;
};

const std::vector<ShaderFile>& shaderFiles();

// The file named "shaders/NAME"; throws std::out_of_range if there is none.
const ShaderFile& shaderFile(const std::string& name);

} // namespace sc::gl
