#include "gl/program.h"

#include <ostream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace sc::gl {

const ShaderFile& shaderFile(const std::string& name) {
  for (const ShaderFile& f : shaderFiles())
    if (f.name == "shaders/" + name) return f;
  throw std::out_of_range("no embedded shader file shaders/" + name);
}

namespace {

std::string lineOf(const std::string& text, int line) {
  std::istringstream in(text);
  std::string s;
  for (int i = 1; std::getline(in, s); ++i)
    if (i == line) return s;
  return "";
}

std::string infoLog(GLuint object, bool program) {
  GLint length = 0;
  if (program) gl.GetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  else gl.GetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  if (program) gl.GetProgramInfoLog(object, length, nullptr, log.data());
  else gl.GetShaderInfoLog(object, length, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

const char* stageName(GLenum type) { return type == GL_VERTEX_SHADER ? "vertex" : "fragment"; }

// The offending line with two lines of context either side.
void printContext(std::ostream& out, const ShaderFile& f, int lineNo) {
  for (int l = std::max(1, lineNo - 2); l <= lineNo + 2; ++l) {
    const std::string text = lineOf(f.text, l);
    if (text.empty() && l > lineNo) break;
    out << (l == lineNo ? "  > " : "    ") << l << " | " << text << "\n";
  }
}

// Where a message the driver placed in no file (source string 0, the preamble) names an
// identifier: Mesa 22.3 reports "initializer of const variable `k' must be a constant
// expression" at 0:LINE, the right line of an unknown file. The file whose line `lineNo` has
// that identifier as a whole word, else the first line of any file that has it, as (file
// index, line); (-1, lineNo) when the message quotes none or no file has it. Line comments
// do not count.
std::pair<int, int> lineNaming(const std::string& message, int lineNo, const std::vector<const ShaderFile*>& files) {
  static const std::regex kQuoted(R"([`'"]([A-Za-z_][A-Za-z0-9_]*)')");
  std::smatch q;
  if (!std::regex_search(message, q, kQuoted)) return {-1, lineNo};
  const std::regex word("\\b" + q[1].str() + "\\b");
  const auto names = [&](const std::string& text) { return std::regex_search(text.substr(0, text.find("//")), word); };
  for (std::size_t i = 0; i < files.size(); ++i)
    if (names(lineOf(files[i]->text, lineNo))) return {static_cast<int>(i), lineNo};
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::istringstream in(files[i]->text);
    std::string text;
    for (int l = 1; std::getline(in, text); ++l)
      if (names(text)) return {static_cast<int>(i), l};
  }
  return {-1, lineNo};
}

} // namespace

std::string describeShaderLog(const std::string& log, const std::vector<const ShaderFile*>& files,
                              const Defines& defines, const char* stage, const char* version) {
  // Mesa: "3:41(7): error: ..."; NVIDIA: "3(41) : error C1008: ..."; ANGLE (browsers):
  // "ERROR: 3:41: ...".
  static const std::regex kLocation(R"(^\s*(?:ERROR:\s*|WARNING:\s*)?(\d+)[:(](\d+)\)?(?:\(\d+\))?\s*:?\s*(.*)$)");
  std::ostringstream out;
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_match(line, m, kLocation)) {
      out << line << "\n";
      continue;
    }
    int fileIndex = std::stoi(m[1]) - 1;
    int lineNo = std::stoi(m[2]);
    const std::string message = m[3];
    std::string note;
    if (fileIndex < 0) { // in no file: the line that names what it quotes
      std::tie(fileIndex, lineNo) = lineNaming(message, lineNo, files);
      note = " (the driver named no file: the line that names it)";
    }
    if (fileIndex < 0 || fileIndex >= static_cast<int>(files.size())) {
      out << "(" << stage << " shader preamble: #version and the defines below) " << message << "\n";
      continue;
    }
    const ShaderFile& f = *files[static_cast<std::size_t>(fileIndex)];
    out << f.name << ":" << lineNo << ": " << message << note << "\n";
    printContext(out, f, lineNo);
  }
  out << "GLSL " << version << ", " << stage << " shader; defines:";
  for (const auto& [k, v] : defines) out << " " << k << "=" << v;
  return out.str();
}

Program Program::build(const std::vector<StageSource>& stages, const Defines& defines, const char* version) {
  if (gl.es) version = kGlslVersionEs; // no fp64 there: the caller asked for float
  Program p;
  p.m_handle = ProgramHandle::create();
  std::vector<GLuint> shaders;
  for (const StageSource& stage : stages) {
    std::vector<const ShaderFile*> files;
    std::vector<std::string> strings{std::string("#version ") + version + "\n"};
    for (const auto& [k, v] : defines) strings.back() += "#define " + k + " " + v + "\n";
    std::vector<std::string> names{gl.es ? "target/es.glsl" : "target/core.glsl"};
    names.insert(names.end(), stage.files.begin(), stage.files.end());
    for (std::size_t i = 0; i < names.size(); ++i) {
      files.push_back(&shaderFile(names[i]));
      strings.push_back("#line 1 " + std::to_string(i + 1) + "\n" + files.back()->text + "\n");
    }
    std::vector<const GLchar*> ptrs;
    for (const std::string& s : strings) ptrs.push_back(s.c_str());
    const GLuint shader = gl.CreateShader(stage.type);
    gl.ShaderSource(shader, static_cast<GLsizei>(ptrs.size()), ptrs.data(), nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      const std::string report =
          describeShaderLog(infoLog(shader, false), files, defines, stageName(stage.type), version);
      gl.DeleteShader(shader);
      for (GLuint s : shaders) gl.DeleteShader(s);
      throw ShaderError("shader compile failed:\n" + report);
    }
    gl.AttachShader(p.m_handle.id(), shader);
    shaders.push_back(shader);
  }
  gl.LinkProgram(p.m_handle.id());
  for (GLuint s : shaders) gl.DeleteShader(s);
  GLint linked = 0;
  gl.GetProgramiv(p.m_handle.id(), GL_LINK_STATUS, &linked);
  if (!linked) throw ShaderError("shader link failed:\n" + infoLog(p.m_handle.id(), true));
  return p;
}

bool Program::bindUniformBlock(const char* name, GLuint binding) {
  const GLuint index = gl.GetUniformBlockIndex(m_handle.id(), name);
  if (index == GL_INVALID_INDEX) return false;
  gl.UniformBlockBinding(m_handle.id(), index, binding);
  return true;
}

GLint Program::uniform(const char* name) {
  const auto it = m_uniforms.find(name);
  if (it != m_uniforms.end()) return it->second;
  const GLint loc = gl.GetUniformLocation(m_handle.id(), name);
  m_uniforms.emplace(name, loc);
  return loc;
}

} // namespace sc::gl
