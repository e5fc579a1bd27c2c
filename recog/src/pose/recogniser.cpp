#include "lfr/recog/pose/recogniser.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "pose/contour_alignment.hpp"
#include "pose/depth_alignment.hpp"
#include "pose/keep_best.hpp"
#include "pose/recogniser_state.hpp"

namespace lfr::recog {
namespace {

using detail::CropWindow;
using detail::ScoredPose;

constexpr std::uint32_t kPrestageSize = 96;    // the ROI's larger side for its histogram
constexpr std::uint32_t kSilhouetteSize = 64;  // training views rendered at create()
constexpr float kSiftMargin = 0.1f;
constexpr std::size_t kMaxBatch = 16;
constexpr std::size_t kMaxStarts = 8;
// The foreground's points aligned to a surface: enough to pin six parameters many times
// over; more only costs time.
constexpr std::size_t kMaxAlignPoints = 400;
// Outline points per contour alignment step, and steps.
constexpr std::size_t kMaxContourPoints = 300;
constexpr std::uint32_t kContourIterations = 6;
// The contour's window: the ROI grown by this share of its size on each side.
constexpr float kContourMargin = 0.25f;
// Depth differences count up to this share of the object's radius (lf's truncated loss).
constexpr float kDepthTruncation = 0.1f;

double ms_between(Timestamp a, Timestamp b) noexcept {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

bool valid_config(const RecogniserConfig& c) noexcept {
  const bool levels_ok = c.levels[0] >= 8 && std::all_of(c.levels.begin(), c.levels.end(),
                                                         [](std::uint32_t l) { return l <= 512; });
  return c.max_width >= 16 && c.max_height >= 16 && c.max_width <= 8192 && c.max_height <= 8192 &&
         c.candidates >= 1 && c.candidates <= kMaxRecogniserCandidates && c.views_per_class >= 1 &&
         c.views_per_class <= 64 && c.rolls >= 1 && c.rolls <= 72 && c.keypoints >= 1 &&
         c.ratio > 0.0f && c.ratio <= 1.0f && c.min_pnp_inliers >= 4 && levels_ok &&
         c.prestage_gate >= 0.0f && c.prestage_gate <= 1.0f && c.roi_margin >= 0.0f &&
         c.roi_margin <= 2.0f && c.refine_iterations >= 1 && c.align_iterations <= 200 &&
         c.aligned_per_class >= 1 && c.aligned_per_class <= 64 && (c.pnp_init || c.view_init) &&
         c.starts >= 1 && c.starts <= kMaxStarts;
}

std::uint32_t largest_level(const RecogniserConfig& c) noexcept {
  return *std::max_element(c.levels.begin(), c.levels.end());
}

// The last level of the coarse-to-fine ladder.
std::uint32_t finest_level(const RecogniserConfig& c) noexcept {
  std::uint32_t level = c.levels[0];
  for (const std::uint32_t l : c.levels) {
    level = l != 0 ? l : level;
  }
  return level;
}

// The refinement's first steps at level `l` of the coarse-to-fine ladder: wide at the
// coarsest, where the initial pose may be off by half a view's spacing.
RefineOptions level_options(const RecogniserConfig& c, std::size_t l) noexcept {
  RefineOptions o;
  const float shrink = std::pow(0.5f, static_cast<float>(l));
  o.rotation_step_deg = 8.0f * shrink;
  o.lateral_step_px = 2.0f;
  o.depth_step = 0.04f * shrink;
  o.min_rotation_step_deg = o.rotation_step_deg / 16.0f;
  o.min_lateral_step_px = 0.25f;
  o.min_depth_step = o.depth_step / 16.0f;
  o.max_iterations = c.refine_iterations;
  o.weights = c.weights;
  return o;
}

}  // namespace

LFR_DEFINE_NAMED_ENUM(RecognitionStatus, LFR_RECOG_RECOGNITION_STATUSES)
LFR_DEFINE_NAMED_ENUM(PoseInit, LFR_RECOG_POSE_INITS)

struct Recogniser::State {
  ObjectDatabase* db = nullptr;
  std::vector<ViewSynthesiser*> synthesisers;
  const Clock* clock = nullptr;
  std::vector<detail::ViewSilhouette> silhouettes;  // per database view
  std::vector<detail::SurfaceModel> surfaces;       // per database object
  float max_radius = 0.0f;
  // Finding the object.
  std::vector<float> scratch;
  std::vector<std::uint32_t> counts;
  std::vector<std::uint8_t> foreground;
  // Pre-stage.
  std::vector<std::uint8_t> prestage_rgb;
  std::vector<float> view_similarity;  // per database view
  detail::ObservedTemplate observed_template;
  struct Pair {
    float distance;
    std::uint32_t view;
    std::uint32_t roll;
  };
  std::array<Pair, 64> pairs{};
  // The foreground's depth as points (camera frame), when the frame has depth.
  std::vector<glm::vec3> cloud;
  std::size_t cloud_count = 0;
  // Without depth, with a silhouette: its boundary, for aligning outlines to it.
  std::optional<detail::ContourField> contour;
  detail::ContourScratch contour_scratch{kMaxContourPoints};
  bool contour_ready = false;
  float contour_size = 0.0f;  // the ROI's larger side, pixels
  [[nodiscard]] lf::Pose outlined(const lf::Pose& p, std::uint16_t class_id,
                                  const lf::Intrinsics& k) noexcept;
  // The starts refined briefly at the coarsest level, then `best`'s twins: `best` and
  // `chosen` (its start) become the best of them all. False when the deadline cut it short.
  bool refine_starts(const RecogniserFrame& f, const detail::Found& found,
                     const RecogniserConfig& c, const Deadline& deadline, ScoredPose& best,
                     std::size_t& chosen, Recognition& out) noexcept;
  // The object's centre in the camera frame at pose `p` (the line of sight's direction).
  [[nodiscard]] glm::vec3 centre_seen(const lf::Pose& p, std::uint16_t class_id) const noexcept {
    return p.rotation * db->objects()[class_id].centre + p.translation;
  }
  // `p` turned half round about `axis` (camera frame) through the object's centre, then
  // aligned to the frame's points (or outlined to its silhouette) as the initial poses are.
  [[nodiscard]] lf::Pose twin(const RecogniserFrame& f, const RecogniserConfig& c,
                              const lf::Pose& p, std::uint16_t class_id,
                              const glm::vec3& axis) noexcept;
  // `p`'s twin about the object's own axis most nearly across the line of sight.
  [[nodiscard]] lf::Pose other_side(const RecogniserFrame& f, const RecogniserConfig& c,
                                    const lf::Pose& p, std::uint16_t class_id) noexcept;
  // The lines (camera frame) that `p`'s twins (RecogniserConfig::flip_twins) turn about:
  // the silhouette's two axes and the line of sight.
  [[nodiscard]] std::array<glm::vec3, 3> silhouette_turns(const RecogniserFrame& f,
                                                          const detail::Found& found,
                                                          const lf::Pose& p,
                                                          std::uint16_t class_id) const noexcept;
  // `best`'s twins refined like the starts; `best` becomes the best of them all. False when
  // the deadline cut it short.
  bool try_twins(const RecogniserFrame& f, const detail::Found& found, const RecogniserConfig& c,
                 const Deadline& deadline, ScoredPose& best, Recognition& out) noexcept;
  // The frame's points (with depth) or its silhouette's boundary (without), for the
  // alignments.
  void prepare_alignment(const RecogniserFrame& f, const detail::Found& found,
                         const RecogniserConfig& c) noexcept;
  // `p` aligned to the frame's points when there are some and the configuration asks for it.
  [[nodiscard]] lf::Pose aligned(const lf::Pose& p, std::uint16_t class_id,
                                 const RecogniserConfig& c) const noexcept;
  // The first `kept` pairs placed and aligned, the best c.aligned_per_class of them by their
  // fit into `fits`, best first; how many.
  // Past the deadline it stops at the first aligned pair (anytime).
  template <typename Placed>
  std::size_t rank_aligned(const RecogniserFrame& f, std::size_t kept, std::uint16_t class_id,
                           const RecogniserConfig& c, const Deadline& deadline,
                           const Placed& placed) noexcept;
  struct Fit {
    float misfit;
    lf::Pose pose;
  };
  std::array<Fit, 64> fits{};
  // The refined pose aligned to the frame's points once more, and scored at the finest level:
  // the rendered comparison's minimum sits a little off the truth where the light field's
  // colours and depth differ from the object's (a degree or so), the depth's does not.
  void polish(const RecogniserFrame& f, const detail::Found& found, std::uint16_t class_id,
              const RecogniserConfig& c, Recognition& out) noexcept;
  // Main stage.
  std::optional<Sift> sift;
  std::vector<std::uint8_t> sift_grey;
  std::vector<std::uint8_t> sift_mask;
  std::vector<Match> matches;
  std::vector<glm::vec3> pnp_object;
  std::vector<glm::vec2> pnp_image;
  std::optional<PnpRansac> pnp;
  Duration sift_cost = Duration::zero();  // what the last frame's SIFT, matching and PnP took
  Duration start_batch_cost = Duration::zero();  // the last batch of initial poses compared
  // Comparison at one level.
  std::vector<std::uint8_t> observed_rgb;
  std::vector<float> observed_depth;
  std::vector<std::uint8_t> observed_mask;
  // The best initial poses, best first: each is refined a little at the coarsest level, and
  // the best of those to the end (a few starts guard against one poor basin).
  std::array<ScoredPose, kMaxStarts> starts{};
  std::size_t start_count = 0;
  void offer(const ScoredPose& p, std::size_t keep) noexcept;
  std::array<lf::Pose, kMaxBatch> batch_poses{};
  std::array<lf::Dissimilarity, kMaxBatch> batch_scores{};
  PoseRefiner refiner;

  // The `keep` best classes into out.candidates, less those under `gate` x the best.
  void prestage(const RecogniserFrame& f, const detail::Found& found, std::size_t keep, float gate,
                Recognition& out) noexcept;
  // NOLINTNEXTLINE(bugprone-exception-escape): see the definition.
  std::optional<ScoredPose> pnp_pose(const RecogniserFrame& f, const detail::Found& found,
                                     const Recognition& out, const RecogniserConfig& c) noexcept;
  // The frame seen through window w; depth differences truncated at a share of class c's
  // radius (an occluder or clutter costs at most that much, at any object size).
  lf::ObservedImage observe(const RecogniserFrame& f, const detail::Found& found,
                            const CropWindow& w, std::uint16_t c) noexcept;
  bool initialise(const RecogniserFrame& f, const detail::Found& found, const RecogniserConfig& c,
                  const Deadline& deadline, Recognition& out) noexcept;
};

Recogniser::Recogniser(std::unique_ptr<State> state, const RecogniserConfig& config)
    : state_(std::move(state)), config_(config) {}
Recogniser::Recogniser(Recogniser&&) noexcept = default;
Recogniser& Recogniser::operator=(Recogniser&&) noexcept = default;
Recogniser::~Recogniser() = default;

expected<Recogniser, Error> Recogniser::create(const RecogniserConfig& config,
                                               ObjectDatabase& database,
                                               std::span<ViewSynthesiser* const> synthesisers,
                                               const Clock& clock) {
  if (!valid_config(config) || synthesisers.size() != database.objects().size() ||
      std::any_of(synthesisers.begin(), synthesisers.end(),
                  [](const ViewSynthesiser* s) { return s == nullptr || s->max_batch() < 1; })) {
    return unexpected(Error::invalid_input);
  }
  auto s = std::make_unique<State>();
  s->db = &database;
  s->synthesisers.assign(synthesisers.begin(), synthesisers.end());
  s->clock = &clock;
  for (const DatabaseObject& o : database.objects()) {
    s->max_radius = std::max(s->max_radius, o.radius);
  }
  const std::size_t frame = std::size_t{config.max_width} * config.max_height;
  s->scratch.resize(frame / 4 + 1);
  s->counts.resize(config.max_width + config.max_height);
  s->foreground.resize(frame);
  s->prestage_rgb.resize(std::size_t{kPrestageSize} * kPrestageSize * 3);
  s->view_similarity.resize(database.views().size());
  s->cloud.resize(kMaxAlignPoints);
  s->contour.emplace(frame);
  if (config.sift_size > 0 && database.has_descriptors()) {
    auto sift = Sift::create(config.sift_size, config.sift_size, config.keypoints);
    if (!sift) {
      return unexpected(sift.error());
    }
    s->sift.emplace(std::move(*sift));
    s->sift_grey.resize(std::size_t{config.sift_size} * config.sift_size);
    s->sift_mask.resize(s->sift_grey.size());
    s->matches.resize(config.keypoints);
    s->pnp_object.resize(config.keypoints);
    s->pnp_image.resize(config.keypoints);
    PnpOptions po;
    po.min_inliers = config.min_pnp_inliers;
    auto pnp = PnpRansac::create(config.keypoints, po);
    if (!pnp) {
      return unexpected(pnp.error());
    }
    s->pnp.emplace(std::move(*pnp));
  }
  const std::uint32_t level = largest_level(config);
  s->observed_rgb.resize(std::size_t{level} * level * 3);
  s->observed_depth.resize(std::size_t{level} * level);
  s->observed_mask.resize(std::size_t{level} * level);
  auto measured = detail::measure_silhouettes(database, s->synthesisers, config.rolls,
                                              kSilhouetteSize, s->silhouettes, s->surfaces);
  if (!measured) {
    return unexpected(measured.error());
  }
  return Recogniser(std::move(s), config);
}

void Recogniser::State::prestage(const RecogniserFrame& f, const detail::Found& found,
                                 std::size_t keep, float gate, Recognition& out) noexcept {
  // The histogram of the object's pixels (the foreground's, where known; the dark background
  // rule of ColourHistogram drops the masked-out rest).
  const CropWindow w = detail::crop_window(found.roi, 0.0f, kPrestageSize);
  detail::crop_rgb(
      f,
      found.has_mask ? std::span<const std::uint8_t>(foreground) : std::span<const std::uint8_t>(),
      w, detail::MaskedColour::black_outside, prestage_rgb);
  auto histogram =
      ColourHistogram::compute(prestage_rgb.data(), w.width, w.height, std::size_t{w.width} * 3);
  const auto& views = db->views();
  std::array<RecognitionCandidate, kMaxRecogniserCandidates> best{};
  std::size_t count = 0;
  for (std::size_t c = 0; c < db->objects().size(); ++c) {
    if (f.class_hint >= 0 && static_cast<std::size_t>(f.class_hint) != c) {
      continue;
    }
    const auto [first, last] = db->class_views(static_cast<std::uint16_t>(c));
    float top = 0.0f;
    for (std::size_t v = first; v < last; ++v) {
      view_similarity[v] = histogram ? histogram->similarity(views[v].histogram) : 0.0f;
      top = std::max(top, view_similarity[v]);
    }
    count = detail::keep_best(std::span(best), count, keep,
                              RecognitionCandidate{static_cast<std::uint16_t>(c), top, 0.0},
                              [](const RecognitionCandidate& x) { return -x.prestage; });
  }
  // Sorted best first: the gate cuts the tail (the best always stays).
  while (count > 1 && best[count - 1].prestage < gate * best[0].prestage) {
    --count;
  }
  out.candidate_count = count;
  std::copy_n(best.begin(), count, out.candidates.begin());
}

// expected's accessors are reached only after checking that a value is held; clang-tidy
// cannot see that their std::get never throws.
// NOLINTNEXTLINE(bugprone-exception-escape)
std::optional<ScoredPose> Recogniser::State::pnp_pose(const RecogniserFrame& f,
                                                      const detail::Found& found,
                                                      const Recognition& out,
                                                      const RecogniserConfig& c) noexcept {
  if (!sift || !pnp) {
    return std::nullopt;
  }
  const CropWindow w = detail::crop_window(found.roi, kSiftMargin, c.sift_size);
  detail::crop_grey(f, w, sift_grey);
  GreyView<std::uint8_t> mask{};
  if (found.has_mask) {
    detail::crop_mask(foreground, f.k.width, f.k.height, w, sift_mask);
    mask = {sift_mask.data(), w.width, w.height, w.width};
  }
  if (!sift->extract(GreyView<std::uint8_t>{sift_grey.data(), w.width, w.height, w.width}, mask)) {
    return std::nullopt;
  }
  std::array<std::uint16_t, kMaxRecogniserCandidates> classes{};
  for (std::size_t i = 0; i < out.candidate_count; ++i) {
    classes[i] = out.candidates[i].class_id;
  }
  DescriptorDatabase& d = db->descriptors();
  const std::size_t matched =
      d.match(sift->descriptors(), std::span(classes).first(out.candidate_count), c.ratio, matches);
  // The candidate class with the most matches that carry a 3D point.
  std::array<std::uint32_t, kMaxRecogniserCandidates> votes{};
  for (std::size_t i = 0; i < matched; ++i) {
    const std::uint32_t e = matches[i].entry;
    for (std::size_t k = 0; k < out.candidate_count; ++k) {
      votes[k] += d.has_point(e) && d.class_of(e) == classes[k] ? 1U : 0U;
    }
  }
  const auto top = static_cast<std::size_t>(
      std::max_element(votes.begin(),
                       votes.begin() + static_cast<std::ptrdiff_t>(out.candidate_count)) -
      votes.begin());
  if (out.candidate_count == 0 || votes[top] < c.min_pnp_inliers) {
    return std::nullopt;
  }
  std::size_t n = 0;
  const auto keypoints = sift->keypoints();
  for (std::size_t i = 0; i < matched; ++i) {
    const std::uint32_t e = matches[i].entry;
    if (d.has_point(e) && d.class_of(e) == classes[top]) {
      const Keypoint& kp = keypoints[matches[i].query];
      pnp_object[n] = d.point3d(e);
      pnp_image[n] = {w.frame_x(kp.x), w.frame_y(kp.y)};
      ++n;
    }
  }
  auto solved = pnp->solve(std::span(pnp_object).first(n), std::span(pnp_image).first(n), f.k);
  if (!solved) {
    return std::nullopt;
  }
  ScoredPose p;
  p.pose = solved->pose;
  p.class_id = classes[top];
  p.init = PoseInit::pnp;
  p.score = static_cast<double>(solved->inliers);  // replaced by its comparison score
  return p;
}

lf::ObservedImage Recogniser::State::observe(const RecogniserFrame& f, const detail::Found& found,
                                             const CropWindow& w, std::uint16_t c) noexcept {
  const std::size_t n = std::size_t{w.width} * w.height;
  lf::ObservedImage o;
  o.depth_truncation_m = kDepthTruncation * db->objects()[c].radius;
  detail::crop_rgb(
      f,
      found.has_mask ? std::span<const std::uint8_t>(foreground) : std::span<const std::uint8_t>(),
      w, detail::MaskedColour::object_first, std::span(observed_rgb).first(3 * n));
  o.rgb = std::span(observed_rgb).first(3 * n);
  if (!f.depth.empty()) {
    detail::crop_depth(f, {}, w, std::span(observed_depth).first(n));
    o.depth = std::span(observed_depth).first(n);
  }
  if (found.has_mask) {
    detail::crop_mask(foreground, f.k.width, f.k.height, w, std::span(observed_mask).first(n));
    o.mask = std::span(observed_mask).first(n);
  }
  return o;
}

lf::Pose Recogniser::State::aligned(const lf::Pose& p, std::uint16_t class_id,
                                    const RecogniserConfig& c) const noexcept {
  if (c.align_iterations == 0 || cloud_count == 0) {
    return p;
  }
  detail::AlignOptions o;
  o.iterations = c.align_iterations;
  return detail::align_to_surface(surfaces[class_id], std::span(cloud).first(cloud_count), p, o)
      .pose;
}

template <typename Placed>
std::size_t Recogniser::State::rank_aligned(const RecogniserFrame& f, std::size_t kept,
                                            std::uint16_t class_id, const RecogniserConfig& c,
                                            const Deadline& deadline,
                                            const Placed& placed) noexcept {
  detail::AlignOptions o;
  o.iterations = c.align_iterations;
  const detail::SurfaceModel& surface = surfaces[class_id];
  const std::size_t keep = std::min<std::size_t>(c.aligned_per_class, fits.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < kept && !(n > 0 && deadline.expired(*clock)); ++i) {
    const detail::Alignment a =
        detail::align_to_surface(surface, std::span(cloud).first(cloud_count), placed(i), o);
    const float misfit = 1.0f - a.inlier_share +
                         detail::silhouette_overflow(surface, a.pose, f.k,
                                                     std::span(foreground).first(f.k.pixels()));
    n = detail::keep_best(std::span(fits), n, keep, Fit{misfit, a.pose},
                          [](const Fit& x) { return x.misfit; });
  }
  return n;
}

void Recogniser::State::prepare_alignment(const RecogniserFrame& f, const detail::Found& found,
                                          const RecogniserConfig& c) noexcept {
  cloud_count = found.has_mask ? detail::observed_points(f, foreground, found.roi, cloud) : 0;
  contour_ready = false;
  if (found.has_mask && f.depth.empty() && c.contour_align) {
    const auto grow = [&](std::int32_t side) noexcept {
      return static_cast<std::int32_t>(kContourMargin * static_cast<float>(side));
    };
    const Roi window{found.roi.x - grow(found.roi.width), found.roi.y - grow(found.roi.height),
                     found.roi.width + 2 * grow(found.roi.width),
                     found.roi.height + 2 * grow(found.roi.height)};
    contour_ready = contour->build(foreground, f.k.width, f.k.height, window);
    contour_size = static_cast<float>(std::max(found.roi.width, found.roi.height));
  }
}

lf::Pose Recogniser::State::outlined(const lf::Pose& p, std::uint16_t class_id,
                                     const lf::Intrinsics& k) noexcept {
  if (!contour_ready) {
    return p;
  }
  return detail::align_to_contour(surfaces[class_id], *contour, k, p, contour_size, contour_scratch,
                                  kContourIterations);
}

void Recogniser::State::polish(const RecogniserFrame& f, const detail::Found& found,
                               std::uint16_t class_id, const RecogniserConfig& c,
                               Recognition& out) noexcept {
  // From near the truth: a short reach, and the directions the points leave open kept as
  // the refinement (which sees the texture) found them.
  detail::AlignOptions o;
  o.iterations = 2 * c.align_iterations;
  o.start_reach = 0.1f;
  o.damping = 0.1;
  const lf::Pose pose =
      cloud_count > 0 ? detail::align_to_surface(surfaces[class_id],
                                                 std::span(cloud).first(cloud_count), out.pose, o)
                            .pose
                      : outlined(out.pose, class_id, f.k);
  const CropWindow w = detail::crop_window(found.roi, c.roi_margin, finest_level(c));
  const lf::ObservedImage observed = observe(f, found, w, class_id);
  std::array<lf::Dissimilarity, 1> d{};
  if (synthesisers[class_id]->compare(w.intrinsics(f.k), std::span(&pose, 1), observed, d)) {
    // The depth alignment is kept whatever the score says (measured points pin the pose
    // better than a comparison at 64 pixels can); the outline is kept only where it compares
    // no worse: a silhouette's boundary is pixel-coarse, and on 70 RGB frames taking it
    // unconditionally left the objects a few per cent too far away (bench/RESULTS.md).
    const double score = candidate_score(d[0], c.weights, observed.depth_truncation_m);
    if (cloud_count > 0 || score <= out.score) {
      out.pose = pose;
      out.score = score;
    }
  }
}

namespace {

// The direction (frame pixels, unit) of the silhouette's longer axis inside the ROI, from its
// second moments; the frame's x axis without a silhouette.
glm::vec2 silhouette_axis(std::span<const std::uint8_t> mask, std::uint32_t width,
                          const Roi& roi) noexcept {
  double n = 0.0;
  double sx = 0.0;
  double sy = 0.0;
  double sxx = 0.0;
  double syy = 0.0;
  double sxy = 0.0;
  for (std::int32_t y = roi.y; !mask.empty() && y < roi.y + roi.height; ++y) {
    for (std::int32_t x = roi.x; x < roi.x + roi.width; ++x) {
      if (mask[static_cast<std::size_t>(y) * width + static_cast<std::size_t>(x)] != 0) {
        const double u = x;
        const double v = y;
        n += 1.0;
        sx += u;
        sy += v;
        sxx += u * u;
        syy += v * v;
        sxy += u * v;
      }
    }
  }
  if (n < 3.0) {
    return {1.0f, 0.0f};
  }
  const double mx = sx / n;
  const double my = sy / n;
  const double angle =
      0.5 * std::atan2(2.0 * (sxy / n - mx * my), (sxx / n - mx * mx) - (syy / n - my * my));
  return {static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle))};
}

}  // namespace

bool Recogniser::State::refine_starts(const RecogniserFrame& f, const detail::Found& found,
                                      const RecogniserConfig& c, const Deadline& deadline,
                                      ScoredPose& best, std::size_t& chosen,
                                      Recognition& out) noexcept {
  bool in_time = true;
  if (start_count > 1) {
    const CropWindow w = detail::crop_window(found.roi, c.roi_margin, c.levels[0]);
    RefineOptions o = level_options(c, 0);
    o.max_iterations = c.start_iterations;
    for (std::size_t i = 0; i < start_count && in_time; ++i) {
      const ScoredPose& start = starts[i];
      const lf::ObservedImage observed = observe(f, found, w, start.class_id);
      const RefineResult r =
          refiner.refine(*synthesisers[start.class_id], w.intrinsics(f.k), observed, start.pose,
                         db->objects()[start.class_id].centre, o, *clock, deadline, start.score);
      out.iterations += r.iterations;
      in_time = r.stop != RefineStop::deadline;
      if (r.score < best.score || i == 0) {
        best = {r.pose, r.score, start.class_id, start.init};
        chosen = i;
      }
    }
  }
  if (c.flip_twins && in_time) {
    in_time = try_twins(f, found, c, deadline, best, out);
  }
  return in_time;
}

lf::Pose Recogniser::State::twin(const RecogniserFrame& f, const RecogniserConfig& c,
                                 const lf::Pose& p, std::uint16_t class_id,
                                 const glm::vec3& axis) noexcept {
  const lf::Pose turned =
      rotate_about(p, axis, std::numbers::pi_v<float>, centre_seen(p, class_id));
  return contour_ready && cloud_count == 0 ? outlined(turned, class_id, f.k)
                                           : aligned(turned, class_id, c);
}

lf::Pose Recogniser::State::other_side(const RecogniserFrame& f, const RecogniserConfig& c,
                                       const lf::Pose& p, std::uint16_t class_id) noexcept {
  const glm::vec3 sight = glm::normalize(centre_seen(p, class_id));
  glm::length_t across = 0;
  for (glm::length_t a = 1; a < 3; ++a) {
    if (std::abs(glm::dot(p.rotation[a], sight)) < std::abs(glm::dot(p.rotation[across], sight))) {
      across = a;
    }
  }
  return twin(f, c, p, class_id, p.rotation[across]);
}

std::array<glm::vec3, 3> Recogniser::State::silhouette_turns(
    const RecogniserFrame& f, const detail::Found& found, const lf::Pose& p,
    std::uint16_t class_id) const noexcept {
  const glm::vec3 sight = glm::normalize(centre_seen(p, class_id));
  // (Turns through the silhouette's centroid instead, which maps a symmetric silhouette onto
  // itself more exactly, fixed fewer of the 70 frames: bench/RESULTS.md.)
  const glm::vec2 axis =
      silhouette_axis(found.has_mask ? std::span<const std::uint8_t>(foreground).first(f.k.pixels())
                                     : std::span<const std::uint8_t>(),
                      f.k.width, found.roi);
  glm::vec3 along(axis.x, axis.y, 0.0f);
  along = glm::normalize(along - glm::dot(along, sight) * sight);
  return {along, glm::cross(sight, along), sight};
}

bool Recogniser::State::try_twins(const RecogniserFrame& f, const detail::Found& found,
                                  const RecogniserConfig& c, const Deadline& deadline,
                                  ScoredPose& best, Recognition& out) noexcept {
  const glm::vec3 centre = db->objects()[best.class_id].centre;
  const CropWindow w = detail::crop_window(found.roi, c.roi_margin, c.levels[0]);
  const lf::ObservedImage observed = observe(f, found, w, best.class_id);
  RefineOptions o = level_options(c, 0);
  o.max_iterations = c.start_iterations;
  const ScoredPose from = best;
  for (const glm::vec3& turn : silhouette_turns(f, found, from.pose, from.class_id)) {
    const RefineResult r =
        refiner.refine(*synthesisers[from.class_id], w.intrinsics(f.k), observed,
                       twin(f, c, from.pose, from.class_id, turn), centre, o, *clock, deadline);
    out.iterations += r.iterations;
    if (r.score < best.score) {
      best = {r.pose, r.score, from.class_id, from.init};
    }
    if (r.stop == RefineStop::deadline) {
      return false;
    }
  }
  return true;
}

// Every candidate view of every candidate class at every roll, placed by the ROI, compared at
// the coarsest level; PnP's pose beside them. False when the deadline cut it short.
void Recogniser::State::offer(const ScoredPose& p, std::size_t keep) noexcept {
  start_count = detail::keep_best(std::span(starts), start_count, std::min(keep, starts.size()), p,
                                  [](const ScoredPose& x) { return x.score; });
}

bool Recogniser::State::initialise(const RecogniserFrame& f, const detail::Found& found,
                                   const RecogniserConfig& c, const Deadline& deadline,
                                   Recognition& out) noexcept {
  const CropWindow w = detail::crop_window(found.roi, c.roi_margin, c.levels[0]);
  const lf::Intrinsics k = w.intrinsics(f.k);
  const auto& views = db->views();
  for (std::size_t ci = 0; ci < out.candidate_count; ++ci) {
    RecognitionCandidate& cand = out.candidates[ci];
    cand.score = INFINITY;
    ViewSynthesiser& synth = *synthesisers[cand.class_id];
    const glm::vec3 centre = db->objects()[cand.class_id].centre;
    const lf::ObservedImage observed = observe(f, found, w, cand.class_id);
    // The class's (view, roll) pairs whose templates look most like the ROI.
    const auto [first, last] = db->class_views(cand.class_id);
    std::size_t kept = 0;
    const std::size_t keep = std::min<std::size_t>(c.views_per_class, pairs.size());
    for (std::size_t v = first; v < last; ++v) {
      const detail::ViewSilhouette& sil = silhouettes[v];
      for (std::uint32_t r = 0; sil.valid && r < c.rolls; ++r) {
        const float d = detail::template_distance(sil.templates[r], observed_template,
                                                  db->objects()[cand.class_id].radius);
        kept = detail::keep_best(std::span(pairs), kept, keep,
                                 Pair{d, static_cast<std::uint32_t>(v), r},
                                 [](const Pair& x) { return x.distance; });
      }
    }
    const std::size_t batch = std::min(kMaxBatch, synth.max_batch());
    std::size_t filled = 0;
    const auto flush = [&]() noexcept {
      if (filled == 0) {
        return true;
      }
      // Once there is a start, a batch that would end past the deadline is not begun.
      if (start_count > 0 && !deadline.allows(*clock, start_batch_cost)) {
        filled = 0;
        return false;
      }
      const Timestamp t0 = clock->now();
      const bool compared = synth
                                .compare(k, std::span(batch_poses).first(filled), observed,
                                         std::span(batch_scores).first(filled))
                                .has_value();
      start_batch_cost = clock->now() - t0;
      if (!compared) {
        filled = 0;
        return true;
      }
      for (std::size_t i = 0; i < filled; ++i) {
        const double s = candidate_score(batch_scores[i], c.weights, observed.depth_truncation_m);
        cand.score = std::min(cand.score, s);
        if (std::isfinite(s)) {
          offer({batch_poses[i], s, cand.class_id, PoseInit::views}, c.starts);
        }
      }
      filled = 0;
      return !(start_count > 0 && deadline.expired(*clock));
    };
    const auto placed = [&](std::size_t i) noexcept {
      const std::uint32_t v = pairs[i].view;
      const std::uint32_t r = pairs[i].roll;
      const detail::ViewSilhouette& sil = silhouettes[v];
      const float depth = found.median_depth > 0.0f ? found.median_depth - sil.depth_offset : 0.0f;
      const float roll =
          2.0f * std::numbers::pi_v<float> * static_cast<float>(r) / static_cast<float>(c.rolls);
      return detail::place_view(views[v], centre, sil.boxes[r], roll, found.roi, f.k, depth);
    };
    // With depth, every pair is aligned to the frame's points and only the best fits (points
    // on the surface, silhouette inside the foreground) are rendered: the alignment costs
    // a tenth of a render.
    const bool aligning = c.align_iterations > 0 && cloud_count > 0;
    const std::size_t rendered =
        aligning ? rank_aligned(f, kept, cand.class_id, c, deadline, placed) : kept;
    // With depth, the best-fitting pair's twin beside them: turned half round about the
    // object's own axis (of the frame its model was made in: up, forward, across) most nearly
    // across the line of sight, which shows the object's other side. Its silhouette and
    // points can fit as well as this side's (the duck from behind and from the front), so that
    // every pair the templates rank first may come from the wrong side; the comparison, which
    // sees the colours, tells the two apart at once. (About the silhouette's axes, or the
    // surface's principal axes, the twin lands too far from the other side; without depth the
    // outlined twins cost one frame of 70; twins about all three object axes cost too much
    // time on a loaded machine: bench/RESULTS.md.)
    // One pose into the batch, which is scored when full; false when the deadline ended it.
    const auto add = [&](const lf::Pose& pose) noexcept {
      batch_poses[filled++] = pose;
      // Past the deadline with nothing scored yet: score what there is, at once (anytime).
      const bool late = start_count == 0 && deadline.expired(*clock);
      return (filled < batch && !late) || flush();
    };
    for (std::size_t i = 0; i < rendered; ++i) {
      if (!add(aligning ? fits[i].pose : outlined(placed(i), cand.class_id, f.k))) {
        return false;
      }
    }
    if (c.flip_twins && aligning && rendered > 0 &&
        !add(other_side(f, c, fits[0].pose, cand.class_id))) {
      return false;
    }
    if (!flush()) {
      return false;
    }
  }
  return true;
}

double Recogniser::score(const RecogniserFrame& f, std::uint16_t class_id,
                         const lf::Pose& pose) noexcept {
  State& s = *state_;
  if (class_id >= s.db->objects().size() || !f.k.valid() || f.k.width > config_.max_width ||
      f.k.height > config_.max_height || f.rgb.size() != 3 * f.k.pixels()) {
    return INFINITY;
  }
  const detail::Found found =
      detail::find_object(f, s.max_radius, config_.colour_mask, s.scratch, s.counts, s.foreground);
  const CropWindow w = detail::crop_window(found.roi, config_.roi_margin, finest_level(config_));
  const lf::ObservedImage observed = s.observe(f, found, w, class_id);
  std::array<lf::Dissimilarity, 1> d{};
  if (!s.synthesisers[class_id]->compare(w.intrinsics(f.k), std::span(&pose, 1), observed, d)) {
    return INFINITY;
  }
  return candidate_score(d[0], config_.weights, observed.depth_truncation_m);
}

expected<void, Error> Recogniser::set_stages(bool pnp_init, bool view_init, bool refine) noexcept {
  if (!pnp_init && !view_init) {
    return unexpected(Error::invalid_input);
  }
  config_.pnp_init = pnp_init;
  config_.view_init = view_init;
  config_.refine = refine;
  return {};
}

Recognition Recogniser::recognise(const RecogniserFrame& f, const Deadline& deadline,
                                  const RecognitionLimits& limits) noexcept {
  State& s = *state_;
  // This frame's configuration: the limits only ever take away (a copy, on the stack).
  RecogniserConfig c = config_;
  c.refine = c.refine && limits.refine;
  if (limits.refine_iterations > 0) {
    c.refine_iterations = std::min(c.refine_iterations, limits.refine_iterations);
    c.start_iterations = std::min(c.start_iterations, limits.refine_iterations);
  }
  const Clock& clock = *s.clock;
  const Timestamp t0 = clock.now();
  Recognition out;
  const std::size_t n = f.k.pixels();
  if (!f.k.valid() || f.k.width > c.max_width || f.k.height > c.max_height ||
      f.rgb.size() != 3 * n || (!f.depth.empty() && f.depth.size() != n) ||
      (!f.mask.empty() && f.mask.size() != n) ||
      (f.class_hint >= 0 && static_cast<std::size_t>(f.class_hint) >= s.db->objects().size()) ||
      (f.roi && (f.roi->width <= 0 || f.roi->height <= 0))) {
    out.status = RecognitionStatus::invalid_input;
    return out;
  }
  const detail::Found found =
      detail::find_object(f, s.max_radius, c.colour_mask, s.scratch, s.counts, s.foreground);
  out.roi = found.roi;
  if (found.roi.width <= 0 || found.roi.height <= 0) {
    out.status = RecognitionStatus::no_match;
    return out;
  }
  const Timestamp t_found = clock.now();
  s.prestage(f, found, c.candidates, c.prestage_gate, out);
  if (!limits.pose) {
    const Timestamp t_end = clock.now();
    out.status =
        out.candidate_count > 0 ? RecognitionStatus::classified : RecognitionStatus::no_match;
    out.class_id = out.candidates[0].class_id;
    out.ms = {ms_between(t0, t_found), ms_between(t_found, t_end), 0.0, 0.0, 0.0,
              ms_between(t0, t_end)};
    return out;
  }
  detail::observe_template(f, s.foreground, found.has_mask, found.median_depth, found.roi,
                           s.observed_template);
  s.prepare_alignment(f, found, c);
  const Timestamp t_prestage = clock.now();
  std::optional<ScoredPose> from_pnp;
  // SIFT and PnP only when the last frame's took still fits before the deadline (unless the
  // views cannot stand in for them).
  if (c.pnp_init && (!c.view_init || deadline.allows(clock, s.sift_cost))) {
    from_pnp = s.pnp_pose(f, found, out, c);
    s.sift_cost = clock.now() - t_prestage;
  }
  const Timestamp t_sift = clock.now();
  s.start_count = 0;
  bool in_time = !c.view_init || s.initialise(f, found, c, deadline, out);
  if (from_pnp) {
    out.pnp_inliers = static_cast<std::uint32_t>(from_pnp->score);
    from_pnp->pose = s.aligned(from_pnp->pose, from_pnp->class_id, c);
    const CropWindow w = detail::crop_window(found.roi, c.roi_margin, c.levels[0]);
    const lf::ObservedImage observed = s.observe(f, found, w, from_pnp->class_id);
    std::array<lf::Dissimilarity, 1> d{};
    if (s.synthesisers[from_pnp->class_id]->compare(w.intrinsics(f.k),
                                                    std::span(&from_pnp->pose, 1), observed, d)) {
      from_pnp->score = candidate_score(d[0], c.weights, observed.depth_truncation_m);
      if (std::isfinite(from_pnp->score) && out.pnp_inliers >= c.trusted_pnp_inliers) {
        // Many 2D-3D matches agreeing on one pose outweigh any rendered comparison (which
        // without depth or a silhouette tells views apart poorly): refine that pose alone.
        s.starts[0] = *from_pnp;
        s.start_count = 1;
      } else if (std::isfinite(from_pnp->score)) {
        s.offer(*from_pnp, c.starts);
      }
    }
  }
  const Timestamp t_init = clock.now();
  if (s.start_count == 0) {
    out.status = RecognitionStatus::no_match;
    out.ms = {ms_between(t0, t_found),
              ms_between(t_found, t_prestage),
              ms_between(t_prestage, t_sift),
              ms_between(t_sift, t_init),
              0.0,
              ms_between(t0, t_init)};
    return out;
  }
  // A few coarse steps from each start (and the best's twins); the best goes on.
  ScoredPose best = s.starts[0];
  std::size_t chosen = 0;
  if (c.refine && in_time) {
    in_time = s.refine_starts(f, found, c, deadline, best, chosen, out);
  }
  out.class_id = best.class_id;
  out.init = best.init;
  out.initial_pose = s.starts[chosen].pose;
  out.pose = best.pose;
  out.score = best.score;
  const glm::vec3 centre = s.db->objects()[best.class_id].centre;
  double score = best.score;
  for (std::size_t l = 0; c.refine && l < kMaxRecogniserLevels && c.levels[l] != 0 && in_time;
       ++l) {
    const CropWindow w = detail::crop_window(found.roi, c.roi_margin, c.levels[l]);
    const lf::ObservedImage observed = s.observe(f, found, w, best.class_id);
    const RefineResult r =
        s.refiner.refine(*s.synthesisers[best.class_id], w.intrinsics(f.k), observed, out.pose,
                         centre, level_options(c, l), clock, deadline, l == 0 ? score : -1.0);
    out.pose = r.pose;
    out.score = r.score;
    score = r.score;
    out.iterations += r.iterations;
    in_time = r.stop != RefineStop::deadline;
  }
  if (c.refine && in_time && ((s.cloud_count > 0 && c.align_iterations > 0) || s.contour_ready)) {
    s.polish(f, found, best.class_id, c, out);
  }
  const Timestamp t_end = clock.now();
  out.status = in_time ? RecognitionStatus::converged : RecognitionStatus::deadline;
  out.ms = {ms_between(t0, t_found),        ms_between(t_found, t_prestage),
            ms_between(t_prestage, t_sift), ms_between(t_sift, t_init),
            ms_between(t_init, t_end),      ms_between(t0, t_end)};
  return out;
}

}  // namespace lfr::recog
