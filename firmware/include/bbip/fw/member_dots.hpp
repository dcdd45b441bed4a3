// The members' basis values against their weights, four members side by side: the predicted
// observations h(x_j) (enkf_update.hpp) and the demo observations of the prior predictive
// (prior_predictive.hpp). For member j and DoF o, sum_b phi_j[b] w_j[o nb + b], the sum over b in
// order from zero as one member at a time would: the same bits on every target and width
// (docs/performance.md, "Speed"). A member's weights are a row; four rows are read four weights
// at a time and transposed (4 x 4), so that each lane is one member.
#pragma once

#include <cstring>
#include <type_traits>

namespace bbip::fw {

template <typename Scalar>
struct MemberQuad {
  typedef Scalar V __attribute__((vector_size(4 * sizeof(Scalar))));

  // Loads and stores through references: a quad of doubles is 32 bytes, which SSE2 would pass
  // by value under another ABI than AVX.
  static void load(const Scalar* p, V& v) { std::memcpy(&v, p, sizeof v); }
  static void store(Scalar* p, const V& v) { std::memcpy(p, &v, sizeof v); }

  // Four W from the bytes at p (any alignment: the blob is read in place), as Scalar.
  template <typename W>
  static void load_as(const unsigned char* p, V& v) {
    typedef W WV __attribute__((vector_size(4 * sizeof(W))));
    WV w;
    std::memcpy(&w, p, sizeof w);
    if constexpr (std::is_same_v<W, Scalar>) {
      v = w;
    } else {
      v = __builtin_convertvector(w, V);
    }
  }
  template <typename W>
  static Scalar one_as(const unsigned char* p) {
    W w;
    std::memcpy(&w, p, sizeof w);
    return static_cast<Scalar>(w);
  }

  // r[i][k] becomes r[k][i].
  static void transpose(V (&r)[4]) {
    const V t0 = __builtin_shufflevector(r[0], r[1], 0, 4, 1, 5);
    const V t1 = __builtin_shufflevector(r[0], r[1], 2, 6, 3, 7);
    const V t2 = __builtin_shufflevector(r[2], r[3], 0, 4, 1, 5);
    const V t3 = __builtin_shufflevector(r[2], r[3], 2, 6, 3, 7);
    r[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
    r[1] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    r[2] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    r[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
  }
};

// out[o][k] = sum_b phi[b][k] w_k[o nb + b] for o < no, b < nb, k < 4. phi[b] holds the four
// members' basis values b; rows[k] points at the bytes of member k's weights w_k, each a W
// (repeat a row where fewer than four members remain: its lanes are then not used).
template <typename Scalar, typename W>
void member_dots(int no, int nb, const unsigned char* const (&rows)[4],
                 const typename MemberQuad<Scalar>::V* phi, typename MemberQuad<Scalar>::V* out) {
  using Q = MemberQuad<Scalar>;
  using V = typename Q::V;
  constexpr int kW = static_cast<int>(sizeof(W));
  for (int o = 0; o < no; ++o) {
    V acc = V{};
    int b = 0;
    for (; b + 4 <= nb; b += 4) {
      V w[4];
      const int at = (o * nb + b) * kW;  // bytes
      for (int k = 0; k < 4; ++k)
        Q::template load_as<W>(rows[k] + at, w[k]);
      Q::transpose(w);  // w[i]: the four members' weight b + i
      for (int i = 0; i < 4; ++i)
        acc += phi[b + i] * w[i];
    }
    for (; b < nb; ++b) {
      const int at = (o * nb + b) * kW;
      const V w = {Q::template one_as<W>(rows[0] + at), Q::template one_as<W>(rows[1] + at),
                   Q::template one_as<W>(rows[2] + at), Q::template one_as<W>(rows[3] + at)};
      acc += phi[b] * w;
    }
    out[o] = acc;
  }
}

// rows[k][0..no) = out[0..no)[k] for k < count (the members' rows from the lanes).
template <typename Scalar, int N>
void member_rows(int no, int count, const typename MemberQuad<Scalar>::V* out, Scalar (*rows)[N]) {
  using Q = MemberQuad<Scalar>;
  using V = typename Q::V;
  int o = 0;
  for (; o + 4 <= no && count == 4; o += 4) {
    V r[4] = {out[o], out[o + 1], out[o + 2], out[o + 3]};
    Q::transpose(r);  // r[k]: member k's o .. o + 3
    for (int k = 0; k < 4; ++k)
      Q::store(rows[k] + o, r[k]);
  }
  for (; o < no; ++o) {
    for (int k = 0; k < count; ++k)
      rows[k][o] = out[o][k];
  }
}

}  // namespace bbip::fw
