#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace lfr::tools {

ProgressBar::ProgressBar(std::string label, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(std::uint64_t done, std::uint64_t total) {
  if (total == 0) {
    return;
  }
  const double fraction = static_cast<double>(done) / static_cast<double>(total);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::fprintf(stderr, "\r%s [%.*s%*s] %llu/%llu %s  %.1f s", label_.c_str(), filled,
                 "##############################", kWidth - filled, "",
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                 unit_.c_str(), seconds);
    drawn_ = true;
  } else {
    const int decile = static_cast<int>(fraction * 10.0);
    if (decile != last_decile_) {
      last_decile_ = decile;
      std::fprintf(stderr, "%s: %llu/%llu %s (%d %%), %.1f s\n", label_.c_str(),
                   static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                   unit_.c_str(), decile * 10, seconds);
    }
  }
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (tty_ && drawn_) {
    std::fputc('\n', stderr);
  }
}

}  // namespace lfr::tools
