#pragma once
// One mechanism for every room's small error enum: the values and their messages are written
// once, side by side, in an X-macro list, so no value can lack a message.
//
//   // <room>/include/lfr/<room>/error.hpp
//   #define LFR_HAL_ERRORS(X) X(timeout, "no frame arrived in time") ...
//   LFR_DECLARE_ERROR_ENUM(Error, LFR_HAL_ERRORS);
//   // <room>/src/error.cpp
//   LFR_DEFINE_ERROR_ENUM(Error, LFR_HAL_ERRORS)
//
// gives `enum class Error : std::uint8_t`, `message(Error)` (what went wrong, for people),
// `name(Error)` (the identifier, for logs and JSON) and `kAllErrors` (every value, for
// tests and tables) in the enclosing namespace.

#include <array>
#include <cstdint>
#include <string_view>

#define LFR_DETAIL_ERROR_VALUE(value, text) value,
#define LFR_DETAIL_ERROR_CASE_MESSAGE(value, text) \
  case EnumType::value:                            \
    return text;
#define LFR_DETAIL_ERROR_CASE_NAME(value, text) \
  case EnumType::value:                         \
    return #value;
#define LFR_DETAIL_ERROR_LIST_ENTRY(value, text) EnumType::value,

#define LFR_DECLARE_ERROR_ENUM(Enum, LIST)                         \
  enum class Enum : std::uint8_t { LIST(LFR_DETAIL_ERROR_VALUE) }; \
  [[nodiscard]] std::string_view message(Enum e) noexcept;         \
  [[nodiscard]] std::string_view name(Enum e) noexcept;            \
  inline constexpr auto kAll##Enum##s = [] {                       \
    using EnumType = Enum;                                         \
    return std::array{LIST(LFR_DETAIL_ERROR_LIST_ENTRY)};          \
  }()

#define LFR_DEFINE_ERROR_ENUM(Enum, LIST)              \
  std::string_view message(Enum e) noexcept {          \
    using EnumType = Enum;                             \
    switch (e) { LIST(LFR_DETAIL_ERROR_CASE_MESSAGE) } \
    return "unknown error";                            \
  }                                                    \
  std::string_view name(Enum e) noexcept {             \
    using EnumType = Enum;                             \
    switch (e) { LIST(LFR_DETAIL_ERROR_CASE_NAME) }    \
    return "unknown";                                  \
  }
