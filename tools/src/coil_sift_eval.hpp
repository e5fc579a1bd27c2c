#pragma once
// The main stage on COIL-100: SIFT over every class, the pre-stage alone, and the
// two stages together (SIFT matching trimmed to the pre-stage's candidate classes), on
// training views every `step` degrees and the held-out views between them.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coil_dataset.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::tools {

struct CoilSiftSettings {
  std::uint16_t step = 35;        // training views every step degrees
  std::size_t candidates = 10;    // the pre-stage's classes that SIFT searches
  bool upsample_training = true;  // training views' SIFT with the upsampled octave (offline)
  bool upsample_query = false;    // the query's (real time)
  bool sift_all = true;           // also match every query against all classes (slow)
  float ratio = 0.9f;             // Lowe's ratio test (second neighbour from another class)
  std::size_t vote_margin = 3;    // unverified: matches a candidate needs over the first's
  std::string database_out;       // when set, the training database is saved there (.lfm)
  std::size_t budget = 0;         // the query's keypoints, strongest first (0: all)
  int max_octaves = 0;            // the query's octaves (0: as many as fit)
  // The query's keypoints only on the object: COIL's black background thresholded and
  // dilated, standing in for the segmentation a depth camera gives.
  bool mask = false;
  // Simulated views (affine SIFT, Morel and Yu 2009): each training view also squeezed
  // horizontally by these factors about its centre, as a turn of the turntable by acos(t)
  // foreshortens the surface facing the camera. Each adds a view to the database.
  std::vector<float> tilts;
};

// The JSON of `lfr eval coil --stage sift|full`: config, protocol, objects, and per method
// (prestage, sift_all, two_stage) accuracy and ms per image; the yaw errors of the estimated
// pose. `progress(done, total)` follows the test images. Needs the images' grey copies.
// Fails when the database cannot be written or the classifier refuses a view.
expected<nlohmann::ordered_json, std::string> evaluate_coil_sift(
    const CoilDataset& data, const CoilSiftSettings& settings,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace lfr::tools
