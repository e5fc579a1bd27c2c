#pragma once
// A subcommand of the lfr program: its CLI11 parser and what it does once parsed.

#include <CLI/CLI.hpp>
#include <functional>

namespace lfr::tools {

struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;  // the process exit status
};

Subcommand add_acquire_command(CLI::App& lfr);
Subcommand add_inspect_command(CLI::App& lfr);
Subcommand add_render_command(CLI::App& lfr);
Subcommand add_quality_command(CLI::App& lfr);
Subcommand add_bench_command(CLI::App& lfr);
Subcommand add_eval_command(CLI::App& lfr);
Subcommand add_camera_command(CLI::App& lfr);

}  // namespace lfr::tools
