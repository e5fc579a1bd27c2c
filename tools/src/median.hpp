#pragma once
// The median the measuring commands report (the upper one of an even count; 0 for none).

#include <vector>

namespace lfr::tools {

[[nodiscard]] double median(std::vector<double> values);

}  // namespace lfr::tools
