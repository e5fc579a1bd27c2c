#include "version.hpp"

#include "lfr/platform/build_config.hpp"

namespace lfr::tools {

extern const char* const kGitRevision;  // generated at build time

namespace {

std::string compiler() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "gcc " __VERSION__;
#else
  return "unknown";
#endif
}

}  // namespace

nlohmann::ordered_json version_info() {
  return {
      {"version", LFR_VERSION_STRING},
      {"git_revision", kGitRevision},
      {"build_type", LFR_BUILD_TYPE},
      {"target", LFR_TARGET_PROCESSOR},
      {"compiler", compiler()},
      {"sanitizers", LFR_SANITIZERS},
      {"parts",
       {{"gles", LFR_WITH_GLES == 1},
        {"aravis", LFR_WITH_ARAVIS == 1},
        {"libusb", LFR_WITH_LIBUSB == 1},
        {"gpiod", LFR_WITH_GPIOD == 1},
        {"tools", LFR_WITH_TOOLS == 1}}},
  };
}

std::string version_text() {
  const nlohmann::ordered_json info = version_info();
  std::string text = "lfr " + info["version"].get<std::string>() + "\n";
  text += "git revision: " + info["git_revision"].get<std::string>() + "\n";
  text += "build type:   " + info["build_type"].get<std::string>() + "\n";
  text += "target:       " + info["target"].get<std::string>() + "\n";
  text += "compiler:     " + info["compiler"].get<std::string>() + "\n";
  if (!info["sanitizers"].get<std::string>().empty()) {
    text += "sanitizers:   " + info["sanitizers"].get<std::string>() + "\n";
  }
  text += "parts:       ";
  for (const auto& [part, on] : info["parts"].items()) {
    text += " " + part + (on.get<bool>() ? "=on" : "=off");
  }
  text += "\n";
  return text;
}

}  // namespace lfr::tools
