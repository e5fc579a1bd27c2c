#include "lfr/recog/onboard/onboard_config.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include "toml_section.hpp"

namespace lfr::recog {
namespace {

using detail::Section;

constexpr std::size_t kMaxConfigBytes = std::size_t{1} << 20;

std::string resolved(std::string_view base_dir, const std::string& path) {
  if (path.empty() || path.front() == '/' || base_dir.empty()) {
    return path;
  }
  std::string out(base_dir);
  if (out.back() != '/') {
    out += '/';
  }
  return out + path;
}

void read_objects(Section& s, OnboardConfig& c) {
  s.require("database");
  s.require("light_fields");
  s.text("database", c.database);
  s.array("light_fields", 64, "non-empty strings", [&](const toml::node& e) {
    const auto v = e.value_exact<std::string>();
    if (v && !v->empty()) {
      c.light_fields.push_back(*v);
    }
    return v && !v->empty();
  });
  s.boolean("in_blocks", c.in_blocks);
  s.finish();
}

}  // namespace

namespace detail {

expected<std::string, std::string> read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return unexpected(path + ": cannot be read");
  }
  std::string text(kMaxConfigBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigBytes) {
    return unexpected(path + ": larger than 1 MiB, not one of lfr's TOML files");
  }
  return text;
}

expected<toml::table, std::string> parse_toml(std::string_view text, std::string_view source) {
  // ASCII only: toml++ 3.3.0 (Debian 12's) reaches __builtin_unreachable() on some non-ASCII
  // code points it asks "whitespace?" of (U+FEFB, found by the fuzz target), which is
  // undefined behaviour on untrusted input; a vehicle's configuration needs none.
  std::size_t line = 1;
  for (const char ch : text) {
    line += ch == '\n' ? 1 : 0;
    if (static_cast<unsigned char>(ch) >= 0x80) {
      return unexpected(std::string(source) + ":" + std::to_string(line) +
                        ": a byte outside ASCII (lfr reads ASCII TOML only)");
    }
  }
  toml::parse_result parsed = toml::parse(text, source);
  if (!parsed) {
    std::ostringstream s;
    s << source << ":" << parsed.error().source().begin.line << ": ";
    // The parser quotes what it saw, control characters and all: one line, escaped.
    for (const char ch : parsed.error().description()) {
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
        s << "\\x"
          << "0123456789abcdef"[(ch >> 4) & 0xf] << "0123456789abcdef"[ch & 0xf];
      } else {
        s << ch;
      }
    }
    return unexpected(s.str());
  }
  return std::move(parsed).table();
}

void read_camera(Section& s, lf::Intrinsics& k) {
  for (const std::string_view key : {"width", "height", "fx", "fy", "cx", "cy"}) {
    s.require(key);
  }
  s.integer("width", 16, 8192, k.width);
  s.integer("height", 16, 8192, k.height);
  s.number("fx", 1.0, 1e6, k.fx);
  s.number("fy", 1.0, 1e6, k.fy);
  s.number("cx", -1e5, 1e5, k.cx);
  s.number("cy", -1e5, 1e5, k.cy);
  s.finish();
}

void read_pipeline(Section& s, PipelineConfig& p) {
  s.number("frame_rate_hz", 0.1, 1000.0, p.frame_rate_hz);
  s.millis("latency_budget_ms", 0.0, 60000.0, p.latency_budget);
  s.millis("margin_ms", 0.0, 1000.0, p.margin);
  s.millis("work_budget_ms", 0.0, 60000.0, p.work_budget);
  s.integer("workers", 1, kMaxPipelineWorkers, p.workers);
  s.integer("queue", 1, kMaxPipelineQueue, p.queue);
  s.integer("reduced_iterations", 1, 1000, p.reduced_iterations);
  s.boolean("adapt", p.adapt);
  s.array("cpus", kMaxPipelineWorkers, "CPU numbers 0..1023", [&](const toml::node& e) {
    const auto v = e.value_exact<std::int64_t>();
    if (v && *v >= 0 && *v < 1024) {
      p.cpus[p.cpu_count++] = static_cast<int>(*v);
    }
    return v && *v >= 0 && *v < 1024;
  });
  constexpr std::array<SchedPolicy, 3> policies{SchedPolicy::normal, SchedPolicy::fifo,
                                                SchedPolicy::round_robin};
  std::size_t policy = 0;
  s.choice("policy", {"normal", "fifo", "round_robin"}, policy);
  p.policy = policies[policy];
  s.integer("priority", 0, 99, p.priority);
  s.boolean("lock_memory", p.lock_memory);
  Section b = s.sub("budgets");
  b.millis("front_ms", 0.0, 60000.0, p.budgets.front);
  b.millis("match_ms", 0.0, 60000.0, p.budgets.match);
  b.millis("refine_ms", 0.0, 60000.0, p.budgets.refine);
  b.millis("reduced_refine_ms", 0.0, 60000.0, p.budgets.reduced_refine);
  b.finish();
  s.finish();
}

void read_recogniser(Section& s, RecogniserConfig& r) {
  s.integer("candidates", 1, kMaxRecogniserCandidates, r.candidates);
  s.number("prestage_gate", 0.0, 1.0, r.prestage_gate);
  s.integer("views_per_class", 1, 64, r.views_per_class);
  s.integer("rolls", 1, 72, r.rolls);
  s.integer("sift_size", 0, 1024, r.sift_size);
  s.integer("keypoints", 1, 4096, r.keypoints);
  std::size_t level = 0;
  s.array("levels", kMaxRecogniserLevels, "comparison sizes 8..512", [&](const toml::node& e) {
    const auto v = e.value_exact<std::int64_t>();
    const bool good = v && *v >= 8 && *v <= 512;
    if (good) {
      r.levels[level++] = static_cast<std::uint32_t>(*v);
    }
    return good;
  });
  if (level > 0) {
    std::fill(r.levels.begin() + static_cast<std::ptrdiff_t>(level), r.levels.end(), 0u);
  }
  s.integer("refine_iterations", 1, 1000, r.refine_iterations);
  s.integer("starts", 1, 8, r.starts);
  s.integer("start_iterations", 1, 1000, r.start_iterations);
  s.integer("align_iterations", 0, 200, r.align_iterations);
  s.boolean("flip_twins", r.flip_twins);
  s.named("render_mode", r.render_mode);
  s.finish();
}

}  // namespace detail

expected<OnboardConfig, std::string> parse_onboard_config(std::string_view text,
                                                          std::string_view source,
                                                          std::string_view base_dir) {
  auto parsed = detail::parse_toml(text, source);
  if (!parsed) {
    return unexpected(parsed.error());
  }
  OnboardConfig c;
  std::string error;
  Section root(&*parsed, "", source, error);
  root.require("objects");
  root.require("camera");
  Section objects = root.sub("objects");
  read_objects(objects, c);
  Section camera = root.sub("camera");
  detail::read_camera(camera, c.camera);
  Section pipeline = root.sub("pipeline");
  detail::read_pipeline(pipeline, c.pipeline);
  Section recogniser = root.sub("recogniser");
  detail::read_recogniser(recogniser, c.recogniser);
  root.finish();
  if (!error.empty()) {
    return unexpected(error);
  }
  c.pipeline.max_width = c.camera.width;
  c.pipeline.max_height = c.camera.height;
  c.recogniser.max_width = c.camera.width;
  c.recogniser.max_height = c.camera.height;
  c.database = resolved(base_dir, c.database);
  for (std::string& lf : c.light_fields) {
    lf = resolved(base_dir, lf);
  }
  return c;
}

expected<OnboardConfig, std::string> load_onboard_config(const std::string& path) {
  auto text = detail::read_text(path);
  if (!text) {
    return unexpected(text.error());
  }
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash);
  return parse_onboard_config(*text, path, dir);
}

}  // namespace lfr::recog
