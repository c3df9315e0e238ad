#include "platform/glfw_context.h"

#include <GLFW/glfw3.h>

namespace sc::platform {
namespace {

std::string g_lastError; // GLFW reports errors through a callback; kept for the message

void onError(int, const char* description) { g_lastError = description ? description : "unknown GLFW error"; }

gl::ProcAddress glfwProc(const char* name) { return reinterpret_cast<gl::ProcAddress>(glfwGetProcAddress(name)); }

} // namespace

GlfwWindow::GlfwWindow(int width, int height, const std::string& title) {
  glfwSetErrorCallback(onError);
  if (!glfwInit()) throw ContextError("no display: " + g_lastError + "; use surfcast render for headless images");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  m_window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!m_window) {
    glfwTerminate();
    throw ContextError("no OpenGL 3.3 core window: " + g_lastError);
  }
  glfwMakeContextCurrent(m_window);
  const std::string missing = loadEntryPoints(glfwProc);
  if (!missing.empty()) {
    glfwDestroyWindow(m_window);
    glfwTerminate();
    throw ContextError("GL entry point " + missing + " missing in the window's context");
  }
}

GlfwWindow::~GlfwWindow() {
  glfwDestroyWindow(m_window);
  glfwTerminate();
}

void GlfwWindow::swapBuffers() { glfwSwapBuffers(m_window); }

bool GlfwWindow::bind() {
  glfwMakeContextCurrent(m_window);
  return glfwGetCurrentContext() == m_window;
}

void GlfwWindow::unbind() {
  if (glfwGetCurrentContext() == m_window) glfwMakeContextCurrent(nullptr);
}

} // namespace sc::platform
