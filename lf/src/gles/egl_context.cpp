#include "lfr/lf/gles/egl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <array>
#include <string_view>
#include <utility>

namespace lfr::lf {

// The display stays initialised for the life of the process, never eglTerminate()d: EGL has one
// per platform and process, shared by every context on it (terminating it would end the
// others'), initialising it again reloads the driver, and Mesa's driver, once unloaded,
// leaves allocations behind that leak checkers report.
struct EglContext::Handles {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;  // only on the default display (pbuffer)

  ~Handles() {
    if (display == EGL_NO_DISPLAY) {
      return;
    }
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context != EGL_NO_CONTEXT) {
      eglDestroyContext(display, context);
    }
    if (surface != EGL_NO_SURFACE) {
      eglDestroySurface(display, surface);
    }
  }
};

namespace {

bool has_extension(const char* list, std::string_view name) noexcept {
  if (list == nullptr) {
    return false;
  }
  // Space-separated names: match whole words only (EXT_foo is not EXT_foo_bar).
  for (std::string_view rest(list); !rest.empty();) {
    const auto space = rest.find(' ');
    if (rest.substr(0, space) == name) {
      return true;
    }
    if (space == std::string_view::npos) {
      break;
    }
    rest.remove_prefix(space + 1);
  }
  return false;
}

std::string gl_string(GLenum what) {
  const auto* s = reinterpret_cast<const char*>(glGetString(what));
  return s != nullptr ? s : "";
}

// The EGL display of a device, a hardware one before Mesa's software device.
EGLDisplay device_display() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_platform_device") ||
      !has_extension(client, "EGL_EXT_device_enumeration")) {
    return EGL_NO_DISPLAY;
  }
  const auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  const auto device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  const auto platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (query_devices == nullptr || platform_display == nullptr) {
    return EGL_NO_DISPLAY;
  }
  std::array<EGLDeviceEXT, 16> devices{};
  EGLint count = 0;
  if (query_devices(static_cast<EGLint>(devices.size()), devices.data(), &count) == EGL_FALSE ||
      count <= 0) {
    return EGL_NO_DISPLAY;
  }
  const auto software = [&](EGLDeviceEXT d) {
    return device_string != nullptr &&
           has_extension(device_string(d, EGL_EXTENSIONS), "EGL_MESA_device_software");
  };
  for (const bool want_software : {false, true}) {
    for (EGLint i = 0; i < count; ++i) {
      if (software(devices[static_cast<std::size_t>(i)]) == want_software) {
        return platform_display(EGL_PLATFORM_DEVICE_EXT, devices[static_cast<std::size_t>(i)],
                                nullptr);
      }
    }
  }
  return EGL_NO_DISPLAY;
}

EGLDisplay surfaceless_display() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_MESA_platform_surfaceless")) {
    return EGL_NO_DISPLAY;
  }
  const auto platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  return platform_display != nullptr
             ? platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)
             : EGL_NO_DISPLAY;
}

// A GLES 3.1 context, else 3.0, current on this thread; false when the display gives none.
bool open_on(EGLDisplay display, EglPlatform platform, EglContext::Handles& h,
             EglContextInfo& info) {
  EGLint major = 0;
  EGLint minor = 0;
  if (display == EGL_NO_DISPLAY || eglInitialize(display, &major, &minor) == EGL_FALSE) {
    return false;
  }
  h.display = display;
  info.egl_major = major;
  info.egl_minor = minor;
  if (eglBindAPI(EGL_OPENGL_ES_API) == EGL_FALSE) {
    return false;
  }
  const bool pbuffer = platform == EglPlatform::default_display;
  const std::array<EGLint, 5> wanted{EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE,
                                     pbuffer ? EGL_PBUFFER_BIT : 0, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (eglChooseConfig(display, wanted.data(), &config, 1, &configs) == EGL_FALSE || configs < 1) {
    return false;
  }
  for (const EGLint want_minor : {1, 0}) {
    const std::array<EGLint, 5> attributes{EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION,
                                           want_minor, EGL_NONE};
    h.context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes.data());
    if (h.context != EGL_NO_CONTEXT) {
      break;
    }
  }
  if (h.context == EGL_NO_CONTEXT) {
    return false;
  }
  if (pbuffer) {
    const std::array<EGLint, 5> size{EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    h.surface = eglCreatePbufferSurface(display, config, size.data());
    if (h.surface == EGL_NO_SURFACE) {
      return false;
    }
  }
  if (eglMakeCurrent(display, h.surface, h.surface, h.context) == EGL_FALSE) {
    return false;
  }
  GLint gl_major = 0;
  GLint gl_minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &gl_major);
  glGetIntegerv(GL_MINOR_VERSION, &gl_minor);
  if (gl_major < 3) {
    return false;
  }
  info.platform = platform;
  info.gles_major = gl_major;
  info.gles_minor = gl_minor;
  info.vendor = gl_string(GL_VENDOR);
  info.renderer = gl_string(GL_RENDERER);
  info.version = gl_string(GL_VERSION);
  for (const char* soft : {"llvmpipe", "softpipe", "SwiftShader"}) {
    info.software = info.software || info.renderer.find(soft) != std::string::npos;
  }
  GlesExtensions& e = info.extensions;
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i) {
    const auto* ext =
        reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    const std::string_view x = ext != nullptr ? ext : "";
    e.texture_compression_s3tc =
        e.texture_compression_s3tc || x == "GL_EXT_texture_compression_s3tc";
    e.texture_compression_dxt1 = e.texture_compression_dxt1 ||
                                 x == "GL_EXT_texture_compression_s3tc" ||
                                 x == "GL_EXT_texture_compression_dxt1";
    e.texture_compression_rgtc =
        e.texture_compression_rgtc || x == "GL_EXT_texture_compression_rgtc";
    e.texture_compression_bptc =
        e.texture_compression_bptc || x == "GL_EXT_texture_compression_bptc";
    e.texture_compression_astc =
        e.texture_compression_astc || x == "GL_KHR_texture_compression_astc_ldr";
    e.color_buffer_float = e.color_buffer_float || x == "GL_EXT_color_buffer_float";
  }
  return true;
}

}  // namespace

expected<EglContext, Error> EglContext::create(const EglContextOptions& options) {
  struct Candidate {
    bool wanted;
    EglPlatform platform;
    EGLDisplay (*display)();
  };
  const std::array<Candidate, 3> order{{
      {options.try_device, EglPlatform::device, &device_display},
      {options.try_surfaceless, EglPlatform::surfaceless, &surfaceless_display},
      {options.try_default_display, EglPlatform::default_display,
       [] { return eglGetDisplay(EGL_DEFAULT_DISPLAY); }},
  }};
  for (const Candidate& c : order) {
    if (!c.wanted) {
      continue;
    }
    auto handles = std::make_unique<Handles>();
    EglContextInfo info;
    if (open_on(c.display(), c.platform, *handles, info)) {
      EglContext ctx;
      ctx.handles_ = std::move(handles);
      ctx.info_ = std::move(info);
      ctx.owner_ = std::this_thread::get_id();
      return ctx;
    }
    // ~Handles releases whatever this platform got as far as.
  }
  return unexpected(Error::gl_unavailable);
}

EglContext::~EglContext() = default;
EglContext::EglContext(EglContext&& other) noexcept = default;
EglContext& EglContext::operator=(EglContext&& other) noexcept = default;

expected<void, Error> EglContext::check_thread() const noexcept {
  if (handles_ == nullptr || std::this_thread::get_id() != owner_) {
    return unexpected(Error::wrong_thread);
  }
  const Handles& h = *handles_;
  if (eglGetCurrentContext() != h.context &&
      eglMakeCurrent(h.display, h.surface, h.surface, h.context) == EGL_FALSE) {
    return unexpected(Error::gl_unavailable);
  }
  return {};
}

std::string EglContext::describe() const {
  return info_.renderer + ", " + info_.version + ", " + std::string(name(info_.platform));
}

}  // namespace lfr::lf
