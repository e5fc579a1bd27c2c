#pragma once
// Training the recogniser's database from light fields (what `lfr train` runs; offline: it
// allocates freely and is not linked into the vehicle's module). Each object is seen from
// `views` viewpoints spread evenly over a sphere around it (a Fibonacci lattice: any count,
// nearly equal spacing), at the light field's camera distance, where its views are best, in
// square images the object's bounding sphere nearly fills. From each view rendered with the
// CPU renderer: the colour histogram of the object's pixels and the SIFT features inside its
// silhouette, each with the 3D point under it (model frame, back-projected through the
// rendered depth; none where the depth around it is missing or jumps, at an edge).
//
// No in-plane rotations: SIFT's descriptors and the colour histogram are both invariant to
// them, so such views would only repeat features. Views run on `threads` threads, each with
// its own renderer and SIFT over one shared preparation of the light field; the result does
// not depend on the thread count.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/error.hpp"

namespace lfr::recog {

struct TrainOptions {
  std::uint32_t views = 162;              // viewpoints per object
  std::uint32_t view_size = 160;          // pixels, square
  std::uint32_t features_per_view = 400;  // the strongest SIFT keypoints kept
  unsigned threads = 1;
};

struct TrainingObject {
  const lf::LightFieldFile* light_field = nullptr;  // must outlive the call
  std::string name;                                 // empty: the light field's own name
};

// Called after each view with (views done, views in all); from the calling thread.
using TrainProgress = std::function<void(std::size_t, std::size_t)>;

// n unit directions, evenly spread over the sphere (n >= 1), the same for the same n.
[[nodiscard]] std::vector<glm::vec3> fibonacci_directions(std::uint32_t n);

// invalid_input for no objects, a missing light field, a name that is empty with no name in
// the light field, too long or repeated, or options out of range (views 1 .. 65535,
// view_size 32 .. 2048, features_per_view >= 1, threads 1 .. 64).
expected<ObjectDatabase, Error> train_objects(std::span<const TrainingObject> objects,
                                              const TrainOptions& options,
                                              const TrainProgress& progress = {});

}  // namespace lfr::recog
