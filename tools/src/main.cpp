// lfr: the command-line program. Subcommands arrive with the features they drive; each one
// that exists does real work.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <vector>

#include "command.hpp"
#include "version.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{
      "lfr: object classification and 6-DoF pose estimation from spherical RGBz light fields.\n"
      "Real-time library, offline tools and hardware-in-the-loop runner for vehicle boards."};
  app.name("lfr");
  bool show_version = false;
  bool json = false;
  app.add_flag("-V,--version", show_version,
               "Print version, git revision, build type and the optional parts compiled in");
  app.add_flag("--json", json, "With --version: print one JSON object instead of text");
  // In the order `lfr --help` lists them.
  std::vector<lfr::tools::Command> commands = {
      lfr::tools::add_acquire_command(app), lfr::tools::add_inspect_command(app),
      lfr::tools::add_render_command(app),  lfr::tools::add_lf_quality_command(app),
      lfr::tools::add_train_command(app),   lfr::tools::add_pose_command(app)};
  lfr::tools::add_bench_commands(app, commands);
  lfr::tools::add_eval_commands(app, commands);
  commands.push_back(lfr::tools::add_camera_command(app));
  commands.push_back(lfr::tools::add_hil_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and the like exit 0; every usage error (CLI11 has one code for each kind)
    // exits 2, as the commands' own usage errors do.
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (const auto status = lfr::tools::run_parsed(commands)) {
    return *status;
  }
  if (show_version) {
    if (json) {
      std::cout << lfr::tools::version_info().dump() << '\n';
    } else {
      std::cout << lfr::tools::version_text();
    }
    return 0;
  }
  if (json) {
    std::cerr << "lfr: --json needs something to report (e.g. --version)\n";
    return 2;
  }
  std::cout << app.help();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Subcommands report their errors as values; anything thrown this far is a bug or an
  // exhausted system, and gets a message and a failure status rather than std::terminate.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "lfr: internal error: " << e.what() << '\n';
  } catch (...) {
    std::cerr << "lfr: internal error\n";
  }
  return 70;  // EX_SOFTWARE
}
