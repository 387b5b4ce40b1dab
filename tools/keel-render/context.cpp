#include "tools/keel-render/context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <SDL2/SDL.h>

#include "tools/keel-render/gl.hpp"

namespace keel::render {
namespace {

std::string gl_renderer() {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + " / " + (v ? v : "?");
}

class Headless final : public Context {
 public:
  ~Headless() override {
    if (dpy_ != EGL_NO_DISPLAY) {
      if (fbo_) {
        glDeleteFramebuffers(1, &fbo_);
        glDeleteRenderbuffers(2, rb_);
      }
      eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, ctx_);
      eglTerminate(dpy_);
    }
  }
  bool open(int w, int h, std::string& error) {
    w_ = w;
    h_ = h;
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display == nullptr) {
      error = "EGL: no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)";
      return false;
    }
    dpy_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy_ == EGL_NO_DISPLAY || eglInitialize(dpy_, &major, &minor) != EGL_TRUE) {
      error = "EGL: cannot open Mesa's surfaceless display (libegl-mesa0, libgl1-mesa-dri)";
      dpy_ = EGL_NO_DISPLAY;
      return false;
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
      error = "EGL: no desktop OpenGL API";
      return false;
    }
    const EGLint attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    ctx_ = eglCreateContext(dpy_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attrs);
    if (ctx_ == EGL_NO_CONTEXT || eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_) != EGL_TRUE) {
      error = "EGL: cannot create an OpenGL 3.3 core context without a surface";
      return false;
    }
    glGenFramebuffers(1, &fbo_);
    glGenRenderbuffers(2, rb_);
    glBindRenderbuffer(GL_RENDERBUFFER, rb_[0]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, rb_[1]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_[0]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, rb_[1]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      error = "GL: incomplete framebuffer object";
      return false;
    }
    return true;
  }
  void begin_frame() override { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }
  void end_frame() override { glFinish(); }
  bool poll() override { return true; }
  [[nodiscard]] int width() const override { return w_; }
  [[nodiscard]] int height() const override { return h_; }
  [[nodiscard]] std::string renderer() const override { return gl_renderer(); }

 private:
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  GLuint fbo_ = 0;
  GLuint rb_[2] = {0, 0};
  int w_ = 0, h_ = 0;
};

class Window final : public Context {
 public:
  ~Window() override {
    if (gl_) SDL_GL_DeleteContext(gl_);
    if (win_) SDL_DestroyWindow(win_);
    SDL_Quit();
  }
  bool open(int w, int h, const std::string& title, std::string& error) {
    if (SDL_Init(SDL_INIT_VIDEO) != 0) {
      error = std::string("SDL: ") + SDL_GetError() + " (no display? use --screenshot for headless rendering)";
      return false;
    }
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
    SDL_GL_SetAttribute(SDL_GL_DEPTH_SIZE, 24);
    SDL_GL_SetAttribute(SDL_GL_STENCIL_SIZE, 8);
    SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
    win_ = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, w, h,
                            SDL_WINDOW_OPENGL | SDL_WINDOW_RESIZABLE);
    if (win_ == nullptr || (gl_ = SDL_GL_CreateContext(win_)) == nullptr) {
      error = std::string("SDL: ") + SDL_GetError();
      return false;
    }
    SDL_GL_SetSwapInterval(1);
    w_ = w;
    h_ = h;
    return true;
  }
  void begin_frame() override {
    SDL_GL_GetDrawableSize(win_, &w_, &h_);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  void end_frame() override { SDL_GL_SwapWindow(win_); }
  bool poll() override {
    SDL_Event e;
    while (SDL_PollEvent(&e) != 0) {
      if (e.type == SDL_QUIT) return false;
      if (e.type == SDL_KEYDOWN && (e.key.keysym.sym == SDLK_ESCAPE || e.key.keysym.sym == SDLK_q)) return false;
    }
    return true;
  }
  [[nodiscard]] int width() const override { return w_; }
  [[nodiscard]] int height() const override { return h_; }
  [[nodiscard]] std::string renderer() const override { return gl_renderer(); }

 private:
  SDL_Window* win_ = nullptr;
  SDL_GLContext gl_ = nullptr;
  int w_ = 0, h_ = 0;
};

}  // namespace

std::unique_ptr<Context> make_headless(int width, int height, std::string& error) {
  auto c = std::make_unique<Headless>();
  if (!c->open(width, height, error)) return nullptr;
  return c;
}

std::unique_ptr<Context> make_window(int width, int height, const std::string& title, std::string& error) {
  auto c = std::make_unique<Window>();
  if (!c->open(width, height, title, error)) return nullptr;
  return c;
}

}  // namespace keel::render
