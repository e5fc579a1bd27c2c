// Shader programs on the headless context: a program draws what it says into a framebuffer
// object and reads back exactly (the GL path the renderer stands on: context, program, FBO,
// readback), and every failure comes back with its stage and the driver's info log.
#include "lfr/lf/gles/gl_program.hpp"

#include <GLES3/gl3.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "lfr/testing/gl_fixture.hpp"
#include "lfr/testing/gl_required.hpp"

namespace {

using lfr::lf::EglContext;
using lfr::lf::Error;
using lfr::lf::GlProgram;

constexpr const char* kFullScreen = R"(#version 300 es
void main() {
  // One triangle over the whole viewport, from the vertex id alone.
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
})";

constexpr const char* kSolid = R"(#version 300 es
precision mediump float;
uniform vec4 colour;
out vec4 fragment;
void main() { fragment = colour; })";

TEST(GlProgram, DrawsIntoAFramebufferAndReadsBackExactly) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  auto program = GlProgram::create(*gl.context, kFullScreen, kSolid);
  ASSERT_TRUE(program) << program.error().stage << ": " << program.error().log;
  constexpr GLsizei kSize = 16;
  GLuint texture = 0;
  GLuint fbo = 0;
  GLuint vao = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, kSize, kSize);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum{GL_FRAMEBUFFER_COMPLETE});
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glViewport(0, 0, kSize, kSize);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glUseProgram(program->id());
  glUniform4f(glGetUniformLocation(program->id(), "colour"), 1.0f, 0.5f, 0.25f, 1.0f);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  std::vector<std::uint8_t> pixels(std::size_t{kSize} * kSize * 4);
  glReadPixels(0, 0, kSize, kSize, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  EXPECT_EQ(glGetError(), GLenum{GL_NO_ERROR});
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < pixels.size(); i += 4) {
    // 0.5 and 0.25 in 8 bits: 127.5 and 63.75, rounded by the rules to 128 and 64 (either
    // neighbour is allowed).
    wrong += pixels[i] != 255 || pixels[i + 1] < 127 || pixels[i + 1] > 128 || pixels[i + 2] < 63 ||
                     pixels[i + 2] > 64 || pixels[i + 3] != 255
                 ? 1u
                 : 0u;
  }
  EXPECT_EQ(wrong, 0u);
  glDeleteVertexArrays(1, &vao);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &texture);
}

TEST(GlProgram, ACompileFailureNamesItsStageAndCarriesTheLog) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto broken = GlProgram::create(*gl.context, kFullScreen,
                                        "#version 300 es\nvoid main() { undeclared = 1.0; }");
  ASSERT_FALSE(broken);
  EXPECT_EQ(broken.error().error, Error::shader_failed);
  EXPECT_EQ(broken.error().stage, "fragment");
  EXPECT_NE(broken.error().log.find("undeclared"), std::string::npos) << broken.error().log;
  const auto vertex =
      GlProgram::create(*gl.context, "#version 300 es\nvoid main() { oops }", kSolid);
  ASSERT_FALSE(vertex);
  EXPECT_EQ(vertex.error().stage, "vertex");
  EXPECT_FALSE(vertex.error().log.empty());
}

TEST(GlProgram, ALinkFailureCarriesTheLinkersLog) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  // The fragment shader reads a varying the vertex shader never writes.
  const auto unlinked = GlProgram::create(*gl.context, kFullScreen, R"(#version 300 es
precision mediump float;
in vec3 normal;
out vec4 fragment;
void main() { fragment = vec4(normal, 1.0); })");
  ASSERT_FALSE(unlinked);
  EXPECT_EQ(unlinked.error().stage, "link");
  EXPECT_FALSE(unlinked.error().log.empty());
}

TEST(GlProgram, IsRefusedOffTheContextsThread) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  Error seen = Error::io_error;
  std::thread other(
      [&] { seen = GlProgram::create(*gl.context, kFullScreen, kSolid).error().error; });
  other.join();
  EXPECT_EQ(seen, Error::wrong_thread);
}

}  // namespace
