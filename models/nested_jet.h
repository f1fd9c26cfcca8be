// SPDX-License-Identifier: MIT
// NestedJet<Inner, N>: ceres::Jet<Inner, N> whose scalar is itself a jet (forward over forward
// automatic differentiation, for second derivatives), usable as the scalar T of the templated
// mechanics (models/rotation.h, models/element.h, models/joints/).
//
// Why a type and not the alias ceres::Jet<ceres::Jet<double, M>, N>: the mechanics write their
// constants as T(0.5), T(d.h), and Jet<Jet<double, M>, N> has no constructor from double (its
// scalar constructor is explicit and takes an Inner, whose own constructor from double is
// explicit too), so they do not compile with it. NestedJet adds that constructor. Its
// arithmetic and the elementary functions that the mechanics use (sqrt, sin, cos, atan2) are
// ceres::Jet's, re-declared here so that they return NestedJet: with ceres::Jet's alone they
// would return the base class, and a template such as QuatAboutAxis(int, const T&, T*) would
// see two scalar types. Comparisons look at the value, as ceres::Jet's do.
//
// Use: seed variable i as `a = Inner(x_i, i)`, `v = e_i`; then for f = E(x), f.a.a = E,
// f.a.v[i] = dE/dx_i and f.v[j].v[i] = d2E / dx_i dx_j.
#pragma once

#include <ceres/jet.h>

namespace jb {

template <typename Inner, int N>
struct NestedJet : ceres::Jet<Inner, N> {
  using Base = ceres::Jet<Inner, N>;
  NestedJet() = default;
  NestedJet(const Base& j) : Base(j) {}  // NOLINT(google-explicit-constructor): jet results
  explicit NestedJet(double s) : Base(Inner(s)) {}
  const Base& base() const { return *this; }
};

#define JB_NESTED_JET_BINARY(op)                                          \
  template <typename Inner, int N>                                        \
  NestedJet<Inner, N> operator op(const NestedJet<Inner, N>& f,           \
                                  const NestedJet<Inner, N>& g) {         \
    return f.base() op g.base();                                          \
  }
JB_NESTED_JET_BINARY(+)
JB_NESTED_JET_BINARY(-)
JB_NESTED_JET_BINARY(*)
JB_NESTED_JET_BINARY(/)
#undef JB_NESTED_JET_BINARY

#define JB_NESTED_JET_COMPARISON(op)                                               \
  template <typename Inner, int N>                                                 \
  bool operator op(const NestedJet<Inner, N>& f, const NestedJet<Inner, N>& g) {   \
    return f.a op g.a;                                                             \
  }
JB_NESTED_JET_COMPARISON(<)
JB_NESTED_JET_COMPARISON(<=)
JB_NESTED_JET_COMPARISON(>)
JB_NESTED_JET_COMPARISON(>=)
#undef JB_NESTED_JET_COMPARISON

#define JB_NESTED_JET_FUNCTION(name)                                   \
  template <typename Inner, int N>                                     \
  NestedJet<Inner, N> name(const NestedJet<Inner, N>& f) {             \
    return ceres::name(f.base());                                      \
  }
JB_NESTED_JET_FUNCTION(sqrt)
JB_NESTED_JET_FUNCTION(sin)
JB_NESTED_JET_FUNCTION(cos)
#undef JB_NESTED_JET_FUNCTION

template <typename Inner, int N>
NestedJet<Inner, N> operator-(const NestedJet<Inner, N>& f) {
  return -f.base();
}

template <typename Inner, int N>
NestedJet<Inner, N> atan2(const NestedJet<Inner, N>& y, const NestedJet<Inner, N>& x) {
  return ceres::atan2(y.base(), x.base());
}

}  // namespace jb
