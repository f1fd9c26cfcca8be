// SPDX-License-Identifier: MIT
#include "solvers/saddle_escape.h"

#include <cmath>

#include "models/energy_model.h"
#include "models/tangent_model.h"
#include "solvers/linalg/scaling.h"
#include "solvers/linalg/stiffness_factor.h"
#include "solvers/stops/slide_stops.h"

namespace jb {
namespace {

// The most negative mode of H_hat (header), dimensionless, unit max-norm; empty if none.
VecX MostNegativeMode(const Problem& problem, const VecX& x) {
  const TangentModel tangent(problem);
  VecX g;
  SparseMatrix H;
  tangent.Assemble(x, &g, &H);
  const std::vector<int> held = ActiveStops(problem, x, g);
  StiffnessFactor f(problem, tangent.pattern());
  f.set_shift_weights(MeshWeights(problem));
  if (!f.Factorize(H, held) || f.negative_pivots() == 0) return VecX();
  double lo = 0, hi = 1e-8 * std::max(1.0, H.diagonal().cwiseAbs().maxCoeff());
  for (int k = 0; k < 200 && !(f.Factorize(H, held, hi) && f.positive_definite()); ++k) {
    lo = hi;
    hi *= 2;
  }
  if (!f.positive_definite()) return VecX();
  for (int k = 0; k < 30 && hi > 1.01 * lo; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (f.Factorize(H, held, mid) && f.positive_definite())
      hi = mid;
    else
      lo = mid;
  }
  f.Factorize(H, held, hi);
  VecX v(g.size());
  for (int i = 0; i < v.size(); ++i) v[i] = std::sin(1.0 + 7.0 * i);  // fixed, generic start
  for (int i : held) v[i] = 0;
  for (int it = 0; it < 30; ++it) {
    VecX w = f.SolveScaledRaw(v);
    const double n = w.lpNorm<Eigen::Infinity>();
    if (!(n > 0) || !std::isfinite(n)) return VecX();
    v = w / n;
  }
  return v;
}

}  // namespace

bool MoveOffSaddle(const Problem& problem, const VecX& x, VecX* out) {
  *out = x;
  const VecX v = MostNegativeMode(problem, x);
  if (v.size() == 0) return false;
  const VecX s = TangentScale(problem);
  const EnergyModel energy(problem);
  const double e0 = energy.Energy(x);
  VecX plus, minus;
  for (double t = 0.05; t > 0.05 / 256; t *= 0.5) {
    Retract(problem, x, t * s.cwiseProduct(v), &plus);
    Retract(problem, x, -t * s.cwiseProduct(v), &minus);
    ClampSlides(problem, &plus);
    ClampSlides(problem, &minus);
    const double ep = energy.Energy(plus), em = energy.Energy(minus);
    const VecX& best = ep <= em ? plus : minus;
    if (std::min(ep, em) < e0) {
      *out = best;
      return true;
    }
  }
  return false;
}

}  // namespace jb
