#pragma once
// The light field room's errors: files, codecs, renderers.

#include "lfr/platform/named_enum.hpp"

namespace lfr::lf {

#define LFR_LF_ERRORS(X)                                                             \
  X(io_error, "file could not be opened, mapped or read")                            \
  X(bad_magic, "not a light field file (wrong magic number)")                        \
  X(unsupported_version, "file format version not supported by this build")          \
  X(truncated, "file ends before the size its header declares")                      \
  X(invalid_header, "a header field is out of its valid range")                      \
  X(checksum_mismatch, "a section's checksum does not match its contents")           \
  X(unsupported_codec, "texel codec not known or not compiled in")                   \
  X(invalid_argument, "argument outside its documented range")                       \
  X(gl_unavailable, "no usable EGL display or OpenGL ES 3 context")                  \
  X(shader_failed, "a shader failed to compile or link")                             \
  X(wrong_thread, "GL calls must come from the thread that owns the context")        \
  X(gl_limit, "the GL driver's limits are below what the light field or view needs") \
  X(no_threads, "the renderer's worker threads could not be started")                \
  X(unsupported_mode, "this renderer does not implement the render mode asked for")  \
  X(out_of_memory, "the system refused the memory that create() asked for")

LFR_DECLARE_ERROR_ENUM(Error, LFR_LF_ERRORS);

}  // namespace lfr::lf
