#include "cli_options.hpp"

#include "cli_values.hpp"

namespace lfr::tools {

CLI::Option* add_size_option(CLI::App& app, const std::string& flag, ImageSize& size,
                             const std::string& description, std::uint32_t min_side,
                             std::uint32_t max_side) {
  const std::string rule = "must be WIDTHxHEIGHT, each " + std::to_string(min_side) + " to " +
                           std::to_string(max_side) + " (e.g. 128x96)";
  auto* option = app.add_option_function<std::string>(
      flag,
      [&size, rule, flag, min_side, max_side](const std::string& text) {
        const auto parsed = parse_size(text);
        if (!parsed || (*parsed)[0] < min_side || (*parsed)[1] < min_side ||
            (*parsed)[0] > max_side || (*parsed)[1] > max_side) {
          throw CLI::ValidationError(flag, rule + ", not '" + text + "'");
        }
        size = {(*parsed)[0], (*parsed)[1]};
      },
      description + " (WIDTHxHEIGHT)");
  if (size.width > 0) {
    option->default_str(std::to_string(size.width) + "x" + std::to_string(size.height));
  }
  return option;
}

}  // namespace lfr::tools
