#pragma once
// One mechanism for every small closed enum (errors, states, modes, codecs, formats, drop
// reasons): the values and their descriptions are written once, side by side, in an X-macro
// list, so no value can lack a name or a description, and nothing maps them by hand.
//
//   // <room>/include/lfr/<room>/<concern>/thing.hpp
//   #define LFR_LF_CODECS(X) X(raw, "uncompressed") X(dxt3, "...") ...
//   LFR_DECLARE_NAMED_ENUM(Codec, std::uint32_t, LFR_LF_CODECS);
//   // <room>/src/<concern>/thing.cpp
//   LFR_DEFINE_NAMED_ENUM(Codec, LFR_LF_CODECS)
//
// gives, in the enclosing namespace, `enum class Codec : std::uint32_t` numbered in list
// order from 0 (so where the numbers are stored in files or sent on wires, values are only
// ever appended), `name(Codec)` (the identifier, for logs, JSON and command lines),
// `message(Codec)` (the description, for people) and `kAllCodecs` (every value, in order).
// Generic over any such enum, in namespace lfr: `all_values<E>()`, `from_name<E>(text)`,
// `from_value<E>(number)` (for values read from untrusted bytes) and `joined_names<E>()`.
// Error enums are the same thing with std::uint8_t (LFR_DECLARE_ERROR_ENUM).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#define LFR_DETAIL_ENUM_VALUE(value, text) value,
#define LFR_DETAIL_ENUM_CASE_MESSAGE(value, text) \
  case EnumType::value:                           \
    return text;
#define LFR_DETAIL_ENUM_CASE_NAME(value, text) \
  case EnumType::value:                        \
    return #value;
#define LFR_DETAIL_ENUM_LIST_ENTRY(value, text) EnumType::value,

#define LFR_DECLARE_NAMED_ENUM(Enum, Underlying, LIST)           \
  enum class Enum : Underlying { LIST(LFR_DETAIL_ENUM_VALUE) };  \
  [[nodiscard]] std::string_view message(Enum e) noexcept;       \
  [[nodiscard]] std::string_view name(Enum e) noexcept;          \
  inline constexpr auto kAll##Enum##s = [] {                     \
    using EnumType = Enum;                                       \
    return std::array{LIST(LFR_DETAIL_ENUM_LIST_ENTRY)};         \
  }();                                                           \
  [[nodiscard]] constexpr std::span<const Enum> lfr_enum_values( \
      std::type_identity<Enum>) noexcept {                       \
    return kAll##Enum##s;                                        \
  }

#define LFR_DEFINE_NAMED_ENUM(Enum, LIST)             \
  std::string_view message(Enum e) noexcept {         \
    using EnumType = Enum;                            \
    switch (e) { LIST(LFR_DETAIL_ENUM_CASE_MESSAGE) } \
    return "(a value outside the list)";              \
  }                                                   \
  std::string_view name(Enum e) noexcept {            \
    using EnumType = Enum;                            \
    switch (e) { LIST(LFR_DETAIL_ENUM_CASE_NAME) }    \
    return "unknown";                                 \
  }

#define LFR_DECLARE_ERROR_ENUM(Enum, LIST) LFR_DECLARE_NAMED_ENUM(Enum, std::uint8_t, LIST)
#define LFR_DEFINE_ERROR_ENUM(Enum, LIST) LFR_DEFINE_NAMED_ENUM(Enum, LIST)

namespace lfr {

// Enums declared with LFR_DECLARE_NAMED_ENUM (found through the hook the macro declares).
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  { lfr_enum_values(std::type_identity<E>{}) } -> std::same_as<std::span<const E>>;
  { name(e) } -> std::same_as<std::string_view>;
};

template <NamedEnum E>
[[nodiscard]] constexpr std::span<const E> all_values() noexcept {
  return lfr_enum_values(std::type_identity<E>{});
}

template <NamedEnum E>
[[nodiscard]] std::optional<E> from_name(std::string_view text) noexcept {
  for (const E e : all_values<E>()) {
    if (name(e) == text) {
      return e;
    }
  }
  return std::nullopt;
}

// A number read from a file or a packet, if it is one of E's values.
template <NamedEnum E>
[[nodiscard]] constexpr std::optional<E> from_value(std::underlying_type_t<E> value) noexcept {
  for (const E e : all_values<E>()) {
    if (static_cast<std::underlying_type_t<E>>(e) == value) {
      return e;
    }
  }
  return std::nullopt;
}

// "a, b, c" (or with another separator): for help texts and error messages (allocates).
template <NamedEnum E>
[[nodiscard]] std::string joined_names(std::string_view separator = ", ") {
  std::string out;
  for (const E e : all_values<E>()) {
    if (!out.empty()) {
      out += separator;
    }
    out += name(e);
  }
  return out;
}

}  // namespace lfr
