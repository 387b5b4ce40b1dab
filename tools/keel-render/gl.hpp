// OpenGL 3.3 core entry points (libglvnd's libOpenGL exports every core function; the
// context comes from EGL when headless, SDL2 with a window).
#pragma once
#pragma GCC system_header

#define GL_GLEXT_PROTOTYPES 1
#define GL_GLCOREARB_PROTOTYPES 1
#include <GL/glcorearb.h>
