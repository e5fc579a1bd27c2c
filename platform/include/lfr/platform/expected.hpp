#pragma once
// expected<T, E>: a value or an error, the return type of every fallible call in lfr.
//
// The project is C++20, whose library has no std::expected yet; this is the subset of
// C++23's std::expected that lfr uses, with the same names and meaning, so that moving to
// the standard type is a using-declaration. Differences, on purpose: value() on an error
// goes to the panic handler (no exceptions on the real-time path), and there is no
// bad_expected_access. Storage is a std::variant, which never allocates.

#include <functional>
#include <type_traits>
#include <utility>
#include <variant>

#include "lfr/platform/panic.hpp"

namespace lfr {

template <class E>
class unexpected {
 public:
  constexpr explicit unexpected(E error) noexcept(std::is_nothrow_move_constructible_v<E>)
      : error_(std::move(error)) {}
  [[nodiscard]] constexpr const E& error() const& noexcept { return error_; }
  [[nodiscard]] constexpr E& error() & noexcept { return error_; }
  [[nodiscard]] constexpr E&& error() && noexcept { return std::move(error_); }
  friend constexpr bool operator==(const unexpected& a, const unexpected& b) {
    return a.error_ == b.error_;
  }

 private:
  E error_;
};

template <class E>
unexpected(E) -> unexpected<E>;

struct unexpect_t {
  explicit unexpect_t() = default;
};
inline constexpr unexpect_t unexpect{};

template <class T, class E>
class expected;

namespace detail {
template <class>
inline constexpr bool is_expected = false;
template <class T, class E>
inline constexpr bool is_expected<expected<T, E>> = true;
template <class>
inline constexpr bool is_unexpected = false;
template <class E>
inline constexpr bool is_unexpected<unexpected<E>> = true;

// Applies f to the value (or to nothing for void) and returns what f returns.
template <class F, class Ex>
constexpr decltype(auto) invoke_on_value(F&& f, Ex&& ex) {
  if constexpr (std::is_void_v<typename std::remove_cvref_t<Ex>::value_type>) {
    return std::invoke(std::forward<F>(f));
  } else {
    return std::invoke(std::forward<F>(f), *std::forward<Ex>(ex));
  }
}
}  // namespace detail

template <class T, class E>
class [[nodiscard]] expected {
  // void becomes an empty alternative so one implementation serves both.
  using Stored = std::conditional_t<std::is_void_v<T>, std::monostate, T>;

 public:
  using value_type = T;
  using error_type = E;
  using unexpected_type = unexpected<E>;
  template <class U>
  using rebind = expected<U, E>;

  // clang-format 14 mangles requires-clauses; the constructors are laid out by hand.
  // clang-format off
  constexpr expected() noexcept(std::is_nothrow_default_constructible_v<Stored>)
    requires std::is_default_constructible_v<Stored>
      : storage_(std::in_place_index<0>) {}

  // The constraints exclude expected itself, so this cannot hide the copy/move constructors.
  template <class U = Stored>
    requires(!std::is_void_v<T> && std::is_constructible_v<Stored, U &&> &&
             !std::is_same_v<std::remove_cvref_t<U>, expected> &&
             !std::is_same_v<std::remove_cvref_t<U>, std::in_place_t> &&
             !std::is_same_v<std::remove_cvref_t<U>, unexpect_t> &&
             !detail::is_unexpected<std::remove_cvref_t<U>>)
  // Implicit, as in std::expected: `return value;` from a function returning expected.
  constexpr expected(U&& value)  // NOLINT(bugprone-forwarding-reference-overload)
      : storage_(std::in_place_index<0>, std::forward<U>(value)) {}

  template <class G>
    requires std::is_constructible_v<E, const G&>
  constexpr expected(const unexpected<G>& u)  // NOLINT(google-explicit-constructor)
      : storage_(std::in_place_index<1>, u.error()) {}

  template <class G>
    requires std::is_constructible_v<E, G&&>
  constexpr expected(unexpected<G>&& u)  // NOLINT(google-explicit-constructor)
      : storage_(std::in_place_index<1>, std::move(u).error()) {}
  // clang-format on

  template <class... Args>
  constexpr explicit expected(std::in_place_t, Args&&... args)
      : storage_(std::in_place_index<0>, std::forward<Args>(args)...) {}

  template <class... Args>
  constexpr explicit expected(unexpect_t, Args&&... args)
      : storage_(std::in_place_index<1>, std::forward<Args>(args)...) {}

  [[nodiscard]] constexpr bool has_value() const noexcept { return storage_.index() == 0; }
  constexpr explicit operator bool() const noexcept { return has_value(); }

  // Value access; calling these on an error is a contract violation.
  constexpr decltype(auto) value() & { return checked_value(*this); }
  constexpr decltype(auto) value() const& { return checked_value(*this); }
  constexpr decltype(auto) value() && { return checked_value(std::move(*this)); }
  constexpr decltype(auto) operator*() & { return checked_value(*this); }
  constexpr decltype(auto) operator*() const& { return checked_value(*this); }
  constexpr decltype(auto) operator*() && { return checked_value(std::move(*this)); }
  constexpr auto* operator->() { return &checked_value(*this); }
  constexpr const auto* operator->() const { return &checked_value(*this); }

  [[nodiscard]] constexpr const E& error() const& {
    LFR_ASSERT(!has_value(), "error() called on an expected that holds a value");
    return std::get<1>(storage_);
  }
  [[nodiscard]] constexpr E& error() & {
    LFR_ASSERT(!has_value(), "error() called on an expected that holds a value");
    return std::get<1>(storage_);
  }
  [[nodiscard]] constexpr E&& error() && {
    LFR_ASSERT(!has_value(), "error() called on an expected that holds a value");
    return std::get<1>(std::move(storage_));
  }

  // clang-format off
  template <class U>
    requires(!std::is_void_v<T>)
  [[nodiscard]] constexpr Stored value_or(U&& fallback) const& {
    return has_value() ? std::get<0>(storage_) : static_cast<Stored>(std::forward<U>(fallback));
  }
  template <class U>
    requires(!std::is_void_v<T>)
  [[nodiscard]] constexpr Stored value_or(U&& fallback) && {
    return has_value() ? std::get<0>(std::move(storage_))
                       : static_cast<Stored>(std::forward<U>(fallback));
  }
  // clang-format on

  // Monadic operations, as in C++23.
  template <class F>
  constexpr auto and_then(F&& f) const& {
    return and_then_impl(*this, std::forward<F>(f));
  }
  template <class F>
  constexpr auto and_then(F&& f) && {
    return and_then_impl(std::move(*this), std::forward<F>(f));
  }
  template <class F>
  constexpr auto transform(F&& f) const& {
    return transform_impl(*this, std::forward<F>(f));
  }
  template <class F>
  constexpr auto transform(F&& f) && {
    return transform_impl(std::move(*this), std::forward<F>(f));
  }
  template <class F>
  constexpr expected or_else(F&& f) const& {
    if (has_value()) {
      return *this;
    }
    return std::invoke(std::forward<F>(f), std::get<1>(storage_));
  }
  template <class F>
  constexpr auto transform_error(F&& f) const& {
    using G = std::remove_cvref_t<std::invoke_result_t<F, const E&>>;
    if (!has_value()) {
      return expected<T, G>(unexpect, std::invoke(std::forward<F>(f), std::get<1>(storage_)));
    }
    if constexpr (std::is_void_v<T>) {
      return expected<T, G>();
    } else {
      return expected<T, G>(std::in_place, std::get<0>(storage_));
    }
  }

  template <class T2, class E2>
  friend constexpr bool operator==(const expected& a, const expected<T2, E2>& b) {
    if (a.has_value() != b.has_value()) {
      return false;
    }
    if (!a.has_value()) {
      return a.error() == b.error();
    }
    if constexpr (std::is_void_v<T>) {
      return true;
    } else {
      return *a == *b;
    }
  }
  template <class G>
  friend constexpr bool operator==(const expected& a, const unexpected<G>& u) {
    return !a.has_value() && a.error() == u.error();
  }

 private:
  template <class Self>
  static constexpr decltype(auto) checked_value(Self&& self) {
    LFR_ASSERT(self.has_value(), "value() called on an expected that holds an error");
    if constexpr (std::is_void_v<T>) {
      return;
    } else {
      return std::get<0>(std::forward<Self>(self).storage_);
    }
  }

  template <class Self, class F>
  static constexpr auto and_then_impl(Self&& self, F&& f) {
    using Result = std::remove_cvref_t<decltype(detail::invoke_on_value(std::forward<F>(f),
                                                                        std::forward<Self>(self)))>;
    static_assert(detail::is_expected<Result>, "and_then: f must return an expected");
    if (self.has_value()) {
      return detail::invoke_on_value(std::forward<F>(f), std::forward<Self>(self));
    }
    return Result(unexpect, std::get<1>(std::forward<Self>(self).storage_));
  }

  template <class Self, class F>
  static constexpr auto transform_impl(Self&& self, F&& f) {
    using U = std::remove_cvref_t<decltype(detail::invoke_on_value(std::forward<F>(f),
                                                                   std::forward<Self>(self)))>;
    if (!self.has_value()) {
      return expected<U, E>(unexpect, std::get<1>(std::forward<Self>(self).storage_));
    }
    if constexpr (std::is_void_v<U>) {
      detail::invoke_on_value(std::forward<F>(f), std::forward<Self>(self));
      return expected<U, E>();
    } else {
      return expected<U, E>(std::in_place,
                            detail::invoke_on_value(std::forward<F>(f), std::forward<Self>(self)));
    }
  }

  std::variant<Stored, E> storage_;
};

}  // namespace lfr
