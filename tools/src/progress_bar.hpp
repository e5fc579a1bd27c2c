#pragma once
// A progress bar on stderr for long offline jobs: redrawn in place on a terminal, a line
// every 10 % otherwise (logs, CI).

#include <chrono>
#include <cstdint>
#include <string>

namespace lfr::tools {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::string unit);
  void update(std::uint64_t done, std::uint64_t total);
  void finish();

 private:
  std::string label_;
  std::string unit_;
  bool tty_;
  int last_decile_ = -1;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace lfr::tools
