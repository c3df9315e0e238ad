# Writes OUTPUT: a C++ file holding every shader file as a string, so the binary needs no
# installed shader path. Run as: cmake -DOUTPUT=... -DROOT=... -DFILES="a;b" -P embed_shaders.cmake
set(body "// Generated from shaders/ by cmake/embed_shaders.cmake; do not edit.\n#include \"gl/shader_files.h\"\n\nnamespace sc::gl {\n\nconst std::vector<ShaderFile>& shaderFiles() {\n  static const std::vector<ShaderFile> files = {\n")
foreach(f IN LISTS FILES)
  file(READ "${ROOT}/${f}" text)
  string(FIND "${text}" ")SC_GLSL\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${f} contains the raw-string delimiter")
  endif()
  string(APPEND body "      {\"shaders/${f}\", R\"SC_GLSL(${text})SC_GLSL\"},\n")
endforeach()
string(APPEND body "  };\n  return files;\n}\n\n} // namespace sc::gl\n")
file(WRITE "${OUTPUT}.tmp" "${body}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
