#pragma once
/// \file exact_grid.h
/// Exact integer geometry for quad extraction (docs/quad_extraction.md, "Exact arithmetic").
///
/// UV coordinates are held in fixed point: an integer multiple of 1/S, S a power of two
/// (GridMap::scale), with |coordinate| < 2^47. Every predicate below is then exact: a cross
/// product of two differences is below 2^97 in magnitude and is computed in 128-bit integers.
/// Internal to the quad module.

#include <cstdint>

namespace framefield {
namespace quad_detail {

__extension__ typedef __int128 i128;

/// A point or vector of the UV plane in fixed point (units of 1/S).
struct IPoint {
  int64_t u = 0;
  int64_t v = 0;
  bool operator==(const IPoint& o) const { return u == o.u && v == o.v; }
  bool operator!=(const IPoint& o) const { return !(*this == o); }
  IPoint operator+(const IPoint& o) const { return {u + o.u, v + o.v}; }
  IPoint operator-(const IPoint& o) const { return {u - o.u, v - o.v}; }
  int64_t operator[](int axis) const { return axis == 0 ? u : v; }
};

/// p rotated by k * 90 degrees counter-clockwise (k any integer).
inline IPoint rotate(const IPoint& p, int k) {
  switch (k & 3) {
    case 0:
      return p;
    case 1:
      return {-p.v, p.u};
    case 2:
      return {-p.u, -p.v};
    default:
      return {p.v, -p.u};
  }
}

/// Grid direction d (0: +u, 1: +v, 2: -u, 3: -v) with length `len`.
inline IPoint direction(int d, int64_t len) {
  return rotate({len, 0}, d);
}

inline i128 cross(const IPoint& a, const IPoint& b) {
  return static_cast<i128>(a.u) * b.v - static_cast<i128>(a.v) * b.u;
}
inline i128 dot(const IPoint& a, const IPoint& b) {
  return static_cast<i128>(a.u) * b.u + static_cast<i128>(a.v) * b.v;
}
/// Twice the signed area of (a, b, c): > 0 counter-clockwise.
inline i128 orient(const IPoint& a, const IPoint& b, const IPoint& c) {
  return cross(b - a, c - a);
}

inline int sign(i128 x) {
  return (x > 0) - (x < 0);
}

/// floor(n / d) for d > 0.
inline i128 floor_div(i128 n, i128 d) {
  i128 q = n / d;
  if (q * d > n) --q;
  return q;
}

/// True if x is a multiple of s (s > 0).
inline bool is_multiple(int64_t x, int64_t s) {
  return x % s == 0;
}

/// An affine chart change x -> R^k x + t (t in fixed point), R the rotation by 90 degrees.
struct ChartMap {
  int k = 0;
  IPoint t;
  IPoint apply(const IPoint& x) const { return rotate(x, k) + t; }
  int apply_dir(int d) const { return (d + k) & 3; }
  ChartMap inverse() const { return {(4 - k) & 3, rotate({-t.u, -t.v}, -k)}; }
  /// This map after `first`: x -> this(first(x)).
  ChartMap after(const ChartMap& first) const {
    return {(k + first.k) & 3, rotate(first.t, k) + t};
  }
};

}  // namespace quad_detail
}  // namespace framefield
