#pragma once
// A subcommand of the lfr program: its CLI11 parser and what it does once parsed.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace lfr::tools {

struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;  // the process exit status
};

// --backend cpu|gles, for the commands that render light fields (see render_backend.hpp).
inline CLI::Option* add_backend_option(CLI::App& app, std::string& backend) {
  return app
      .add_option("--backend", backend,
                  "Light-field renderer: cpu, or gles (headless OpenGL ES; falls back to the "
                  "CPU, saying why, where there is none)")
      ->check(CLI::IsMember({"cpu", "gles"}))
      ->capture_default_str();
}

Subcommand add_acquire_command(CLI::App& lfr);
Subcommand add_inspect_command(CLI::App& lfr);
Subcommand add_render_command(CLI::App& lfr);
Subcommand add_lf_quality_command(CLI::App& lfr);
Subcommand add_bench_command(CLI::App& lfr);
Subcommand add_eval_command(CLI::App& lfr);
Subcommand add_camera_command(CLI::App& lfr);

}  // namespace lfr::tools
