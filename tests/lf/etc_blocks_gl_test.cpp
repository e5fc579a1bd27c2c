// lfr's ETC2 (punch-through alpha) and EAC R11 decoders against the GL driver's own: random
// blocks (every mode: differential, T, H and planar, opaque or not) uploaded as the formats
// OpenGL ES 3.0 defines, fetched texel by texel and read back, must be what lf decodes.
#include <GLES3/gl3.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "lfr/lf/gles/gl_program.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/testing/gl_fixture.hpp"
#include "lfr/testing/gl_required.hpp"

namespace {
namespace etc_on_gl {  // its own names: the tests are built as one unity source

constexpr GLsizei kWidth = 256;  // texels: 64 x 16 blocks
constexpr GLsizei kHeight = 64;
constexpr std::size_t kBlocks = std::size_t{kWidth / 4} * (kHeight / 4);

constexpr const char* kFullScreen = R"(#version 300 es
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
})";

// Colour as it is; an R11 value split into 8 high and 3 low bits, each exact in 8 bits.
constexpr const char* kFetchColour = R"(#version 300 es
precision highp float;
uniform highp sampler2D map;
out vec4 fragment;
void main() { fragment = texelFetch(map, ivec2(gl_FragCoord.xy), 0); })";
constexpr const char* kFetchR11 = R"(#version 300 es
precision highp float;
uniform highp sampler2D map;
out vec4 fragment;
void main() {
  uint v = uint(texelFetch(map, ivec2(gl_FragCoord.xy), 0).r * 2047.0 + 0.5);
  fragment = vec4(float(v >> 3u) / 255.0, float(v & 7u) / 255.0, 0.0, 1.0);
})";

// The texture of `format` holding `blocks` (row after row of blocks), fetched by `shader`
// into an RGBA8 image of the same size.
std::vector<std::uint8_t> fetch(const lfr::lf::EglContext& context, GLenum format,
                                const std::vector<std::byte>& blocks, const char* shader) {
  auto program = lfr::lf::GlProgram::create(context, kFullScreen, shader);
  EXPECT_TRUE(program) << program.error().stage << ": " << program.error().log;
  if (!program) {
    return {};
  }
  GLuint map = 0;
  GLuint target = 0;
  GLuint fbo = 0;
  GLuint vao = 0;
  glGenTextures(1, &map);
  glBindTexture(GL_TEXTURE_2D, map);
  glCompressedTexImage2D(GL_TEXTURE_2D, 0, format, kWidth, kHeight, 0,
                         static_cast<GLsizei>(blocks.size()), blocks.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glGenTextures(1, &target);
  glBindTexture(GL_TEXTURE_2D, target);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, kWidth, kHeight);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target, 0);
  EXPECT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum{GL_FRAMEBUFFER_COMPLETE});
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glViewport(0, 0, kWidth, kHeight);
  glUseProgram(program->id());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, map);
  glUniform1i(glGetUniformLocation(program->id(), "map"), 0);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  std::vector<std::uint8_t> pixels(std::size_t{kWidth} * kHeight * 4);
  glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  EXPECT_EQ(glGetError(), GLenum{GL_NO_ERROR});
  glDeleteVertexArrays(1, &vao);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &target);
  glDeleteTextures(1, &map);
  return pixels;
}

std::vector<std::byte> random_blocks(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::byte> blocks(kBlocks * 8);
  for (auto& b : blocks) {
    b = static_cast<std::byte>(rng());
  }
  return blocks;
}

// The image texel of texel t of block b.
std::size_t at(std::size_t b, unsigned t) {
  const std::size_t x = (b % (kWidth / 4)) * 4 + t % 4;
  const std::size_t y = (b / (kWidth / 4)) * 4 + t / 4;
  return (y * kWidth + x) * 4;
}

TEST(EtcBlocksOnGl, Etc2PunchThroughDecodesAsTheDriverDoes) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto blocks = random_blocks(5);
  const auto pixels = fetch(*gl.context, 0x9276, blocks, kFetchColour);  // RGB8 punch-through A1
  ASSERT_EQ(pixels.size(), std::size_t{kWidth} * kHeight * 4);
  std::size_t clear = 0;
  for (std::size_t b = 0; b < kBlocks; ++b) {
    std::uint8_t rgb[16][3];
    bool opaque[16];
    lfr::lf::decode_etc2_a1_block(blocks.data() + b * 8, rgb, opaque);
    for (unsigned t = 0; t < 16; ++t) {
      const std::uint8_t* p = pixels.data() + at(b, t);
      ASSERT_EQ(p[3], opaque[t] ? 255 : 0) << "block " << b << " texel " << t;
      clear += opaque[t] ? 0 : 1;
      for (std::size_t k = 0; k < 3; ++k) {
        ASSERT_EQ(p[k], rgb[t][k]) << "block " << b << " texel " << t << " channel " << k;
      }
    }
  }
  EXPECT_GT(clear, kBlocks) << "transparent texels are tested too";
}

TEST(EtcBlocksOnGl, EacR11DecodesAsTheDriverDoes) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto blocks = random_blocks(6);
  const auto pixels = fetch(*gl.context, 0x9270, blocks, kFetchR11);  // COMPRESSED_R11_EAC
  ASSERT_EQ(pixels.size(), std::size_t{kWidth} * kHeight * 4);
  for (std::size_t b = 0; b < kBlocks; ++b) {
    std::uint16_t values[16];
    lfr::lf::decode_eac_r11_block(blocks.data() + b * 8, values);
    for (unsigned t = 0; t < 16; ++t) {
      const std::uint8_t* p = pixels.data() + at(b, t);
      ASSERT_EQ((unsigned{p[0]} << 3) | p[1], values[t]) << "block " << b << " texel " << t;
    }
  }
}

}  // namespace etc_on_gl
}  // namespace
