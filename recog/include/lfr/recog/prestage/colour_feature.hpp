#pragma once
// The paper's pre-stage feature: the mean RGB of a low-passed pyramid level, in 0..1, read
// two ways. The paper says the mean colour of the reduced image; averaged over the whole
// image (image_mean), the background is included, so on COIL-100's black background the mean
// also encodes the object's size in the image. Averaged over the object's pixels only
// (object_mean), it is the object's colour: on a camera frame that is the only reading that
// works (the background is the scene's), and on COIL-100 it reproduces Table 1 more closely
// (bench/RESULTS.md, "Table 1").

#include <cstdint>

#include <glm/vec3.hpp>

#include "lfr/platform/named_enum.hpp"
#include "lfr/recog/sift/octave_pyramid.hpp"

namespace lfr::recog {

#define LFR_RECOG_PRESTAGE_FEATURES(X)                                          \
  X(image_mean, "the mean RGB of the whole reduced image, background included") \
  X(object_mean,                                                                \
    "the mean RGB of the reduced image's object pixels (brighter than the "     \
    "dark background)")
LFR_DECLARE_NAMED_ENUM(PrestageFeature, std::uint8_t, LFR_RECOG_PRESTAGE_FEATURES);

// A pixel of the reduced image is the object's where its brightest channel exceeds this
// (0..255): the dark background of COIL-100 (and of a masked or depth-segmented camera
// frame) stays below it.
inline constexpr float kObjectMinChannel = 40.0f;

[[nodiscard]] glm::vec3 mean_rgb(const PyramidLevel& level) noexcept;
// The mean over pixels whose brightest channel exceeds `min_channel`; the whole image's mean
// where no pixel does (an object as dark as the background is still described).
[[nodiscard]] glm::vec3 object_mean_rgb(const PyramidLevel& level,
                                        float min_channel = kObjectMinChannel) noexcept;
[[nodiscard]] glm::vec3 prestage_feature(const PyramidLevel& level,
                                         PrestageFeature feature) noexcept;

}  // namespace lfr::recog
