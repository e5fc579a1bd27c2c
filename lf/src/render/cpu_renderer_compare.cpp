#include "lfr/lf/render/cpu_renderer.hpp"

namespace lfr::lf {

expected<void, Error> CpuRenderer::render_and_compare(const Intrinsics& k,
                                                      std::span<const Pose> poses, RenderMode mode,
                                                      const ObservedImage& observed,
                                                      const ViewBuffers& scratch,
                                                      std::span<Dissimilarity> out) const noexcept {
  if (out.size() != poses.size()) {
    return unexpected(Error::invalid_argument);
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (auto ok = render(k, poses[i], mode, scratch); !ok) {
      return ok;
    }
    auto d = compare_view(k, scratch, observed);
    if (!d) {
      return unexpected(d.error());
    }
    out[i] = *d;
  }
  return {};
}

}  // namespace lfr::lf
