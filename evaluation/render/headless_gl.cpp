#include "evaluation/render/headless_gl.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <Eigen/Geometry>
#include <GL/gl.h>

namespace rgbdlab::render {
namespace {

// the camera's world-to-eye transform (OpenGL eye: x right, y up, looking down -z)
Eigen::Matrix4f LookAt(const View& v) {
  const Eigen::Vector3f f = (v.target - v.eye).normalized();
  Eigen::Vector3f up(0, 0, 1);
  if (std::abs(f.dot(up)) > 0.999f) up = Eigen::Vector3f(0, 1, 0);  // looking straight down
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(v.eye);
  m(1, 3) = -u.dot(v.eye);
  m(2, 3) = f.dot(v.eye);
  return m;
}

// the perspective projection of gluPerspective
Eigen::Matrix4f Perspective(const View& v) {
  const float t = 1.0f / std::tan(0.5f * v.fov_y_deg * std::numbers::pi_v<float> / 180.0f);
  const float aspect = static_cast<float>(v.width_px) / static_cast<float>(v.height_px);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (v.far_m + v.near_m) / (v.near_m - v.far_m);
  p(2, 3) = 2.0f * v.far_m * v.near_m / (v.near_m - v.far_m);
  p(3, 2) = -1.0f;
  return p;
}

void CheckView(const View& v) {
  if (!(v.fov_y_deg > 1.0f && v.fov_y_deg < 170.0f)) {
    throw std::invalid_argument("render view: fov_y_deg must be in (1, 170)");
  }
  if (!(v.near_m > 0.0f && v.far_m > v.near_m)) {
    throw std::invalid_argument("render view: need 0 < near_m < far_m");
  }
  if (v.width_px < 1 || v.width_px > 8192 || v.height_px < 1 || v.height_px > 8192) {
    throw std::invalid_argument("render view: width_px and height_px must be in [1, 8192]");
  }
  if (!((v.target - v.eye).norm() > 0.0f)) {
    throw std::invalid_argument("render view: eye and target are the same point");
  }
}

// Lambert with one light and ambient, two-sided (scene meshes do not agree on a winding)
std::array<std::uint8_t, 3> Shaded(const Eigen::Vector3f* tri,
                                   const std::array<std::uint8_t, 3>& color,
                                   const Drawing& d) {
  const Eigen::Vector3f n = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
  const float len = n.norm();
  const float lambert = len > 0.0f ? std::abs(n.dot(d.light_dir.normalized())) / len : 0.0f;
  const float shade = d.ambient + (1.0f - d.ambient) * lambert;
  std::array<std::uint8_t, 3> out{};
  for (int c = 0; c < 3; ++c) {
    out[c] = static_cast<std::uint8_t>(std::lround(std::min(255.0f, color[c] * shade)));
  }
  return out;
}

}  // namespace

Eigen::Vector2f View::Project(const Eigen::Vector3f& p_world) const {
  const Eigen::Vector4f clip = Perspective(*this) * LookAt(*this) * p_world.homogeneous();
  const Eigen::Vector2f ndc = clip.head<2>() / clip.w();
  return {0.5f * (ndc.x() + 1.0f) * static_cast<float>(width_px),
          0.5f * (1.0f - ndc.y()) * static_cast<float>(height_px)};
}

struct HeadlessGl::Egl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;
};

HeadlessGl::HeadlessGl(int width_px, int height_px)
    : egl_(std::make_unique<Egl>()), width_px_(width_px), height_px_(height_px) {
  const auto fail = [](const std::string& what) {
    throw std::runtime_error("headless OpenGL: " + what + " (EGL error 0x" + [] {
      char hex[16];
      std::snprintf(hex, sizeof hex, "%x", static_cast<unsigned>(eglGetError()));
      return std::string(hex);
    }() + "; Mesa's libegl-mesa0 and libgl1-mesa-dri provide it)");
  };
  const auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_display == nullptr) fail("no eglGetPlatformDisplayEXT");
  egl_->display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (egl_->display == EGL_NO_DISPLAY || !eglInitialize(egl_->display, nullptr, nullptr)) {
    fail("no surfaceless EGL display");
  }
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                   EGL_PBUFFER_BIT,
                                   EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_DEPTH_SIZE,
                                   24,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(egl_->display, config_attribs, &config, 1, &configs) || configs < 1) {
    fail("no RGB8 + depth24 pbuffer config");
  }
  const EGLint surface_attribs[] = {EGL_WIDTH, width_px, EGL_HEIGHT, height_px, EGL_NONE};
  egl_->surface = eglCreatePbufferSurface(egl_->display, config, surface_attribs);
  if (egl_->surface == EGL_NO_SURFACE)
    fail("cannot make a " + std::to_string(width_px) + "x" + std::to_string(height_px) +
         " pbuffer");
  if (!eglBindAPI(EGL_OPENGL_API)) fail("no desktop OpenGL API");
  egl_->context = eglCreateContext(egl_->display, config, EGL_NO_CONTEXT, nullptr);
  if (egl_->context == EGL_NO_CONTEXT) fail("cannot create a context");
  if (!eglMakeCurrent(egl_->display, egl_->surface, egl_->surface, egl_->context)) {
    fail("cannot make the context current");
  }
}

HeadlessGl::~HeadlessGl() {
  if (egl_->display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (egl_->context != EGL_NO_CONTEXT) eglDestroyContext(egl_->display, egl_->context);
  if (egl_->surface != EGL_NO_SURFACE) eglDestroySurface(egl_->display, egl_->surface);
  eglTerminate(egl_->display);
}

RgbImage HeadlessGl::Render(const Drawing& d, const View& view) {
  CheckView(view);
  if (view.width_px != width_px_ || view.height_px != height_px_) {
    throw std::invalid_argument("render view: size differs from the context's");
  }
  if (d.triangle_vertices.size() != 3 * d.triangle_colors.size() ||
      d.points.size() != d.point_colors.size()) {
    throw std::invalid_argument("render drawing: a colour list does not match its geometry");
  }
  if (d.keep_half_spaces.size() > 6) {
    throw std::invalid_argument("render drawing: at most 6 clip planes");
  }
  if (!(d.point_size_px >= 1.0f && d.point_size_px <= 64.0f)) {
    throw std::invalid_argument("render drawing: point_size_px must be in [1, 64]");
  }
  eglMakeCurrent(egl_->display, egl_->surface, egl_->surface, egl_->context);
  glViewport(0, 0, width_px_, height_px_);
  glClearColor(d.background[0] / 255.0f, d.background[1] / 255.0f, d.background[2] / 255.0f, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glDisable(GL_POINT_SMOOTH);
  glMatrixMode(GL_PROJECTION);
  const Eigen::Matrix4f projection = Perspective(view);
  glLoadMatrixf(projection.data());
  glMatrixMode(GL_MODELVIEW);
  const Eigen::Matrix4f model_view = LookAt(view);
  glLoadMatrixf(model_view.data());
  // the kept half-spaces, given in world coordinates under the current model-view
  for (size_t i = 0; i < d.keep_half_spaces.size(); ++i) {
    const Eigen::Vector4d plane = d.keep_half_spaces[i].cast<double>();
    glClipPlane(GL_CLIP_PLANE0 + static_cast<GLenum>(i), plane.data());
    glEnable(GL_CLIP_PLANE0 + static_cast<GLenum>(i));
  }

  std::vector<std::array<std::uint8_t, 3>> vertex_colors;
  vertex_colors.reserve(d.triangle_vertices.size());
  for (size_t t = 0; t < d.triangle_colors.size(); ++t) {
    const auto c = Shaded(&d.triangle_vertices[3 * t], d.triangle_colors[t], d);
    vertex_colors.insert(vertex_colors.end(), {c, c, c});
  }
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  if (!d.triangle_vertices.empty()) {
    glVertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), d.triangle_vertices.data());
    glColorPointer(3, GL_UNSIGNED_BYTE, 3, vertex_colors.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(d.triangle_vertices.size()));
  }
  if (!d.points.empty()) {
    glPointSize(d.point_size_px);
    glVertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), d.points.data());
    glColorPointer(3, GL_UNSIGNED_BYTE, 3, d.point_colors.data());
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(d.points.size()));
  }
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  for (size_t i = 0; i < d.keep_half_spaces.size(); ++i) {
    glDisable(GL_CLIP_PLANE0 + static_cast<GLenum>(i));
  }
  glFinish();

  RgbImage image;
  image.width = width_px_;
  image.height = height_px_;
  image.rgb.resize(static_cast<size_t>(3) * width_px_ * height_px_);
  std::vector<std::uint8_t> bottom_up(image.rgb.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_px_, height_px_, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("headless OpenGL: drawing failed");
  const size_t row = static_cast<size_t>(3) * width_px_;
  for (int r = 0; r < height_px_; ++r) {
    std::copy_n(bottom_up.data() + row * (height_px_ - 1 - r), row, image.rgb.data() + row * r);
  }
  return image;
}

}  // namespace rgbdlab::render
