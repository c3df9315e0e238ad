// A GLFW window with an OpenGL 3.3 core context, behind the same GlContext interface as the
// headless backends: for the interactive viewer. Needs a display; headless work never uses it.
#pragma once

#include "platform/context.h"

struct GLFWwindow;

namespace sc::platform {

class GlfwWindow : public GlContext {
public:
  // Opens a window, makes its context current and loads the GL entry points. Throws
  // ContextError ("no display: ...") when there is no display or no 3.3 core context.
  GlfwWindow(int width, int height, const std::string& title);
  ~GlfwWindow() override;
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  std::string backend() const override { return "GLFW window"; }
  GLFWwindow* window() const { return m_window; }
  void swapBuffers();

private:
  bool bind() override;
  void unbind() override;
  GLFWwindow* m_window = nullptr;
};

} // namespace sc::platform
