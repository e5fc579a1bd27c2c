#pragma once
// What the recogniser knows of its objects, built by `lfr train` from their light fields:
// per object its name, the identity of the light field it was trained from and its bounding
// sphere; per training view (an object seen from one viewpoint of a sphere around it) its
// pose and intrinsics and the colour histogram of the object's pixels (the pre-stage's
// training); and the main stage's SIFT descriptors, each with the 3D point it sees in the
// object's frame (back-projected through the rendered depth), which is what turns matches
// into 2D-3D correspondences for PnP.
//
// Class ids are object indices, 0 .. objects() - 1, in the order given to create(). The
// descriptors' `yaw` is 0: a viewpoint on a sphere has no single turntable angle, and the
// view's pose says more.
//
// One file (.lfm, kind 4: model_file.hpp's header), little-endian:
//   header: records = views, nodes = features;
//   u32 objects, u32 zero;
//   per object 96 bytes: 64 bytes name (UTF-8, NUL-padded, at least one NUL), u32 light-field
//     identity, f32 radius (metres), f32 centre x, y, z (metres, model frame), 12 zero bytes;
//   per view: u16 class id, u16 view id, f32 rotation (9, row-major), f32 translation (3),
//     f32 fx, fy, cx, cy, u32 width, u32 height, the histogram record (model_file.hpp's
//     views payload from "bins used" on);
//   per feature: the descriptor database's feature record (172 bytes).
// parse_object_database() checks every count, index, name, pose and value and says what is
// wrong; any input gives an error value, never a crash (fuzz target tests/fuzz/model_file_fuzz).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/prestage/colour_histogram.hpp"

namespace lfr::recog {

inline constexpr std::size_t kObjectNameCapacity = 64;  // bytes, NUL included

struct DatabaseObject {
  std::string name;                  // 1 .. 63 printable bytes, unique in a database
  std::uint32_t light_field_id = 0;  // lf::LightFieldFile::identity() of its light field
  float radius = 0.0f;               // metres: the bounding sphere, for ADD and placement
  glm::vec3 centre{0.0f};            // metres, model frame: the bounding sphere's centre
};

struct DatabaseView {
  std::uint16_t class_id = 0;
  std::uint16_t view_id = 0;  // unique within its class
  lf::Pose pose;              // model to the view's camera
  lf::Intrinsics k;           // of the rendered view image
  ColourHistogram histogram;  // of the object's pixels in it
};

class ObjectDatabase {
 public:
  // Checks that every view names a known object and a pose (orthonormal rotation, the object
  // in front of the camera) and intrinsics that are valid, that (class, view id) pairs are
  // unique, and that every feature belongs to a view and lies in its image; invalid_input
  // otherwise. Features may be empty for a view (a featureless side of an object).
  static expected<ObjectDatabase, Error> create(std::vector<DatabaseObject> objects,
                                                std::vector<DatabaseView> views,
                                                std::span<const TrainingFeature> features);

  [[nodiscard]] std::span<const DatabaseObject> objects() const noexcept { return objects_; }
  // Views sorted by class, then view id.
  [[nodiscard]] std::span<const DatabaseView> views() const noexcept { return views_; }
  // The class's views [first, second) in views().
  [[nodiscard]] std::array<std::size_t, 2> class_views(std::uint16_t class_id) const noexcept;
  // Index into views() of (class, view id); views().size() when there is none.
  [[nodiscard]] std::size_t find_view(std::uint16_t class_id, std::uint16_t view_id) const noexcept;
  // The class whose object has this name, or -1.
  [[nodiscard]] int find_object(std::string_view name) const noexcept;

  [[nodiscard]] DescriptorDatabase& descriptors() noexcept { return descriptors_; }
  [[nodiscard]] const DescriptorDatabase& descriptors() const noexcept { return descriptors_; }
  [[nodiscard]] bool has_descriptors() const noexcept { return has_descriptors_; }

 private:
  ObjectDatabase() = default;

  std::vector<DatabaseObject> objects_;
  std::vector<DatabaseView> views_;
  std::vector<std::size_t> class_begin_;  // objects() + 1 offsets into views_
  DescriptorDatabase descriptors_;        // empty (default) when no view has a feature
  bool has_descriptors_ = false;
};

[[nodiscard]] std::string serialise_object_database(const ObjectDatabase& database);
expected<ObjectDatabase, Error> parse_object_database(std::span<const std::byte> bytes);
// Reads and parses a file; invalid_input when it cannot be read.
expected<ObjectDatabase, Error> load_object_database(const std::string& path);

}  // namespace lfr::recog
