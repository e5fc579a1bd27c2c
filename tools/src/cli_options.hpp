#pragma once
// Options whose values are checked where they are parsed: a wrong value is a usage error
// from the parser ("--mode: must be one of naive, paper, fast"), so a command's code only
// ever sees valid values. Named enums (platform/named_enum.hpp) give their choices by name.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cli_values.hpp"
#include "lfr/platform/named_enum.hpp"

namespace lfr::tools {

struct ImageSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

// --size WIDTHxHEIGHT, each within [min_side, max_side].
CLI::Option* add_size_option(CLI::App& app, const std::string& flag, ImageSize& size,
                             const std::string& description, std::uint32_t min_side = 1,
                             std::uint32_t max_side = 16384);

// N comma-separated finite numbers ("rx,ry,rz,tx,ty,tz") that `valid` accepts; `rule` says
// what they must be when a value is refused. Unset (nullopt) unless given.
template <std::size_t N>
CLI::Option* add_numbers_option(CLI::App& app, const std::string& flag,
                                std::optional<std::array<float, N>>& value,
                                const std::string& description, const std::string& rule,
                                bool (*valid)(const std::array<float, N>&) = nullptr) {
  return app.add_option_function<std::string>(
      flag,
      [&value, flag, rule, valid](const std::string& text) {
        value = parse_numbers<N>(text);
        if (!value || (valid != nullptr && !valid(*value))) {
          throw CLI::ValidationError(flag, "must be " + rule + ", not '" + text + "'");
        }
      },
      description);
}

// A named enum's value by its name, one of `allowed` (default: every value).
template <NamedEnum E>
CLI::Option* add_enum_option(CLI::App& app, const std::string& flag, E& value,
                             const std::string& description,
                             std::span<const E> allowed = all_values<E>()) {
  std::string choices;
  for (const E e : allowed) {
    choices += (choices.empty() ? "" : ", ") + std::string(name(e));
  }
  const std::vector<E> permitted(allowed.begin(), allowed.end());
  auto* option = app.add_option_function<std::string>(
      flag,
      [&value, permitted, choices, flag](const std::string& text) {
        // object-mean as well as object_mean: hyphens are how command lines spell it.
        std::string spelled = text;
        std::replace(spelled.begin(), spelled.end(), '-', '_');
        const auto parsed = from_name<E>(spelled);
        if (!parsed || std::find(permitted.begin(), permitted.end(), *parsed) == permitted.end()) {
          throw CLI::ValidationError(flag, "must be one of " + choices + " (not '" + text + "')");
        }
        value = *parsed;
      },
      description + ": " + choices);
  option->default_str(std::string(name(value)));
  return option;
}

}  // namespace lfr::tools
