// The GL context keel-render draws with: headless (EGL on Mesa's surfaceless platform,
// llvmpipe when there is no GPU, into a framebuffer object) or a desktop window (SDL2).
#pragma once

#include <memory>
#include <string>

namespace keel::render {

class Context {
 public:
  virtual ~Context() = default;
  // Binds the framebuffer to draw the frame into (the FBO headless, 0 in a window).
  virtual void begin_frame() = 0;
  // Shows the frame (window) or finishes it (headless).
  virtual void end_frame() = 0;
  // false once the window was closed (headless: always true).
  virtual bool poll() = 0;
  [[nodiscard]] virtual int width() const = 0;
  [[nodiscard]] virtual int height() const = 0;
  [[nodiscard]] virtual std::string renderer() const = 0;  // GL_RENDERER
};

std::unique_ptr<Context> make_headless(int width, int height, std::string& error);
std::unique_ptr<Context> make_window(int width, int height, const std::string& title, std::string& error);

}  // namespace keel::render
