#include "tools/keel-render/scene.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tools/keel-render/gl.hpp"
#include "tools/keel-render/image.hpp"

namespace keel::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kEarthRadiusM = 6371000.0;
constexpr double kFarRadiusM = 80000.0;

using Mat4 = Eigen::Matrix4f;
using Vec3f = Eigen::Vector3f;

// GL world: x east, y up, z south (-north), metres, relative to the own ship's horizontal
// position (floats stay precise near the eye).
Vec3f to_gl(double n, double e, double d) {
  return {static_cast<float>(e), static_cast<float>(-d), static_cast<float>(-n)};
}

Mat4 perspective(double fovy_rad, double aspect, double znear, double zfar) {
  const double f = 1.0 / std::tan(fovy_rad / 2.0);
  Mat4 m = Mat4::Zero();
  m(0, 0) = static_cast<float>(f / aspect);
  m(1, 1) = static_cast<float>(f);
  m(2, 2) = static_cast<float>((zfar + znear) / (znear - zfar));
  m(2, 3) = static_cast<float>(2.0 * zfar * znear / (znear - zfar));
  m(3, 2) = -1.0f;
  return m;
}

Mat4 look_dir(const Vec3f& eye, const Vec3f& fwd_in) {
  const Vec3f f = fwd_in.normalized();
  Vec3f up(0, 1, 0);
  if (std::fabs(f.dot(up)) > 0.999f) up = Vec3f(0, 0, -1);
  const Vec3f s = f.cross(up).normalized();
  const Vec3f u = s.cross(f);
  Mat4 m = Mat4::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

// Body (x fwd, y stbd, z down) -> NED rotation, Euler z-y-x.
Eigen::Matrix3d r_ned_body(const Pose& p) {
  return (Eigen::AngleAxisd(p.heading_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(p.pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(p.roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Model matrix: body coordinates -> GL world (relative to origin n0, e0).
Mat4 model_of(const Pose& p, double n0, double e0) {
  Eigen::Matrix3d ned_to_gl;
  ned_to_gl << 0, 1, 0, 0, 0, -1, -1, 0, 0;
  const Eigen::Matrix3d r = ned_to_gl * r_ned_body(p);
  Mat4 m = Mat4::Identity();
  m.block<3, 3>(0, 0) = r.cast<float>();
  m.block<3, 1>(0, 3) = to_gl(p.north_m - n0, p.east_m - e0, p.depth_m);
  return m;
}

const char* const kCommon = R"GLSL(
#version 330 core
uniform vec3 u_eye;
uniform float u_eye_under;
uniform float u_eye_depth;
uniform vec3 u_sun;
const float kEarthR = 6371000.0;
const float kWaterVis = 40.0;
const float kAirVis = 22000.0;
// ls: log2 of the cosine between d and the sun (the sun's terms are powers of it: one log2).
vec3 sky_l(vec3 d, float ls) {
  float el = clamp(d.y, 0.0, 1.0);
  vec3 c = mix(vec3(0.72, 0.80, 0.88), vec3(0.20, 0.40, 0.78), pow(el, 0.45));
  return c + vec3(1.0, 0.9, 0.7) * (exp2(800.0 * ls) * 4.0 + exp2(12.0 * ls) * 0.12);
}
float log2_sun(vec3 d) { return log2(max(dot(d, u_sun), 1e-30)); }
vec3 sky(vec3 d) { return sky_l(d, log2_sun(d)); }
vec3 haze() { return vec3(0.68, 0.76, 0.84); }
vec3 water_fog(float depth) { return vec3(0.05, 0.28, 0.36) * exp(-max(depth, 0.0) / 45.0); }
vec3 fog_air(vec3 c, float dist) { return mix(haze(), c, exp(-dist / kAirVis)); }
vec3 fog_water(vec3 c, float dist) { return mix(water_fog(u_eye_depth), c, exp(-dist / kWaterVis)); }
)GLSL";

const char* const kSeaVs = R"GLSL(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_vp;
out vec3 v_pos;
out vec3 v_n;
void main() {
  vec3 p = a_pos;
  vec2 d = p.xz - u_eye.xz;
  p.y -= dot(d, d) / (2.0 * kEarthR);  // the earth's curvature: the horizon dips
  v_pos = p;
  v_n = a_normal;
  gl_Position = u_vp * vec4(p, 1.0);
}
)GLSL";

// The wave carpets: the wave model evaluated here, per vertex, from the same component list
// as dynamics::WaveField (amplitude, wavenumber vector, phase): the CPU passes each
// component's phase at the carpet's centre and this frame's time, reduced in double
// (Renderer::Impl::wave_uniforms), so the shader's sums are over small local arguments and
// float is precise to far below a pixel. Heights need not be bit-identical to the kernel's
// (keel-render --probe is); they are the same sum, every component at every vertex (the
// geometric rings are the level of detail). It was computed on the CPU in double with the
// kernel's own sin/cos, 8 321 vertices x 64 components every frame: 42 % of the frame's CPU.
const char* const kCarpetVs = R"GLSL(
layout(location = 0) in vec3 a_pos;   // x east, z south, metres from the carpet's centre
layout(location = 1) in vec3 a_attr;  // x: fade to flat (1 inside, 0 at the edge)
uniform mat4 u_vp;
uniform vec3 u_center;                // the carpet's centre (GL, relative to the own ship)
uniform vec4 u_wave[64];              // k east, -k north (rad/m), amplitude (m), phase at the centre now
uniform int u_nwave;
out vec3 v_pos;
out vec3 v_n;
void main() {
  vec2 q = a_pos.xz;
  float fade = a_attr.x;
  float h = 0.0;
  vec2 g = vec2(0.0);
  if (fade > 0.0) {
    for (int i = 0; i < u_nwave; ++i) {
      vec4 c = u_wave[i];
      float ph = c.x * q.x + c.y * q.y + c.w;
      h += c.z * cos(ph);
      g -= (c.z * sin(ph)) * c.xy;
    }
  }
  vec3 p = u_center + vec3(q.x, fade * h, q.y);
  vec2 d = p.xz - u_eye.xz;
  p.y -= dot(d, d) / (2.0 * kEarthR);  // the earth's curvature, as the far ocean's
  v_pos = p;
  v_n = vec3(-fade * g.x, 1.0, -fade * g.y);
  gl_Position = u_vp * vec4(p, 1.0);
}
)GLSL";

// One shading for the far ocean and the wave carpet: Fresnel mix of the water body and the
// reflected sky, sun glitter, air fog; from below, Snell's window and the undersea fog.
const char* const kSeaFs = R"GLSL(
in vec3 v_pos;
in vec3 v_n;
uniform float u_detail;  // slope of the short-wave detail (0: calm)
uniform vec4 u_det[4];   // short waves: k (x, z), phase at the GL origin now, wavelength (m)
uniform float u_hs;
out vec4 o_color;
float g_rough = 0.0;
// Short wind waves below the wave model's shortest component, for the eye only: normals,
// never heights; the same function of world position on the carpet and the far ocean.
// Each wave's wavenumber vector and its phase at the GL origin (the own ship) at this
// frame's time come from the CPU (draw_3d, in double); they fade out between 40 and 200
// wavelengths away.
// cos(x) to within 0.001 for the eye: a parabola refined once (Mesa's exact cos costs
// llvmpipe several times more, and these four run for every sea pixel).
float fast_cos(float x) {
  float t = 2.0 * fract(x * 0.15915494 + 0.75) - 1.0;  // cos(x) = sin(pi t)
  float y = 4.0 * t * (1.0 - abs(t));
  return y + 0.225 * (y * abs(y) - y);
}
vec3 detail_normal(vec3 p, float dist) {
  vec2 w = p.xz;
  vec2 g = vec2(0.0);
  float a = 0.0;
  if (dist > u_det[0].w * 200.0) {  // past the longest one's fade: all averaged out
    g_rough = u_detail > 0.0 ? 1.0 : 0.0;
    return vec3(0.0, 1.0, 0.0);
  }
  // Written out (constant indices: no per-pixel gather from the uniform array).
  vec4 f4 = vec4(1.0) - smoothstep(vec4(u_det[0].w, u_det[1].w, u_det[2].w, u_det[3].w) * 40.0,
                                   vec4(u_det[0].w, u_det[1].w, u_det[2].w, u_det[3].w) * 200.0, vec4(dist));
  // direction = k / |k|, 1 / |k| = lambda / 2 pi
  g += u_det[0].xy * (fast_cos(dot(u_det[0].xy, w) + u_det[0].z) * f4.x * u_det[0].w);
  g += u_det[1].xy * (fast_cos(dot(u_det[1].xy, w) + u_det[1].z) * f4.y * u_det[1].w);
  g += u_det[2].xy * (fast_cos(dot(u_det[2].xy, w) + u_det[2].z) * f4.z * u_det[2].w);
  g += u_det[3].xy * (fast_cos(dot(u_det[3].xy, w) + u_det[3].z) * f4.w * u_det[3].w);
  g *= u_detail * 0.15915494;
  a = f4.x + f4.y + f4.z + f4.w;
  g_rough = u_detail > 0.0 ? 1.0 - a / 4.0 : 0.0;  // detail averaged out with distance
  return normalize(vec3(-g.x, 1.0, -g.y));
}
vec3 water_above(vec3 p, vec3 n) {
  vec3 v = normalize(u_eye - p);
  float cosi = clamp(dot(n, v), 0.0, 1.0);
  // Fresnel; facets too small to draw still scatter: the far sea reflects less than a mirror.
  float m = 1.0 - cosi, m2 = m * m;
  float f = min(0.02 + 0.98 * (m2 * m2 * m), 0.65 - 0.2 * g_rough);
  vec3 r = reflect(-v, n);
  r.y = abs(r.y);
  vec3 body = vec3(0.02, 0.10, 0.14) * (0.55 + 0.45 * max(u_sun.y, 0.0));
  body += vec3(0.0, 0.07, 0.06) * clamp(p.y / max(u_hs, 0.1), 0.0, 1.0);  // light through the crests
  float ls = log2_sun(r);
  float glitter = exp2(300.0 * ls) * 1.5;
  return mix(body, sky_l(r, ls) * 0.85, f) + vec3(glitter);
}
vec3 water_below(vec3 p, vec3 n) {
  vec3 d = normalize(p - u_eye);
  float c = abs(dot(d, n));
  vec3 window = sky(normalize(vec3(d.x, max(d.y, 0.0) * 2.0 + 0.2, d.z))) * 0.9;
  return mix(water_fog(0.0) * 0.7, window, smoothstep(0.64, 0.70, c));  // critical angle 48.6 deg
}
void main() {
  float dist = length(v_pos - u_eye);
  vec3 dn = detail_normal(v_pos, dist);
  vec3 n = normalize(v_n);
  n = normalize(n + vec3(dn.x, 0.0, dn.z));
  vec3 c = u_eye_under < 0.5 ? fog_air(water_above(v_pos, n), dist) : fog_water(water_below(v_pos, n), dist);
  o_color = vec4(c, 1.0);
}
)GLSL";

const char* const kSkyVs = R"GLSL(
out vec2 v_ndc;
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  v_ndc = p;
  gl_Position = vec4(p, 0.0, 1.0);
}
)GLSL";
const char* const kSkyFs = R"GLSL(
in vec2 v_ndc;
uniform mat4 u_inv_rot_vp;
out vec4 o_color;
void main() {
  vec4 w = u_inv_rot_vp * vec4(v_ndc, 1.0, 1.0);
  vec3 d = normalize(w.xyz / w.w);
  o_color = vec4(fog_air(sky(d), 30000.0 * (1.0 - smoothstep(0.0, 0.05, d.y))), 1.0);
}
)GLSL";

const char* const kObjVs = R"GLSL(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_vp;
uniform mat4 u_model;
out vec3 v_pos;
out vec3 v_n;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_pos = w.xyz;
  v_n = mat3(u_model) * a_normal;
  gl_Position = u_vp * w;
}
)GLSL";
const char* const kObjFs = R"GLSL(
in vec3 v_pos;
in vec3 v_n;
uniform vec3 u_color;
uniform float u_sand;
uniform vec2 u_sand_offset;
uniform float u_hide_far;
out vec4 o_color;
void main() {
  float dist = length(v_pos - u_eye);
  float depth = -v_pos.y;
  // Beyond the carpet the sea is drawn without depth: the surface hides what is across it.
  if (dist > u_hide_far && ((u_eye_under < 0.5 && depth > 0.5) || (u_eye_under > 0.5 && depth < -0.5))) discard;
  vec3 n = normalize(v_n);
  vec3 base = u_color;
  if (u_sand > 0.5) {
    vec2 w = v_pos.xz + u_sand_offset;
    float r = 0.5 + 0.5 * sin(w.x * 1.2566 + 1.5 * sin(w.y * 0.1257));
    float s = 0.5 + 0.5 * sin(w.y * 0.6283 + w.x * 0.0628);
    base *= 0.75 + 0.15 * r + 0.1 * s;
  }
  vec3 c = base * (0.35 + 0.65 * max(dot(n, u_sun), 0.0));
  if (depth > 0.0) c *= exp(-depth / 45.0) * vec3(0.55, 0.85, 1.0);  // daylight absorbed with depth
  c = u_eye_under > 0.5 ? fog_water(c, dist) : fog_air(c, dist);
  o_color = vec4(c, 1.0);
}
)GLSL";

const char* const k2dVs = R"GLSL(
#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
uniform vec2 u_size;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = vec4(a_pos.x / u_size.x * 2.0 - 1.0, 1.0 - a_pos.y / u_size.y * 2.0, 0.0, 1.0);
}
)GLSL";
const char* const k2dFs = R"GLSL(
#version 330 core
in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)GLSL";

GLuint compile(GLenum type, const std::string& src, std::string& error) {
  const GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok == 0) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    error = std::string("GLSL: ") + log;
    return 0;
  }
  return s;
}

GLuint program(const std::string& vs, const std::string& fs, std::string& error) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs, error);
  if (v == 0) return 0;
  const GLuint f = compile(GL_FRAGMENT_SHADER, fs, error);
  if (f == 0) return 0;
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok == 0) {
    char log[2048] = {};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    error = std::string("GLSL link: ") + log;
    return 0;
  }
  return p;
}

struct MeshData {
  std::vector<float> v;  // x y z nx ny nz
  std::vector<uint32_t> i;
  void vert(const Vec3f& p, const Vec3f& n) {
    v.insert(v.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
  }
  [[nodiscard]] uint32_t count() const { return static_cast<uint32_t>(v.size() / 6); }
  void quad(const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& d) {
    const Vec3f n = (b - a).cross(d - a).normalized();
    const uint32_t k = count();
    vert(a, n), vert(b, n), vert(c, n), vert(d, n);
    i.insert(i.end(), {k, k + 1, k + 2, k, k + 2, k + 3});
  }
  // An axis-aligned box in body coordinates (x fwd, y stbd, z down).
  void box(const Vec3f& lo, const Vec3f& hi) {
    const float x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
    quad({x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1});  // bow
    quad({x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0});  // stern
    quad({x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0});  // starboard
    quad({x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1});  // port
    quad({x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0});  // top (z up = -z)
    quad({x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1});  // bottom
  }
  // A body of revolution about x: radius(t), t in [-1, 1] from stern to bow.
  template <typename F>
  void revolution(double length, double radius, F&& shape, int nx = 24, int nr = 16) {
    const uint32_t base = count();
    for (int a = 0; a <= nx; ++a) {
      const double t = -1.0 + 2.0 * a / nx;
      const double r = radius * shape(t);
      for (int b = 0; b <= nr; ++b) {
        const double ph = 2.0 * kPi * b / nr;
        const Vec3f p(static_cast<float>(0.5 * length * t), static_cast<float>(r * std::cos(ph)),
                      static_cast<float>(r * std::sin(ph)));
        vert(p, Vec3f(0, static_cast<float>(std::cos(ph)), static_cast<float>(std::sin(ph))));
      }
    }
    for (int a = 0; a < nx; ++a) {
      for (int b = 0; b < nr; ++b) {
        const auto k = static_cast<uint32_t>(base + static_cast<uint32_t>(a * (nr + 1) + b));
        const auto k2 = k + static_cast<uint32_t>(nr + 1);
        i.insert(i.end(), {k, k2, k + 1, k + 1, k2, k2 + 1});
      }
    }
  }
};

struct Mesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
  void upload(const MeshData& d, GLenum usage = GL_STATIC_DRAW) {
    if (vao == 0) {
      glGenVertexArrays(1, &vao);
      glGenBuffers(1, &vbo);
      glGenBuffers(1, &ebo);
    }
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(d.v.size() * sizeof(float)), d.v.data(), usage);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(d.i.size() * sizeof(uint32_t)), d.i.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));  // NOLINT(performance-no-int-to-ptr): GL's buffer offset
    count = static_cast<GLsizei>(d.i.size());
  }
  void draw() const {
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
  }
};

// A polar grid in GL: its mesh, and the index ranges draw_polar picks from.
struct Polar {
  Mesh mesh;
  int ns = 0;
  size_t always = 0;     // indices always drawn (centre fan and the innermost rings)
  size_t per_wedge = 0;  // then indices per wedge, ns wedges
  double r_in = 0, r_out = 0;  // the wedges' radii
  std::vector<double> ring_in;  // inner radius of each wedge's quads, inner to outer
  size_t triangles = 0;
};

double hull_shape(double t) {  // bow ellipse, parallel midbody, tapered stern
  if (t > 0.7) return std::sqrt(std::max(0.0, 1.0 - std::pow((t - 0.7) / 0.3, 2.0)));
  if (t < -0.5) return std::pow(std::max(0.0, 1.0 - std::pow((t + 0.5) / 0.5, 2.0)), 0.8);
  return 1.0;
}

MeshData submarine_mesh(double length, double dia) {
  MeshData m;
  m.revolution(length, dia / 2, hull_shape);
  const auto L = static_cast<float>(length), R = static_cast<float>(dia / 2);
  m.box({0.12f * L, -0.05f * L * 0.5f, -R - 0.85f * R}, {0.25f * L, 0.05f * L * 0.5f, -R * 0.5f});  // sail
  m.box({-0.5f * L, -0.01f * L, -R * 1.2f}, {-0.42f * L, 0.01f * L, R * 1.2f});                      // rudder
  m.box({-0.48f * L, -R * 1.3f, -0.01f * L}, {-0.42f * L, R * 1.3f, 0.01f * L});                    // stern planes
  return m;
}

MeshData ship_mesh() {  // a 150 m warship: hull with 6 m draft, superstructure, mast
  MeshData m;
  m.box({-75, -9, -4}, {60, 9, 6});
  m.quad({60, -9, -4}, {75, 0, -4}, {75, 0, 6}, {60, -9, 6});  // bow, port
  m.quad({60, 9, -4}, {60, 9, 6}, {75, 0, 6}, {75, 0, -4});    // bow, starboard
  m.quad({60, -9, -4}, {60, 9, -4}, {75, 0, -4}, {75, 0, -4}); // foredeck
  m.box({-30, -7, -14}, {20, 7, -4});
  m.box({-10, -2, -30}, {-6, 2, -14});
  return m;
}

MeshData torpedo_mesh() {
  MeshData m;
  m.revolution(5.8, 0.27, [](double t) { return t > 0.8 ? std::sqrt(std::max(0.0, 1.0 - std::pow((t - 0.8) / 0.2, 2.0))) : (t < -0.8 ? 0.6 : 1.0); }, 12, 10);
  return m;
}

MeshData missile_mesh() {
  MeshData m;
  m.revolution(6.2, 0.26, [](double t) { return t > 0.7 ? std::max(0.05, 1.0 - (t - 0.7) / 0.3) : 1.0; }, 12, 10);
  m.box({-3.1f, -0.9f, -0.02f}, {-2.4f, 0.9f, 0.02f});
  m.box({-3.1f, -0.02f, -0.9f}, {-2.4f, 0.02f, 0.9f});
  m.box({0.2f, -1.3f, -0.02f}, {1.2f, 1.3f, 0.02f});  // wings
  return m;
}

struct Vertex2d {
  float x, y, r, g, b, a;
};

}  // namespace

struct Renderer::Impl {
  RenderOptions opt;
  const dynamics::WaveField* waves = nullptr;
  GLuint sea_prog = 0, carpet_prog = 0, sky_prog = 0, obj_prog = 0, ui_prog = 0;
  Polar carpet, far, ccarpet;
  Mesh bottom, sub, ship, torpedo, missile;
  GLuint ui_vao = 0, ui_vbo = 0;
  GLsizeiptr ui_capacity = 0;
  static constexpr size_t kMaxShaderWaves = 64;  // kCarpetVs: u_wave[64]
  static_assert(dynamics::kWaveComponents <= kMaxShaderWaves, "kCarpetVs holds every wave component");
  std::array<float, 4 * kMaxShaderWaves> wave_u{};
  GLint u_wave = -1, u_nwave = -1, u_center = -1;
  size_t bottom_tris = 0;
  MeshData bottom_data;  // the heightmap grid (empty when flat)
  int bottom_n = 0;
  float bottom_half = 0;
  double bottom_sn = 1e300, bottom_se = 1e300;  // where its heights were computed for

  // The heightmap grid about the lattice point (sn, se): heights above the base depth and
  // normals (central differences) once each time the grid moves, not every frame.
  void update_bottom(double sn, double se) {
    if (bottom_data.v.empty() || (sn == bottom_sn && se == bottom_se)) return;
    bottom_sn = sn;
    bottom_se = se;
    const BottomMap& bm = opt.bottom_map;
    auto h = [&](double dn, double de) { return bm.relief_m * bm.value(sn + dn, se + de); };
    const double d = 0.5 * static_cast<double>(bottom_half) / bottom_n;
    for (size_t k = 0; k < bottom_data.v.size() / 6; ++k) {
      float* vx = &bottom_data.v[k * 6];
      const double de = static_cast<double>(vx[0]), dn = -static_cast<double>(vx[2]);
      vx[1] = static_cast<float>(h(dn, de));
      const double gx = (h(dn, de + d) - h(dn, de - d)) / (2 * d), gn = (h(dn + d, de) - h(dn - d, de)) / (2 * d);
      const Vec3f nrm = Vec3f(static_cast<float>(-gx), 1.0f, static_cast<float>(gn)).normalized();
      vx[3] = nrm.x(), vx[4] = nrm.y(), vx[5] = nrm.z();
    }
    glBindBuffer(GL_ARRAY_BUFFER, bottom.vbo);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bottom_data.v.size() * sizeof(float)),
                    bottom_data.v.data());
  }
  std::vector<Vertex2d> ui;
  Vec3f sun = Vec3f(0.35f, 0.55f, -0.75f).normalized();

  void uniforms(GLuint p, const Vec3f& eye, bool under, double eye_depth) {
    glUseProgram(p);
    glUniform3f(glGetUniformLocation(p, "u_eye"), eye.x(), eye.y(), eye.z());
    glUniform1f(glGetUniformLocation(p, "u_eye_under"), under ? 1.0f : 0.0f);
    glUniform1f(glGetUniformLocation(p, "u_eye_depth"), static_cast<float>(std::max(0.0, eye_depth)));
    glUniform3f(glGetUniformLocation(p, "u_sun"), sun.x(), sun.y(), sun.z());
  }

  // A polar grid: a centre vertex and nr rings of ns vertices, radii growing geometrically
  // from r0 to R (fine near the centre, coarse at the edge: the level of detail). Static:
  // each vertex carries its position about the centre and its fade to flat (waves fade out
  // from taper * R to R, where the far ocean takes over); the heights are the carpet vertex
  // shader's (kCarpetVs). Indices: the centre fan and the rings inside kWedgeFromM always,
  // then the rest wedge by wedge (one segment's angle, inner rings to outer), so a frame
  // draws only the wedges its view can see (draw_polar).
  static constexpr double kWedgeFromM = 4.0;
  static void build_polar(int nr, int ns, double r0, double R, double taper, Polar& pg) {
    MeshData m;
    std::vector<double> radii;
    radii.reserve(static_cast<size_t>(nr));
    for (int i = 0; i < nr; ++i) radii.push_back(r0 * std::pow(R / r0, static_cast<double>(i) / (nr - 1)));
    const double r_taper = taper * R;
    auto attr = [&](double r) {
      double fade = 1.0;
      if (r > r_taper) {
        const double u = std::min(1.0, (r - r_taper) / (R - r_taper));
        fade = 1.0 - u * u * (3.0 - 2.0 * u);
      }
      return Vec3f(static_cast<float>(fade), 0.0f, 0.0f);
    };
    m.vert({0, 0, 0}, attr(0.0));  // centre
    for (int i = 0; i < nr; ++i) {
      const double r = radii[static_cast<size_t>(i)];
      for (int j = 0; j < ns; ++j) {
        const double a = 2.0 * kPi * j / ns;
        m.vert({static_cast<float>(r * std::sin(a)), 0.0f, static_cast<float>(-r * std::cos(a))}, attr(r));
      }
    }
    for (int j = 0; j < ns; ++j) {
      const auto a = static_cast<uint32_t>(1 + j), b = static_cast<uint32_t>(1 + (j + 1) % ns);
      m.i.insert(m.i.end(), {0u, b, a});
    }
    int split = 0;
    while (split + 1 < nr && radii[static_cast<size_t>(split)] < kWedgeFromM) ++split;
    auto quad = [&](int i, int j) {
      const auto a = static_cast<uint32_t>(1 + i * ns + j), b = static_cast<uint32_t>(1 + i * ns + (j + 1) % ns);
      const auto c = a + static_cast<uint32_t>(ns), d = b + static_cast<uint32_t>(ns);
      m.i.insert(m.i.end(), {a, b, d, a, d, c});
    };
    for (int i = 0; i < split; ++i) {
      for (int j = 0; j < ns; ++j) quad(i, j);
    }
    pg.always = m.i.size();
    for (int j = 0; j < ns; ++j) {
      for (int i = split; i + 1 < nr; ++i) quad(i, j);
    }
    pg.per_wedge = 6 * static_cast<size_t>(nr - 1 - split);
    pg.ring_in.assign(radii.begin() + split, radii.end() - 1);
    pg.ns = ns;
    pg.r_in = radii[static_cast<size_t>(split)];
    pg.r_out = R;
    pg.triangles = m.i.size() / 3;
    pg.mesh.upload(m);
  }

  void build_carpet() {
    const int ns = opt.carpet_segments;
    const double R = opt.carpet_radius_m;
    build_polar(opt.carpet_rings, ns, 1.5, R, opt.carpet_taper, carpet);
    build_polar(opt.contact_carpet_rings, opt.contact_carpet_segments, 2.0, opt.contact_carpet_radius_m,
                opt.carpet_taper, ccarpet);
    // The far ocean: flat rings from the carpet's edge (the same segments: no gap, no
    // T-junction) to 80 km, every vertex at the mean sea level, wedge by wedge.
    MeshData f;
    const int fr = 48;
    for (int i = 0; i < fr; ++i) {
      const double r = R * std::pow(kFarRadiusM / R, static_cast<double>(i) / (fr - 1));
      for (int j = 0; j < ns; ++j) {
        const double a = 2.0 * kPi * j / ns;
        f.vert({static_cast<float>(r * std::sin(a)), 0.0f, static_cast<float>(-r * std::cos(a))}, {0, 1, 0});
      }
    }
    // Inner rings first in each wedge: drawn in this order without depth, each pixel is
    // claimed by the first (nearest) ring that covers it and never shaded again (stencil
    // bit 4): past the horizon the earth's curvature folds the far rings behind the near
    // sea, which is the one seen.
    for (int j = 0; j < ns; ++j) {
      for (int i = 0; i + 1 < fr; ++i) {
        const auto a = static_cast<uint32_t>(i * ns + j), b = static_cast<uint32_t>(i * ns + (j + 1) % ns);
        const auto c2 = a + static_cast<uint32_t>(ns), d = b + static_cast<uint32_t>(ns);
        f.i.insert(f.i.end(), {a, b, d, a, d, c2});
      }
    }
    far.always = 0;
    far.ring_in.clear();
    for (int i = 0; i + 1 < fr; ++i) far.ring_in.push_back(R * std::pow(kFarRadiusM / R, static_cast<double>(i) / (fr - 1)));
    far.per_wedge = 6 * static_cast<size_t>(fr - 1);
    far.ns = ns;
    far.r_in = R;
    far.r_out = kFarRadiusM;
    far.triangles = f.i.size() / 3;
    far.mesh.upload(f);
  }

  // What the frame's eye sees of the ground plane: its position and the azimuths (clockwise
  // from north) within half_az of yaw; all of them when it looks steeply up or down.
  struct Sight {
    double x = 0, z = 0;  // GL x east, z south
    double yaw = 0, half_az = kPi;
  };
  // Draws the polar grid centred (cn, ce) m from the own ship: the always-drawn part and the
  // wedges the eye can see (a wedge is tested by its corners and arc middles; one that
  // spans more than half a turn seen from the eye, i.e. the eye beside it, is drawn).
  // Returns the triangles drawn.
  static size_t draw_polar(const Polar& pg, double cn, double ce, const Sight& sight, double max_r = 1e30) {
    size_t drawn = pg.always / 3;
    glBindVertexArray(pg.mesh.vao);
    if (pg.always > 0) glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(pg.always), GL_UNSIGNED_INT, nullptr);
    const auto wrap = [](double a) { return std::remainder(a, 2.0 * kPi); };
    auto visible = [&](int j) {
      if (sight.half_az >= kPi) return true;
      const double a0 = 2.0 * kPi * j / pg.ns, a1 = 2.0 * kPi * (j + 1) / pg.ns, am = 0.5 * (a0 + a1);
      double lo = 0, hi = 0, first = 0;
      int k = 0;
      for (const double r : {pg.r_in, pg.r_out}) {
        for (const double a : {a0, am, a1}) {
          const double e = ce + r * std::sin(a) - sight.x, n = cn + r * std::cos(a) + sight.z;
          const double az = std::atan2(e, n);
          if (k++ == 0) {
            first = az;
            continue;
          }
          const double d = wrap(az - first);
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
      }
      if (hi - lo > kPi) return true;
      // The wedge's azimuths [first + lo, first + hi] against the view's [yaw -+ half_az].
      const double c = wrap(first + 0.5 * (lo + hi) - sight.yaw);
      return std::fabs(c) <= sight.half_az + 0.5 * (hi - lo);
    };
    // Rings of each wedge up to max_r (the far ocean: a ring past the horizon is hidden by
    // the earth, and drawn without depth it would claim pixels of a neighbouring wedge's
    // nearer sea); whole wedges in runs of neighbours.
    size_t quads = pg.per_wedge / 6;
    if (max_r < pg.r_out) {
      quads = 0;
      while (quads < pg.per_wedge / 6 && pg.ring_in[quads] < max_r) ++quads;
    }
    const size_t part = 6 * quads;
    int j = 0;
    while (j < pg.ns) {
      if (!visible(j)) {
        ++j;
        continue;
      }
      const int j0 = j;
      ++j;
      if (part == pg.per_wedge) {
        while (j < pg.ns && visible(j)) ++j;
      }
      const size_t first = pg.always + static_cast<size_t>(j0) * pg.per_wedge;
      const size_t count = part == pg.per_wedge ? static_cast<size_t>(j - j0) * pg.per_wedge : part;
      if (count == 0) continue;
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(first * sizeof(uint32_t)));  // NOLINT(performance-no-int-to-ptr): GL's offset
      drawn += count / 3;
    }
    return drawn;
  }

  // The carpet shader's component list for a carpet centred (cn, ce) metres from the own
  // ship at (n0, e0) at time t: each component's phase at the centre, reduced in double.
  void wave_uniforms(double cn, double ce, double n0, double e0, double t_s) {
    const size_t n = waves != nullptr ? std::min<size_t>(waves->size(), kMaxShaderWaves) : 0;
    const double north = n0 + cn, east = e0 + ce;
    for (size_t i = 0; i < n; ++i) {
      const dynamics::WaveComponent& c = waves->component(i);
      const double ph = std::remainder(c.k_n * north + c.k_e * east - c.omega_rps * t_s + c.phase_rad, 2.0 * kPi);
      float* u = &wave_u[4 * i];
      u[0] = static_cast<float>(c.k_e);
      u[1] = static_cast<float>(-c.k_n);
      u[2] = static_cast<float>(c.amplitude_m);
      u[3] = static_cast<float>(ph);
    }
    glUniform4fv(u_wave, static_cast<GLsizei>(std::max<size_t>(n, 1)), wave_u.data());
    glUniform1i(u_nwave, static_cast<GLint>(n));
    glUniform3f(u_center, static_cast<float>(ce), 0.0f, static_cast<float>(-cn));
  }

  void line(float x0, float y0, float x1, float y1, float w, const std::array<float, 4>& c) {
    const float dx = x1 - x0, dy = y1 - y0, len = std::max(1e-6f, std::sqrt(dx * dx + dy * dy));
    const float nx = -dy / len * w * 0.5f, ny = dx / len * w * 0.5f;
    const Vertex2d a{x0 + nx, y0 + ny, c[0], c[1], c[2], c[3]}, b{x1 + nx, y1 + ny, c[0], c[1], c[2], c[3]};
    const Vertex2d d{x0 - nx, y0 - ny, c[0], c[1], c[2], c[3]}, e{x1 - nx, y1 - ny, c[0], c[1], c[2], c[3]};
    ui.insert(ui.end(), {a, b, e, a, e, d});
  }
  void rect(float x0, float y0, float x1, float y1, const std::array<float, 4>& c) {
    const Vertex2d a{x0, y0, c[0], c[1], c[2], c[3]}, b{x1, y0, c[0], c[1], c[2], c[3]};
    const Vertex2d d{x0, y1, c[0], c[1], c[2], c[3]}, e{x1, y1, c[0], c[1], c[2], c[3]};
    ui.insert(ui.end(), {a, b, e, a, e, d});
  }
  void text(float x, float y, float px, const std::string& s, const std::array<float, 4>& c) {
    for (char ch : s) {
      const auto& g = glyph(ch);
      for (int row = 0; row < 7; ++row) {
        for (int col = 0; col < 5; ++col) {
          if ((g[static_cast<size_t>(row)] >> (4 - col)) & 1) {
            const auto fc = static_cast<float>(col), fr = static_cast<float>(row);
            rect(x + fc * px, y + fr * px, x + (fc + 1) * px, y + (fr + 1) * px, c);
          }
        }
      }
      x += 6 * px;
    }
  }
  // Draws the queued 2-D triangles; the vertex buffer grows when it must and is otherwise
  // rewritten in place (no reallocation per frame). Opaque ones (the eyepiece's black
  // surround) skip blending.
  void flush_ui(int w, int h, bool blend = true) {
    if (ui.empty()) return;
    glDisable(GL_DEPTH_TEST);
    if (blend) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    }
    glUseProgram(ui_prog);
    glUniform2f(glGetUniformLocation(ui_prog, "u_size"), static_cast<float>(w), static_cast<float>(h));
    glBindVertexArray(ui_vao);
    glBindBuffer(GL_ARRAY_BUFFER, ui_vbo);
    const auto bytes = static_cast<GLsizeiptr>(ui.size() * sizeof(Vertex2d));
    if (bytes > ui_capacity) {
      ui_capacity = std::max<GLsizeiptr>(2 * bytes, 64 * 1024);
      glBufferData(GL_ARRAY_BUFFER, ui_capacity, nullptr, GL_DYNAMIC_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, ui.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(ui.size()));
    glDisable(GL_BLEND);
    ui.clear();
  }

  const Mesh& mesh_of(ContactType t) const {
    switch (t) {
      case ContactType::kSubmarine: return sub;
      case ContactType::kShip: return ship;
      case ContactType::kTorpedo: return torpedo;
      case ContactType::kMissile: return missile;
    }
    return ship;
  }
  static std::array<float, 3> colour_of(ContactType t) {
    switch (t) {
      case ContactType::kSubmarine: return {0.16f, 0.17f, 0.18f};
      case ContactType::kShip: return {0.50f, 0.53f, 0.56f};
      case ContactType::kTorpedo: return {0.75f, 0.72f, 0.45f};
      case ContactType::kMissile: return {0.90f, 0.90f, 0.88f};
    }
    return {0.5f, 0.5f, 0.5f};
  }

  FrameStats draw_3d(const FrameInput& in, int w, int h);
  FrameStats draw_plan(const FrameInput& in, int w, int h);
};

double BottomMap::value(double north_m, double east_m) const {
  if (v.empty() || width < 1 || height < 1) return 0.0;
  // Cell centres: column c at east (c - (w - 1) / 2) cell, row r at north ((h - 1) / 2 - r) cell.
  const double fc = east_m / cell_m + 0.5 * (width - 1), fr = 0.5 * (height - 1) - north_m / cell_m;
  if (fc < -0.5 || fr < -0.5 || fc > width - 0.5 || fr > height - 0.5) return 0.0;
  const double c = std::clamp(fc, 0.0, static_cast<double>(width - 1));
  const double r = std::clamp(fr, 0.0, static_cast<double>(height - 1));
  const int c0 = std::min(static_cast<int>(c), width - 1), r0 = std::min(static_cast<int>(r), height - 1);
  const int c1 = std::min(c0 + 1, width - 1), r1 = std::min(r0 + 1, height - 1);
  const double u = c - c0, w = r - r0;
  auto at = [&](int cc, int rr) {
    return static_cast<double>(v[static_cast<size_t>(rr) * static_cast<size_t>(width) + static_cast<size_t>(cc)]);
  };
  return (1 - w) * ((1 - u) * at(c0, r0) + u * at(c1, r0)) + w * ((1 - u) * at(c0, r1) + u * at(c1, r1));
}

double bottom_depth_at(const RenderOptions& opt, double north_m, double east_m) {
  return opt.bottom_depth_m - opt.bottom_map.relief_m * opt.bottom_map.value(north_m, east_m);
}

Renderer::Renderer() : impl_(new Impl) {}
Renderer::~Renderer() { delete impl_; }

bool Renderer::init(const RenderOptions& opt, const dynamics::WaveField& waves, std::string& error) {
  Impl& m = *impl_;
  m.opt = opt;
  m.waves = &waves;
  const std::string common = kCommon;
  if ((m.sea_prog = program(common + kSeaVs, common + kSeaFs, error)) == 0) return false;
  if ((m.carpet_prog = program(common + kCarpetVs, common + kSeaFs, error)) == 0) return false;
  m.u_wave = glGetUniformLocation(m.carpet_prog, "u_wave");
  m.u_nwave = glGetUniformLocation(m.carpet_prog, "u_nwave");
  m.u_center = glGetUniformLocation(m.carpet_prog, "u_center");
  if ((m.sky_prog = program(common + kSkyVs, common + kSkyFs, error)) == 0) return false;
  if ((m.obj_prog = program(common + kObjVs, common + kObjFs, error)) == 0) return false;
  if ((m.ui_prog = program(k2dVs, k2dFs, error)) == 0) return false;
  m.build_carpet();
  MeshData b;
  // Flat: 100 m squares over 6 km. A heightmap: 10 m squares over 1.6 km (the water's 40 m
  // visibility hides the rest), heights set where the grid moves to (update_bottom).
  const bool relief = !opt.bottom_map.empty();
  const float half = relief ? 800.0f : 3000.0f;
  const int n = relief ? 160 : 60;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const float fi = static_cast<float>(i) / static_cast<float>(n), fj = static_cast<float>(j) / static_cast<float>(n);
      b.vert({-half + 2 * half * fi, 0.0f, -half + 2 * half * fj}, {0, 1, 0});
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const auto a = static_cast<uint32_t>(i * (n + 1) + j), c = a + static_cast<uint32_t>(n + 1);
      b.i.insert(b.i.end(), {a, a + 1, c + 1, a, c + 1, c});
    }
  }
  m.bottom_tris = b.i.size() / 3;
  m.bottom.upload(b);
  if (relief) {
    m.bottom_data = std::move(b);
    m.bottom_n = n;
    m.bottom_half = half;
  }
  m.sub.upload(submarine_mesh(opt.hull_length_m, opt.hull_diameter_m));
  m.ship.upload(ship_mesh());
  m.torpedo.upload(torpedo_mesh());
  m.missile.upload(missile_mesh());
  glGenVertexArrays(1, &m.ui_vao);
  glGenBuffers(1, &m.ui_vbo);
  glBindVertexArray(m.ui_vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.ui_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex2d), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex2d), reinterpret_cast<void*>(2 * sizeof(float)));  // NOLINT(performance-no-int-to-ptr): GL's buffer offset
  return true;
}

FrameStats Renderer::draw(const FrameInput& in, int w, int h) {
  glViewport(0, 0, w, h);
  return impl_->opt.view == View::kPlan ? impl_->draw_plan(in, w, h) : impl_->draw_3d(in, w, h);
}

FrameStats Renderer::Impl::draw_3d(const FrameInput& in, int w, int h) {
  FrameStats st;
  const double n0 = in.own.north_m, e0 = in.own.east_m;
  // The eye and where it looks.
  Eigen::Vector3d eye_ned;
  double yaw = 0, pitch = 0, fovy = 50.0 * kDeg;
  const bool scope = opt.view == View::kPeriscope;
  if (scope) {
    const double mast = in.scope_raised ? opt.mast_height_m : opt.mast_lowered_m;
    eye_ned = Eigen::Vector3d(n0, e0, in.own.depth_m) + r_ned_body(in.own) * Eigen::Vector3d(opt.mast_x_m, 0, -mast);
    yaw = in.own.heading_rad + in.scope_az_deg * kDeg;
    pitch = in.scope_el_deg * kDeg;
    fovy = 32.0 * kDeg * 1.5 / std::max(1.0, in.zoom);  // 1.5x: 32 deg field, 6x: 8 deg
  } else {
    const double back = 1.0 * opt.hull_length_m, up = 0.22 * opt.hull_length_m;
    const double hd = in.own.heading_rad;
    eye_ned = Eigen::Vector3d(n0 - back * std::cos(hd), e0 - back * std::sin(hd), in.own.depth_m - up);
    yaw = hd;
    pitch = -std::atan2(up, back);
    fovy = 55.0 * kDeg;
  }
  const Vec3f eye = to_gl(eye_ned.x() - n0, eye_ned.y() - e0, eye_ned.z());
  const double eye_up = -eye_ned.z();
  const double wave_here = waves != nullptr ? waves->height_m(eye_ned.x(), eye_ned.y(), in.t_s) : 0.0;
  const bool under = eye_up < wave_here;
  st.eye_up_m = eye_up;
  st.bottom_depth_m = bottom_depth_at(opt, n0, e0);
  st.eye_above_wave_m = eye_up - wave_here;
  st.fov_v_deg = fovy / kDeg;
  st.horizon_dip_deg = eye_up > 0 ? std::sqrt(2.0 * eye_up / kEarthRadiusM) / kDeg : 0.0;
  st.view_heading_deg = std::fmod(yaw / kDeg + 720.0, 360.0);
  st.view_pitch_deg = pitch / kDeg;
  const Vec3f fwd(static_cast<float>(std::sin(yaw) * std::cos(pitch)), static_cast<float>(std::sin(pitch)),
                  static_cast<float>(-std::cos(yaw) * std::cos(pitch)));
  const double aspect = static_cast<double>(w) / std::max(1, h);
  const Mat4 view = look_dir(eye, fwd);
  const Mat4 proj_far = perspective(fovy, aspect, std::min(50.0, 0.5 * opt.carpet_radius_m), 2.0 * kFarRadiusM);
  const Mat4 proj = perspective(fovy, aspect, 0.25, 30000.0);
  const double eye_depth = -eye_up;

  if (under) {
    const float f = static_cast<float>(std::exp(-std::max(0.0, eye_depth) / 45.0));
    glClearColor(0.05f * f, 0.28f * f, 0.36f * f, 1.0f);
  } else {
    glClearColor(0.7f, 0.78f, 0.86f, 1.0f);
  }
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glDisable(GL_CULL_FACE);
  // Every pixel is shaded about once (llvmpipe's budget): stencil bit 2 = outside the
  // eyepiece (black, nothing drawn), bit 1 = the near pass (carpet, bottom, contacts, with
  // depth), bit 4 = the far ocean; the sky fills what is left.
  glEnable(GL_STENCIL_TEST);
  glStencilMask(0xFF);
  const auto fw = static_cast<float>(w), fh = static_cast<float>(h);
  const float cx = fw / 2, cy = fh / 2;
  if (scope) {
    const float r = 0.47f * std::min(fw, fh), big = fw + fh;
    const int n = 96;
    for (int i = 0; i < n; ++i) {
      const float a0 = static_cast<float>(2 * kPi * i / n), a1 = static_cast<float>(2 * kPi * (i + 1) / n);
      const Vertex2d p0{cx + r * std::cos(a0), cy + r * std::sin(a0), 0, 0, 0, 1};
      const Vertex2d p1{cx + r * std::cos(a1), cy + r * std::sin(a1), 0, 0, 0, 1};
      const Vertex2d q0{cx + big * std::cos(a0), cy + big * std::sin(a0), 0, 0, 0, 1};
      const Vertex2d q1{cx + big * std::cos(a1), cy + big * std::sin(a1), 0, 0, 0, 1};
      ui.insert(ui.end(), {p0, q0, q1, p0, q1, p1});
    }
    glStencilFunc(GL_ALWAYS, 2, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    st.triangles += ui.size() / 3;
    flush_ui(w, h, false);
  }
  // The short waves of the fragment shader's normals: 13 m and three shorter, spread about
  // the mean direction of travel, deep-water dispersion; phases at the GL origin (the own
  // ship's world position, GL x east, z south) and this frame's time, reduced in double.
  std::array<float, 16> det{};
  {
    const double down = waves != nullptr ? (waves->config().wind_from_deg + 180.0) * kDeg : 0.0;
    const double dx = std::sin(down), dz = -std::cos(down);
    double lambda = 13.0;
    for (int i = 0; i < 4; ++i) {
      const double th = (i - 1.5) * 0.55, k = 2.0 * kPi / lambda, omega = std::sqrt(9.81 * k);
      const double ux = dx * std::cos(th) - dz * std::sin(th), uz = dx * std::sin(th) + dz * std::cos(th);
      const size_t u = 4 * static_cast<size_t>(i);
      det[u] = static_cast<float>(k * ux);
      det[u + 1] = static_cast<float>(k * uz);
      det[u + 2] = static_cast<float>(std::remainder(k * (ux * e0 - uz * n0) - omega * in.t_s + i * 1.7, 2.0 * kPi));
      det[u + 3] = static_cast<float>(lambda);
      lambda *= 0.55;
    }
  }
  // The sea's shading parameters, the same in both sea programs (carpets and far ocean).
  auto sea_params = [&](GLuint p) {
    uniforms(p, eye, under, eye_depth);
    const double state = waves != nullptr ? waves->config().state : 0;
    glUniform1f(glGetUniformLocation(p, "u_detail"), static_cast<float>(state > 0 ? 0.03 + 0.012 * state : 0.0));
    glUniform4fv(glGetUniformLocation(p, "u_det"), 4, det.data());
    glUniform1f(glGetUniformLocation(p, "u_hs"), static_cast<float>(waves != nullptr ? waves->hs_m() : 0.0));
  };
  sea_params(carpet_prog);
  // Near pass: the carpet and the objects, with depth.
  glStencilFunc(GL_EQUAL, 1, 0x02);  // passes where bit 2 is clear; writes 1
  glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  glEnable(GL_DEPTH_TEST);
  const Mat4 vp = proj * view;
  // What the view can see of the sea plane, in azimuth: a ray at screen tangents (u, v)
  // has the horizontal direction (u, cos p - v sin p) about the view's heading at pitch p;
  // the widest is at a corner. A wedge's margin is a degree beyond its own span.
  Sight sight;
  sight.x = static_cast<double>(eye.x());
  sight.z = static_cast<double>(eye.z());
  sight.yaw = yaw;
  {
    const double tv = std::tan(fovy / 2), tu = tv * aspect;
    const double den = std::cos(pitch) - tv * std::fabs(std::sin(pitch));
    sight.half_az = den > 0.05 ? std::atan(tu / den) + kDeg : kPi;
  }
  glUniformMatrix4fv(glGetUniformLocation(carpet_prog, "u_vp"), 1, GL_FALSE, vp.data());
  wave_uniforms(0.0, 0.0, n0, e0, in.t_s);
  st.triangles += draw_polar(carpet, 0.0, 0.0, sight);
  // Carpets under the surfaced contacts wholly beyond the own carpet (nearer ones already
  // float on it); each fades to flat at its edge, where the far ocean takes over unseen.
  auto surfaced = [](const Contact& c) {
    return (c.type == ContactType::kShip || c.type == ContactType::kSubmarine) && c.pose.depth_m < 3.0;
  };
  if (opt.contact_carpets && waves != nullptr && !waves->calm()) {
    for (const Contact& c : in.contacts) {
      const double cn = c.pose.north_m - n0, ce = c.pose.east_m - e0, d = std::hypot(cn, ce);
      if (!surfaced(c) || d - opt.contact_carpet_radius_m < opt.carpet_radius_m ||
          d > opt.contact_carpet_max_range_m)
        continue;
      // Out of the view's azimuths as a whole (the eye is outside it: d > its radius).
      const double az = std::atan2(ce - sight.x, cn + sight.z);
      const double dist = std::hypot(ce - sight.x, cn + sight.z);
      if (sight.half_az < kPi && dist > opt.contact_carpet_radius_m &&
          std::fabs(std::remainder(az - yaw, 2.0 * kPi)) > sight.half_az + std::asin(opt.contact_carpet_radius_m / dist))
        continue;
      wave_uniforms(cn, ce, n0, e0, in.t_s);
      st.triangles += draw_polar(ccarpet, cn, ce, sight);
      ++st.contact_carpets;
    }
  }

  uniforms(obj_prog, eye, under, eye_depth);
  glUniformMatrix4fv(glGetUniformLocation(obj_prog, "u_vp"), 1, GL_FALSE, vp.data());
  glUniform1f(glGetUniformLocation(obj_prog, "u_hide_far"), static_cast<float>(opt.carpet_radius_m * 0.95));
  auto draw_obj = [&](const Mesh& mesh, const Mat4& model, const std::array<float, 3>& c, bool sand) {
    glUniformMatrix4fv(glGetUniformLocation(obj_prog, "u_model"), 1, GL_FALSE, model.data());
    glUniform3f(glGetUniformLocation(obj_prog, "u_color"), c[0], c[1], c[2]);
    glUniform1f(glGetUniformLocation(obj_prog, "u_sand"), sand ? 1.0f : 0.0f);
    mesh.draw();
    st.triangles += static_cast<size_t>(mesh.count / 3);
  };
  // The bottom, on a 100 m lattice (the sand pattern repeats every 100 m, so it stays fixed
  // in the world while the grid follows the ship).
  if (under) {  // from above the opaque sea hides the bottom: not drawn (nor shaded)
    const double sn = std::round(n0 / 100.0) * 100.0, se = std::round(e0 / 100.0) * 100.0;
    Mat4 model = Mat4::Identity();
    model.block<3, 1>(0, 3) = to_gl(sn - n0, se - e0, opt.bottom_depth_m);
    const float on = static_cast<float>(std::fmod(se, 100.0)), oe = static_cast<float>(std::fmod(-sn, 100.0));
    glUniform2f(glGetUniformLocation(obj_prog, "u_sand_offset"), on, oe);
    update_bottom(sn, se);
    draw_obj(bottom, model, {0.55f, 0.50f, 0.38f}, true);
  }
  if (!scope) draw_obj(sub, model_of(in.own, n0, e0), {0.14f, 0.15f, 0.16f}, false);
  for (const Contact& c : in.contacts) {
    if (c.ended) continue;  // detonated, sunk or gone: only the plan view shows its track
    Pose p = c.pose;
    // A surfaced hull rides the sea under it (heave only: the kernel's own wave height).
    if (surfaced(c) && waves != nullptr && !waves->calm()) p.depth_m -= waves->height_m(p.north_m, p.east_m, in.t_s);
    draw_obj(mesh_of(c.type), model_of(p, n0, e0), colour_of(c.type), false);
  }

  // Far ocean where the near pass drew nothing, rings front to back without depth: the
  // first ring to reach a pixel sets stencil bit 4 and no later ring shades it again.
  glDisable(GL_DEPTH_TEST);
  glStencilFunc(GL_EQUAL, 0, 0x07);
  glStencilMask(0x04);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
  sea_params(sea_prog);
  const Mat4 vp_far = proj_far * view;
  glUniformMatrix4fv(glGetUniformLocation(sea_prog, "u_vp"), 1, GL_FALSE, vp_far.data());
  // Rings out to just past the horizon's distance sqrt(2 h R) (beyond, the earth hides the
  // sea); from under water, all of them.
  const double horizon_r = eye_up > 0.0 ? 1.05 * std::sqrt(2.0 * eye_up * kEarthRadiusM) + 100.0 : 1e30;
  st.triangles += draw_polar(far, 0.0, 0.0, sight, horizon_r);
  glStencilMask(0xFF);
  // The sky where nothing else is (above water; below, the fog colour it was cleared to).
  if (!under) {
    glStencilFunc(GL_EQUAL, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    Mat4 rot = view;
    rot.block<3, 1>(0, 3).setZero();
    const Mat4 inv = (proj * rot).inverse();
    uniforms(sky_prog, eye, under, eye_depth);
    glUniformMatrix4fv(glGetUniformLocation(sky_prog, "u_inv_rot_vp"), 1, GL_FALSE, inv.data());
    glBindVertexArray(carpet.mesh.vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    st.triangles += 1;
  }
  glDisable(GL_STENCIL_TEST);

  // Overlays.
  const std::array<float, 4> green{0.55f, 1.0f, 0.55f, 0.9f};
  const float px = std::max(1.0f, fh / 384.0f);
  if (scope) {
    const float r = 0.47f * std::min(fw, fh);
    // Reticle: cross wires with a gap, stadimeter ticks every 0.5 deg (long every 1 deg).
    const float ppd = fh / static_cast<float>(fovy / kDeg);  // pixels per degree
    const float gap = 0.02f * fh;
    line(cx - r, cy, cx - gap, cy, px, green);
    line(cx + gap, cy, cx + r, cy, px, green);
    line(cx, cy - r, cx, cy - gap, px, green);
    line(cx, cy + gap, cx, cy + r, px, green);
    for (int k = 1; static_cast<float>(k) * 0.5f * ppd < r; ++k) {
      const float d = static_cast<float>(k) * 0.5f * ppd, len = (k % 2 == 0 ? 0.018f : 0.009f) * fh;
      line(cx - len, cy - d, cx + len, cy - d, px, green);
      line(cx - len, cy + d, cx + len, cy + d, px, green);
      line(cx - d, cy - len, cx - d, cy + len, px, green);
      line(cx + d, cy - len, cx + d, cy + len, px, green);
    }
    char buf[64];
    const double brg = std::fmod(yaw / kDeg + 720.0, 360.0);
    std::snprintf(buf, sizeof buf, "BRG %05.1f T", brg);
    text(cx - 6 * 11 * px, fh - 18 * px, 2 * px, buf, green);
    std::snprintf(buf, sizeof buf, "REL %05.1f  EL %+05.1f", std::fmod(in.scope_az_deg + 720.0, 360.0), in.scope_el_deg);
    text(8 * px, 8 * px, 1.5f * px, buf, green);
    std::snprintf(buf, sizeof buf, "%.1fX %s", in.zoom, in.scope_raised ? "RAISED" : "LOWERED");
    text(8 * px, 20 * px, 1.5f * px, buf, green);
    std::snprintf(buf, sizeof buf, "DEPTH %.1f M", in.own.depth_m);
    text(fw - 6 * 14 * 1.5f * px, 8 * px, 1.5f * px, buf, green);
    if (under) text(cx - 6 * 6 * 2 * px, cy + 0.25f * fh, 2 * px, "UNDER", {0.9f, 0.4f, 0.3f, 0.9f});
  } else {
    char buf[64];
    std::snprintf(buf, sizeof buf, "CHASE HDG %05.1f DEPTH %.1f M", in.own.heading_rad / kDeg, in.own.depth_m);
    text(8 * px, 8 * px, 1.5f * px, buf, green);
  }
  st.triangles += ui.size() / 3;
  flush_ui(w, h);
  return st;
}

FrameStats Renderer::Impl::draw_plan(const FrameInput& in, int w, int h) {
  FrameStats st;
  glClearColor(0.03f, 0.09f, 0.16f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const auto fw = static_cast<float>(w), fh = static_cast<float>(h);
  const float scale = fh / 2.0f / static_cast<float>(opt.plan_range_m);  // pixels per metre
  const float px = std::max(1.0f, fh / 384.0f);
  const double n0 = in.own.north_m, e0 = in.own.east_m;
  auto sx = [&](double e) { return fw / 2 + static_cast<float>(e - e0) * scale; };
  auto sy = [&](double n) { return fh / 2 - static_cast<float>(n - n0) * scale; };
  const std::array<float, 4> grid{0.25f, 0.45f, 0.6f, 0.6f}, own{0.4f, 1.0f, 0.5f, 1.0f};
  // Range rings about the own ship, north up: every 500 m out to a 3 km range, then 1 km,
  // then 5 km beyond 10 km (a dozen rings at most across the picture's height).
  const double ring = opt.plan_range_m <= 3000.0 ? 500.0 : opt.plan_range_m <= 10000.0 ? 1000.0 : 5000.0;
  for (double rr = ring; rr <= opt.plan_range_m * 1.5; rr += ring) {
    const int n = 128;
    for (int i = 0; i < n; ++i) {
      const double a0 = 2 * kPi * i / n, a1 = 2 * kPi * (i + 1) / n;
      line(sx(e0 + rr * std::sin(a0)), sy(n0 + rr * std::cos(a0)), sx(e0 + rr * std::sin(a1)), sy(n0 + rr * std::cos(a1)),
           px, grid);
    }
  }
  line(fw / 2, 0, fw / 2, fh, px, grid);
  line(0, fh / 2, fw, fh / 2, px, grid);
  text(fw / 2 + 4 * px, 4 * px, 2 * px, "N", grid);
  auto track = [&](const std::vector<std::array<double, 2>>& t, const std::array<float, 4>& c) {
    for (size_t i = 1; i < t.size(); ++i) line(sx(t[i - 1][1]), sy(t[i - 1][0]), sx(t[i][1]), sy(t[i][0]), 1.5f * px, c);
  };
  auto symbol = [&](const Pose& p, float size, const std::array<float, 4>& c) {
    const float x = sx(p.east_m), y = sy(p.north_m);
    const auto hd = static_cast<float>(p.heading_rad);
    const float fx = std::sin(hd), fy = -std::cos(hd);
    const Vertex2d a{x + fx * size, y + fy * size, c[0], c[1], c[2], c[3]};
    const Vertex2d b{x - fx * size * 0.6f - fy * size * 0.5f, y - fy * size * 0.6f + fx * size * 0.5f, c[0], c[1], c[2], c[3]};
    const Vertex2d d{x - fx * size * 0.6f + fy * size * 0.5f, y - fy * size * 0.6f - fx * size * 0.5f, c[0], c[1], c[2], c[3]};
    ui.insert(ui.end(), {a, b, d});
  };
  auto cross = [&](const Pose& p, float size, const std::array<float, 4>& c) {
    const float x = sx(p.east_m), y = sy(p.north_m);
    line(x - size, y - size, x + size, y + size, 1.5f * px, c);
    line(x - size, y + size, x + size, y - size, 1.5f * px, c);
  };
  track(in.own_track, {0.4f, 1.0f, 0.5f, 0.7f});
  // Contacts first, own weapons over them: a weapon's track is drawn solid and opaque in
  // its kind's colour (torpedo orange, Harpoon cyan, Tomahawk magenta) and ends in a
  // cross where it detonated or stopped; a contact that ended (sunk) ends in a cross too.
  for (int pass = 0; pass < 2; ++pass) {
    for (const Contact& c : in.contacts) {
      const bool weapon = c.weapon != OwnWeapon::kNone;
      if (weapon != (pass == 1)) continue;
      std::array<float, 4> col{1.0f, 0.4f, 0.3f, 1.0f};
      float size = 8 * px;
      if (c.type == ContactType::kShip) col = {0.9f, 0.9f, 0.3f, 1.0f};
      if (c.type == ContactType::kTorpedo) col = {1.0f, 0.6f, 0.1f, 1.0f}, size = 5 * px;
      if (c.type == ContactType::kMissile) col = {1.0f, 1.0f, 1.0f, 1.0f}, size = 5 * px;
      if (c.weapon == OwnWeapon::kHarpoon) col = {0.3f, 0.9f, 1.0f, 1.0f};
      if (c.weapon == OwnWeapon::kTomahawk) col = {1.0f, 0.45f, 1.0f, 1.0f};
      if (weapon) {
        for (size_t i = 1; i < c.track.size(); ++i) {
          line(sx(c.track[i - 1][1]), sy(c.track[i - 1][0]), sx(c.track[i][1]), sy(c.track[i][0]), 2.0f * px, col);
        }
      } else {
        track(c.track, {col[0], col[1], col[2], 0.6f});
      }
      if (c.ended) {
        cross(c.pose, size, col);
      } else {
        symbol(c.pose, size, col);
      }
    }
  }
  symbol(in.own, 10 * px, own);
  char buf[64];
  std::snprintf(buf, sizeof buf, "PLAN T %.1f S  HDG %05.1f  DEPTH %.1f M  RINGS %.0f M", in.t_s, in.own.heading_rad / kDeg,
                in.own.depth_m, ring);
  text(8 * px, fh - 14 * px, 1.5f * px, buf, {0.8f, 0.9f, 1.0f, 1.0f});
  st.triangles = ui.size() / 3;
  flush_ui(w, h);
  return st;
}

}  // namespace keel::render
