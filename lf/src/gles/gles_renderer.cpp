#include "lfr/lf/gles/gles_renderer.hpp"

#include <GLES3/gl3.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "gles/shaders.hpp"
#include "lfr/lf/geometry/camera_frame.hpp"
#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/geometry/parabolic_map.hpp"
#include "lfr/lf/render/depth_pyramid.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/platform/byte_order.hpp"
#include "render/ray_cast_geometry.hpp"

namespace lfr::lf {
namespace {

// Data textures are this many texels wide (GLES 3.0 guarantees 2048).
constexpr int kDataWidth = 1024;
constexpr int kMaxPyramidLevels = 16;  // u_pyramid_origin's length in the shader
// The proxy: a level-1 icosphere (80 faces), scaled so that its faces clear the sphere.
constexpr int kProxyLevel = 1;
// EXT_texture_compression_s3tc's formats (not in the core GLES 3 header).
constexpr GLenum kCompressedRgbDxt1 = 0x83F0;
constexpr GLenum kCompressedRgbaDxt3 = 0x83F2;
// OpenGL ES 3.0's own (every driver samples it; GLES3/gl3.h names it too).
constexpr GLenum kCompressedRgb8PunchthroughAlpha1Etc2 = 0x9276;
// The comparison's sums: four RGBA32UI targets per reduction pass (compare_rows.frag), the
// most draw buffers GLES 3.0 guarantees.
constexpr std::size_t kSumTargets = 4;
constexpr std::size_t kSumsPerCandidate = kSumTargets * 4;
// RenderMode::warp: the cameras one instanced draw warps (warp.vert's u_cams), and the spacing
// (pixels, at the object's centre) that the level of detail aims its mesh's vertices at: the
// mesh only seeds the resolve, which finds the surface exactly, so it may be coarse (on
// llvmpipe, whose vertex work is serial, 2 px cost 39 ms a 128x128 view, 4 px 17-19, 8 px 13.6,
// 16 px 13.0, at the same PSNR; a GPU's vertex work is nearly free).
constexpr int kWarpBatch = 64;
constexpr float kWarpSpacing = 8.0f;
// Depth per lateral distance of the steepest surface the warp's seeds allow for (CpuWarp's
// kSteepestSlope): the search starts this far in front of a neighbour's warped surface.
constexpr float kSteepestSlope = 3.0f;
constexpr std::size_t kModes = 4;  // naive, paper, fast, warp

// A shader's source: the #version line, its defines, `prelude` (shared functions), its body.
std::string program_source(std::string_view body, int mode, std::string_view prelude = {}) {
  std::string s = "#version 300 es\n";
  if (mode >= 0) {
    s += "#define MODE " + std::to_string(mode) + "\n";
  }
  s += "#define WARP_BATCH " + std::to_string(kWarpBatch) + "\n";
  s += "#define DATA_WIDTH " + std::to_string(kDataWidth) + "\n";
  s += prelude;
  s += body;
  return s;
}

// What the shaders that read depth maps (the ray caster, the warp) are given: how to read a
// code from the depth texture the host uploaded.
// `blocks`: the codec whose depth blocks went up (raw: the decoded codes did); `etc2_colour`:
// ETC2's colour blocks went up as integer texels, decoded in the shader.
// `map_tiles`: maps a side of each array layer (MapTiling); `pyramid`: a camera's pyramid
// layer's size (pyramid_layout).
std::string depth_prelude(Codec blocks, bool etc2_colour, std::uint32_t map_tiles,
                          glm::uvec2 pyramid) {
  return std::string("#define DEPTH_BC4 ") + (blocks == Codec::bc1_bc4 ? "1\n" : "0\n") +
         "#define DEPTH_EAC " + (blocks == Codec::etc2_eac ? "1\n" : "0\n") +
         "#define COLOUR_ETC2 " + (etc2_colour ? "1\n" : "0\n") + "#define MAP_TILES " +
         std::to_string(map_tiles) + "\n#define PYRAMID_WIDTH " + std::to_string(pyramid.x) +
         "\n#define PYRAMID_HEIGHT " + std::to_string(pyramid.y) + "\n" + shaders::kDepthCodeGlsl;
}

// Where the cameras' maps lie in their array textures: tiles x tiles maps to a layer, camera
// by camera along the rows of a layer, then the next layer. One a layer wherever the driver has
// a layer per camera; more where it has fewer (GLES 3.0 promises 256 layers; llvmpipe, Mali,
// Adreno and NVIDIA's drivers have 2048, fewer than a 2562-camera light field has maps).
// depth_code.glsl's map_at() is its shader side.
struct MapTiling {
  std::uint32_t tiles = 1;
  [[nodiscard]] std::uint32_t per_layer() const noexcept { return tiles * tiles; }
  [[nodiscard]] std::uint32_t layers(std::uint32_t cameras) const noexcept {
    return (cameras + per_layer() - 1) / per_layer();
  }
  // Camera `cam`'s map's first texel (in maps of `size` texels a side) and its layer.
  [[nodiscard]] std::array<GLint, 3> at(std::uint32_t cam, glm::uvec2 size) const noexcept {
    const std::uint32_t i = cam % per_layer();
    return {static_cast<GLint>((i % tiles) * size.x), static_cast<GLint>((i / tiles) * size.y),
            static_cast<GLint>(cam / per_layer())};
  }
};
// The fewest maps a side that fit `cameras` into `max_layers` layers (0 where none does).
std::uint32_t map_tiles_for(std::uint32_t cameras, std::uint32_t resolution, GLint max_layers,
                            GLint max_size) noexcept {
  if (max_layers <= 0 || max_size <= 0) {
    return 0;
  }
  std::uint32_t tiles = 1;
  while (MapTiling{tiles}.layers(cameras) > static_cast<std::uint32_t>(max_layers)) {
    ++tiles;
  }
  return std::uint64_t{tiles} * resolution <= static_cast<std::uint64_t>(max_size) ? tiles : 0;
}

// Where each level of a camera's pyramid sits in its layer of the pyramid texture: level 0 at
// the origin, the coarser ones in a column beside it (a quarter less texture than all side by
// side: 15.8 MB, not 21, for 642 maps of 256x256), and the layer's size. Where the shader
// bounds the depth blocks itself (finest_in_blocks(): bc1_bc4's, etc2_eac's with its colour
// blocks in the shader) level 0 is left out (its cells are the blocks: depth_code.glsl's
// block_bounds) and the column is the layer: 2.6 MB of 8-bit cells, not 7.9.
struct PyramidLayout {
  std::array<GLint, std::size_t{2} * kMaxPyramidLevels> origins{};  // x, y per level
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::size_t first_level = 0;  // the first level in the texture
};
PyramidLayout pyramid_layout(const DepthPyramid& levels, bool finest_in_blocks) {
  PyramidLayout p;
  p.first_level = finest_in_blocks ? 1 : 0;
  const std::uint32_t first = finest_in_blocks ? 0 : levels.level_cells(0);
  p.width = first + (levels.level_count() > 1 ? levels.level_cells(1) : 0);
  std::uint32_t y = 0;
  for (std::size_t l = 1; l < levels.level_count(); ++l) {
    p.origins[2 * l] = static_cast<GLint>(first);
    p.origins[2 * l + 1] = static_cast<GLint>(y);
    y += levels.level_cells(l);
  }
  // At least one cell: a map of one block has no level in the texture.
  p.width = std::max(p.width, 1u);
  p.height = std::max({first, y, 1u});
  return p;
}

// A pyramid cell's bound (a uint16 depth code) as the 8-bit code whose widening (the codec's,
// depth_code.glsl's widen_code8) still bounds it: for a minimum the largest whose widening is
// at most the code, for a maximum the smallest at least it. Exact for codes that are 8-bit
// ones widened (bc1_bc4's); the empty cell (kDepthEmpty, 0) stays empty (kDepth8Empty, 0).
std::uint8_t narrow_bound(std::uint16_t code, bool maximum) noexcept {
  if (code == kDepthEmpty) {
    return kDepth8Empty;
  }
  const auto widen = [](unsigned c) { return (c * unsigned{kDepthMaxCode} + 127u) / 254u; };
  unsigned c = (code * 254u + 32767u) / unsigned{kDepthMaxCode};  // the nearest
  if (maximum) {
    while (widen(c) < code) {
      ++c;
    }
  } else {
    while (c > 0 && widen(c) > code) {
      --c;
    }
  }
  return static_cast<std::uint8_t>(c);
}

// Whether the driver samples `codec`'s colour blocks as the file stores them: BC1 for
// bc1_bc4 and BC2 = DXT3 for dxt3 where it has S3TC; ETC2 with punch-through alpha for
// etc2_eac always, OpenGL ES 3.0 requiring it.
bool samples_colour_blocks(const GlesExtensions& ext, Codec codec) noexcept {
  return (codec == Codec::bc1_bc4 && ext.texture_compression_dxt1) ||
         (codec == Codec::dxt3 && ext.texture_compression_s3tc) || codec == Codec::etc2_eac;
}

GlShaderFailure failure(Error e, std::string log = {}) {
  GlShaderFailure f;
  f.error = e;
  f.log = std::move(log);
  return f;
}

// A 2D texture of `items` texels, kDataWidth wide, filled from `data` (`channels` values of
// `type` per texel).
GLuint data_texture(GLenum internal, GLenum format, GLenum type, const void* data,
                    std::size_t items, std::size_t bytes_per_item) {
  const auto rows = static_cast<GLsizei>((items + kDataWidth - 1) / kDataWidth);
  std::vector<std::uint8_t> padded(static_cast<std::size_t>(rows) * kDataWidth * bytes_per_item, 0);
  std::memcpy(padded.data(), data, items * bytes_per_item);
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal, kDataWidth, std::max(rows, 1));
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kDataWidth, rows, format, type, padded.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

// An element buffer holding `data`, bound to the vertex array bound now.
template <typename Index>
GLuint element_buffer(std::span<const Index> data) {
  GLuint b = 0;
  glGenBuffers(1, &b);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size_bytes()), data.data(),
               GL_STATIC_DRAW);
  return b;
}

GLuint target_texture(GLenum internal, GLsizei w, GLsizei h) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal, w, h);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

// A framebuffer with `targets` as colour attachments 0, 1, ... (at most kSumTargets); 0 when
// the driver cannot render to them.
GLuint framebuffer(std::span<const GLuint> targets) {
  GLuint f = 0;
  glGenFramebuffers(1, &f);
  glBindFramebuffer(GL_FRAMEBUFFER, f);
  std::array<GLenum, kSumTargets> draw{};
  for (std::size_t i = 0; i < targets.size() && i < draw.size(); ++i) {
    draw[i] = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i);
    glFramebufferTexture2D(GL_FRAMEBUFFER, draw[i], GL_TEXTURE_2D, targets[i], 0);
  }
  glDrawBuffers(static_cast<GLsizei>(std::min(targets.size(), draw.size())), draw.data());
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (!complete) {
    glDeleteFramebuffers(1, &f);
    return 0;
  }
  return f;
}

float le_float(const std::uint8_t* b) noexcept {
  const std::uint32_t bits = std::uint32_t{b[0]} | (std::uint32_t{b[1]} << 8) |
                             (std::uint32_t{b[2]} << 16) | (std::uint32_t{b[3]} << 24);
  float f = 0.0f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

float bits_float(std::uint32_t bits) noexcept {
  float f = 0.0f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

}  // namespace

struct GlesRenderer::State {
  struct RayUniforms {
    GLint to_model, origin, rotation_z, translation_z, intrinsics, tile_origin;
    GLint rotation, translation, view_size;   // the proxy's vertex shader
    GLint warp_range, tile_end, seed_margin;  // the warp's resolve
  };
  struct WarpUniforms {
    GLint cams, stride, grid, rotation, translation, intrinsics, view_size, depth_range;
  };

  const EglContext* context = nullptr;
  LightFieldInfo info;
  GlesRendererOptions options;
  bool native_colour = false;  // colour sampled in its stored blocks (S3TC, ETC2)
  bool shader_colour = false;  // ... ETC2's decoded in the shader (colour_blocks_in_shader)
  bool native_depth = false;   // depth sampled in its stored blocks (BC4 or EAC R11: info.codec)
  MapTiling tiling;            // the maps' (and pyramids') place in their array textures
  std::array<std::optional<GlProgram>, kModes> ray;  // by RenderMode
  std::array<RayUniforms, kModes> ray_uniforms{};
  std::optional<GlProgram> warp;  // RenderMode::warp's first pass (warp.vert)
  WarpUniforms warp_uniforms{};
  std::vector<glm::vec3> camera_positions;
  std::vector<GLint> warp_cams;  // the cameras a view warps, sized at create
  float longest_edge = 0.0f;     // metres: the icosphere's longest triangle edge
  float discard = 0.0f;          // metres (RayCastGeometry's)
  float texels_per_q = 0.0f;
  std::optional<GlProgram> rows;
  std::optional<GlProgram> sums;
  GLint rows_has_depth = -1;
  GLint rows_has_mask = -1;
  GLint rows_depth_truncation = -1;
  GLint rows_width = -1;
  GLint rows_columns = -1;
  GLint rows_tile_size = -1;
  GLint sums_height = -1;

  // Light field and tables.
  GLuint colour = 0, depth = 0, pyramid = 0, cameras = 0, normals = 0, triangles = 0, table = 0;
  // The proxy mesh.
  GLuint vao = 0, vertices = 0, indices = 0;
  GLsizei index_count = 0;
  // The warp's grid meshes: no attributes (warp.vert reads the maps), one index range per
  // stride 1, 2, 4, ... (its first index and its count), triangle strips.
  GLuint warp_vao = 0, warp_indices = 0;
  GLenum warp_index_type = GL_UNSIGNED_INT;
  std::size_t warp_index_bytes = sizeof(std::uint32_t);
  struct GridLevel {
    std::uint32_t stride;
    GLint grid;  // vertices per row
    std::size_t first;
    GLsizei count;
  };
  std::vector<GridLevel> grid_levels;
  // Targets: the atlas of views, per-row sums, per-candidate sums; the observed image.
  GLuint atlas_colour = 0, atlas_depth = 0, atlas = 0;
  // The warp's nearest surfaces, per pixel of the atlas (a depth target of its own).
  GLuint warp_depth = 0, warp_fbo = 0;
  // The reductions' targets, as compare_rows.frag's outputs: sums, counts, moments, cross.
  std::array<GLuint, kSumTargets> row_targets{};
  std::array<GLuint, kSumTargets> cand_targets{};
  GLuint rows_fbo = 0, sums_fbo = 0;
  std::vector<std::uint32_t> readback;  // kSumsPerCandidate per candidate, sized at create
  GLuint observed_rgb = 0, observed_depth = 0, observed_mask = 0;
  GLuint empty_depth = 0, empty_mask = 0;  // 1x1 stand-ins when the observed image has none
  std::uint32_t columns = 1;               // atlas tiles per row
  // Readback: two pixel buffer objects used in turn, each one view's colour then depth.
  std::array<GLuint, 2> pbo{};
  std::array<Intrinsics, 2> pending{};  // the view each buffer holds
  std::size_t oldest = 0;               // the buffer collect() reads next
  std::size_t in_flight = 0;

  State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;
  ~State() {
    // In this renderer's own context (another may be current: one renderer per object),
    // and only on its thread: a name deleted elsewhere would be another context's.
    if (context == nullptr || !context->check_thread()) {
      return;
    }
    const std::array<GLuint, 15> textures{colour,        depth,        pyramid,    cameras,
                                          normals,       triangles,    table,      atlas_colour,
                                          atlas_depth,   observed_rgb, warp_depth, observed_depth,
                                          observed_mask, empty_depth,  empty_mask};
    glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
    glDeleteTextures(static_cast<GLsizei>(kSumTargets), row_targets.data());
    glDeleteTextures(static_cast<GLsizei>(kSumTargets), cand_targets.data());
    const std::array<GLuint, 4> framebuffers{atlas, rows_fbo, sums_fbo, warp_fbo};
    glDeleteFramebuffers(4, framebuffers.data());
    const std::array<GLuint, 5> buffers{vertices, indices, warp_indices, pbo[0], pbo[1]};
    glDeleteBuffers(5, buffers.data());
    const std::array<GLuint, 2> arrays{vao, warp_vao};
    glDeleteVertexArrays(2, arrays.data());
  }

  expected<void, GlShaderFailure> build_programs(const detail::RayCastGeometry& g,
                                                 const Icosphere& sphere,
                                                 const DepthPyramid& levels,
                                                 const ParabolicMap& map,
                                                 const RenderSettings& settings);
  expected<void, GlShaderFailure> upload(const PreparedLightField& prepared);
  expected<void, GlShaderFailure> upload_maps(const PreparedLightField& prepared);  // upload()'s
  expected<void, GlShaderFailure> build_targets();
  void build_proxy();
  void build_warp_grids(const Icosphere& sphere, const detail::RayCastGeometry& g);
  void draw(const Intrinsics& k, const Pose& pose, RenderMode mode, std::uint32_t tile);
  [[nodiscard]] std::size_t choose_warp_cameras(const Pose& pose);
  void warp_view(const Intrinsics& k, const Pose& pose, glm::vec2 range);
  void bind_light_field() const;
  // The pyramid's finest cells are the depth blocks on the GPU (depth_code.glsl's
  // block_bounds): BC4's, or EAC's where the ETC2 colour blocks, which say which blocks are
  // empty, are read in the shader too.
  [[nodiscard]] bool finest_in_blocks() const noexcept {
    return native_depth && (info.codec == Codec::bc1_bc4 || shader_colour);
  }
};

PreparedMaps GlesRenderer::maps_needed(const EglContext& context, Codec codec,
                                       const GlesRendererOptions& options) noexcept {
  // Colour blocks the driver samples go up as the file holds them: no decoded colour needed;
  // depth blocks that depth_code.glsl decodes (upload_maps()) no decoded depth either.
  if (!samples_colour_blocks(context.info().extensions, codec)) {
    return PreparedMaps::colour_and_depth;
  }
  return options.depth_blocks && (codec == Codec::bc1_bc4 || codec == Codec::etc2_eac)
             ? PreparedMaps::blocks
             : PreparedMaps::depth_only;
}

expected<GlesRenderer, GlShaderFailure> GlesRenderer::create(const EglContext& context,
                                                             const LightFieldFile& lf,
                                                             RenderSettings settings,
                                                             GlesRendererOptions options) {
  settings.warp = false;  // the CPU warp's levels: GLES warps its depth maps as they are
  if (auto ok = context.check_thread(); !ok) {
    return unexpected(failure(ok.error()));
  }
  auto prepared =
      PreparedLightField::create(lf, settings, maps_needed(context, lf.info().codec, options));
  if (!prepared) {
    return unexpected(failure(prepared.error()));
  }
  return create(context, **prepared, options);
}

expected<GlesRenderer, GlShaderFailure> GlesRenderer::create(const EglContext& context,
                                                             const PreparedLightField& prepared,
                                                             GlesRendererOptions options) {
  if (auto ok = context.check_thread(); !ok) {
    return unexpected(failure(ok.error()));
  }
  if (options.max_width == 0 || options.max_height == 0 || options.max_batch == 0 ||
      options.max_width > 16384 || options.max_height > 16384 || options.max_batch > 4096 ||
      options.modes == 0 || (options.modes & ~kAllModeBits) != 0) {
    return unexpected(failure(Error::invalid_argument));
  }
  auto state = std::make_unique<State>();
  State& s = *state;
  s.context = &context;
  s.info = prepared.info();
  s.options = options;

  GLint max_layers = 0;
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  // The atlas: as many tiles per row as fit, rows for the rest.
  s.columns = std::min<std::uint32_t>(options.max_batch,
                                      static_cast<std::uint32_t>(max_size) / options.max_width);
  if (options.max_map_layers > 0) {
    max_layers = std::min(
        max_layers, static_cast<GLint>(std::min<std::uint32_t>(options.max_map_layers, 1u << 30)));
  }
  s.tiling.tiles = map_tiles_for(s.info.cameras, s.info.resolution, max_layers, max_size);
  if (s.columns == 0 || s.tiling.tiles == 0 ||
      std::cmp_greater(((options.max_batch + s.columns - 1) / s.columns) * options.max_height,
                       max_size) ||
      std::cmp_greater(options.max_batch, max_size) ||
      prepared.pyramid().level_count() > static_cast<std::size_t>(kMaxPyramidLevels)) {
    return unexpected(failure(Error::gl_limit));
  }
  if (auto ok = s.upload(prepared); !ok) {
    return unexpected(ok.error());
  }
  if (auto ok = s.build_programs(prepared.geometry(), prepared.sphere(), prepared.pyramid(),
                                 prepared.map(), prepared.settings());
      !ok) {
    return unexpected(ok.error());
  }
  if (auto ok = s.build_targets(); !ok) {
    return unexpected(ok.error());
  }
  s.build_proxy();
  if ((options.modes & mode_bit(RenderMode::warp)) != 0) {
    s.build_warp_grids(prepared.sphere(), prepared.geometry());  // 0.35 MB of grid indices
  }
  if (glGetError() != GL_NO_ERROR) {
    return unexpected(failure(Error::gl_limit, "a GL call failed while uploading"));
  }
  prepared.file().release_resident();  // the colour blocks went up from the file's pages
  return GlesRenderer(std::move(state));
}

expected<void, GlShaderFailure> GlesRenderer::State::upload_maps(
    const PreparedLightField& prepared) {
  const LightFieldFile& lf = prepared.file();
  const auto r = static_cast<GLsizei>(info.resolution);
  const auto layers = static_cast<GLsizei>(tiling.layers(info.cameras));
  const auto tiles = static_cast<GLsizei>(tiling.tiles);
  // Colour and depth, camera by camera, as prepared (a block codec decoded once there). The
  // block codecs' colour blocks go up as they are stored where the driver samples them
  // (samples_colour_blocks): a quarter or a third of the memory, and texel fetches decode them.
  // Depth goes up as the exact codes the CPU decodes (agreement tests and the pyramid compare
  // codes): bc1_bc4's BC4 blocks and etc2_eac's EAC R11 blocks as they are stored, one block an
  // RG32UI texel that depth_code.glsl decodes (EAC's coverage from the ETC2 colour's alpha,
  // sampled as stored), else the decoded codes (dxt3's depth shares its colour blocks).
  shader_colour = options.colour_blocks_in_shader && info.codec == Codec::etc2_eac;
  native_colour = samples_colour_blocks(context->info().extensions, info.codec);
  native_depth = options.depth_blocks &&
                 (info.codec == Codec::bc1_bc4 || (info.codec == Codec::etc2_eac && native_colour));
  if (!native_depth && prepared.depth() == nullptr) {
    return unexpected(failure(Error::invalid_argument, "the preparation has no decoded depth"));
  }
  if (!native_colour && !prepared.has_colour()) {
    return unexpected(failure(Error::invalid_argument, "the preparation has no colour maps"));
  }
  const GLenum compressed = info.codec == Codec::dxt3       ? kCompressedRgbaDxt3
                            : info.codec == Codec::etc2_eac ? kCompressedRgb8PunchthroughAlpha1Etc2
                                                            : kCompressedRgbDxt1;
  const GLsizei blocks_across = r / 4;
  glGenTextures(1, &colour);
  glBindTexture(GL_TEXTURE_2D_ARRAY, colour);
  if (shader_colour) {
    glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_RG32UI, tiles * blocks_across, tiles * blocks_across,
                   layers);
  } else {
    glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, native_colour ? compressed : GL_RGB8, tiles * r,
                   tiles * r, layers);
  }
  glGenTextures(1, &depth);
  glBindTexture(GL_TEXTURE_2D_ARRAY, depth);
  if (native_depth) {
    glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_RG32UI, tiles * blocks_across, tiles * blocks_across,
                   layers);
  } else {
    glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_R16UI, tiles * r, tiles * r, layers);
  }
  // ETC2's and EAC's blocks are big-endian 64-bit words: they go up as (high half, low half).
  const std::size_t map_blocks = std::size_t{info.resolution / 4} * (info.resolution / 4);
  std::vector<std::uint32_t> etc_words(
      info.codec == Codec::etc2_eac && (native_depth || shader_colour) ? 2 * map_blocks : 0);
  const auto as_words = [&](std::span<const std::byte> blocks) {
    for (std::size_t b = 0; b < map_blocks; ++b) {
      const std::uint64_t w = get_be64(blocks.data() + b * 8);
      etc_words[2 * b] = static_cast<std::uint32_t>(w >> 32);
      etc_words[2 * b + 1] = static_cast<std::uint32_t>(w);
    }
    return static_cast<const void*>(etc_words.data());
  };
  for (std::uint32_t cam = 0; cam < info.cameras; ++cam) {
    const void* colour_data = prepared.colour_map(cam).data();
    const void* depth_data = prepared.depth_map(cam).data();
    // Its place in texels and in blocks (a map's texel offsets are whole blocks).
    const std::array<GLint, 3> t = tiling.at(cam, glm::uvec2(info.resolution));
    const std::array<GLint, 3> b = tiling.at(cam, glm::uvec2(info.resolution / 4));
    glBindTexture(GL_TEXTURE_2D_ARRAY, colour);
    if (shader_colour) {
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, b[0], b[1], b[2], blocks_across, blocks_across, 1,
                      GL_RG_INTEGER, GL_UNSIGNED_INT, as_words(lf.colour_map(cam)));
    } else if (native_colour) {
      const auto blocks = lf.colour_map(cam);
      glCompressedTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, t[0], t[1], t[2], r, r, 1, compressed,
                                static_cast<GLsizei>(blocks.size()), blocks.data());
    } else {
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, t[0], t[1], t[2], r, r, 1, GL_RGB, GL_UNSIGNED_BYTE,
                      colour_data);
    }
    glBindTexture(GL_TEXTURE_2D_ARRAY, depth);
    if (native_depth) {
      // BC4: 8 bytes as two little-endian words; EAC: the word's halves.
      static_assert(std::endian::native == std::endian::little);
      const void* words =
          info.codec == Codec::etc2_eac ? as_words(lf.depth_map(cam)) : lf.depth_map(cam).data();
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, b[0], b[1], b[2], blocks_across, blocks_across, 1,
                      GL_RG_INTEGER, GL_UNSIGNED_INT, words);
    } else {
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, t[0], t[1], t[2], r, r, 1, GL_RED_INTEGER,
                      GL_UNSIGNED_SHORT, depth_data);
    }
  }
  for (const GLuint t : {colour, depth}) {
    glBindTexture(GL_TEXTURE_2D_ARRAY, t);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  return {};
}

expected<void, GlShaderFailure> GlesRenderer::State::upload(const PreparedLightField& prepared) {
  const Icosphere& sphere = prepared.sphere();
  const DepthPyramid& levels = prepared.pyramid();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (auto ok = upload_maps(prepared); !ok) {
    return ok;
  }

  // The pyramid: each camera's levels in one tile of a layer (pyramid_layout, tiled as the maps).
  static_assert(DepthPyramid::kFirstLevel == 2, "the finest cells are 4x4 blocks");
  const PyramidLayout layout = pyramid_layout(levels, finest_in_blocks());
  const std::uint32_t width = layout.width;
  const std::uint32_t height = layout.height;
  // With depth blocks the cells go up as 8-bit codes (RG8UI, half the texture; depth_code.glsl
  // widens them back): bc1_bc4's exactly (each is an 8-bit code widened), etc2_eac's 11-bit
  // ones rounded outwards (narrow_bound()), at most 1/254 of the depth range looser.
  std::vector<std::uint16_t> cells(std::size_t{width} * height * 2, 0);
  std::vector<std::uint8_t> narrow(native_depth ? cells.size() : 0);
  glGenTextures(1, &pyramid);
  glBindTexture(GL_TEXTURE_2D_ARRAY, pyramid);
  glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, native_depth ? GL_RG8UI : GL_RG16UI,
                 static_cast<GLsizei>(tiling.tiles * width),
                 static_cast<GLsizei>(tiling.tiles * height),
                 static_cast<GLsizei>(tiling.layers(info.cameras)));
  for (std::uint32_t cam = 0; cam < info.cameras; ++cam) {
    for (std::size_t l = layout.first_level; l < levels.level_count(); ++l) {
      const std::uint32_t n = levels.level_cells(l);
      const auto x0 = static_cast<std::size_t>(layout.origins[2 * l]);
      const auto y0 = static_cast<std::size_t>(layout.origins[2 * l + 1]);
      for (std::uint32_t cy = 0; cy < n; ++cy) {
        for (std::uint32_t cx = 0; cx < n; ++cx) {
          const DepthPyramid::Range c = levels.cell(cam, l, cx, cy);
          const std::size_t at = ((y0 + cy) * width + x0 + cx) * 2;
          cells[at] = c.min;
          cells[at + 1] = c.max;
        }
      }
    }
    for (std::size_t i = 0; i < narrow.size(); ++i) {  // minimum, maximum, minimum, ...
      narrow[i] = narrow_bound(cells[i], i % 2 == 1);
    }
    const std::array<GLint, 3> t = tiling.at(cam, {width, height});
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, t[0], t[1], t[2], static_cast<GLsizei>(width),
                    static_cast<GLsizei>(height), 1, GL_RG_INTEGER,
                    native_depth ? GL_UNSIGNED_BYTE : GL_UNSIGNED_SHORT,
                    native_depth ? static_cast<const void*>(narrow.data()) : cells.data());
  }
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

  // Cameras: position, then the columns of to_camera (as CpuRenderer builds them).
  std::vector<float> camera_data;
  camera_data.reserve(std::size_t{info.cameras} * 16);
  for (const glm::vec3& v : sphere.vertices()) {
    const CameraFrame f = make_camera_frame(v, info.centre, info.camera_radius);
    const std::array<glm::vec3, 4> items{f.position, f.to_camera[0], f.to_camera[1],
                                         f.to_camera[2]};
    for (const glm::vec3& q : items) {
      camera_data.insert(camera_data.end(), {q.x, q.y, q.z, 0.0f});
    }
  }
  cameras = data_texture(GL_RGBA32F, GL_RGBA, GL_FLOAT, camera_data.data(), camera_data.size() / 4,
                         4 * sizeof(float));

  const auto tris = sphere.triangles();
  std::vector<float> normal_data;
  std::vector<std::uint32_t> triangle_data;
  normal_data.reserve(tris.size() * 12);
  triangle_data.reserve(tris.size() * 4);
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    for (const glm::vec3& n : sphere.edge_normals(t)) {
      normal_data.insert(normal_data.end(), {n.x, n.y, n.z, 0.0f});
    }
    triangle_data.insert(triangle_data.end(), {tris[t].v[0], tris[t].v[1], tris[t].v[2], 0u});
  }
  normals = data_texture(GL_RGBA32F, GL_RGBA, GL_FLOAT, normal_data.data(), normal_data.size() / 4,
                         4 * sizeof(float));
  triangles = data_texture(GL_RGBA32UI, GL_RGBA_INTEGER, GL_UNSIGNED_INT, triangle_data.data(),
                           tris.size(), 4 * sizeof(std::uint32_t));
  std::vector<std::uint32_t> table_data(sphere.table_offsets().begin(),
                                        sphere.table_offsets().end());
  table_data.insert(table_data.end(), sphere.table_triangles().begin(),
                    sphere.table_triangles().end());
  table = data_texture(GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, table_data.data(),
                       table_data.size(), sizeof(std::uint32_t));
  return {};
}

expected<void, GlShaderFailure> GlesRenderer::State::build_programs(
    const detail::RayCastGeometry& g, const Icosphere& sphere, const DepthPyramid& levels,
    const ParabolicMap& map, const RenderSettings& settings) {
  const PyramidLayout layout = pyramid_layout(levels, finest_in_blocks());
  const std::string depth_reader =
      depth_prelude(native_depth ? info.codec : Codec::raw, shader_colour, tiling.tiles,
                    {layout.width, layout.height});
  for (int mode = 0; mode < static_cast<int>(kModes); ++mode) {
    if ((options.modes & mode_bit(static_cast<RenderMode>(mode))) == 0) {
      continue;  // not asked for: neither compiled nor kept
    }
    auto p = GlProgram::create(*context, program_source(shaders::kProxyVert, -1),
                               program_source(shaders::kLightFieldFrag, mode, depth_reader));
    if (!p) {
      return unexpected(std::move(p.error()));
    }
    const GLuint id = p->id();
    glUseProgram(id);
    auto u = [id](const char* name) { return glGetUniformLocation(id, name); };
    // Samplers: one unit each, in the order bind_light_field() binds them.
    const std::array<const char*, 8> samplers{"u_colour",  "u_depth",     "u_pyramid",
                                              "u_cameras", "u_normals",   "u_triangles",
                                              "u_table",   "u_warp_depth"};
    for (std::size_t i = 0; i < samplers.size(); ++i) {
      glUniform1i(u(samplers[i]), static_cast<GLint>(i));
    }
    glUniform3f(u("u_centre"), info.centre.x, info.centre.y, info.centre.z);
    glUniform1f(u("u_object_radius"), info.object_radius);
    glUniform1f(u("u_camera_radius"), info.camera_radius);
    glUniform1f(u("u_step"), settings.step * info.object_radius);
    glUniform1f(u("u_tolerance"), g.tolerance);
    glUniform1f(u("u_discard"), g.discard);
    glUniform1i(u("u_resolution"), static_cast<GLint>(info.resolution));
    glUniform1f(u("u_half_res"), g.half_res);
    glUniform1f(u("u_texels_per_q"), g.texels_per_q);
    glUniform1f(u("u_cos_max"), map.cos_max_angle());
    glUniform1f(u("u_depth_near"), info.depth_near);
    glUniform1f(u("u_depth_scale"), g.depth_scale);
    glUniform3f(u("u_box_min"), g.box_min.x, g.box_min.y, g.box_min.z);
    glUniform3f(u("u_box_max"), g.box_max.x, g.box_max.y, g.box_max.z);
    glUniform1i(u("u_table_n"), static_cast<GLint>(sphere.table_resolution()));
    glUniform1i(u("u_table_cells"), static_cast<GLint>(sphere.table_offsets().size() - 1));
    glUniform1i(u("u_pyramid_levels"), static_cast<GLint>(levels.level_count()));
    glUniform2iv(u("u_pyramid_origin"), kMaxPyramidLevels, layout.origins.data());
    ray_uniforms[static_cast<std::size_t>(mode)] = {
        u("u_to_model"),   u("u_origin"),      u("u_rotation_z"), u("u_translation_z"),
        u("u_intrinsics"), u("u_tile_origin"), u("u_rotation"),   u("u_translation"),
        u("u_view_size"),  u("u_warp_range"),  u("u_tile_end"),   u("u_seed_margin")};
    ray[static_cast<std::size_t>(mode)].emplace(std::move(*p));
  }
  discard = g.discard;
  texels_per_q = g.texels_per_q;
  if ((options.modes & mode_bit(RenderMode::warp)) != 0) {
    auto wp = GlProgram::create(*context, program_source(shaders::kWarpVert, -1, depth_reader),
                                program_source(shaders::kWarpFrag, -1));
    if (!wp) {
      return unexpected(std::move(wp.error()));
    }
    warp.emplace(std::move(*wp));
    glUseProgram(warp->id());
    const GLuint id = warp->id();
    auto u = [id](const char* name) { return glGetUniformLocation(id, name); };
    glUniform1i(u("u_colour"), 0);  // bind_light_field()'s units (the colour for EAC's coverage)
    glUniform1i(u("u_depth"), 1);
    glUniform1i(u("u_cameras"), 3);
    glUniform1i(u("u_resolution"), static_cast<GLint>(info.resolution));
    glUniform1f(u("u_half_res"), g.half_res);
    glUniform1f(u("u_texels_per_q"), g.texels_per_q);
    glUniform1f(u("u_depth_near"), info.depth_near);
    glUniform1f(u("u_depth_scale"), g.depth_scale);
    warp_uniforms = {u("u_cams"),        u("u_stride"),     u("u_grid"),      u("u_rotation"),
                     u("u_translation"), u("u_intrinsics"), u("u_view_size"), u("u_depth_range")};
  }
  auto r = GlProgram::create(*context, program_source(shaders::kFullscreenVert, -1),
                             program_source(shaders::kCompareRowsFrag, -1));
  if (!r) {
    return unexpected(std::move(r.error()));
  }
  rows.emplace(std::move(*r));
  glUseProgram(rows->id());
  auto ur = [this](const char* name) { return glGetUniformLocation(rows->id(), name); };
  const std::array<const char*, 5> row_samplers{"u_rendered", "u_rendered_depth", "u_observed",
                                                "u_observed_depth", "u_observed_mask"};
  for (std::size_t i = 0; i < row_samplers.size(); ++i) {
    glUniform1i(ur(row_samplers[i]), static_cast<GLint>(i));
  }
  rows_has_depth = ur("u_has_depth");
  rows_has_mask = ur("u_has_mask");
  rows_depth_truncation = ur("u_depth_truncation");
  rows_width = ur("u_width");
  rows_columns = ur("u_columns");
  rows_tile_size = ur("u_tile_size");
  auto t = GlProgram::create(*context, program_source(shaders::kFullscreenVert, -1),
                             program_source(shaders::kCompareSumFrag, -1));
  if (!t) {
    return unexpected(std::move(t.error()));
  }
  sums.emplace(std::move(*t));
  glUseProgram(sums->id());
  const std::array<const char*, kSumTargets> sum_samplers{"u_row_sums", "u_row_counts",
                                                          "u_row_moments", "u_row_cross"};
  for (std::size_t i = 0; i < sum_samplers.size(); ++i) {
    glUniform1i(glGetUniformLocation(sums->id(), sum_samplers[i]), static_cast<GLint>(i));
  }
  sums_height = glGetUniformLocation(sums->id(), "u_height");
  glUseProgram(0);
  return {};
}

expected<void, GlShaderFailure> GlesRenderer::State::build_targets() {
  const auto w = static_cast<GLsizei>(options.max_width);
  const auto h = static_cast<GLsizei>(options.max_height);
  const auto batch = static_cast<GLsizei>(options.max_batch);
  const auto cols = static_cast<GLsizei>(columns);
  const GLsizei tile_rows = (batch + cols - 1) / cols;
  atlas_colour = target_texture(GL_RGBA8, cols * w, tile_rows * h);
  atlas_depth = target_texture(GL_RGBA8, cols * w, tile_rows * h);
  const std::array<GLuint, 2> atlas_targets{atlas_colour, atlas_depth};
  atlas = framebuffer(atlas_targets);
  for (std::size_t i = 0; i < kSumTargets; ++i) {
    row_targets[i] = target_texture(GL_RGBA32UI, batch, h);
    cand_targets[i] = target_texture(GL_RGBA32UI, batch, 1);
  }
  glGenTextures(1, &warp_depth);
  glBindTexture(GL_TEXTURE_2D, warp_depth);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT32F, cols * w, tile_rows * h);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glGenFramebuffers(1, &warp_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, warp_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, warp_depth, 0);
  const GLenum none = GL_NONE;
  glDrawBuffers(1, &none);
  const bool warp_complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (!warp_complete) {
    return unexpected(failure(Error::gl_limit, "the warp's depth target is not complete"));
  }
  rows_fbo = framebuffer(row_targets);
  sums_fbo = framebuffer(cand_targets);
  readback.assign(std::size_t{options.max_batch} * kSumsPerCandidate, 0);
  if (atlas == 0 || rows_fbo == 0 || sums_fbo == 0) {
    return unexpected(failure(Error::gl_limit, "a render target is not complete"));
  }
  observed_rgb = target_texture(GL_RGB8, w, h);
  observed_depth = target_texture(GL_R32F, w, h);
  observed_mask = target_texture(GL_R8, w, h);
  empty_depth = target_texture(GL_R32F, 1, 1);
  empty_mask = target_texture(GL_R8, 1, 1);
  glGenBuffers(2, pbo.data());
  for (const GLuint b : pbo) {
    glBindBuffer(GL_PIXEL_PACK_BUFFER, b);
    glBufferData(GL_PIXEL_PACK_BUFFER,
                 static_cast<GLsizeiptr>(std::size_t{options.max_width} * options.max_height * 8),
                 nullptr, GL_STREAM_READ);
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  return {};
}

void GlesRenderer::State::build_proxy() {
  // A convex mesh around the bounding sphere: the icosphere's vertices pushed out until its
  // flattest face (the one nearest the centre) clears the sphere.
  auto proxy = Icosphere::create(kProxyLevel);
  const auto verts = proxy->vertices();
  const auto tris = proxy->triangles();
  float inradius = 1.0f;
  for (const Triangle& t : tris) {
    const glm::vec3 n =
        glm::normalize(glm::cross(verts[t.v[1]] - verts[t.v[0]], verts[t.v[2]] - verts[t.v[0]]));
    inradius = std::min(inradius, std::abs(glm::dot(n, verts[t.v[0]])));
  }
  const float scale = 1.01f * info.object_radius / inradius;
  std::vector<float> positions;
  positions.reserve(verts.size() * 3);
  for (const glm::vec3& v : verts) {
    const glm::vec3 p = info.centre + scale * v;
    positions.insert(positions.end(), {p.x, p.y, p.z});
  }
  std::vector<std::uint16_t> index_data;
  index_data.reserve(tris.size() * 3);
  for (const Triangle& t : tris) {
    for (const std::uint32_t v : t.v) {
      index_data.push_back(static_cast<std::uint16_t>(v));
    }
  }
  index_count = static_cast<GLsizei>(index_data.size());
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vertices);
  glBindBuffer(GL_ARRAY_BUFFER, vertices);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positions.size() * sizeof(float)),
               positions.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  indices = element_buffer(std::span<const std::uint16_t>(index_data));
  glBindVertexArray(0);
}

void GlesRenderer::State::build_warp_grids(const Icosphere& sphere,
                                           const detail::RayCastGeometry& geometry) {
  // The cameras' positions (the ray-cast geometry's frames) and the longest triangle edge,
  // for choose_warp_cameras().
  camera_positions.reserve(info.cameras);
  for (const CameraFrame& f : geometry.cameras) {
    camera_positions.push_back(f.position);
  }
  for (const Triangle& t : sphere.triangles()) {
    for (std::size_t e = 0; e < 3; ++e) {
      longest_edge = std::max(
          longest_edge, glm::length(camera_positions[t.v[e]] - camera_positions[t.v[(e + 1) % 3]]));
    }
  }
  warp_cams.assign(info.cameras, 0);
  // Strides up to an eighth of the map (warp_view's coarsest). Each grid a triangle strip
  // row by row (its triangles a, a + g, a + 1 and a + g, a + 1, a + g + 1: those of the grid's
  // cells split along the same diagonal), the rows joined by two repeated indices (triangles
  // of no area): a third of a triangle list's indices, 16-bit where every vertex fits (maps of
  // up to 256 texels a side): 0.35 MB, not 2.1, for 256x256 maps.
  std::vector<std::uint32_t> index_data;
  for (std::uint32_t stride = 1; stride <= std::max(info.resolution / 8, 1u); stride *= 2) {
    const std::uint32_t g = (info.resolution - 1 + stride - 1) / stride + 1;
    const std::size_t first = index_data.size();
    for (std::uint32_t y = 0; y + 1 < g; ++y) {
      if (y > 0) {
        index_data.insert(index_data.end(), {index_data.back(), y * g});
      }
      for (std::uint32_t x = 0; x < g; ++x) {
        index_data.insert(index_data.end(), {y * g + x, (y + 1) * g + x});
      }
    }
    grid_levels.push_back(
        {stride, static_cast<GLint>(g), first, static_cast<GLsizei>(index_data.size() - first)});
  }
  glGenVertexArrays(1, &warp_vao);
  glBindVertexArray(warp_vao);
  if (std::ranges::max(index_data) <= 0xFFFFu) {
    const std::vector<std::uint16_t> narrow(index_data.begin(), index_data.end());
    warp_indices = element_buffer(std::span<const std::uint16_t>(narrow));
    warp_index_type = GL_UNSIGNED_SHORT;
    warp_index_bytes = sizeof(std::uint16_t);
  } else {
    warp_indices = element_buffer(std::span<const std::uint32_t>(index_data));
  }
  glBindVertexArray(0);
}

void GlesRenderer::State::bind_light_field() const {
  const std::array<std::pair<GLenum, GLuint>, 8> units{{{GL_TEXTURE_2D_ARRAY, colour},
                                                        {GL_TEXTURE_2D_ARRAY, depth},
                                                        {GL_TEXTURE_2D_ARRAY, pyramid},
                                                        {GL_TEXTURE_2D, cameras},
                                                        {GL_TEXTURE_2D, normals},
                                                        {GL_TEXTURE_2D, triangles},
                                                        {GL_TEXTURE_2D, table},
                                                        {GL_TEXTURE_2D, warp_depth}}};
  for (std::size_t i = 0; i < units.size(); ++i) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    glBindTexture(units[i].first, units[i].second);
  }
}

// One view into tile `tile` of the atlas (which must be bound, with the program's textures).
void GlesRenderer::State::draw(const Intrinsics& k, const Pose& pose, RenderMode mode,
                               std::uint32_t tile) {
  const auto m = static_cast<std::size_t>(mode);
  const RayUniforms& u = ray_uniforms[m];
  const auto w = static_cast<GLint>(k.width);
  const auto h = static_cast<GLint>(k.height);
  const auto tx = static_cast<GLint>((tile % columns) * options.max_width);
  const auto ty = static_cast<GLint>((tile / columns) * options.max_height);
  glViewport(tx, ty, w, h);
  glScissor(tx, ty, w, h);
  if (mode == RenderMode::warp) {
    // The object's view depths; a view at or inside the object warps what lies in front of
    // its camera, from a hundredth of the radius on.
    const float z_centre = (pose.rotation * info.centre + pose.translation).z;
    const glm::vec2 range(std::max(z_centre - info.object_radius, 0.01f * info.object_radius),
                          z_centre + 1.01f * info.object_radius);
    warp_view(k, pose, range);
    glBindFramebuffer(GL_FRAMEBUFFER, atlas);
    glUseProgram(ray[m]->id());
    glBindVertexArray(vao);
    glUniform2f(u.warp_range, range.x, range.y);
    glUniform2f(u.tile_end, static_cast<float>(tx + w), static_cast<float>(ty + h));
    // From a neighbour's surface the pixel's may be nearer by the steepest slope across about
    // a pixel and a half, and the search starts a discard distance in front of that.
    glUniform1f(u.seed_margin, discard + kSteepestSlope * 1.5f * range.y / std::min(k.fx, k.fy));
  }
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  const glm::mat3 to_model = glm::transpose(pose.rotation);
  const glm::vec3 origin = pose.camera_centre();
  const glm::vec3 row_z(pose.rotation[0][2], pose.rotation[1][2], pose.rotation[2][2]);
  glUniformMatrix3fv(u.to_model, 1, GL_FALSE, &to_model[0][0]);
  glUniform3f(u.origin, origin.x, origin.y, origin.z);
  glUniform3f(u.rotation_z, row_z.x, row_z.y, row_z.z);
  glUniform1f(u.translation_z, pose.translation.z);
  glUniform4f(u.intrinsics, k.fx, k.fy, k.cx, k.cy);
  glUniform2f(u.tile_origin, static_cast<float>(tx), static_cast<float>(ty));
  glUniformMatrix3fv(u.rotation, 1, GL_FALSE, &pose.rotation[0][0]);
  glUniform3f(u.translation, pose.translation.x, pose.translation.y, pose.translation.z);
  glUniform2f(u.view_size, static_cast<float>(k.width), static_cast<float>(k.height));
  glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_SHORT, nullptr);
}

// The cameras whose triangles some pixel's ray may enter the camera sphere in: those within a
// triangle's edge of the cap that the rays through the object's bounding sphere cross, on the
// side the rays enter (every camera when the view is inside the camera sphere).
std::size_t GlesRenderer::State::choose_warp_cameras(const Pose& pose) {
  const glm::vec3 o = pose.camera_centre();
  const glm::vec3 oc = o - info.centre;
  const float l = glm::length(oc);
  std::size_t n = 0;
  if (l <= info.camera_radius) {
    for (std::uint32_t c = 0; c < info.cameras; ++c) {
      warp_cams[n++] = static_cast<GLint>(c);
    }
    return n;
  }
  const glm::vec3 axis = -oc / l;
  const float cone = std::asin(std::min(info.object_radius / l, 1.0f));
  for (std::uint32_t c = 0; c < info.cameras; ++c) {
    const glm::vec3 q = camera_positions[c];
    const glm::vec3 v = q - o;
    const float lv = glm::length(v);
    const float reach = std::min(longest_edge / lv, 1.0f);
    const float angle = std::acos(std::clamp(glm::dot(v, axis) / lv, -1.0f, 1.0f));
    const glm::vec3 normal = (q - info.centre) / info.camera_radius;
    if (angle <= cone + std::asin(reach) && glm::dot(normal, v) <= lv * reach) {
      warp_cams[n++] = static_cast<GLint>(c);
    }
  }
  return n;
}

// The warp's first pass for one view into its tile of warp_fbo (the viewport and scissor set):
// the chosen cameras' grid meshes, at the level of detail the view needs (warp.vert).
void GlesRenderer::State::warp_view(const Intrinsics& k, const Pose& pose, glm::vec2 range) {
  glBindFramebuffer(GL_FRAMEBUFFER, warp_fbo);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glClearDepthf(1.0f);
  glClear(GL_DEPTH_BUFFER_BIT);
  const std::size_t n = choose_warp_cameras(pose);
  // The coarsest stride whose vertices fall at most kWarpSpacing pixels apart at the object's
  // centre (a map texel there spans 2 / texels_per_q radians); the finest when the view is at
  // or inside the object.
  const float z_centre = (pose.rotation * info.centre + pose.translation).z;
  std::size_t level = 0;
  if (z_centre > info.object_radius) {
    const float spacing =
        2.0f / texels_per_q * info.camera_radius * std::max(k.fx, k.fy) / z_centre;
    while (level + 1 < grid_levels.size() &&
           static_cast<float>(grid_levels[level + 1].stride) * spacing <= kWarpSpacing) {
      ++level;
    }
  }
  const GridLevel& grid = grid_levels[level];
  const WarpUniforms& u = warp_uniforms;
  glUseProgram(warp->id());
  glBindVertexArray(warp_vao);
  // A surface that faces the view winds clockwise there in the strips' order (the grid's
  // triangles turn as the map's texels do); one that faces away is behind another and is not
  // drawn. The proxy's culling stays as it was set (GL_BACK, counter-clockwise front).
  glFrontFace(GL_CW);
  glUniform1i(u.stride, static_cast<GLint>(grid.stride));
  glUniform1i(u.grid, grid.grid);
  glUniformMatrix3fv(u.rotation, 1, GL_FALSE, &pose.rotation[0][0]);
  glUniform3f(u.translation, pose.translation.x, pose.translation.y, pose.translation.z);
  glUniform4f(u.intrinsics, k.fx, k.fy, k.cx, k.cy);
  glUniform2f(u.view_size, static_cast<float>(k.width), static_cast<float>(k.height));
  glUniform2f(u.depth_range, range.x, range.y);
  for (std::size_t first = 0; first < n; first += kWarpBatch) {
    const auto count = static_cast<GLsizei>(std::min<std::size_t>(kWarpBatch, n - first));
    glUniform1iv(u.cams, count, &warp_cams[first]);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes a buffer offset as a pointer
    const void* offset = reinterpret_cast<const void*>(grid.first * warp_index_bytes);
    glDrawElementsInstanced(GL_TRIANGLE_STRIP, grid.count, warp_index_type, offset, count);
  }
  glFrontFace(GL_CCW);
  glDisable(GL_DEPTH_TEST);
}

GlesRenderer::GlesRenderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
GlesRenderer::GlesRenderer(GlesRenderer&&) noexcept = default;
GlesRenderer& GlesRenderer::operator=(GlesRenderer&&) noexcept = default;
GlesRenderer::~GlesRenderer() = default;

const LightFieldInfo& GlesRenderer::info() const noexcept {
  return state_->info;
}
const GlesRendererOptions& GlesRenderer::options() const noexcept {
  return state_->options;
}
bool GlesRenderer::samples_codec_natively() const noexcept {
  return state_->native_colour;
}
bool GlesRenderer::samples_depth_natively() const noexcept {
  return state_->native_depth;
}
std::uint32_t GlesRenderer::maps_per_layer() const noexcept {
  return state_->tiling.per_layer();
}

namespace {

void begin_views(const GlesRenderer::State& s, GLuint program) {
  glBindFramebuffer(GL_FRAMEBUFFER, s.atlas);
  glUseProgram(program);
  s.bind_light_field();
  glBindVertexArray(s.vao);
  glEnable(GL_SCISSOR_TEST);
  // The far side of the proxy (see proxy.vert): with window y the image row, it winds
  // counter-clockwise, GL's front.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
}

void end_views() {
  glBindVertexArray(0);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
}

}  // namespace

expected<void, Error> GlesRenderer::render(const Intrinsics& k, const Pose& pose, RenderMode mode,
                                           const ViewBuffers& out) noexcept {
  State& s = *state_;
  if (auto ok = s.context->check_thread(); !ok) {
    return ok;
  }
  const std::size_t n = k.pixels();
  if ((!out.rgb.empty() && out.rgb.size() != n * 3) ||
      (!out.depth.empty() && out.depth.size() != n) ||
      (!out.mask.empty() && out.mask.size() != n) || s.in_flight != 0) {
    return unexpected(Error::invalid_argument);
  }
  if (auto ok = submit(k, pose, mode); !ok) {
    return ok;
  }
  return collect(out);
}

expected<void, Error> GlesRenderer::submit(const Intrinsics& k, const Pose& pose,
                                           RenderMode mode) noexcept {
  State& s = *state_;
  if (auto ok = s.context->check_thread(); !ok) {
    return ok;
  }
  if (!k.valid() || k.width > s.options.max_width || k.height > s.options.max_height ||
      static_cast<std::size_t>(mode) >= kModes || s.in_flight == s.pbo.size()) {
    return unexpected(Error::invalid_argument);
  }
  if (!s.ray[static_cast<std::size_t>(mode)]) {
    return unexpected(Error::unsupported_mode);
  }
  begin_views(s, s.ray[static_cast<std::size_t>(mode)]->id());
  s.draw(k, pose, mode, 0);
  end_views();
  // Colour then depth into the next pixel buffer object. GL orders this copy before the next
  // view's draw into the same tile, and does not make the caller wait for it.
  const std::size_t slot = (s.oldest + s.in_flight) % s.pbo.size();
  s.pending[slot] = k;
  ++s.in_flight;
  const auto w = static_cast<GLsizei>(k.width);
  const auto h = static_cast<GLsizei>(k.height);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, s.pbo[slot]);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes a buffer offset as a pointer
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, reinterpret_cast<void*>(k.pixels() * 4));
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return {};
}

expected<void, Error> GlesRenderer::collect(const ViewBuffers& out) noexcept {
  State& s = *state_;
  if (auto ok = s.context->check_thread(); !ok) {
    return ok;
  }
  if (s.in_flight == 0) {
    return unexpected(Error::invalid_argument);
  }
  const Intrinsics& k = s.pending[s.oldest];
  const std::size_t n = k.pixels();
  if ((!out.rgb.empty() && out.rgb.size() != n * 3) ||
      (!out.depth.empty() && out.depth.size() != n) ||
      (!out.mask.empty() && out.mask.size() != n)) {
    return unexpected(Error::invalid_argument);
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, s.pbo[s.oldest]);
  s.oldest = (s.oldest + 1) % s.pbo.size();
  --s.in_flight;
  const auto* mapped = static_cast<const std::uint8_t*>(
      glMapBufferRange(GL_PIXEL_PACK_BUFFER, 0, static_cast<GLsizeiptr>(n * 8), GL_MAP_READ_BIT));
  if (mapped == nullptr) {
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    return unexpected(Error::gl_unavailable);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = mapped + i * 4;
    if (!out.rgb.empty()) {
      out.rgb[i * 3] = p[0];
      out.rgb[i * 3 + 1] = p[1];
      out.rgb[i * 3 + 2] = p[2];
    }
    if (!out.mask.empty()) {
      out.mask[i] = p[3] != 0 ? 255 : 0;
    }
    if (!out.depth.empty()) {
      out.depth[i] = le_float(mapped + n * 4 + i * 4);
    }
  }
  glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  return {};
}

namespace {

void upload_observed(const GlesRenderer::State& s, const Intrinsics& k,
                     const ObservedImage& observed) {
  const auto w = static_cast<GLsizei>(k.width);
  const auto h = static_cast<GLsizei>(k.height);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glBindTexture(GL_TEXTURE_2D, s.observed_rgb);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, observed.rgb.data());
  if (!observed.depth.empty()) {
    glBindTexture(GL_TEXTURE_2D, s.observed_depth);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_FLOAT, observed.depth.data());
  }
  if (!observed.mask.empty()) {
    glBindTexture(GL_TEXTURE_2D, s.observed_mask);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, observed.mask.data());
  }
}

// Per candidate and row, then per candidate, into sums_fbo's first `count` texels.
void reduce(const GlesRenderer::State& s, const Intrinsics& k, const ObservedImage& observed,
            GLsizei count) {
  const bool has_depth = !observed.depth.empty();
  const bool has_mask = !observed.mask.empty();
  const auto h = static_cast<GLsizei>(k.height);
  glBindFramebuffer(GL_FRAMEBUFFER, s.rows_fbo);
  glViewport(0, 0, count, h);
  glUseProgram(s.rows->id());
  const std::array<GLuint, 5> inputs{s.atlas_colour, s.atlas_depth, s.observed_rgb,
                                     has_depth ? s.observed_depth : s.empty_depth,
                                     has_mask ? s.observed_mask : s.empty_mask};
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    glBindTexture(GL_TEXTURE_2D, inputs[i]);
  }
  glUniform1i(s.rows_has_depth, has_depth ? 1 : 0);
  glUniform1i(s.rows_has_mask, has_mask ? 1 : 0);
  glUniform1f(s.rows_depth_truncation, observed.depth_truncation_m);
  glUniform1i(s.rows_width, static_cast<GLint>(k.width));
  glUniform1i(s.rows_columns, static_cast<GLint>(s.columns));
  glUniform2i(s.rows_tile_size, static_cast<GLint>(s.options.max_width),
              static_cast<GLint>(s.options.max_height));
  glDrawArrays(GL_TRIANGLES, 0, 3);

  glBindFramebuffer(GL_FRAMEBUFFER, s.sums_fbo);
  glViewport(0, 0, count, 1);
  glUseProgram(s.sums->id());
  for (std::size_t i = 0; i < kSumTargets; ++i) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    glBindTexture(GL_TEXTURE_2D, s.row_targets[i]);
  }
  glUniform1i(s.sums_height, h);
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

std::uint64_t bits_count(std::uint32_t bits) noexcept {
  return static_cast<std::uint64_t>(std::lround(bits_float(bits)));
}

// One candidate's kSumsPerCandidate values, target by target (compare_rows.frag's layout).
Dissimilarity unpack_sums(const std::uint32_t* v) noexcept {
  Dissimilarity d;
  d.intensity_ssd = bits_float(v[0]);
  d.depth_ssd = bits_float(v[1]);
  d.pixels = bits_count(v[2]);
  d.depth_pixels = bits_count(v[3]);
  d.depth_missing = bits_count(v[4]);
  d.covered = bits_count(v[5]);
  d.only_rendered = bits_count(v[6]);
  d.only_observed = bits_count(v[7]);
  d.sum_r = bits_float(v[8]);
  d.sum_o = bits_float(v[9]);
  d.sum_rr = bits_float(v[10]);
  d.sum_oo = bits_float(v[11]);
  d.sum_ro = bits_float(v[12]);
  d.depth_robust = bits_float(v[13]);
  d.correlated = bits_count(v[14]);
  return d;
}

}  // namespace

expected<void, Error> GlesRenderer::render_and_compare(const Intrinsics& k,
                                                       std::span<const Pose> poses, RenderMode mode,
                                                       const ObservedImage& observed,
                                                       std::span<Dissimilarity> out) noexcept {
  State& s = *state_;
  if (auto ok = s.context->check_thread(); !ok) {
    return ok;
  }
  const std::size_t n = k.pixels();
  const bool has_depth = !observed.depth.empty();
  const bool has_mask = !observed.mask.empty();
  if (!k.valid() || k.width > s.options.max_width || k.height > s.options.max_height ||
      poses.size() != out.size() || poses.size() > s.options.max_batch ||
      observed.rgb.size() != n * 3 || (has_depth && observed.depth.size() != n) ||
      (has_depth && !(observed.depth_truncation_m > 0.0f)) ||
      (has_mask && observed.mask.size() != n) || static_cast<std::size_t>(mode) >= kModes) {
    return unexpected(Error::invalid_argument);
  }
  if (!s.ray[static_cast<std::size_t>(mode)]) {
    return unexpected(Error::unsupported_mode);
  }
  if (poses.empty()) {
    return {};
  }
  const auto count = static_cast<GLsizei>(poses.size());
  upload_observed(s, k, observed);
  begin_views(s, s.ray[static_cast<std::size_t>(mode)]->id());
  for (std::uint32_t i = 0; i < poses.size(); ++i) {
    s.draw(k, poses[i], mode, i);
  }
  end_views();
  reduce(s, k, observed, count);

  // K x 16 numbers back, one row per target, into the array sized at create (no pixel
  // buffer: they are few).
  const std::size_t stride = std::size_t{4} * static_cast<std::size_t>(count);
  for (std::size_t t = 0; t < kSumTargets; ++t) {
    glReadBuffer(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(t));
    glReadPixels(0, 0, count, 1, GL_RGBA_INTEGER, GL_UNSIGNED_INT, &s.readback[t * stride]);
  }
  std::array<std::uint32_t, kSumsPerCandidate> one{};
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (std::size_t t = 0; t < kSumTargets; ++t) {
      std::memcpy(&one[t * 4], &s.readback[t * stride + i * 4], 4 * sizeof(std::uint32_t));
    }
    out[i] = unpack_sums(one.data());
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glUseProgram(0);
  return {};
}

}  // namespace lfr::lf
