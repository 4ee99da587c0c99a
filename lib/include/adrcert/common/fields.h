#pragma once
/// @file fields.h
/// Each settings struct declares its fields once, Drake's `Serialize(Archive*)` habit:
///
///     template <class Archive> void Serialize(Archive* a) {
///       a->Visit("t_final", &t_final, NumberRule::Positive());
///       a->Nested("initial", [&](auto* b) { b->Visit("x1", &x1, NumberRule::Finite()); });
///     }
///
/// The same list drives the scenario reader (io/), the JSON writer of the reports, the
/// validation of values set from code, and the Python bindings. An archive provides
///   Visit(name, double*, NumberRule)          Visit(name, Eigen::VectorXd*, NumberRule)
///   Visit(name, int* | unsigned*, IntegerRule) Visit(name, bool*)
///   Visit(name, E*, const std::array<EnumName<E>, N>&)   (an enum spelled by its names)
///   Nested(name, f)                           (a sub-object; f(archive) visits its fields)
/// A vector field is per axis (length n, or empty for "not given"); a number in a file is
/// accepted for every axis.

#include <array>
#include <cmath>
#include <string>
#include <string_view>

namespace adrcert {

/// The numbers a field accepts, and how a message says so.
struct NumberRule {
  enum class Kind {
    kFinite,       ///< any finite number.
    kPositive,     ///< finite and > 0.
    kNonNegative,  ///< finite and ≥ 0.
    kOpenClosed,   ///< finite, lo < x ≤ hi.
    kClosed,       ///< finite, lo ≤ x ≤ hi.
    kMagnitude,    ///< finite, |x| ≤ hi.
  };
  Kind kind = Kind::kFinite;
  double lo = 0.0, hi = 0.0;
  const char* unit = "";  ///< appended to the message, e.g. "[s]".

  static constexpr NumberRule Finite() { return {Kind::kFinite, 0.0, 0.0}; }
  static constexpr NumberRule Positive() { return {Kind::kPositive, 0.0, 0.0}; }
  static constexpr NumberRule NonNegative() { return {Kind::kNonNegative, 0.0, 0.0}; }
  static constexpr NumberRule OpenClosed(double lo, double hi) {
    return {Kind::kOpenClosed, lo, hi};
  }
  static constexpr NumberRule Closed(double lo, double hi, const char* unit = "") {
    return {Kind::kClosed, lo, hi, unit};
  }
  static constexpr NumberRule Magnitude(double hi, const char* unit = "") {
    return {Kind::kMagnitude, -hi, hi, unit};
  }

  [[nodiscard]] bool Accepts(double x) const {
    if (!std::isfinite(x)) return false;
    switch (kind) {
      case Kind::kFinite:
        return true;
      case Kind::kPositive:
        return x > 0.0;
      case Kind::kNonNegative:
        return x >= 0.0;
      case Kind::kOpenClosed:
        return x > lo && x <= hi;
      case Kind::kClosed:
        return x >= lo && x <= hi;
      case Kind::kMagnitude:
        return x >= -hi && x <= hi;
    }
    return false;
  }
  /// The text after "expected " in a message.
  [[nodiscard]] std::string Expected() const;
  /// For the bounded kinds, the range alone: "in [lo, hi] unit" or "with |x| <= hi unit".
  [[nodiscard]] std::string Range() const;
};

/// Integers lo ≤ x ≤ hi.
struct IntegerRule {
  long long lo = 0, hi = 0;
  [[nodiscard]] bool Accepts(long long x) const { return x >= lo && x <= hi; }
  [[nodiscard]] std::string Expected() const {
    return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  }
};

/// One spelling of an enum value.
template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// The name of `value` in `names` ("" when absent).
template <class E, std::size_t N>
constexpr const char* NameOf(E value, const std::array<EnumName<E>, N>& names) {
  for (const EnumName<E>& e : names)
    if (e.value == value) return e.name;
  return "";
}

/// The name of an enum value by its position: names[i] names the value i, for enums
/// declared without explicit values, in declaration order ("unknown" out of range).
template <class E, std::size_t N>
constexpr std::string_view NameByIndex(E value, const char* const (&names)[N]) {
  const auto i = static_cast<std::size_t>(value);
  return i < N ? std::string_view(names[i]) : std::string_view("unknown");
}

}  // namespace adrcert
