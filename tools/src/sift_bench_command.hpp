#pragma once
// lfr bench sift, a child of lfr bench.

#include "subcommand.hpp"

namespace lfr::tools {

Subcommand add_bench_sift_command(CLI::App& bench);

}  // namespace lfr::tools
