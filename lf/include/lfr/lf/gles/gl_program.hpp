#pragma once
// A linked GLES shader program. A compile or link failure comes back as a value with the stage that
// failed and GL's info log, so that a driver's complaint reaches the person reading the error.
// Programs are made and used on the context's own thread.

#include <cstdint>
#include <string>
#include <string_view>

#include "lfr/lf/error.hpp"
#include "lfr/lf/gles/egl_context.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::lf {

struct GlShaderFailure {
  Error error = Error::shader_failed;  // or wrong_thread, gl_unavailable
  std::string stage;                   // "vertex", "fragment" or "link"
  std::string log;                     // the driver's info log
};

class GlProgram {
 public:
  static expected<GlProgram, GlShaderFailure> create(const EglContext& context,
                                                     std::string_view vertex_source,
                                                     std::string_view fragment_source);
  // Deletes the program (in a build with GLES; without, there is none to delete).
  ~GlProgram();  // NOLINT(performance-trivially-destructible)
  GlProgram(GlProgram&& other) noexcept;
  GlProgram& operator=(GlProgram&& other) noexcept;
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  [[nodiscard]] std::uint32_t id() const noexcept { return id_; }

 private:
  explicit GlProgram(std::uint32_t id) : id_(id) {}
  std::uint32_t id_ = 0;
};

}  // namespace lfr::lf
