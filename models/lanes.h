// SPDX-License-Identifier: MIT
// Four doubles computed as one: the scalar on which the element closed forms
// (models/element_hessian_closed_form.h, templated on the scalar) run four elements at once
// (ElementHessian4, models/element_hessian.h) and the chord retraction its chord maps
// (models/chord_retraction.cc, with a value-and-derivative type on them). A GCC/Clang vector
// extension: one AVX register
// with -march=x86-64-v3 (the default build), two SSE2 registers on the x86-64 baseline.
//
// Contract.
//   * Arithmetic (+, -, *, /, negation) is lane by lane; so are the functions sqrt, sin, cos and
//     atan2, which call the double ones on each lane. Lane k of a result is the double
//     computation on lane k's inputs, to within the compiler's contraction of a * b + c into an
//     FMA, which may differ between the vector and the scalar code (tests: 1e-13 relative).
//   * A comparison gives a LaneMask. Its conversion to bool (the `if` of a series threshold or
//     of a sign flip in the templated code) is the lanes' common value. When the lanes disagree
//     it returns lane 0's value and raises the thread's divergence flag
//     (LanesDiverged): the result is then not the four elements' own, and the caller computes
//     them one by one. Nothing else branches on a scalar's value in the closed forms.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace jb {

using LaneVector = double __attribute__((vector_size(32)));
using LaneBits = decltype(LaneVector{} < LaneVector{});  // a comparison's lanes: 0 or -1
inline constexpr int kLanes = 4;

namespace lanes_internal {
inline thread_local bool diverged = false;
}  // namespace lanes_internal

// Clears the flag; true if a comparison's lanes disagreed since the last reset.
inline void ResetLanesDiverged() { lanes_internal::diverged = false; }
inline bool LanesDiverged() { return lanes_internal::diverged; }

struct LaneMask {
  LaneBits bits;
  explicit operator bool() const {
    const bool first = bits[0] != 0;
    if ((bits[1] != 0) != first || (bits[2] != 0) != first || (bits[3] != 0) != first)
      lanes_internal::diverged = true;
    return first;
  }
};

struct Lanes {
  LaneVector v;
  Lanes() = default;                  // uninitialised, as a double
  Lanes(double x) : v{x, x, x, x} {}  // NOLINT: implicit, as a scalar
  static Lanes Of(const LaneVector& x) {
    Lanes l;
    l.v = x;
    return l;
  }
  double operator[](int k) const { return v[k]; }
};

inline Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes::Of(a.v + b.v); }
inline Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes::Of(a.v - b.v); }
inline Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes::Of(a.v * b.v); }
inline Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes::Of(a.v / b.v); }
inline Lanes operator-(const Lanes& a) { return Lanes::Of(-a.v); }
inline Lanes& operator+=(Lanes& a, const Lanes& b) { return a = a + b; }
inline Lanes& operator-=(Lanes& a, const Lanes& b) { return a = a - b; }
inline Lanes& operator*=(Lanes& a, const Lanes& b) { return a = a * b; }
inline Lanes& operator/=(Lanes& a, const Lanes& b) { return a = a / b; }
inline LaneMask operator<(const Lanes& a, const Lanes& b) { return {a.v < b.v}; }
inline LaneMask operator>(const Lanes& a, const Lanes& b) { return {a.v > b.v}; }
inline LaneMask operator<=(const Lanes& a, const Lanes& b) { return {a.v <= b.v}; }
inline LaneMask operator>=(const Lanes& a, const Lanes& b) { return {a.v >= b.v}; }

#define JB_LANE_FUNCTION(f)            \
  inline Lanes f(const Lanes& a) {     \
    Lanes r;                           \
    for (int k = 0; k < kLanes; ++k) { \
      r.v[k] = std::f(a.v[k]);         \
    }                                  \
    return r;                          \
  }
JB_LANE_FUNCTION(sqrt)
JB_LANE_FUNCTION(sin)
JB_LANE_FUNCTION(cos)
#undef JB_LANE_FUNCTION
inline Lanes atan2(const Lanes& a, const Lanes& b) {
  Lanes r;
  for (int k = 0; k < kLanes; ++k) r.v[k] = std::atan2(a.v[k], b.v[k]);
  return r;
}

// True for the lanes. A template that reads the loads of one ElementData (d.n_W, d.M_W) would
// give every lane lane 0's loads; those templates static_assert(!kIsLanes<T>), and the lanes
// take the loads per lane (ElementPotential's seven-argument form, closed_form::ElementLoads).
template <typename T>
inline constexpr bool kIsLanes = false;
template <>
inline constexpr bool kIsLanes<Lanes> = true;

}  // namespace jb

// Eigen's view of the lanes: the closed forms compute on Eigen 3 x 3 matrices of them.
template <>
struct Eigen::NumTraits<jb::Lanes> : Eigen::NumTraits<double> {
  using Real = jb::Lanes;
  using NonInteger = jb::Lanes;
  using Literal = jb::Lanes;
  using Nested = jb::Lanes;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
};
