#pragma once
/// \file option_checks.h
/// Internal: the range checks that the validate() members of the options structs are
/// written with, so that every option is refused the same way (an InvalidOption naming
/// the struct, the field, the range and the value). Not part of the API.

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "framefield/core/error.h"

namespace framefield::detail {

/// A number as a message shows it: up to 6 significant digits ("20.7", "1e-06", "nan").
inline std::string option_value(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}
inline std::string option_value(long long x) {
  return std::to_string(x);
}

/// `v` finite and >= lo.
inline void require_at_least(const char* owner, const char* field, double v, double lo) {
  if (!(std::isfinite(v) && v >= lo))
    throw InvalidOption(owner, field, "must be finite and >= " + option_value(lo), option_value(v));
}

/// `v` finite and > lo.
inline void require_above(const char* owner, const char* field, double v, double lo) {
  if (!(std::isfinite(v) && v > lo))
    throw InvalidOption(owner, field, "must be finite and > " + option_value(lo), option_value(v));
}

/// `v` in [lo, hi] (so finite).
inline void require_in(const char* owner, const char* field, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi))
    throw InvalidOption(owner, field,
                        "must be in [" + option_value(lo) + ", " + option_value(hi) + "]",
                        option_value(v));
}

/// `v` in (lo, hi] (so finite).
inline void require_above_at_most(const char* owner, const char* field, double v, double lo,
                                  double hi) {
  if (!(v > lo && v <= hi))
    throw InvalidOption(owner, field,
                        "must be in (" + option_value(lo) + ", " + option_value(hi) + "]",
                        option_value(v));
}

/// `v` in [lo, hi) (so finite).
inline void require_at_least_below(const char* owner, const char* field, double v, double lo,
                                   double hi) {
  if (!(v >= lo && v < hi))
    throw InvalidOption(owner, field,
                        "must be in [" + option_value(lo) + ", " + option_value(hi) + ")",
                        option_value(v));
}

/// `v` in (lo, hi) (so finite).
inline void require_between(const char* owner, const char* field, double v, double lo, double hi) {
  if (!(v > lo && v < hi))
    throw InvalidOption(owner, field,
                        "must be in (" + option_value(lo) + ", " + option_value(hi) + ")",
                        option_value(v));
}

/// `v` finite.
inline void require_finite(const char* owner, const char* field, double v) {
  if (!std::isfinite(v)) throw InvalidOption(owner, field, "must be finite", option_value(v));
}

/// An integer in [lo, hi]; "must be >= lo" when hi is the maximum of int or long long.
inline void require_int_in(const char* owner, const char* field, long long v, long long lo,
                           long long hi = std::numeric_limits<int>::max()) {
  if (v >= lo && v <= hi) return;
  const bool unbounded =
      hi == std::numeric_limits<int>::max() || hi == std::numeric_limits<long long>::max();
  const std::string range = unbounded
                                ? "must be >= " + option_value(lo)
                                : "must be in [" + option_value(lo) + ", " + option_value(hi) + "]";
  throw InvalidOption(owner, field, range, option_value(v));
}

/// An enum holding one of its named values (`count` of them, numbered 0 .. count - 1).
template <class Enum>
void require_enum(const char* owner, const char* field, Enum v, int count) {
  const int i = static_cast<int>(v);
  if (i < 0 || i >= count)
    throw InvalidOption(owner, field, "is not a value of its enum",
                        option_value(static_cast<long long>(i)));
}

/// Rethrows an InvalidOption of a nested struct as one of the enclosing struct, its
/// field prefixed by the member's name: ("WarpOptions", "deform") turns
/// "DeformOptions: options.lambda" into "WarpOptions: options.deform.lambda".
template <class Validate>
void validate_member(const char* owner, const char* member, Validate&& validate) {
  try {
    validate();
  } catch (const InvalidOption& e) {
    throw InvalidOption(owner, std::string(member) + "." + e.field(), e.requirement(), e.got());
  }
}

}  // namespace framefield::detail
