// Small dense linear algebra of the filter's Gaussians, over the leading n x n block of
// fixed-capacity arrays: Cholesky factor, log-likelihood, sample covariance, softmax numerators.
#pragma once

#include "bbip/detmath.hpp"
#include "bbip/fw/lanes.hpp"

namespace bbip::fw {

template <typename Scalar>
constexpr bool finite(Scalar v) {
  return v == v && v - v == Scalar(0);
}

// True when p[0..count) are all finite: v - v is +0 for a finite v and NaN for an infinite or NaN
// one, and a sum of +0s stays +0. A vector at a time (bbip/fw/lanes.hpp), without a branch per
// value.
template <typename Scalar>
bool all_finite(const Scalar* p, int count) {
  using L = Lanes<Scalar>;
  constexpr int kK = L::kCount;
  typename L::V acc{};
  int i = 0;
  for (; i + kK <= count; i += kK) {
    const typename L::V v = L::load(p + i);
    acc += v - v;
  }
  Scalar tail = Scalar(0);
  for (; i < count; ++i)
    tail += p[i] - p[i];
  Scalar lanes[kK];
  L::store(lanes, acc);
  for (int k = 0; k < kK; ++k)
    tail += lanes[k];
  return tail == Scalar(0);
}

template <typename Scalar>
constexpr Scalar clamp(Scalar v, Scalar lo, Scalar hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

// The lower Cholesky factor of the n x n matrix in `a`, in place: the lower triangle becomes L
// and the upper is zeroed; a[i][j] is any row-indexable storage (a 2-D array, or the verifier's
// flat workspace). A non-positive pivot gives a zero column. True when every pivot is positive
// and finite (false means the matrix is not positive definite or the numbers are broken). The
// one Cholesky of the firmware: the filter's and the blob verifier's.
template <typename Scalar, typename Rows>
bool cholesky_in_place(Rows& a, int n) {
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      Scalar s = a[i][j];
      for (int m = 0; m < j; ++m)
        s -= a[i][m] * a[j][m];
      if (i == j) {
        a[i][i] = s > Scalar(0) ? detmath::sqrt(s) : Scalar(0);
      } else {
        a[i][j] = a[j][j] > Scalar(0) ? s / a[j][j] : Scalar(0);
      }
    }
    for (int j = i + 1; j < n; ++j)
      a[i][j] = Scalar(0);
  }
  for (int o = 0; o < n; ++o) {
    if (!(a[o][o] > Scalar(0)) || !finite(a[o][o])) return false;
  }
  return true;
}

// The Cholesky factor of A into Lo; false as cholesky_in_place().
template <int N, typename Scalar>
bool cholesky_positive(const Scalar (&A)[N][N], int n, Scalar (&Lo)[N][N]) {
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      Lo[i][j] = A[i][j];
  }
  return cholesky_in_place<Scalar>(Lo, n);
}

// log N(y; mean, A) + n/2 log(2 pi), by the Cholesky factor of A; false when it cannot be
// factored or the result is not finite.
template <int N, typename Scalar>
bool gaussian_loglik(const Scalar (&A)[N][N], int n, const Scalar* mean, const Scalar* y,
                     Scalar* out) {
  Scalar Lo[N][N];
  if (!cholesky_positive(A, n, Lo)) return false;
  Scalar log_det = Scalar(0);
  Scalar u[N];
  Scalar quad = Scalar(0);
  for (int o = 0; o < n; ++o) {
    log_det += detmath::log(Lo[o][o]);
    Scalar acc = y[o] - mean[o];
    for (int k = 0; k < o; ++k)
      acc -= Lo[o][k] * u[k];
    u[o] = acc / Lo[o][o];
    quad += u[o] * u[o];
  }
  *out = Scalar(-0.5) * quad - log_det;
  return finite(*out);
}

// sum[o] = the sum of rows[j][o] over j < count in order, for o < n; rows of R, whole vectors.
template <int R, typename Scalar>
void row_sum(const Scalar (*rows)[R], int count, int n, Scalar* sum) {
  using L = Lanes<Scalar>;
  using V = typename L::V;
  constexpr int kK = L::kCount;
  static_assert(R % kK == 0, "rows of whole vectors");
  V acc[R / kK] = {};
  for (int j = 0; j < count; ++j) {
    for (int v = 0; v < R / kK; ++v)
      acc[v] += L::load(rows[j] + v * kK);
  }
  Scalar all[R];
  for (int v = 0; v < R / kK; ++v)
    L::store(all + v * kK, acc[v]);
  for (int o = 0; o < n; ++o)
    sum[o] = all[o];
}

// rows[0..count) hold samples of n values and `mean` their sum: makes `mean` the mean, the rows
// the deviations from it, and out = sum_j dev_j dev_j^T / (count - 1) + add (nothing added when
// add is null). Row a of the sum a vector of columns b <= a at a time (rows are R long, R whole
// vectors, bbip/fw/lanes.hpp), each entry summed over j in order: the bits of one entry at a time.
template <int R, int N, typename Scalar>
void centred_covariance(Scalar (*rows)[R], int count, int n, Scalar* mean, const Scalar (*add)[N],
                        Scalar (&out)[N][N]) {
  using L = Lanes<Scalar>;
  using V = typename L::V;
  constexpr int kK = L::kCount;
  static_assert(R % kK == 0 && R >= N, "rows of whole vectors");
  const Scalar inv_n1 = Scalar(1) / static_cast<Scalar>(count - 1);
  const Scalar inv_n = Scalar(1) / static_cast<Scalar>(count);
  for (int o = 0; o < n; ++o)
    mean[o] *= inv_n;
  Scalar padded_mean[R] = {};  // zero past n: the rows' padding stays as it is
  for (int o = 0; o < n; ++o)
    padded_mean[o] = mean[o];
  for (int j = 0; j < count; ++j) {
    for (int v = 0; v < R / kK; ++v)
      L::store(rows[j] + v * kK, L::load(rows[j] + v * kK) - L::load(padded_mean + v * kK));
  }
  // Rows a0 .. a0 + kGroup - 1 of the sum in one pass over the samples: each sample's vectors
  // are loaded once for the group, and the group's sums are independent chains.
  constexpr int kGroup = 3;
  constexpr int kRowVectors = R / kK;
  for (int a0 = 0; a0 < n; a0 += kGroup) {
    V acc[kGroup][kRowVectors];
    for (int g = 0; g < kGroup; ++g) {
      for (int v = 0; v < kRowVectors; ++v)
        acc[g][v] = V{};
    }
    const int last = (a0 + kGroup < n ? a0 + kGroup : n) - 1;  // the group's last row
    for (int j = 0; j < count; ++j) {
      V row[kRowVectors];
      for (int v = 0; v < kRowVectors; ++v)
        row[v] = v <= last / kK ? L::load(rows[j] + v * kK) : V{};
      for (int g = 0; g < kGroup; ++g) {
        const int a = a0 + g;
        if (a >= n) break;
        const V ra = L::splat(rows[j][a]);
        for (int v = 0; v <= a / kK; ++v)  // columns 0..a
          acc[g][v] += ra * row[v];
      }
    }
    for (int g = 0; g < kGroup && a0 + g < n; ++g) {
      const int a = a0 + g;
      for (int v = 0; v <= a / kK; ++v) {
        Scalar sums[kK];
        L::store(sums, acc[g][v]);
        for (int k = 0; k < kK && v * kK + k <= a; ++k) {
          const int b = v * kK + k;
          out[a][b] = add != nullptr ? sums[k] * inv_n1 + add[a][b] : sums[k] * inv_n1;
          out[b][a] = out[a][b];
        }
      }
    }
  }
}

// e[h] = exp(lg[h] - max lg) for h < n, and their sum (>= 1): the softmax numerators.
template <typename Scalar>
Scalar shifted_exp(const Scalar* lg, int n, Scalar* e) {
  Scalar top = lg[0];
  for (int h = 1; h < n; ++h)
    top = lg[h] > top ? lg[h] : top;
  Scalar sum = Scalar(0);
  for (int h = 0; h < n; ++h) {
    e[h] = detmath::exp(lg[h] - top);
    sum += e[h];
  }
  return sum;
}

}  // namespace bbip::fw
