#pragma once
// The light-field renderer on OpenGL ES 3 (headless, through lf::EglContext): the same modes
// as lf::CpuRenderer. The three ray casters (naive, paper, fast) are computed per pixel by a
// fragment shader that follows the CPU's trace step for step
// (lf/src/gles/shaders/light_field.frag), so that the two render the same image. `warp` first
// draws each camera whose triangles the view's rays may cross as a grid mesh displaced by its
// depth map (shaders/warp.vert, depth-tested: per pixel the nearest surface), then resolves
// each pixel as lf::CpuRenderer's warp does: the warped surface moved onto the nearest
// camera's and confirmed, else fast's search from just in front of it.
//
// At create() the light field goes to the GPU once: colour as a texture array in its stored
// S3TC blocks where the driver samples them (else decoded once to RGB8), depth codes as an
// R16UI array (one map a layer, or several maps tiled in a layer where the driver has fewer
// array layers than the light field has cameras: 2562 against llvmpipe's and most embedded
// GPUs' 2048), the `fast` mode's min/max depth pyramid as an RG16UI array, and the cameras, the
// icosphere's triangles and its cube-map locate table as data textures. A frame rasterises a proxy
// around the bounding sphere from the virtual viewpoint (only pixels whose rays can meet the object
// run the ray caster) into a framebuffer of fixed capacity, and is read back through a pixel
// buffer object into the caller's buffers.
//
// render_and_compare() renders K candidate poses into tiles of one atlas and reduces each
// tile against the observed image on the GPU (two passes: per row, then per candidate), so
// that K dissimilarities come back, not K images; the CPU renderer answers the same call.
//
// The renderer belongs to the context's thread: a call from any other is refused with
// wrong_thread. Built without GLES (LFR_WITH_GLES=OFF), create() returns gl_unavailable.

#include <cstdint>
#include <memory>
#include <span>

#include "lfr/lf/error.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/gles/egl_context.hpp"
#include "lfr/lf/gles/gl_program.hpp"
#include "lfr/lf/render/prepared_light_field.hpp"
#include "lfr/lf/render/render_settings.hpp"
#include "lfr/lf/render/view_comparison.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::lf {

// A set of render modes, one bit each (mode_bit()).
[[nodiscard]] constexpr std::uint32_t mode_bit(RenderMode m) noexcept {
  return std::uint32_t{1} << static_cast<unsigned>(m);
}
inline constexpr std::uint32_t kAllModeBits = [] {
  std::uint32_t bits = 0;
  for (const RenderMode m : kAllRenderModes) {
    bits |= mode_bit(m);
  }
  return bits;
}();

// Capacity, fixed at create(): the largest view, and the most candidates in one batch.
struct GlesRendererOptions {
  std::uint32_t max_width = 640;
  std::uint32_t max_height = 480;
  std::uint32_t max_batch = 16;
  // Depth kept in the file's own blocks on the GPU and decoded per fetch in the shader
  // (bc1_bc4's BC4, etc2_eac's EAC R11 with the ETC2 colour's alpha for its coverage: a
  // quarter of the decoded codes' memory, the same codes to the last bit); false uploads the
  // decoded codes instead (faster on llvmpipe, whose texel fetches are slow).
  bool depth_blocks = true;
  // etc2_eac's ETC2 colour blocks decoded in the shader (uploaded as integer texels, one a
  // block) instead of sampled as the driver's ETC2 format: for drivers without ETC2 in their
  // hardware (llvmpipe, desktop GPUs), which expand the blocks to RGBA8 at upload, four times
  // the memory (the duck: 168 MB against 21); slower there, as every texel fetch decodes. The
  // same colours to the bit (the driver's decoder and lfr's are both the format's). Other
  // codecs ignore it.
  bool colour_blocks_in_shader = false;
  // The modes whose programs create() builds (mode_bit()s, at least one): each mode is a
  // program of its own (warp two, and its grids' indices), and a software rasteriser keeps
  // their compiled code (llvmpipe: fast's 10 MB, the other three's 8 MB and warp's grids 0.35 MB,
  // against the bc1_bc4 duck's 50 MB of textures). A mode left out is refused
  // (unsupported_mode).
  std::uint32_t modes = kAllModeBits;
  // The most array layers the maps may take (0: as many as the driver has). Maps beyond them
  // are tiled several to a layer (maps_per_layer()), as they are wherever the driver has fewer
  // layers than the light field has cameras: the same images to the bit, in fewer layers.
  std::uint32_t max_map_layers = 0;
};

class GlesRenderer {
 public:
  // `context` must outlive the renderer and stay where it is (its address is kept); `lf` is
  // only read during create(). The failure's
  // error: shader_failed (its stage and the driver's log filled in) when a program does not
  // build; gl_limit when the driver's limits are below what the light field or the capacity
  // needs; invalid_argument for bad settings or options (no mode, or one that is not one);
  // wrong_thread off the context's thread.
  static expected<GlesRenderer, GlShaderFailure> create(const EglContext& context,
                                                        const LightFieldFile& lf,
                                                        RenderSettings settings = {},
                                                        GlesRendererOptions options = {});
  // From a light field prepared once (its maps decoded, pyramid and geometry built), which
  // may also serve a CpuRenderer; read only during create(), as is its file. A depth_only or
  // blocks preparation serves where the driver samples the codec's colour blocks, blocks only
  // with options.depth_blocks (invalid_argument where not). The first overload prepares as
  // maps_needed() says.
  static expected<GlesRenderer, GlShaderFailure> create(const EglContext& context,
                                                        const PreparedLightField& prepared,
                                                        GlesRendererOptions options = {});

  // The maps a GLES renderer on `context` with `options` needs prepared for a light field of
  // `codec`: depth_only where the driver samples the codec's colour blocks as the file holds
  // them, and blocks (nothing kept decoded) where the depth blocks go up too.
  [[nodiscard]] static PreparedMaps maps_needed(const EglContext& context, Codec codec,
                                                const GlesRendererOptions& options = {}) noexcept;

  GlesRenderer(GlesRenderer&&) noexcept;
  GlesRenderer& operator=(GlesRenderer&&) noexcept;
  GlesRenderer(const GlesRenderer&) = delete;
  GlesRenderer& operator=(const GlesRenderer&) = delete;
  ~GlesRenderer();

  // One view into caller-owned buffers (any may be empty), as CpuRenderer::render.
  // invalid_argument for a view beyond the capacity, buffers of the wrong size, or while
  // submitted views wait to be collected; unsupported_mode for a mode not built
  // (GlesRendererOptions::modes).
  expected<void, Error> render(const Intrinsics& k, const Pose& pose, RenderMode mode,
                               const ViewBuffers& out) noexcept;
  // The same, pipelined: submit() draws a view and starts its readback into one of two pixel
  // buffers without waiting for it; collect() gives the oldest submitted view (buffers sized
  // for it). With two in flight, a frame's readback overlaps the next frame's draw.
  // invalid_argument for a third submit() before a collect(), or a collect() of nothing.
  expected<void, Error> submit(const Intrinsics& k, const Pose& pose, RenderMode mode) noexcept;
  expected<void, Error> collect(const ViewBuffers& out) noexcept;
  // Each candidate pose rendered and compared with `observed` on the GPU; out[i] is
  // poses[i]'s dissimilarity (as compare_view computes it, in float sums). At most
  // max_batch poses.
  expected<void, Error> render_and_compare(const Intrinsics& k, std::span<const Pose> poses,
                                           RenderMode mode, const ObservedImage& observed,
                                           std::span<Dissimilarity> out) noexcept;

  [[nodiscard]] const LightFieldInfo& info() const noexcept;
  [[nodiscard]] const GlesRendererOptions& options() const noexcept;
  // Whether the colour maps are sampled in their stored block codec (S3TC where the driver
  // has it, ETC2, or ETC2 decoded in the shader) rather than decoded at create().
  [[nodiscard]] bool samples_codec_natively() const noexcept;
  // Whether the depth maps are sampled in their stored blocks (GlesRendererOptions::depth_blocks)
  // rather than as the decoded codes.
  [[nodiscard]] bool samples_depth_natively() const noexcept;
  // Camera maps tiled in each array layer: 1 where the driver has a layer per camera, else
  // the fewest that fit (4 for 2562 cameras on a driver of 2048 layers).
  [[nodiscard]] std::uint32_t maps_per_layer() const noexcept;

  struct State;  // GL objects, kept out of this header

 private:
  explicit GlesRenderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace lfr::lf
