// SPDX-License-Identifier: MIT
// Shear-soft columns past their critical load: clamped-free, L = 1, EI = GJ = 1, EA = 50,
// GA L^2/EI = 1, 8 and 1000, a dead tip force P = f P_cr along -x (f = 1.05 and 3) with a
// lateral imperfection Q = 1e-3 P along +y, which selects the buckled branch bent towards +y.
// P_cr solves P (1 + P (1/GA - 1/EA)) = pi^2 EI / (4 L^2) (Reissner's shear and extension).
//
// Exact solution: the planar shear-deformable, extensible elastica. With theta the angle of d3
// from x towards y, the internal force is the tip force n = (-P, Q) everywhere; its material
// components are N3 = n.d3 = -P cos theta + Q sin theta and N1 = n.t = P sin theta + Q cos theta,
// t = (-sin theta, cos theta); the strains eps = N3/EA, gamma = N1/GA; r' = (1 + eps) d3 +
// gamma t, and the moment balance EI theta'' + (r' x n).z = 0 becomes
//   EI theta'' = -N1 (1 - a N3),   a = 1/GA - 1/EA
// (with Q = 0: EI theta'' + P sin theta (1 + a P cos theta) = 0, the pendulum whose coefficient
// depends on the load). theta(0) = 0 (clamp) and theta'(1) = 0 (no tip moment): shooting on
// theta'(0) > 0: the first upward zero crossing of theta'(1) (BuckledTip); each shot integrates
// (theta, theta', x, y) with GSL's rk8pd (relative and absolute 1e-13), the root by bisection to
// rounding. At 3 P_cr the tip turns by about 2 rad. The error is |r_tip - r(1)| / L.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"

namespace jb {
namespace {

struct Column {
  double EA, GA, EI, P, Q;
};

int Rhs(double, const double y[], double dydt[], void* params) {
  const Column& c = *static_cast<const Column*>(params);
  const double ct = std::cos(y[0]), st = std::sin(y[0]);
  const double N3 = -c.P * ct + c.Q * st, N1 = c.P * st + c.Q * ct;
  const double eps = N3 / c.EA, gamma = N1 / c.GA, a = 1 / c.GA - 1 / c.EA;
  dydt[0] = y[1];
  dydt[1] = -N1 * (1 - a * N3) / c.EI;
  dydt[2] = (1 + eps) * ct - gamma * st;
  dydt[3] = (1 + eps) * st + gamma * ct;
  return GSL_SUCCESS;
}

// (theta, theta', x, y) at s = L from theta'(0) = kappa0; false if the integration failed.
bool Shoot(const Column& c, double L, double kappa0, double out[4]) {
  gsl_odeiv2_system sys = {Rhs, nullptr, 4, const_cast<Column*>(&c)};
  gsl_odeiv2_driver* d =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-13, 1e-13);
  double s = 0, y[4] = {0, kappa0, 0, 0};
  const int status = gsl_odeiv2_driver_apply(d, &s, L, y);
  gsl_odeiv2_driver_free(d);
  for (int i = 0; i < 4; ++i) out[i] = y[i];
  return status == GSL_SUCCESS;
}

// The tip of the first buckled mode bent towards +y (header); NaN if no bracket was found.
// theta'(1) as a function of theta'(0) = kappa0 crosses zero upwards at the buckled state; past
// P_cr it may first cross downwards near kappa0 = 0 (the straight state, unstable, perturbed by
// the imperfection), so the bracket is the first upward crossing on a scan of step 0.1.
Vec3 BuckledTip(const Column& c, double L) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double y[4];
  double lo = 0, g_lo = 0;
  if (!Shoot(c, L, lo, y)) return Vec3::Constant(nan);
  g_lo = y[1];
  double hi = 0;
  for (int k = 1;; ++k) {
    hi = 0.1 * k;
    if (hi > 100 || !Shoot(c, L, hi, y)) return Vec3::Constant(nan);
    if (g_lo < 0 && y[1] >= 0) break;
    lo = hi, g_lo = y[1];
  }
  for (int it = 0; it < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (!Shoot(c, L, mid, y)) return Vec3::Constant(nan);
    (y[1] < 0 ? lo : hi) = mid;
  }
  Shoot(c, L, 0.5 * (lo + hi), y);
  return Vec3(y[2], y[3], 0);
}

class ShearSoftColumnCase : public AnalyticCase {
 public:
  ShearSoftColumnCase(std::string name, double GA, double factor)
      : name_(std::move(name)), GA_(GA), factor_(factor) {}
  std::string Name() const override { return name_; }
  std::string Description() const override {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "shear-soft column, GA L^2/EI = %g, EA = 50, at %g P_cr (P_cr = %.6g) with a "
                  "1e-3 lateral imperfection: planar shear-deformable extensible elastica "
                  "(shooting, GSL rk8pd)",
                  GA_, factor_, CriticalLoad());
    return buf;
  }
  std::string ErrorMeasure() const override {
    return "relative tip position error |dr|/L against the planar shear-extensible elastica";
  }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = name_;
    s.beams = {cases::Beam("column", kLength, elements, cases::IsoSection(kEA, GA_, kEI, kEI),
                           ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ()))};
    const double P = factor_ * CriticalLoad();
    s.loads = {cases::Load(LoadType::kTipForce, 0, Vec3(-P, kImperfection * P, 0))};
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    // The reference depends on the case alone: shot once (about 600 integrations), on first use.
    std::call_once(exact_once_, [this] {
      const double P = factor_ * CriticalLoad();
      exact_ = BuckledTip(Column{kEA, GA_, kEI, P, kImperfection * P}, kLength);
    });
    if (!exact_.allFinite()) return std::numeric_limits<double>::infinity();
    return (TipPosition(problem, x, 0) - exact_).norm() / kLength;
  }

 private:
  double CriticalLoad() const {
    const double a = 1 / GA_ - 1 / kEA, c = M_PI * M_PI * kEI / (4 * kLength * kLength);
    return (-1 + std::sqrt(1 + 4 * a * c)) / (2 * a);
  }
  static constexpr double kLength = 1.0, kEI = 1.0, kEA = 50.0, kImperfection = 1e-3;
  std::string name_;
  double GA_, factor_;
  mutable std::once_flag exact_once_;
  mutable Vec3 exact_ = Vec3::Zero();
};

}  // namespace

void AddShearSoftColumnCases(CaseList* cases) {
  for (double GA : {1.0, 8.0, 1000.0})
    for (double f : {1.05, 3.0}) {
      char name[64];
      std::snprintf(name, sizeof name, "shear-soft-ga%g-at%g", GA, f);
      cases->push_back(std::make_unique<ShearSoftColumnCase>(name, GA, f));
    }
}

}  // namespace jb
