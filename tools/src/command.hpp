#pragma once
// A command of the lfr program: its CLI11 parser and what it does once parsed. Commands
// nested under a group (`lfr bench render`, `lfr eval coil`) are commands like the others,
// so one dispatcher runs whichever was parsed and no command picks its children by hand.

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
  std::function<int()> run;  // the process exit status
};

using AddCommand = Command (*)(CLI::App& parent);

// A group of commands under `parent` (`lfr bench`), which parsing requires one of; its
// commands are appended to `out`.
void add_command_group(CLI::App& parent, const std::string& name, const std::string& description,
                       std::initializer_list<AddCommand> commands, std::vector<Command>& out);

// The exit status of the command that was parsed, or nullopt when none was.
[[nodiscard]] std::optional<int> run_parsed(std::span<const Command> commands);

Command add_acquire_command(CLI::App& lfr);
Command add_inspect_command(CLI::App& lfr);
Command add_render_command(CLI::App& lfr);
Command add_lf_quality_command(CLI::App& lfr);
Command add_train_command(CLI::App& lfr);
Command add_pose_command(CLI::App& lfr);
void add_bench_commands(CLI::App& lfr, std::vector<Command>& out);  // lfr bench ...
Command add_bench_render_command(CLI::App& bench);
Command add_bench_sift_command(CLI::App& bench);
void add_eval_commands(CLI::App& lfr, std::vector<Command>& out);  // lfr eval ...
Command add_eval_coil_command(CLI::App& eval);
Command add_eval_sift_command(CLI::App& eval);
Command add_eval_pose_command(CLI::App& eval);
Command add_camera_command(CLI::App& lfr);
Command add_hil_command(CLI::App& lfr);

}  // namespace lfr::tools
