#pragma once
// The process's resident memory, for the commands that report what loading costs.

namespace lfr::tools {

// Megabytes resident now (Linux: /proc/self/statm); 0 where it cannot be read.
[[nodiscard]] double resident_mb();

}  // namespace lfr::tools
