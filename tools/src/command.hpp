#pragma once
// A command of the lfr program: its CLI11 parser, what it does once parsed, and the commands
// nested under it (`lfr bench render`, `lfr eval coil`). One dispatcher runs whichever was
// parsed, so no command picks its children by hand.

#include <CLI/CLI.hpp>
#include <functional>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace lfr::tools {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // the process exit status; empty for a group
  std::vector<Command> children;
};

using AddCommand = Command (*)(CLI::App& parent);

// A group of commands under `parent` (`lfr bench`): parsing requires one of its children.
Command add_command_group(CLI::App& parent, const std::string& name, const std::string& description,
                          std::initializer_list<AddCommand> children);

// The exit status of the parsed command deepest in the tree, or nullopt when none was parsed.
[[nodiscard]] std::optional<int> run_parsed(std::span<const Command> commands);

Command add_acquire_command(CLI::App& lfr);
Command add_inspect_command(CLI::App& lfr);
Command add_render_command(CLI::App& lfr);
Command add_lf_quality_command(CLI::App& lfr);
Command add_bench_command(CLI::App& lfr);
Command add_bench_render_command(CLI::App& bench);
Command add_bench_sift_command(CLI::App& bench);
Command add_eval_command(CLI::App& lfr);
Command add_eval_coil_command(CLI::App& eval);
Command add_eval_sift_command(CLI::App& eval);
Command add_camera_command(CLI::App& lfr);

}  // namespace lfr::tools
