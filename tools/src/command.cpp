#include "command.hpp"

namespace lfr::tools {

Command add_command_group(CLI::App& parent, const std::string& name, const std::string& description,
                          std::initializer_list<AddCommand> children) {
  Command group{parent.add_subcommand(name, description), {}, {}};
  group.app->require_subcommand(1);
  for (const AddCommand add : children) {
    group.children.push_back(add(*group.app));
  }
  return group;
}

std::optional<int> run_parsed(std::span<const Command> commands) {
  for (const Command& c : commands) {
    if (!c.app->parsed()) {
      continue;
    }
    if (auto child = run_parsed(c.children)) {
      return child;
    }
    if (c.run) {
      return c.run();
    }
  }
  return std::nullopt;
}

}  // namespace lfr::tools
