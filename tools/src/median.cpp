#include "median.hpp"

#include <algorithm>
#include <cstddef>

namespace lfr::tools {

double median(std::vector<double> values) {
  if (values.empty()) {
    return 0.0;
  }
  const auto mid = static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[values.size() / 2];
}

}  // namespace lfr::tools
