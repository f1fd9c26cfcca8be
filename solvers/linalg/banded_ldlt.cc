// SPDX-License-Identifier: MIT
#include "solvers/linalg/banded_ldlt.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define JB_BANDED_LDLT_AVX2 1
#endif

namespace jb {

// The generic kernels below are the reference arithmetic (any b, any n), and all of it without
// AVX2 and FMA. With them, a half bandwidth with kernels of its own (HasFastKernels: 4 .. 24,
// stored as PaddedBand; 11 for a chain of beams, stored as 12, and 12 to 14 with joints
// between them) runs kernels templated on it,
// on 4-wide vectors, for the interior columns; the generic kernels do the first and last few.
// Why: the generic loops have short variable trip counts, and each column's update reads what
// the previous column's update has just stored, in pieces of other sizes (the store-to-load
// forwarding fails): a chain of dependent loads and stores per column, several times the
// arithmetic's latency (docs/performance.md, the iteration's parts).
//
// The factorisation and the forward substitution do the same operations in the same order as
// the generic kernels (one fused multiply-add per update, the updates of an entry in increasing
// column order): the factor, hence the inertia, is bit for bit that of the generic code where
// the compiler contracts the generic a - b * c into an FMA (GCC at -O2 and above). The
// back substitution sums its dot products in another order (reassociation: a few ulps, the
// terms of the rows just computed last, so that the chain from a row to the next is one
// multiply-add). Lanes outside the band are updated with a zero coefficient (x - 0 * y = x for
// finite y): every load and store is then a whole vector at a fixed offset of its column. A
// non-finite entry may so spread to a few more entries of a factorisation that fails anyway
// (at the same pivot) or a solve whose result is already non-finite.

namespace {

// The generic right-looking factorisation of columns j0 .. n-1: column j, scaled by 1/d_j,
// updates columns j+1 .. j+b. w is b doubles of scratch.
bool FactorGeneric(int n, int b, int j0, double* band, double* d, double* w) {
  for (int j = j0; j < n; ++j) {
    const double dj = d[j];
    if (dj == 0 || !std::isfinite(dj)) return false;
    double* col = band + static_cast<size_t>(j) * b;
    const int m = std::min(b, n - 1 - j);
    for (int r = 0; r < m; ++r) {
      w[r] = col[r];       // d_j L(j+1+r, j)
      col[r] = w[r] / dj;  // L(j+1+r, j)
    }
    for (int c = 0; c < m; ++c) {  // column j+1+c: rows j+1+c .. j+m
      const double f = col[c];
      d[j + 1 + c] -= f * w[c];
      double* target = band + static_cast<size_t>(j + 1 + c) * b;
      for (int r = c + 1; r < m; ++r) target[r - c - 1] -= col[r] * w[c];
    }
  }
  return true;
}

// L y = x in place, columns j0 .. j1-1 (column j updates x[j+1 .. j+b]).
void ForwardGeneric(int n, int b, int j0, int j1, const double* band, double* x) {
  for (int j = j0; j < j1; ++j) {
    const double* col = band + static_cast<size_t>(j) * b;
    const int m = std::min(b, n - 1 - j);
    for (int r = 0; r < m; ++r) x[j + 1 + r] -= col[r] * x[j];
  }
}

// L^T x = z in place, rows j1-1 down to j0 (row j reads x[j+1 .. j+b]).
void BackwardGeneric(int n, int b, int j0, int j1, const double* band, double* x) {
  for (int j = j1 - 1; j >= j0; --j) {
    const double* col = band + static_cast<size_t>(j) * b;
    const int m = std::min(b, n - 1 - j);
    double s = x[j];
    for (int r = 0; r < m; ++r) s -= col[r] * x[j + 1 + r];
    x[j] = s;
  }
}

#ifdef JB_BANDED_LDLT_AVX2

// Up to this band the factorisation keeps a column in registers (6 of the 16 vector registers
// for 24).
constexpr int kMaxFastBand = 24;

// f(std::integral_constant<int, I>) for I = 0 .. N-1, unrolled: the lane and vector indices of
// the kernels are compile-time constants (the immediates of the shuffles).
template <typename F, int... I>
inline __attribute__((always_inline)) void UnrollImpl(F&& f, std::integer_sequence<int, I...>) {
  (f(std::integral_constant<int, I>{}), ...);
}
template <int N, typename F>
inline __attribute__((always_inline)) void Unroll(F&& f) {
  UnrollImpl(f, std::make_integer_sequence<int, N>{});
}

// Lane k of v in every lane.
template <int K>
inline __attribute__((always_inline)) __m256d Broadcast(__m256d v) {
  return _mm256_permute4x64_pd(v, K * 0x55);
}

// The lanes of (lo, hi) shifted down by K (0 .. 3): lanes K .. K+3 of the 8 lanes lo, hi.
template <int K>
inline __attribute__((always_inline)) __m256d Shift(__m256d lo, __m256d hi) {
  if constexpr (K == 0) {
    return lo;
  } else {
    const __m256d t = _mm256_permute2f128_pd(lo, hi, 0x21);      // lo2 lo3 hi0 hi1
    if constexpr (K == 1) return _mm256_shuffle_pd(lo, t, 0x5);  // lo1 lo2 lo3 hi0
    if constexpr (K == 2) return t;
    if constexpr (K == 3) return _mm256_shuffle_pd(t, hi, 0x5);  // lo3 hi0 hi1 hi2
  }
}

// The right-looking factorisation of columns 0 .. n-2-4V, V = ceil(B/4) vectors per column:
// every one with B rows below it and the window of d past it. The column j+1 and the
// diagonal d_j+1 .. d_j+4V are carried in registers from one column to the next (the pivot's
// chain: divide, update the next column and pivot, divide) and written back at the end; the
// other columns of the update are read and written in memory. A column's vectors may pass its
// end (B not a multiple of 4) into the next column: the lanes past B of the carried column are
// zeroed; a store of the column L(., j) covers the head of column j+1, which is carried then
// (in registers, loaded before) and written whole in the next step; the updates of the other
// columns add zero to the lanes past their end. Returns the first column not factored,
// n-1-4V, or the column of a zero or non-finite pivot (the generic kernel then refuses it);
// the memory is then as the generic kernel leaves it at that column.
template <int B>
int FactorFast(int n, double* band, double* d) {
  constexpr int NV = (B + 3) / 4;
  constexpr int kTail = (1 << (B - 4 * (NV - 1))) - 1;  // the lanes of the last vector in B
  const int jend = n - 1 - 4 * NV;
  if (jend <= 0) return 0;
  const __m256d zero = _mm256_setzero_pd();
  __m256d w[NV], dw[NV];  // column j (d_j L(j+1 .. j+B, j)), d_j+1 .. d_j+4V
  Unroll<NV>([&](auto vc) {
    w[vc] = _mm256_loadu_pd(band + 4 * vc);
    dw[vc] = _mm256_loadu_pd(d + 1 + 4 * vc);
  });
  w[NV - 1] = _mm256_blend_pd(zero, w[NV - 1], kTail);
  // w again, for the broadcasts of its entries (loads, not shuffles): written with the next
  // column, read in the step after, two buffers alternating.
  alignas(32) double wbuf[2][4 * NV];
  Unroll<NV>([&](auto vc) { _mm256_store_pd(wbuf[0] + 4 * vc, w[vc]); });
  double dj = d[0];
  int j = 0;
  for (; j < jend; ++j) {
    if (dj == 0 || !std::isfinite(dj)) break;
    double* col = band + static_cast<size_t>(j) * B;
    const double* wb = wbuf[j & 1];
    d[j] = dj;
    const __m256d vdj = _mm256_set1_pd(dj);
    __m256d l[NV + 1];  // L(j+1 .. j+B, j), then zeros
    Unroll<NV>([&](auto vc) {
      l[vc] = _mm256_div_pd(w[vc], vdj);
      dw[vc] = _mm256_fnmadd_pd(l[vc], w[vc], dw[vc]);  // d_j+1+c -= L(j+1+c, j) w_c
    });
    l[NV] = zero;
    // Column j+1, rows j+2 .. j+1+B: L(j+2+q, j) w_0 off, into registers (the chain).
    __m256d next[NV];
    {
      const __m256d w0 = _mm256_broadcast_sd(wb);
      Unroll<NV>([&](auto vc) {
        next[vc] =
            _mm256_fnmadd_pd(Shift<1>(l[vc], l[vc + 1]), w0, _mm256_loadu_pd(col + B + 4 * vc));
      });
      next[NV - 1] = _mm256_blend_pd(zero, next[NV - 1], kTail);
    }
    Unroll<NV>([&](auto vc) {
      _mm256_storeu_pd(col + 4 * vc, l[vc]);
      _mm256_store_pd(wbuf[(j + 1) & 1] + 4 * vc, next[vc]);
    });
    // Columns j+1+c, c >= 1, rows j+2+c .. j+B: target[q] -= L(j+2+c+q, j) w_c, on the vectors
    // that hold the rows, in memory. Vector V of l shifted down by K = c+1 lanes is
    // Shift<K % 4> of vectors V + K / 4 and the next (zeros past the end), in registers.
    Unroll<B - 1>([&](auto cc) {
      constexpr int C = decltype(cc)::value + 1, K = C + 1;
      const __m256d wc = _mm256_broadcast_sd(wb + C);
      double* target = col + (C + 1) * B;
      constexpr int kVectors = (B - 1 - C + 3) / 4;
      Unroll<kVectors>([&](auto vc) {
        constexpr int V = decltype(vc)::value, Q = V + K / 4;
        const __m256d lk = Shift<K % 4>(l[Q], l[Q + 1]);
        _mm256_storeu_pd(target + 4 * V, _mm256_fnmadd_pd(lk, wc, _mm256_loadu_pd(target + 4 * V)));
      });
    });
    dj = _mm256_cvtsd_f64(dw[0]);
    // d_j+2 .. d_j+1+4V for the next column.
    Unroll<NV>([&](auto vc) {
      constexpr int V = decltype(vc)::value;
      if constexpr (V + 1 < NV)
        dw[V] = Shift<1>(dw[V], dw[V + 1]);
      else
        dw[V] = Shift<1>(dw[V], _mm256_broadcast_sd(d + j + 1 + 4 * NV));
    });
    Unroll<NV>([&](auto vc) { w[vc] = next[vc]; });
  }
  // Back to memory: column j (its B entries only), d_j .. d_j+4V.
  d[j] = dj;
  alignas(32) double tail[4 * NV];
  Unroll<NV>([&](auto vc) {
    _mm256_store_pd(tail + 4 * vc, w[vc]);
    _mm256_storeu_pd(d + j + 1 + 4 * vc, dw[vc]);
  });
  std::copy(tail, tail + B, band + static_cast<size_t>(j) * B);
  return j;
}

// The lanes t of vector V of a window of x starting at x[j - S] (S = j mod 4) that hold rows
// j+1+Skip .. j+B: L(j - S + 4V + t, j) = col[4V + t - S - 1] for Skip <= 4V + t - S - 1 < B.
constexpr int CoefficientMask(int b, int s, int v, int skip) {
  int mask = 0;
  for (int t = 0; t < 4; ++t) {
    const int r = 4 * v + t - s - 1;
    if (r >= skip && r < b) mask |= 1 << t;
  }
  return mask;
}

// Column j's coefficients for vector V of that window, zero outside rows j+1+Skip .. j+B. The
// whole-vector load reads the neighbouring columns' entries (inside the array for
// 1 <= j <= n-2) and masks them.
template <int B, int S, int V, int Skip = 0>
inline __attribute__((always_inline)) __m256d Coefficients(const double* col) {
  constexpr int kMask = CoefficientMask(B, S, V, Skip);
  const __m256d c = _mm256_loadu_pd(col + 4 * V - S - 1);
  return _mm256_blend_pd(_mm256_setzero_pd(), c, kMask);
}

// L y = x, columns 4 .. 4g-1 for the first g whose window would pass the end: the window
// x[4g .. 4g+4V+3] (V = ceil(B/4)) in registers; column j = 4g+S updates lanes S+1 .. S+B. Returns
// the first column not done. Expects columns 0 .. 3 done.
template <int B>
int ForwardFast(int n, const double* band, double* x) {
  constexpr int NV = (B + 3) / 4;
  int g = 1;
  if (4 * g + 4 * NV + 3 > n - 1) return 4;
  __m256d X[NV + 1];
  Unroll<NV + 1>([&](auto vc) {
    constexpr int v = decltype(vc)::value;
    X[v] = _mm256_loadu_pd(x + 4 * g + 4 * v);
  });
  for (;;) {
    Unroll<4>([&](auto sc) {
      constexpr int S = decltype(sc)::value;
      const double* col = band + static_cast<size_t>(4 * g + S) * B;
      const __m256d xj = Broadcast<S>(X[0]);
      Unroll<NV + 1>([&](auto vc) {
        constexpr int V = decltype(vc)::value;
        if constexpr (!(V == 0 && S == 3))
          X[V] = _mm256_fnmadd_pd(Coefficients<B, S, V>(col), xj, X[V]);
      });
    });
    _mm256_storeu_pd(x + 4 * g, X[0]);
    if (4 * (g + 1) + 4 * NV + 3 > n - 1) {
      Unroll<NV>([&](auto vc) {
        constexpr int v = decltype(vc)::value + 1;
        _mm256_storeu_pd(x + 4 * g + 4 * v, X[v]);
      });
      return 4 * (g + 1);
    }
    Unroll<NV>([&](auto vc) { X[decltype(vc)::value] = X[decltype(vc)::value + 1]; });
    ++g;
    X[NV] = _mm256_loadu_pd(x + 4 * g + 4 * NV);
  }
}

// L^T x = z, rows 4g+3 down to 4 for g = top .. 1, top the last group whose window
// x[4g .. 4g+4V+3] is inside x; expects the rows past it done (the generic kernel), and leaves
// rows 0 .. 3. Row j = 4g+S: x_j = z_j - sum_{r>=K} L(j+1+r, j) x_j+1+r (on vectors, from the
// window) - L(j+K, j) x_j+K - .. - L(j+1, j) x_j+1 (scalars, the K rows just computed, the
// newest last): the chain from a row to the next is one multiply-add, and the vector sum has K
// rows to come in: all of the band up to 12 (no vector sum), 8 past it (the fastest on this
// project's machines; bench/micro IterationPart/solve).
template <int B>
void BackwardFast(int top, const double* band, double* x) {
  constexpr int NV = (B + 3) / 4;
  constexpr int K = B <= 12 ? B : 8;
  __m256d Y[NV + 1];
  Unroll<NV + 1>([&](auto vc) { Y[vc] = _mm256_loadu_pd(x + 4 * top + 4 * vc); });
  double xs[K];  // x_j+1 .. x_j+K
  Unroll<K>([&](auto rc) { xs[rc] = x[4 * top + 4 + rc]; });
  for (int g = top; g >= 1; --g) {
    Unroll<4>([&](auto sc) {
      constexpr int S = 3 - decltype(sc)::value;
      const int j = 4 * g + S;
      const double* col = band + static_cast<size_t>(j) * B;
      // The vectors holding rows j+1+K .. j+B, the oldest first (the newest last in the chain).
      constexpr int kLow = (S + 1 + K) / 4;
      __m256d acc = _mm256_setzero_pd();
      Unroll<NV + 1 - kLow>([&](auto vc) {
        constexpr int V = NV - decltype(vc)::value;
        if constexpr (CoefficientMask(B, S, V, K) != 0)
          acc = _mm256_fmadd_pd(Coefficients<B, S, V, K>(col), Y[V], acc);
      });
      __m128d h = _mm_add_pd(_mm256_castpd256_pd128(acc), _mm256_extractf128_pd(acc, 1));
      h = _mm_add_sd(h, _mm_unpackhi_pd(h, h));
      double xj = x[j] - _mm_cvtsd_f64(h);
      Unroll<K>([&](auto rc) {
        constexpr int R = K - 1 - decltype(rc)::value;
        xj = std::fma(-col[R], xs[R], xj);
      });
      Y[0] = _mm256_blend_pd(Y[0], _mm256_set1_pd(xj), 1 << S);
      Unroll<K - 1>([&](auto rc) { xs[K - 1 - rc] = xs[K - 2 - rc]; });
      xs[0] = xj;
    });
    _mm256_storeu_pd(x + 4 * g, Y[0]);
    Unroll<NV>([&](auto vc) { Y[NV - vc] = Y[NV - 1 - vc]; });
    Y[0] = _mm256_loadu_pd(x + 4 * g - 4);
  }
}

template <int B>
void SolveFast(int n, const double* band, const double* d, double* x) {
  // L y = b
  ForwardGeneric(n, B, 0, std::min(n, 4), band, x);
  const int j = n > 4 ? ForwardFast<B>(n, band, x) : n;
  ForwardGeneric(n, B, j, n, band, x);
  // D z = y
  int i = 0;
  for (; i + 4 <= n; i += 4)
    _mm256_storeu_pd(x + i, _mm256_div_pd(_mm256_loadu_pd(x + i), _mm256_loadu_pd(d + i)));
  for (; i < n; ++i) x[i] /= d[i];
  // L^T x = z
  constexpr int NV = (B + 3) / 4;
  const int top = (n - 4 - 4 * NV) / 4;  // the last group with x[4g .. 4g+4V+3] inside x
  if (n - 4 - 4 * NV >= 0 && top >= 1) {
    BackwardGeneric(n, B, 4 * top + 4, n, band, x);
    BackwardFast<B>(top, band, x);
    BackwardGeneric(n, B, 0, 4, band, x);
  } else {
    BackwardGeneric(n, B, 0, n, band, x);
  }
}

// The half bandwidths with vectorised kernels: every one from 4 (a column's vectors then pass
// its end by less than a column) to 24 (a chain of beams: 11, and up to 11 plus a joint's
// coordinates, at most kMaxJointTangent = 4); the others run the generic kernels (each kernel
// is unrolled for its band: the compile time grows as b^2, and bands past 24 take a buffer path
// that only wider joints would use).
constexpr bool HasFastKernels(int b) { return b >= 4 && b <= kMaxFastBand; }

// A band of 3 mod 4 (7, 11, ..., 23) is stored with one more row, zero, so that a column is a
// whole number of 32-byte vectors: every vector of the factorisation then starts at a multiple
// of 32 bytes of the (aligned) band, and none crosses a cache line. With 11, perf annotate of
// FactorFast<11> had a store and a blend right after the loads of the updated columns as its
// hottest instructions (36 % and 16 % of its samples); the extra row adds no vector
// (ceil(b / 4) per column either way) and one column update per column, and the factor keeps it
// zero (no fill outside the band). Measured at n = 6144 on random bands (factorisation, fastest
// of 7): 7, 11, 15, 19, 23 padded as fast or faster; bands of 1 or 2 mod 4 padded to the next
// multiple were slower (5 -> 8, 9, 10 -> 12, 13, 14 -> 16 by 10-30 %), so they are not.
constexpr int PaddedBand(int b) { return HasFastKernels(b) && b % 4 == 3 ? b + 1 : b; }

struct FastKernels {
  int (*factor)(int, double*, double*);
  void (*solve)(int, const double*, const double*, double*);
};
template <int B>
constexpr FastKernels KernelsOf() {
  if constexpr (HasFastKernels(B) && PaddedBand(B) == B)  // a padded band never runs its own
    return {&FactorFast<B>, &SolveFast<B>};
  else
    return {nullptr, nullptr};
}
template <int... I>
constexpr auto MakeFastKernels(std::integer_sequence<int, I...>) {
  return std::array<FastKernels, sizeof...(I)>{KernelsOf<I>()...};
}
constexpr auto kFastKernels = MakeFastKernels(std::make_integer_sequence<int, kMaxFastBand + 1>{});

const FastKernels* FastKernelsFor(int b) {
  return b >= 0 && b <= kMaxFastBand && kFastKernels[b].factor ? &kFastKernels[b] : nullptr;
}

#endif  // JB_BANDED_LDLT_AVX2

}  // namespace

int BandedLdlt::StoredBand(int b) {
#ifdef JB_BANDED_LDLT_AVX2
  return PaddedBand(b);
#else
  return b;
#endif
}

int BandedLdlt::HalfBandwidth(PatternView lower) {
  int b = 0;
  for (int j = 0; j < lower.n; ++j)
    for (int k = lower.outer[j]; k < lower.outer[j + 1]; ++k) b = std::max(b, lower.inner[k] - j);
  return b;
}

void BandedLdlt::Analyze(PatternView lower) {
  n_ = lower.n;
  pattern_b_ = std::max(1, HalfBandwidth(lower));
  b_ = StoredBand(pattern_b_);
  band_.assign(static_cast<size_t>(n_) * b_, 0.0);
  d_.assign(n_, 0.0);
  work_.assign(b_, 0.0);
}

void BandedLdlt::ThrowOutsideTheBand() const {
  throw std::invalid_argument("BandedLdlt: an entry outside the band (or another size) of " +
                              std::to_string(n_) + " unknowns, half bandwidth " +
                              std::to_string(pattern_b_));
}

bool BandedLdlt::Factorize(const SparseMatrix& lower) {
  const double* values = lower.valuePtr();
  Fill(
      lower, [values](int k, int, int) { return values[k]; },
      [values](int k, int) { return values[k]; });
  return FactorizeInPlace();
}

void BandedLdlt::FillScaled(PatternView lower, const double* v, const double* s, double shift,
                            const double* w) {
  if (lower.n != n_) ThrowOutsideTheBand();
  auto off = [v, s](int k, int i, int j) { return s[i] * v[k] * s[j]; };
  auto diagonal = [v, s, shift, w](int k, int j) { return s[j] * v[k] * s[j] + shift * w[j]; };
#ifdef JB_BANDED_LDLT_AVX2
  if (b_ % 4 == 0) {
    // A chain's column: vector q holds rows j+1+4q .. j+4+4q, the lanes past the run m masked
    // (a masked-off lane is read as 0 and never faults, past the arrays' ends too), the column
    // stored whole (aligned: b_ a multiple of 4). The same products, in the same order, as off.
    const __m256i lane = _mm256_setr_epi64x(0, 1, 2, 3);
    for (int j = 0; j < n_; ++j) {
      const int begin = lower.outer[j], m = ChainRun(lower, j);
      if (m < 0) {
        FillColumn(lower, j, off, diagonal);
        continue;
      }
      d_[j] = diagonal(begin, j);
      double* col = band_.data() + static_cast<size_t>(j) * b_;
      const __m256d sj = _mm256_set1_pd(s[j]);
      const __m256i run = _mm256_set1_epi64x(m);
      for (int q = 0; 4 * q < b_; ++q) {
        const __m256i in_run =
            _mm256_cmpgt_epi64(run, _mm256_add_epi64(lane, _mm256_set1_epi64x(4 * q)));
        const __m256d si = _mm256_maskload_pd(s + j + 1 + 4 * q, in_run);
        const __m256d vi = _mm256_maskload_pd(v + begin + 1 + 4 * q, in_run);
        _mm256_store_pd(col + 4 * q, _mm256_mul_pd(_mm256_mul_pd(si, vi), sj));
      }
    }
    return;
  }
#endif
  for (int j = 0; j < n_; ++j) FillColumn(lower, j, off, diagonal);
}

bool BandedLdlt::FactorizeInPlace() {
  int j = 0;
#ifdef JB_BANDED_LDLT_AVX2
  if (const FastKernels* k = FastKernelsFor(b_)) j = k->factor(n_, band_.data(), d_.data());
#endif
  return FactorGeneric(n_, b_, j, band_.data(), d_.data(), work_.data());
}

void BandedLdlt::Solve(double* x) const {
#ifdef JB_BANDED_LDLT_AVX2
  if (const FastKernels* k = FastKernelsFor(b_)) {
    k->solve(n_, band_.data(), d_.data(), x);
    return;
  }
#endif
  ForwardGeneric(n_, b_, 0, n_, band_.data(), x);   // L y = b
  for (int j = 0; j < n_; ++j) x[j] /= d_[j];       // D z = y
  BackwardGeneric(n_, b_, 0, n_, band_.data(), x);  // L^T x = z
}

}  // namespace jb
