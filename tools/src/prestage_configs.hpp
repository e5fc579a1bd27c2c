#pragma once
// The training-angle configurations of the pre-stage evaluation: the 12 rows of the paper's
// Table 1 and the sparse every-35 / every-90 sets. Each forest is a list of trees, each tree
// a set of COIL yaw angles (degrees) whose images train it.

#include <cstdint>
#include <string>
#include <vector>

namespace lfr::tools {

struct ForestConfig {
  std::string label;                              // as printed in Table 1
  std::vector<std::vector<std::uint16_t>> trees;  // angle sets
  double paper_accuracy = -1.0;                   // Table 1's figure (0..1), -1: none
  std::string reading;                            // how "..." or an odd value was read
};

// Rows 1-6 are single trees, rows 7-12 forests, in the table's order.
std::vector<ForestConfig> table1_configs();
// One tree on the views 0, step, 2 step, ... below 360.
ForestConfig every_config(std::uint16_t step);

// "0,35,70" style, for output.
std::string angles_text(const std::vector<std::vector<std::uint16_t>>& trees);

}  // namespace lfr::tools
