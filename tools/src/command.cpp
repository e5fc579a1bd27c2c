#include "command.hpp"

#include <algorithm>

namespace lfr::tools {

void add_command_group(CLI::App& parent, const std::string& name, const std::string& description,
                       std::initializer_list<AddCommand> commands, std::vector<Command>& out) {
  CLI::App* group = parent.add_subcommand(name, description);
  group->require_subcommand(1);
  for (const AddCommand add : commands) {
    out.push_back(add(*group));
  }
}

std::optional<int> run_parsed(std::span<const Command> commands) {
  // A nested command counts as parsed only when its group was: at most one is.
  const auto parsed = std::find_if(commands.begin(), commands.end(),
                                   [](const Command& c) { return c.app->parsed(); });
  if (parsed == commands.end()) {
    return std::nullopt;
  }
  return parsed->run();
}

void add_bench_commands(CLI::App& lfr, std::vector<Command>& out) {
  add_command_group(lfr, "bench", "Measure the real-time parts",
                    {add_bench_render_command, add_bench_sift_command}, out);
}

void add_eval_commands(CLI::App& lfr, std::vector<Command>& out) {
  add_command_group(lfr, "eval", "Evaluate recognition stages on image sets",
                    {add_eval_coil_command, add_eval_sift_command, add_eval_pose_command}, out);
}

}  // namespace lfr::tools
