#pragma once
// The recogniser's working state and the pieces its stages are made of (private).

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/recog/pose/recogniser.hpp"
#include "pose/surface_model.hpp"

namespace lfr::recog::detail {

// A window of the frame resampled to w x h. Coordinates are edge coordinates, as the
// renderers project (pixel i spans [i, i + 1), its centre at i + 0.5): frame point x0 + u /
// scale lands on crop point u.
struct CropWindow {
  float x0 = 0.0f;  // frame coordinates of the window's top-left corner
  float y0 = 0.0f;
  float scale = 1.0f;  // crop pixels per frame pixel
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  // The frame's intrinsics seen through the crop.
  [[nodiscard]] lf::Intrinsics intrinsics(const lf::Intrinsics& k) const noexcept;
  // A crop position in SIFT's convention (pixel i's centre at i) as a frame position in
  // edge coordinates, the renderers' and PnP's here.
  [[nodiscard]] float frame_x(float x) const noexcept { return x0 + (x + 0.5f) / scale; }
  [[nodiscard]] float frame_y(float y) const noexcept { return y0 + (y + 0.5f) / scale; }
};

// The window around `roi` (grown by margin on each side) whose larger side becomes `size`.
[[nodiscard]] CropWindow crop_window(const Roi& roi, float margin, std::uint32_t size) noexcept;

// What crop_rgb does with its mask (frame-sized; an empty one is never looked at).
enum class MaskedColour : std::uint8_t {
  // The frame's pixels zeroed where the mask is 0 (the pre-stage's histogram: the object's
  // colours alone, the rest dropped as dark background).
  black_outside,
  // A crop pixel with any masked frame pixel under it averages those alone: the object's own
  // colour out to its outline, as a renderer paints a covered pixel (a plain box filter
  // darkens or tints the outline with the background, and on an object of little texture
  // that blend is most of what a correlation sees).
  object_first,
};

// Area-averaged (box-filtered) crops; pixels outside the frame are 0 / invalid.
void crop_rgb(const RecogniserFrame& f, std::span<const std::uint8_t> mask, const CropWindow& w,
              MaskedColour masked, std::span<std::uint8_t> out) noexcept;
void crop_grey(const RecogniserFrame& f, const CropWindow& w, std::span<std::uint8_t> out) noexcept;
// Mean of the valid depths under each crop pixel whose mask (if any) is set; 0 where none.
void crop_depth(const RecogniserFrame& f, std::span<const std::uint8_t> mask, const CropWindow& w,
                std::span<float> out) noexcept;
// 255 where at least half the frame pixels under it are set.
void crop_mask(std::span<const std::uint8_t> mask, std::uint32_t frame_width,
               std::uint32_t frame_height, const CropWindow& w,
               std::span<std::uint8_t> out) noexcept;

// Where the object is: the ROI (as given, clipped; or from the depth foreground; or the whole
// frame) and the foreground mask (frame-sized, 255 object, 0 elsewhere): the frame's own, or
// with depth the near pixels, or (`colour_mask`, a ROI and neither) the ROI's pixels whose
// colours are rare in a ring around it.
struct Found {
  Roi roi;
  bool has_mask = false;
  float median_depth = 0.0f;  // of the foreground inside the ROI (0 without depth)
};
// `scratch` holds at least a quarter of the frame's pixels, `counts` its width + height.
Found find_object(const RecogniserFrame& f, float max_radius, bool colour_mask,
                  std::span<float> scratch, std::span<std::uint32_t> counts,
                  std::span<std::uint8_t> foreground) noexcept;

// A training view's silhouette, for placing it: per roll, its box relative to the projected
// centre (pixels of the view's own intrinsics), and how far in front of the centre its
// visible surface lies (median depth minus the centre's, metres).
// A view's look at one roll, sampled on a kTemplateSide^2 grid stretched over its
// silhouette's box: which cells the object covers and their grey levels. Matching these
// against the same grid over the frame's ROI ranks every view and roll in microseconds,
// where rendering each would take milliseconds: the initialisation renders only the best.
inline constexpr std::uint32_t kTemplateSide = 20;
inline constexpr std::uint32_t kTemplateCells = kTemplateSide * kTemplateSide;
inline constexpr std::uint32_t kTemplateWords = (kTemplateCells + 63) / 64;
struct ViewTemplate {
  std::array<std::uint8_t, kTemplateCells> grey{};
  // Depth relative to the view's median, in object radii (the shape's relief); 0 uncovered.
  std::array<float, kTemplateCells> relief{};
  std::array<std::uint64_t, kTemplateWords> mask{};
  float sum = 0.0f;     // of grey over the covered cells
  float sum_sq = 0.0f;  // of grey^2 over the covered cells
  std::uint32_t covered = 0;
  float aspect = 1.0f;  // box width / height
};

struct ViewSilhouette {
  std::vector<std::array<float, 4>> boxes;  // per roll: x min, x max, y min, y max
  std::vector<ViewTemplate> templates;      // per roll
  float depth_offset = 0.0f;
  bool valid = false;
};

// The frame's ROI on the same grid: grey levels, and the foreground where it is known.
struct ObservedTemplate {
  std::array<float, kTemplateCells> grey{};
  std::array<float, kTemplateCells> relief{};  // metres from the foreground's median depth
  std::array<std::uint64_t, kTemplateWords> has_depth{};
  std::array<std::uint64_t, kTemplateWords> mask{};
  bool has_mask = false;
  std::uint32_t covered = 0;
  float aspect = 1.0f;
};
void observe_template(const RecogniserFrame& f, std::span<const std::uint8_t> foreground,
                      bool has_mask, float median_depth, const Roi& roi,
                      ObservedTemplate& out) noexcept;
// How unlike the view's template the observation is: 1 - NCC of the grey levels over the
// view's covered cells, plus 1 - IoU of the masks where the observation has one, plus the
// aspect ratios' log difference, plus the mean relief difference (in radii, capped at 1)
// where both have depth. Lower is better.
[[nodiscard]] float template_distance(const ViewTemplate& t, const ObservedTemplate& o,
                                      float radius) noexcept;

// Every database view rendered once at `size` pixels through its own synthesiser: its
// silhouette's box at each of `rolls` in-plane angles (k * 360 / rolls degrees), and the
// surface it shows added to its object's model (`surfaces`, one per object, finished here).
expected<void, Error> measure_silhouettes(const ObjectDatabase& db,
                                          std::span<ViewSynthesiser* const> synthesisers,
                                          std::uint32_t rolls, std::uint32_t size,
                                          std::vector<ViewSilhouette>& out,
                                          std::vector<SurfaceModel>& surfaces);

// The foreground's depth inside the ROI as camera-frame points, every `stride`-th pixel in
// both directions with the stride that keeps them within out's size; how many were written.
std::size_t observed_points(const RecogniserFrame& f, std::span<const std::uint8_t> foreground,
                            const Roi& roi, std::span<glm::vec3> out) noexcept;

// The candidate's pose: view `v` turned by roll angle `roll_rad` in the image plane, its
// silhouette's box `box` fitted to `roi` in a camera `k`, at depth `z` when z > 0 (else from
// the fit).
[[nodiscard]] lf::Pose place_view(const DatabaseView& v, const glm::vec3& centre,
                                  const std::array<float, 4>& box, float roll_rad, const Roi& roi,
                                  const lf::Intrinsics& k, float depth) noexcept;

struct ScoredPose {
  lf::Pose pose;
  double score = 0.0;
  std::uint16_t class_id = 0;
  PoseInit init = PoseInit::none;
};

}  // namespace lfr::recog::detail
