#pragma once
// Reading lfr's TOML files (the onboard configuration, the HIL runner's scenarios): one table
// at a time, every key type- and range-checked, errors as one line naming the file, the line
// and the key. Private to lfr (it includes toml++, which the installed headers do not need):
// recog's sources and the lfr program include it from recog/src.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>

// toml++ header-only, without exceptions: a parse error is a value.
#define TOML_EXCEPTIONS 0
#define TOML_HEADER_ONLY 1
#include <toml++/toml.h>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/named_enum.hpp"
#include "lfr/recog/pipeline/pipeline.hpp"
#include "lfr/recog/pose/recogniser.hpp"

namespace lfr::recog::detail {

// One table of the file: reads its keys into a configuration, type- and range-checked, and
// remembers which it read so that finish() can name one it does not know (a typo would
// otherwise be a silently ignored setting). The first error wins and stops the rest.
class Section {
 public:
  Section(const toml::table* table, std::string path, std::string_view source, std::string& error)
      : table_(table), path_(std::move(path)), source_(source), error_(&error) {}

  [[nodiscard]] bool present() const noexcept { return table_ != nullptr; }

  template <typename T>
  void integer(std::string_view key, std::int64_t lo, std::int64_t hi, T& out) {
    const toml::node* n = find(key);
    if (n == nullptr) {
      return;
    }
    const auto v = n->value_exact<std::int64_t>();
    if (!v || *v < lo || *v > hi) {
      fail(*n, key, "an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
      return;
    }
    out = static_cast<T>(*v);
  }
  void number(std::string_view key, double lo, double hi, double& out) {
    const toml::node* n = find(key);
    if (n == nullptr) {
      return;
    }
    const auto v = n->value<double>();  // integers too
    if (!v || !std::isfinite(*v) || *v < lo || *v > hi) {
      std::ostringstream range;
      range << "a number in " << lo << ".." << hi;
      fail(*n, key, range.str());
      return;
    }
    out = *v;
  }
  void number(std::string_view key, double lo, double hi, float& out) {
    double d = out;
    number(key, lo, hi, d);
    out = static_cast<float>(d);
  }
  void millis(std::string_view key, double lo, double hi, Duration& out) {
    double ms = std::chrono::duration<double, std::milli>(out).count();
    number(key, lo, hi, ms);
    out = std::chrono::duration_cast<Duration>(std::chrono::duration<double, std::milli>(ms));
  }
  void boolean(std::string_view key, bool& out) {
    const toml::node* n = find(key);
    if (n == nullptr) {
      return;
    }
    const auto v = n->value_exact<bool>();
    if (!v) {
      fail(*n, key, "true or false");
      return;
    }
    out = *v;
  }
  void text(std::string_view key, std::string& out) {
    const toml::node* n = find(key);
    if (n == nullptr) {
      return;
    }
    const auto v = n->value_exact<std::string>();
    if (!v || v->empty()) {
      fail(*n, key, "a non-empty string");
      return;
    }
    out = *v;
  }
  // An array of 1..max_count elements, each read by `each(node) -> bool` (false: wrong).
  template <typename Each>
  void array(std::string_view key, std::size_t max_count, std::string_view what, Each each) {
    const toml::node* n = find(key);
    if (n == nullptr) {
      return;
    }
    const toml::array* a = n->as_array();
    const std::string expected =
        "an array of 1.." + std::to_string(max_count) + " " + std::string(what);
    if (a == nullptr || a->empty() || a->size() > max_count) {
      fail(*n, key, expected);
      return;
    }
    for (const toml::node& e : *a) {
      if (!each(e)) {
        fail(e, key, expected);
        return;
      }
    }
  }
  // A string out of `names`; `index` is its place.
  void choice(std::string_view key, std::initializer_list<std::string_view> names,
              std::size_t& index) {
    const toml::node* n = find(key);
    if (n == nullptr) {
      return;
    }
    const auto v = n->value_exact<std::string>();
    std::string expected = "one of";
    std::size_t i = 0;
    for (const std::string_view name : names) {
      if (v && *v == name) {
        index = i;
        return;
      }
      expected += (i++ == 0 ? " " : ", ") + std::string(name);
    }
    fail(*n, key, expected);
  }
  // A named enum's value (lfr/platform/named_enum.hpp), by its name.
  template <NamedEnum E>
  void named(std::string_view key, E& value) {
    const toml::node* n = find(key);
    if (n == nullptr) {
      return;
    }
    const auto v = n->value_exact<std::string>();
    if (const std::optional<E> e = v ? from_name<E>(*v) : std::nullopt) {
      value = *e;
      return;
    }
    fail(*n, key, "one of " + joined_names<E>());
  }
  void require(std::string_view key) {
    if (ok() && (table_ == nullptr || !table_->contains(key))) {
      *error_ = std::string(source_) + ": " + name(key) + ": missing";
    }
  }
  [[nodiscard]] Section sub(std::string_view key) {
    const toml::node* n = find(key);
    const toml::table* t = n != nullptr ? n->as_table() : nullptr;
    if (n != nullptr && t == nullptr) {
      fail(*n, key, "a table");
    }
    return {t, name(key), source_, *error_};
  }
  void finish() {
    if (table_ == nullptr) {
      return;
    }
    for (const auto& [k, node] : *table_) {
      if (ok() && read_.count(std::string(k.str())) == 0) {
        fail(node, k.str(), "not a key lfr knows here");
      }
    }
  }
  [[nodiscard]] bool ok() const noexcept { return error_->empty(); }

 private:
  const toml::node* find(std::string_view key) {
    read_.insert(std::string(key));
    return ok() && table_ != nullptr ? table_->get(key) : nullptr;
  }
  [[nodiscard]] std::string name(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  void fail(const toml::node& n, std::string_view key, const std::string& expected) {
    if (!ok()) {
      return;
    }
    std::ostringstream s;
    s << source_ << ":" << n.source().begin.line << ": " << name(key) << ": " << expected;
    *error_ = s.str();
  }

  const toml::table* table_;
  std::string path_;
  std::string_view source_;
  std::string* error_;
  std::set<std::string> read_;
};

// A TOML file's text (at most 1 MiB), or "<path>: cannot be read".
expected<std::string, std::string> read_text(const std::string& path);
// The parsed document of `text`, or the error as one line: "<source>:<line>: <what>". ASCII
// only (see the definition).
expected<toml::table, std::string> parse_toml(std::string_view text, std::string_view source);

// The sections the onboard configuration and the scenarios share; each ends with finish().
void read_camera(Section& s, lf::Intrinsics& k);
void read_pipeline(Section& s, PipelineConfig& p);
void read_recogniser(Section& s, RecogniserConfig& r);

}  // namespace lfr::recog::detail
