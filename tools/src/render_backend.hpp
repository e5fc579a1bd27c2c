#pragma once
// The light-field renderer a command asked for (--backend cpu|gles) behind one face. Asked
// for GLES where there is none (a build without it, no EGL display, a driver below the
// light field's needs), it says why and renders on the CPU instead: the program goes on.

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lfr/lf/gles/egl_context.hpp"
#include "lfr/lf/gles/gles_renderer.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/named_enum.hpp"

namespace CLI {  // NOLINT(readability-identifier-naming): CLI11's own name
class App;
class Option;
}  // namespace CLI

namespace lfr::tools {

#define LFR_TOOLS_BACKENDS(X) \
  X(cpu, "the CPU renderer")  \
  X(gles, "headless OpenGL ES (falls back to the CPU, saying why, where there is none)")
LFR_DECLARE_NAMED_ENUM(Backend, std::uint8_t, LFR_TOOLS_BACKENDS);

class RenderBackend {
 public:
  // The view and batch capacity matter to GLES only; `capacity.depth_blocks` false keeps the
  // maps decoded in memory on either backend. A GLES fallback's reason goes to `notes`,
  // prefixed with `who` ("lfr render").
  static expected<RenderBackend, std::string> open(const lf::LightFieldFile& lf, Backend backend,
                                                   const lf::RenderSettings& settings,
                                                   const lf::GlesRendererOptions& capacity,
                                                   std::string_view who, std::ostream& notes);

  expected<void, lf::Error> render(const lf::Intrinsics& k, const lf::Pose& pose,
                                   lf::RenderMode mode, const lf::ViewBuffers& out);
  expected<void, lf::Error> render_and_compare(const lf::Intrinsics& k,
                                               std::span<const lf::Pose> poses, lf::RenderMode mode,
                                               const lf::ObservedImage& observed,
                                               std::span<lf::Dissimilarity> out);

  // What renders, after any fallback.
  [[nodiscard]] Backend backend() const noexcept { return gles_ ? Backend::gles : Backend::cpu; }
  [[nodiscard]] std::string_view name() const noexcept { return tools::name(backend()); }
  // The GL stack ("llvmpipe (...), OpenGL ES 3.2 Mesa ..., surfaceless"), or "" on the CPU.
  [[nodiscard]] const std::string& gl() const noexcept { return gl_; }
  // Why GLES was asked for and not used, or "".
  [[nodiscard]] const std::string& fallback() const noexcept { return fallback_; }
  // Resident memory the EGL context took when it was created (the GL stack's libraries, the
  // driver's state: the process's, shared by every light field it loads), 0 on the CPU.
  [[nodiscard]] double gl_context_mb() const noexcept { return gl_context_mb_; }

 private:
  RenderBackend() = default;
  std::optional<lf::CpuRenderer> cpu_;
  std::unique_ptr<lf::EglContext> context_;  // held in place: the renderer keeps its address
  std::optional<lf::GlesRenderer> gles_;
  std::string gl_;
  std::string fallback_;
  double gl_context_mb_ = 0.0;
  // The CPU's scratch view for render_and_compare, sized on first use.
  std::vector<std::uint8_t> rgb_;
  std::vector<float> depth_;
  std::vector<std::uint8_t> mask_;
};

// The preamble of every command that renders a light field: the file opened and its renderer
// created, or why not printed to std::cerr as "<who>: ..." (nullopt). The file is held where
// it stays (the renderers keep views of its mapped sections).
struct OpenedLightField {
  std::unique_ptr<lf::LightFieldFile> file;
  RenderBackend renderer;
  // What starting cost: opening the file (checksums included), then creating the renderer
  // (its preparation, and on GLES the context and the upload); resident memory before the
  // file was opened and after the renderer was made, and what of it the EGL context took.
  double open_s = 0.0;
  double create_s = 0.0;
  double resident_mb_before = 0.0;
  double resident_mb_after = 0.0;
  // What loading the light field added: after - before - the GL context (a process's cost).
  [[nodiscard]] double light_field_mb() const noexcept {
    return resident_mb_after - resident_mb_before - renderer.gl_context_mb();
  }
};
[[nodiscard]] std::optional<OpenedLightField> open_light_field(
    const std::string& path, Backend backend, const lf::RenderSettings& settings,
    const lf::GlesRendererOptions& capacity, std::string_view who);

// --backend cpu|gles.
CLI::Option* add_backend_option(CLI::App& app, Backend& backend);

}  // namespace lfr::tools
