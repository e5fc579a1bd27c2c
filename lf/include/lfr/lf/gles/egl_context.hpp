#pragma once
// A headless OpenGL ES 3 context through EGL, for the GLES renderer: no window, no display
// server. Platforms are tried in order: the EGL device platform (EGL_EXT_platform_device:
// NVIDIA desktop, Jetson, DRIVE; a hardware device before Mesa's software one), Mesa's
// surfaceless platform (llvmpipe on CI machines), then the default display with a 1x1
// pbuffer. GLES 3.1 is asked for first, 3.0 is the minimum. Rendering goes to framebuffer
// objects, so the context needs no surface of its own.
//
// The context is current on the thread that created it, which owns it: GL calls from any
// other thread are a bug the renderer refuses (check_thread(): wrong_thread). Built without
// EGL/GLES (LFR_WITH_GLES=OFF), create() returns gl_unavailable.

#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "lfr/lf/error.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/named_enum.hpp"

namespace lfr::lf {

#define LFR_LF_EGL_PLATFORMS(X)                                        \
  X(device, "EGL_EXT_platform_device: a GPU without a display server") \
  X(surfaceless, "EGL_MESA_platform_surfaceless")                      \
  X(default_display, "eglGetDisplay(EGL_DEFAULT_DISPLAY) and a pbuffer")
LFR_DECLARE_NAMED_ENUM(EglPlatform, std::uint8_t, LFR_LF_EGL_PLATFORMS);

// What the renderer may rely on, resolved once at create().
struct GlesExtensions {
  bool texture_compression_dxt1 = false;  // BC1 (EXT_texture_compression_dxt1, or s3tc)
  bool texture_compression_s3tc = false;  // BC1-BC3 (EXT_texture_compression_s3tc)
  bool texture_compression_rgtc = false;  // BC4-BC5 (EXT_texture_compression_rgtc)
  bool texture_compression_bptc = false;  // BC6H-BC7 (EXT_texture_compression_bptc)
  bool texture_compression_astc = false;  // KHR_texture_compression_astc_ldr
  bool color_buffer_float = false;        // EXT_color_buffer_float: render to float targets
};

struct EglContextInfo {
  EglPlatform platform = EglPlatform::surfaceless;
  bool software = false;  // a software rasteriser (llvmpipe, softpipe, SwiftShader)
  int egl_major = 0;
  int egl_minor = 0;
  int gles_major = 0;
  int gles_minor = 0;
  std::string vendor;    // GL_VENDOR
  std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;   // GL_VERSION, e.g. "OpenGL ES 3.2 Mesa 22.3.6"
  GlesExtensions extensions;
};

struct EglContextOptions {
  // Platforms to try, in this order; switching one off skips it (tests pin a platform).
  bool try_device = true;
  bool try_surfaceless = true;
  bool try_default_display = true;
};

class EglContext {
 public:
  // gl_unavailable when no platform gives a GLES 3.0 context (or lfr was built without GLES).
  static expected<EglContext, Error> create(const EglContextOptions& options = {});
  ~EglContext();
  EglContext(EglContext&& other) noexcept;
  EglContext& operator=(EglContext&& other) noexcept;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  [[nodiscard]] const EglContextInfo& info() const noexcept { return info_; }
  // wrong_thread unless called on the thread that created the context; there, the context is
  // made current if another one is (several contexts on one thread, e.g. one renderer per
  // object, take turns: without this a renderer's GL names would be read in another's
  // context). Every renderer call starts with it.
  [[nodiscard]] expected<void, Error> check_thread() const noexcept;
  // One line for people: "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL ES 3.2 Mesa 22.3.6,
  // surfaceless".
  [[nodiscard]] std::string describe() const;

  struct Handles;  // EGL's display and context, kept out of this header

 private:
  EglContext() = default;
  std::unique_ptr<Handles> handles_;
  EglContextInfo info_;
  std::thread::id owner_;
};

}  // namespace lfr::lf
