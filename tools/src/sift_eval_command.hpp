#pragma once
// lfr eval sift, a child of lfr eval.

#include "subcommand.hpp"

namespace lfr::tools {

Subcommand add_eval_sift_command(CLI::App& eval);

}  // namespace lfr::tools
