#pragma once
// The CPU light-field renderer, the reference every other backend is compared with (paper,
// section 2.3). For each pixel, the viewing ray meets the camera sphere in one of its
// triangles, whose three cameras (with the point's barycentric weights) supply the colour:
//   naive  every camera looks at the ray's entry into the bounding sphere (no depth
//          correction; shows the ghosting of the paper's Fig. 4, left);
//   paper  the ray is sampled from the bounding sphere at a fixed step; at each sample the
//          three cameras' depth maps say where they see the surface along their own rays;
//          the first sample that one camera confirms (within a tolerance) is the surface,
//          cameras that disagree there are discarded and the weights renormalised;
//   fast   exactly paper's answer (the same samples along the ray, the same first agreement)
//          with far less work: per camera, stretches of the ray that a min/max depth
//          pyramid proves cannot agree are skipped whole, growing while they can be skipped
//          and halving near the surface, and only the stretches left are sampled;
//   warp   the loop turned around: the few cameras whose triangles the view's rays fall in
//          project their texels into the view at the level of detail it needs, and each
//          pixel's surface found so is confirmed and shaded as paper confirms and shades
//          its first agreement (render/cpu_warp.hpp): paper's coverage and colours, depths
//          not quantised to its steps, no search (but where the warp finds nothing sure).
// A raw light field is used in place, block codecs are decoded once, when the light field is
// prepared (PreparedLightField, shareable with the GLES renderer); render() allocates nothing.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "lfr/lf/error.hpp"
#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/geometry/parabolic_map.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/render/depth_pyramid.hpp"
#include "lfr/lf/render/prepared_light_field.hpp"
#include "lfr/lf/render/render_settings.hpp"
#include "lfr/lf/render/view_comparison.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/worker_pool.hpp"

namespace lfr::lf {

namespace detail {
class CpuWarp;
}  // namespace detail

class CpuRenderer {
 public:
  // `lf` must outlive the renderer (its maps are read in place). Prepared as maps_needed() says.
  static expected<CpuRenderer, Error> create(const LightFieldFile& lf,
                                             RenderSettings settings = {});
  // From a light field prepared once (and perhaps shared with other renderers); its
  // settings are the renderer's. invalid_argument for a preparation without colour
  // (PreparedMaps::depth_only).
  static expected<CpuRenderer, Error> create(std::shared_ptr<const PreparedLightField> prepared);
  // The maps a CPU renderer with `settings` is prepared with: bc1_bc4's and etc2_eac's blocks
  // sampled where the file holds them (PreparedMaps::blocks: 1 byte a texel in memory, not 5),
  // in every mode (the warp decodes the few cameras' depth it warps as it renders).
  [[nodiscard]] static PreparedMaps maps_needed(const RenderSettings& /*settings*/) noexcept {
    return PreparedMaps::blocks;
  }

  CpuRenderer(CpuRenderer&&) noexcept;
  CpuRenderer& operator=(CpuRenderer&&) noexcept;
  CpuRenderer(const CpuRenderer&) = delete;
  CpuRenderer& operator=(const CpuRenderer&) = delete;
  ~CpuRenderer();

  // One frame; with several threads they all work on it and it returns when it is done.
  // Calls are serialised (one frame at a time per renderer).
  expected<void, Error> render(const Intrinsics& k, const Pose& pose, RenderMode mode,
                               const ViewBuffers& out) const noexcept;
  // Analysis by synthesis: each candidate pose rendered (into `scratch`, caller-owned, the
  // view's size; depth needed when `observed` has depth) and compared with `observed`;
  // out[i] is poses[i]'s dissimilarity. The same call the GLES renderer answers on the GPU,
  // so an optimiser serves either backend alike. Allocates nothing.
  expected<void, Error> render_and_compare(const Intrinsics& k, std::span<const Pose> poses,
                                           RenderMode mode, const ObservedImage& observed,
                                           const ViewBuffers& scratch,
                                           std::span<Dissimilarity> out) const noexcept;
  [[nodiscard]] const LightFieldInfo& info() const noexcept { return info_; }

 private:
  // The rows y = first, first + stride, ... of a ray-cast frame (what each thread does).
  void render_rows(const Intrinsics& k, const Pose& pose, RenderMode mode, const ViewBuffers& out,
                   std::uint32_t first, std::uint32_t stride) const noexcept;

  struct Camera {
    glm::vec3 position;
    glm::mat3 to_camera;
  };
  // Where a point falls in one camera's map.
  struct Projection {
    glm::vec2 texel;  // continuous texel coordinates
    float distance;   // metres from the camera
    bool covered;     // inside the camera's cone
  };
  // One camera's view of one ray: the ray's nearest approach to the camera.
  struct RayToCamera {
    std::uint32_t cam;
    float t_nearest;
    float nearest2;  // squared distance at t_nearest
    float margin;    // metres taken off every clear stretch, against rounding
  };
  struct Sample {
    float depth;       // metres from the camera along its ray; +inf where it sees nothing
    float distance;    // metres from the camera to the probed point
    glm::vec2 texel;   // continuous texel coordinates
    bool covered;      // the probed point lies inside the camera's cone
    bool coloured;     // some object texel is around it: `colour` holds their mean
    glm::vec3 colour;  // [0, 1], the object texels' bilinear mean (background left out)
  };
  struct Hit {
    glm::vec3 colour;
    glm::vec3 point;
    bool found;
  };

  // The samples along one ray: t_i = min(t0 + i step, t_end), i = 0 .. last.
  struct Ray {
    glm::vec3 origin;
    glm::vec3 direction;
    float t0;
    float step;
    float t_end;
    std::uint32_t last;
    [[nodiscard]] float t(std::uint32_t i) const noexcept {
      return std::min(t0 + static_cast<float>(i) * step, t_end);
    }
    [[nodiscard]] glm::vec3 point(std::uint32_t i) const noexcept {
      return origin + t(i) * direction;
    }
  };

  // The warp finds each pixel's surface by warping and shades it as the ray casters do.
  friend class detail::CpuWarp;

  explicit CpuRenderer(std::shared_ptr<const PreparedLightField> prepared);
  [[nodiscard]] Projection project(std::uint32_t cam, const glm::vec3& x) const noexcept;
  [[nodiscard]] Sample probe(std::uint32_t cam, const glm::vec3& x) const noexcept;
  [[nodiscard]] float depth_at(std::uint32_t cam, const glm::vec2& texel) const noexcept;
  // The bilinear colour ([0, 1]) at continuous texel coordinates inside the object's
  // silhouette, where every texel of the footprint sees the object (no depth is read).
  [[nodiscard]] glm::vec3 colour_at(std::uint32_t cam, const glm::vec2& texel) const noexcept;
  // f(maps) over camera cam's maps of whichever kind the preparation holds (cpu_renderer.cpp's
  // DecodedMaps, BlockMaps or EtcMaps).
  template <class F>
  float with_maps(std::uint32_t cam, F&& f) const noexcept;
  // `probed`, when given, holds the three cameras' probes at x (those of zero weight unused).
  [[nodiscard]] Hit shade(const SphericalHit& cams, const glm::vec3& x, bool check_depth,
                          const Sample* probed = nullptr) const noexcept;
  [[nodiscard]] bool agrees(std::uint32_t cam, const Projection& p) const noexcept;
  [[nodiscard]] float clear_until(const RayToCamera& rc, float ta, float tb, const Projection& a,
                                  const Projection& b) const noexcept;
  [[nodiscard]] std::uint32_t first_agreement(std::uint32_t cam, const Ray& ray,
                                              std::uint32_t begin,
                                              std::uint32_t end) const noexcept;
  // The ray o + t d (d unit) from t = t_from on (earlier samples are not looked at).
  [[nodiscard]] Hit trace(const glm::vec3& o, const glm::vec3& d, RenderMode mode,
                          float t_from = 0.0f) const noexcept;

  // The maps, pyramid and geometry (shared); what the hot loops read is copied or pointed
  // to here, one indirection away.
  std::shared_ptr<const PreparedLightField> prepared_;
  LightFieldInfo info_;
  RenderSettings settings_;
  const Icosphere* sphere_;
  ParabolicMap map_;
  const std::uint8_t* colour_;  // decoded maps; null where the preparation keeps blocks
  const std::uint16_t* depth_;
  const std::byte* colour_blocks_;  // PreparedMaps::blocks: as the file holds them
  const std::byte* depth_blocks_;
  bool etc_blocks_;  // the blocks are etc2_eac's (else bc1_bc4's)
  const DepthPyramid* pyramid_;
  std::vector<Camera> cameras_;
  std::uint32_t res_ = 0;
  float depth_scale_ = 0.0f;  // metres per depth code
  float tolerance_ = 0.0f;    // metres
  // Texels per unit of the parabolic disk coordinate q: the radius of the smallest circle a
  // straight line's image in a map can lie on (see cannot_agree).
  float texels_per_q_ = 0.0f;
  // Where the maps see the object (model frame), widened by what a depth agreement can be
  // off: rays that miss it cannot agree anywhere, and the rest start sampling at it.
  glm::vec3 box_min_{0.0f};
  glm::vec3 box_max_{0.0f};
  float half_res_ = 0.0f;
  float codes_per_metre_ = 0.0f;
  std::unique_ptr<WorkerPool> pool_;  // null for one thread
  // RenderMode::warp's scratch and passes (one frame at a time, as render() is).
  std::unique_ptr<detail::CpuWarp> warp_;
};

}  // namespace lfr::lf
