// The members' basis values against their weights, a vector of members side by side: the
// predicted observations h(x_j) (enkf_update.hpp) and the demo observations of the prior
// predictive (prior_predictive.hpp). For member j and DoF o, sum_b phi_j[b] w_j[o nb + b], the sum
// over b in order from zero as one member at a time would: the same bits on every target and
// width (docs/performance.md, "Speed"). A member's weights are a row. The rows of a block of
// members are read four weights at a time, four rows into each group of four lanes, and
// transposed 4 x 4 within each group, so that each lane is one member.
#pragma once

#include <cstring>
#include <type_traits>
#include <utility>

#include "bbip/fw/lanes.hpp"

namespace bbip::fw {

// Members per block: the target's vector of Scalar, and at least four (a 4 x 4 transpose; on a
// target without SIMD GCC turns the four lanes into scalar code).
template <typename Scalar>
inline constexpr int kMemberLanes = Lanes<Scalar>::kCount > 4 ? Lanes<Scalar>::kCount : 4;

template <typename Scalar, int K = kMemberLanes<Scalar>>
struct MemberBlock {
  static_assert(K == 4 || K == 8 || K == 16, "groups of four lanes, one to four of them");
  static constexpr int kMembers = K;
  typedef Scalar V __attribute__((vector_size(K * sizeof(Scalar))));
  typedef Scalar Quad __attribute__((vector_size(4 * sizeof(Scalar))));

  // Vectors go through references: a quad of doubles is 32 bytes, which SSE2 would pass by value
  // under another ABI than AVX.
  static void load(const Scalar* p, V& v) { std::memcpy(&v, p, sizeof v); }
  static void splat(Scalar s, V& v) { splat(s, v, std::make_integer_sequence<int, K>{}); }

  // r[i], lanes 4g .. 4g + 3: four W from the bytes at rows[4g + i] + at (any alignment: the blob
  // is read in place), as Scalar.
  template <typename W>
  static void load_rows(const unsigned char* const (&rows)[K], int at, V (&r)[4]) {
    for (int i = 0; i < 4; ++i) {
      if constexpr (K == 4) {  // no copy (on a target without SIMD the vectors are in memory)
        load_as<W>(rows[i] + at, r[i]);
      } else {
        Quad q[K / 4];
        for (int g = 0; g < K / 4; ++g)
          load_as<W>(rows[4 * g + i] + at, q[g]);
        join(q, r[i]);
      }
    }
  }
  // One W from the bytes at rows[k] + at in lane k.
  template <typename W>
  static void load_one(const unsigned char* const (&rows)[K], int at, V& v) {
    load_one<W>(rows, at, v, std::make_integer_sequence<int, K>{});
  }

  // In each group of four lanes, r[i][4g + k] becomes r[k][4g + i].
  static void transpose(V (&r)[4]) {
    constexpr auto all = std::make_integer_sequence<int, K>{};
    V t0, t1, t2, t3;
    shuffle<kUnpack, 0>(r[0], r[1], t0, all);
    shuffle<kUnpack, 2>(r[0], r[1], t1, all);
    shuffle<kUnpack, 0>(r[2], r[3], t2, all);
    shuffle<kUnpack, 2>(r[2], r[3], t3, all);
    shuffle<kPairs, 0>(t0, t2, r[0], all);
    shuffle<kPairs, 2>(t0, t2, r[1], all);
    shuffle<kPairs, 0>(t1, t3, r[2], all);
    shuffle<kPairs, 2>(t1, t3, r[3], all);
  }

  // Lanes 4g .. 4g + 3 of v to row 4g + i from entry at, for each group g (rows `stride` apart).
  static void store_groups(const V& v, int i, Scalar* rows, int stride, int at) {
    store_groups(v, i, rows, stride, at, std::make_integer_sequence<int, K / 4>{});
  }

 private:
  enum Pattern { kUnpack, kPairs };
  // Lane i of the shuffle of a and b (lanes K + i: b's), in the group of four of lane i: for
  // kUnpack a[s], b[s], a[s + 1], b[s + 1]; for kPairs a[s], a[s + 1], b[s], b[s + 1].
  static constexpr int lane(Pattern p, int s, int i) {
    const int base = 4 * (i / 4) + s;
    return p == kUnpack ? base + (i % 4) / 2 + (i % 2) * K : base + i % 2 + (i % 4) / 2 * K;
  }
  template <Pattern P, int S, int... I>
  static void shuffle(const V& a, const V& b, V& out, std::integer_sequence<int, I...>) {
    out = __builtin_shufflevector(a, b, lane(P, S, I)...);
  }

  template <int... I>
  static void splat(Scalar s, V& v, std::integer_sequence<int, I...>) {
    v = V{(static_cast<void>(I), s)...};
  }
  template <typename W>
  static void load_as(const unsigned char* p, Quad& q) {
    typedef W WQ __attribute__((vector_size(4 * sizeof(W))));
    WQ w;
    std::memcpy(&w, p, sizeof w);
    if constexpr (std::is_same_v<W, Scalar>) {
      q = w;
    } else {
      q = __builtin_convertvector(w, Quad);
    }
  }
  template <typename W>
  static Scalar one_as(const unsigned char* p) {
    W w;
    std::memcpy(&w, p, sizeof w);
    return static_cast<Scalar>(w);
  }
  template <typename W, int... I>
  static void load_one(const unsigned char* const (&rows)[K], int at, V& v,
                       std::integer_sequence<int, I...>) {
    v = V{one_as<W>(rows[I] + at)...};
  }

  // The quads side by side, q[0] in lanes 0 .. 3.
  static void join(const Quad (&q)[K / 4], V& v) {
    if constexpr (K == 8) {
      v = __builtin_shufflevector(q[0], q[1], 0, 1, 2, 3, 4, 5, 6, 7);
    } else {
      typedef Scalar Eight __attribute__((vector_size(8 * sizeof(Scalar))));
      const Eight lo = __builtin_shufflevector(q[0], q[1], 0, 1, 2, 3, 4, 5, 6, 7);
      const Eight hi = __builtin_shufflevector(q[2], q[3], 0, 1, 2, 3, 4, 5, 6, 7);
      v = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    }
  }
  template <int G>
  static void group(const V& v, Quad& q) {
    q = __builtin_shufflevector(v, v, 4 * G, 4 * G + 1, 4 * G + 2, 4 * G + 3);
  }
  template <int... G>
  static void store_groups(const V& v, int i, Scalar* rows, int stride, int at,
                           std::integer_sequence<int, G...>) {
    if constexpr (K == 4) {
      std::memcpy(rows + i * stride + at, &v, sizeof v);
    } else {
      Quad q[K / 4];
      (group<G>(v, q[G]), ...);
      (std::memcpy(rows + (4 * G + i) * stride + at, &q[G], sizeof(Quad)), ...);
    }
  }
};

// out[o][k] = sum_b phi[b][k] w_k[o nb + b] for o < no, b < nb, k < K. phi[b] holds the block's
// members' basis values b; rows[k] points at the bytes of member k's weights w_k, each a W
// (repeat a row where fewer than K members remain: its lanes are then not used).
template <typename Scalar, typename W, int K = kMemberLanes<Scalar>>
void member_dots(int no, int nb, const unsigned char* const (&rows)[K],
                 const typename MemberBlock<Scalar, K>::V* phi,
                 typename MemberBlock<Scalar, K>::V* out) {
  using B = MemberBlock<Scalar, K>;
  using V = typename B::V;
  constexpr int kW = static_cast<int>(sizeof(W));
  for (int o = 0; o < no; ++o) {
    V acc = V{};
    int b = 0;
    for (; b + 4 <= nb; b += 4) {
      V w[4];
      B::template load_rows<W>(rows, (o * nb + b) * kW, w);
      B::transpose(w);  // w[i]: the members' weight b + i
      for (int i = 0; i < 4; ++i)
        acc += phi[b + i] * w[i];
    }
    for (; b < nb; ++b) {
      V w;
      B::template load_one<W>(rows, (o * nb + b) * kW, w);
      acc += phi[b] * w;
    }
    out[o] = acc;
  }
}

// Row k's entries 0 .. no - 1 = out[0 .. no)[k] for k < count: the members' rows from the lanes
// (rows `stride` entries apart from `rows`).
template <typename Scalar, int K = kMemberLanes<Scalar>>
void member_rows(int no, int count, const typename MemberBlock<Scalar, K>::V* out, Scalar* rows,
                 int stride) {
  using B = MemberBlock<Scalar, K>;
  using V = typename B::V;
  int o = 0;
  for (; o + 4 <= no && count == K; o += 4) {
    V r[4] = {out[o], out[o + 1], out[o + 2], out[o + 3]};
    B::transpose(r);  // r[i], lanes 4g .. 4g + 3: member 4g + i's o .. o + 3
    for (int i = 0; i < 4; ++i)
      B::store_groups(r[i], i, rows, stride, o);
  }
  for (; o < no; ++o) {
    for (int k = 0; k < count; ++k)
      rows[k * stride + o] = out[o][k];
  }
}

// out[o][k] = entry o of the Scalars at rows[k] (any alignment) for o < no: the members' columns
// in the lanes, the inverse of member_rows().
template <typename Scalar, int K = kMemberLanes<Scalar>>
void member_columns(int no, const unsigned char* const (&rows)[K],
                    typename MemberBlock<Scalar, K>::V* out) {
  using B = MemberBlock<Scalar, K>;
  using V = typename B::V;
  constexpr int kS = static_cast<int>(sizeof(Scalar));
  int o = 0;
  for (; o + 4 <= no; o += 4) {
    V r[4];
    B::template load_rows<Scalar>(rows, o * kS, r);
    B::transpose(r);  // r[i]: the members' entry o + i
    for (int i = 0; i < 4; ++i)
      out[o + i] = r[i];
  }
  for (; o < no; ++o)
    B::template load_one<Scalar>(rows, o * kS, out[o]);
}

}  // namespace bbip::fw
