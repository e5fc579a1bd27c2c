#pragma once
// RenderMode::warp on the CPU: depth-image-based rendering of the light field. Internal to lf
// (CpuRenderer holds one).
//
// The paper's renderer searches along each pixel's ray for the surface three cameras agree
// on. The warp finds that surface by turning the loop around, in three passes over a band of
// the view:
//   1. locate: each pixel's ray gives its icosphere triangle (where the ray's line enters the
//      camera sphere, as the ray casters do) and its three cameras' barycentric weights;
//   2. warp: each camera that some pixel uses projects its object texels (depth = a 3D point)
//      at the level of detail that matches the view (WarpLevels; the maps made as views need
//      them into WarpDepthCache, a few cameras at a time), those that can land in the
//      rectangle of pixels using it, into those pixels. A texel is a tent splat reaching its
//      already projected neighbours on the same surface (so that no cracks open); each pixel
//      keeps per camera its two nearest surfaces (a splat-weighted depth each): an
//      occluder's edge may spill over a pixel and the surface behind must still be there;
//   3. resolve: a pixel whose cameras all warped one surface into it, each from texels inside
//      that surface (not beside an empty texel or a depth jump, whose splats may spill past
//      it), is shaded from the warp alone: each camera's colour read where its samples came
//      from in its map, no projection, no depth read (~80 % of an object's pixels; off with
//      RenderSettings::warp_interior). Elsewhere the surfaces found, nearest first, are
//      confirmed as the ray casters confirm their first agreement: the depth moved onto the
//      surface of the camera that sees it nearest, agreement within the tolerance, then
//      shade() (cameras that see another surface there discarded, colours bilinear from the
//      full-resolution maps). A pixel none of whose surfaces is confirmed gets fast's search
//      from the nearest one on.
// So the coverage and colours are the ray casters' rules at surfaces found without a search:
// paper's image, with depths not quantised to its march steps.
// A pixel records its three cameras, so a camera writes only the slot it owns in the pixels
// that use it: cameras warp in parallel without locks. Scratch is sized at construction (a
// band of kBandPixels pixels; larger views are rendered band by band); render() allocates
// nothing.

#include <array>
#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "lfr/lf/geometry/camera_frame.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/lf/render/prepared_light_field.hpp"
#include "lfr/platform/worker_pool.hpp"
#include "render/warp_depth_cache.hpp"

namespace lfr::lf::detail {

class CpuWarp {
 public:
  // A 128x128 view is one band; larger views are rendered in a few (a 256x256 one as fast
  // with bands of 136x136 pixels as of 160x160, measured; the scratch is 3 slots a pixel).
  static constexpr std::size_t kBandPixels = std::size_t{136} * 136;

  // `lanes`: the threads that will render with it (scratch per lane).
  CpuWarp(const PreparedLightField& lf, std::size_t lanes);

  // Renders into `out` (validated by the caller); `pool` may be null. One call at a time.
  // `shader` is the renderer that owns this warp: it shades the surfaces found.
  void render(const CpuRenderer& shader, const Intrinsics& k, const Pose& pose,
              const ViewBuffers& out, WorkerPool* pool) noexcept;

 private:
  static constexpr std::uint16_t kNoCamera = 0xFFFF;
  // What pass 1 finds for a pixel: its triangle's cameras and their weights.
  struct Pixel {
    std::array<std::uint16_t, 3> cams;  // kNoCamera in cams[0]: the ray misses the object
    std::array<float, 3> weights;
  };
  // A surface one camera shows at a pixel: its nearest depth and the tent-weighted sums of
  // its samples' depths.
  struct Layer {
    float z_front;
    float z_sum;
    float w_sum;
  };
  // Per camera and pixel the two nearest surfaces: the edge of a nearer one often reaches
  // into a pixel only partly, and the surface behind it must still be there to show.
  // The front one also carries where in the camera's map its samples came from (their level
  // texels' places, weighted as z_sum's): the pixel's ray meets the camera's map there, so an
  // interior pixel's colour is read there with no projection. at_w: the weight of its samples
  // from texels inside their surface (not beside an empty texel or across a jump), whose
  // splats do not spill past its edges.
  struct Slot {
    Layer front;
    Layer back;
    float at_x;
    float at_y;
    float at_w;
  };
  static const Layer kEmptyLayer;
  // The pixels of the band that use a camera.
  struct Rect {
    std::uint16_t x0, y0, x1, y1;  // inclusive
  };
  struct Band {
    std::uint32_t x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1) of the view
    [[nodiscard]] std::uint32_t width() const noexcept { return x1 - x0; }
  };
  // Projected texels of two rows of a level (per lane), the one being warped and the one
  // before it, swapped row by row: where each landed, at what distance, and which row
  // projected it there (a texel the row did not project keeps an older row's). Entry x + 1 is
  // texel x (entry 0 stands left of texel 0, never projected), so that a texel's left
  // neighbour is read as a vector too.
  struct ProjectedRow {
    std::vector<float> u, v, dist;
    std::vector<std::int32_t> row;
  };
  struct RowMemory {
    std::array<ProjectedRow, 2> rows;
    // The row being warped, entry x for texel x: view depth, the texel's footprint (pixels),
    // the depth step that still counts as its surface, the splat's radius.
    std::vector<float> z, step, jump, radius;
  };
  // What a row's texels are projected with.
  struct RowProjection {
    const std::uint16_t* depth;       // the level's row
    const WarpLevels::Texel* texels;  // the level's row
    glm::vec3 o;
    glm::mat3 m;
    float fx, fy, cx, cy, focal;
  };
  struct View {
    const Intrinsics* k;
    const Pose* pose;
    Band band;
    // The view is so near the object that its finest texels may span more than the largest
    // splat: a pixel nothing was warped into gets the search from the ray's start.
    bool search_bare;
  };

  // The level of detail camera `cam` warps at for this view.
  [[nodiscard]] std::uint32_t level_for(const Intrinsics& k, const Pose& pose,
                                        std::uint32_t cam) const noexcept;
  void locate_rows(const View& view, std::uint32_t first, std::uint32_t stride) noexcept;
  // Camera key.cam at key.level, over the texels of key.rect (texel_bounds()'s).
  void warp_camera(const View& view, const WarpDepthCache::Key& key, const WarpDepthCache::Map& map,
                   RowMemory& memory) noexcept;
  // Texels [x0, x1) of row y: projected into `cur`, and their splats' radii (reaching the
  // neighbours on their surface: left in `cur`, above in `prev`) into memory's current row.
  // Four texels a step, the scalar twin for the rest.
  void project_texels(const RowProjection& rp, std::int32_t y, int x0, int x1, ProjectedRow& cur,
                      RowMemory& memory) const noexcept;
  void project_texel(const RowProjection& rp, std::int32_t y, int x, ProjectedRow& cur,
                     RowMemory& memory) const noexcept;
  void reach_texels(std::int32_t y, int x0, int x1, const ProjectedRow& cur,
                    const ProjectedRow& prev, RowMemory& memory) const noexcept;
  void reach_texel(std::int32_t y, int x, const ProjectedRow& cur, const ProjectedRow& prev,
                   RowMemory& memory) const noexcept;
  // (tx, ty): the texel's place in its level; `interior`: its four neighbours on its surface.
  void splat(const View& view, std::uint16_t cam, const Rect& rect, float u, float v, float radius,
             float z, float tx, float ty, bool interior) noexcept;
  // Pixel i of the band: its colour and view depth from its cameras' warped samples alone,
  // where each camera's surface there is interior and all agree (no projection, no depth
  // read: one colour fetch per camera). False where it needs the probes. `spread`: raised
  // to the most any camera's samples there lie behind their nearest (from 0).
  [[nodiscard]] bool resolve_interior(const CpuRenderer& shader, std::size_t i, glm::vec3& colour,
                                      float& z, float& spread) const noexcept;
  [[nodiscard]] std::size_t candidates(std::size_t pixel, std::array<float, 6>& z) const noexcept;
  // The texels of camera `cam`'s level `level` that can land in its rectangle of the view
  // (empty where none can).
  [[nodiscard]] WarpLevels::Rect texel_bounds(const View& view, std::uint16_t cam,
                                              std::uint32_t level) const noexcept;
  void resolve_rows(const View& view, const CpuRenderer& shader, const ViewBuffers& out,
                    std::uint32_t first, std::uint32_t stride) noexcept;
  [[nodiscard]] std::uint64_t blocks_landing(const View& view, std::uint16_t cam,
                                             std::uint32_t level, int block, int by, int bx0,
                                             int bx1, const glm::vec3& o, const glm::mat3& m,
                                             const glm::vec4& bounds) const noexcept;
  // `probed`: the pixel's cameras' samples at x, where they were probed there (or null);
  // `steps`: onto the camera's surface in two steps, or one.
  [[nodiscard]] glm::vec3 settle(const CpuRenderer& shader, const Pixel& px, glm::vec3 x,
                                 const glm::vec3& d, const CpuRenderer::Sample* probed,
                                 int steps = 2) const noexcept;
  static void write(const ViewBuffers& out, const Intrinsics& k, const Pose& pose, std::uint32_t x,
                    std::uint32_t y, const CpuRenderer::Hit& hit) noexcept;
  static void write(const ViewBuffers& out, const Intrinsics& k, std::uint32_t x, std::uint32_t y,
                    const glm::vec3& colour, float z) noexcept;
  [[nodiscard]] bool object_rect(const Intrinsics& k, const Pose& pose, Band& rect) const noexcept;

  const PreparedLightField* lf_;
  std::vector<CameraFrame> cameras_;
  float depth_near_ = 0.0f;
  float depth_scale_ = 0.0f;
  float tolerance_ = 0.0f;
  float discard_ = 0.0f;
  bool interior_ = true;  // RenderSettings::warp_interior
  glm::vec3 box_min_{0.0f};
  glm::vec3 box_max_{0.0f};
  std::vector<Pixel> pixels_;
  std::vector<Slot> slots_;              // 3 per pixel
  std::vector<std::uint8_t> used_;       // per camera: some pixel of the band uses it
  std::vector<std::uint16_t> involved_;  // the cameras used, in the order first met
  std::vector<Rect> rects_;              // per camera, valid while it is involved
  std::vector<std::uint8_t> levels_;     // per camera, its level, valid while it is involved
  std::vector<RowMemory> memory_;        // per lane
  WarpDepthCache cache_;
  std::vector<WarpDepthCache::Key> keys_;  // a round's requests (cache_.slots())
};

}  // namespace lfr::lf::detail
