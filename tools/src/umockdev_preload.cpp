#include "umockdev_preload.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

namespace lfr::tools {

namespace {

constexpr const char* kLibrary = "libumockdev-preload.so.0";
constexpr const char* kRerun = "LFR_UMOCKDEV_RERUN";  // set in the re-run: never loop

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::string(v) : std::string();
}

}  // namespace

bool umockdev_preloaded() {
  // The library's own marker is its presence in the maps; LD_PRELOAD names what was asked.
  std::ifstream maps("/proc/self/maps");
  const std::string text((std::istreambuf_iterator<char>(maps)), std::istreambuf_iterator<char>());
  return text.find("libumockdev-preload") != std::string::npos;
}

expected<void, std::string> rerun_with_umockdev_preload() {
  if (!env(kRerun).empty()) {
    return {};
  }
  // The arguments as this process got them, NUL-separated.
  std::ifstream cmdline("/proc/self/cmdline", std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(cmdline)),
                        std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  for (std::size_t at = 0; at < raw.size();) {
    const std::size_t end = raw.find('\0', at);
    args.push_back(raw.substr(at, end == std::string::npos ? std::string::npos : end - at));
    at = end == std::string::npos ? raw.size() : end + 1;
  }
  if (args.empty()) {
    return unexpected(std::string("cannot read this process's arguments (/proc/self/cmdline)"));
  }
  const std::string preload = env("LD_PRELOAD");
  const std::string library = preload.empty() ? kLibrary : std::string(kLibrary) + ":" + preload;
  // A sanitizer build checks that its runtime comes first among the loaded libraries; the
  // preloaded one now does, which the runtime handles (as the test programs tell it).
  const std::string asan = env("ASAN_OPTIONS");
  const std::string asan_options =
      asan.empty() ? "verify_asan_link_order=0" : asan + ":verify_asan_link_order=0";
  if (setenv("LD_PRELOAD", library.c_str(), 1) != 0 || setenv(kRerun, "1", 1) != 0 ||
      setenv("ASAN_OPTIONS", asan_options.c_str(), 1) != 0) {
    return unexpected(std::string("cannot set the re-run's environment"));
  }
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  ::execv("/proc/self/exe", argv.data());
  return unexpected("cannot run again under umockdev's preload library: " +
                    std::string(std::strerror(errno)));
}

}  // namespace lfr::tools
