#pragma once
// The paper's pre-stage feature: the mean RGB of a low-passed pyramid level, in 0..1. The
// whole image is averaged, background included, as the paper describes it (COIL-100's
// background is black, so the mean also encodes the object's size in the image).

#include <glm/vec3.hpp>

#include "lfr/recog/sift/octave_pyramid.hpp"

namespace lfr::recog {

[[nodiscard]] glm::vec3 mean_rgb(const PyramidLevel& level) noexcept;

}  // namespace lfr::recog
