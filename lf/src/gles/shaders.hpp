#pragma once
// The GLES renderer's shader sources (lf/src/gles/shaders/), embedded at build time by
// cmake/LfrEmbedText.cmake. Internal.

namespace lfr::lf::shaders {

extern const char kProxyVert[];
extern const char kFullscreenVert[];
extern const char kLightFieldFrag[];
extern const char kWarpVert[];
extern const char kWarpFrag[];
extern const char kCompareRowsFrag[];
extern const char kCompareSumFrag[];
extern const char kDepthCodeGlsl[];

}  // namespace lfr::lf::shaders
