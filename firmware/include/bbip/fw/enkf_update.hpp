// The EnKF measurement update of each class's sub-ensemble (paper Sec. III-B, with the blending
// of Sec. III-C): x_j += p_c K_c (y + e_j - h(x_j)), e_j ~ N(0, R), K_c from the sub-ensemble.
#pragma once

#include <cstdint>

#include "bbip/blob/format.hpp"
#include "bbip/blob/verify.hpp"
#include "bbip/fw/basis.hpp"
#include "bbip/fw/ensemble.hpp"
#include "bbip/fw/gaussian.hpp"
#include "bbip/fw/lanes.hpp"
#include "bbip/fw/member_dots.hpp"
#include "bbip/fw/rng.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class EnkfUpdate {
  static constexpr int kDo = Shape::kMaxObserved;
  static constexpr int kPhase = blob::state::kPhase;
  using L = Lanes<Scalar>;
  using V = typename L::V;
  static constexpr int kLanes = L::kCount;
  static constexpr int kStride = Ensemble<Shape, Scalar>::kStride;
  static constexpr int kBlock = 32;  // members per block of the cross-covariance
  // SSE2 broadcasts a float in two instructions, so the cross-covariance broadcasts a block's HA
  // entries once into hb_. AVX and NEON broadcast from memory in one instruction (AVX-512 inside
  // the multiply), so they read H_ directly and keep hb_ out of the cache.
#if defined(__SSE2__) && !defined(__AVX__)
  static constexpr bool kBroadcastBlock = true;
#else
  static constexpr bool kBroadcastBlock = false;
#endif
  // The gains go a vector of members at a time. Where the vector is a block of member_dots.hpp
  // (four lanes or more), their inputs and outputs cross between the members' rows and the lanes
  // through its transposes; else (one or two lanes) lane by lane.
  static constexpr bool kGainBlocks = kLanes == kMemberLanes<Scalar>;

 public:
  void load(const Shape& sh, const blob::ModelView& view) {
    for (int i = 0; i < sh.observed(); ++i) {
      for (int j = 0; j < sh.observed(); ++j) {
        R_[i][j] = static_cast<Scalar>(
            view.measurement_noise(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)));
      }
    }
    cholesky_positive(R_, sh.observed(),
                      Lr_);  // for the perturbations (R: verified positive definite)
  }

  // Every member's basis values at its phase and predicted observations h(x_j); per class their
  // mean and the Cholesky factor of the innovation covariance S = HA^T HA / (n - 1) + R. False
  // when the numbers are broken.
  bool predict_observations(const Shape& sh, const Ensemble<Shape, Scalar>& ens,
                            const Basis<Shape, Scalar>& basis) {
    for (int c = 0; c < sh.classes(); ++c) {
      const int off = sh.offset(c);
      const int n = sh.members(c);
      Scalar* hmean = hmean_[c];
      basis.at_members(
          sh, n, [&](int j) { return ens.member(off + j)[kPhase]; }, phi_ + off, kPhiStride);
      // h(x_j), a block of members at a time (member_dots.hpp), then their sum over the members
      // in order, a row of observations at a time.
      using B = MemberBlock<Scalar>;
      constexpr int kK = B::kMembers;
      for (int j0 = 0; j0 < n; j0 += kK) {
        const int count = n - j0 < kK ? n - j0 : kK;
        const unsigned char* rows[kK];
        for (int k = 0; k < kK; ++k) {
          const Scalar* x = ens.member(off + j0 + (k < count ? k : 0));
          rows[k] =
              reinterpret_cast<const unsigned char*>(x + blob::state::weight(0, 0, sh.basis()));
        }
        typename B::V phi[Shape::kMaxBasis], h[kDo];
        for (int b = 0; b < sh.basis(); ++b)
          B::load(phi_ + b * kPhiStride + off + j0, phi[b]);
        member_dots<Scalar, Scalar>(sh.observed(), sh.basis(), rows, phi, h);
        member_rows<Scalar>(sh.observed(), count, h, H_[off + j0], L::padded(kDo));
      }
      row_sum(H_ + off, n, sh.observed(), hmean);
      Scalar Sm[kDo][kDo];
      centred_covariance(H_ + off, n, sh.observed(), hmean, R_, Sm);  // H_ rows become HA
      if (!cholesky_positive(Sm, sh.observed(), Ls_[c])) return false;
    }
    return true;
  }

  // The row length of the basis values: whole vectors of members past the last, in the width of
  // the vectors and of member_dots().
  static constexpr int kPhiStride = Shape::kMaxMembers + kMemberLanes<Scalar>;

  // Basis values at each member's phase (predict_observations()): member j's value b at
  // member_basis()[b * kPhiStride + j].
  const Scalar* member_basis() const {
    return phi_;
  }
  const Scalar (&measurement_noise() const)[kDo][kDo] {
    return R_;
  }

  // The update of class c's sub-ensemble with the gain scaled by its class probability p
  // (predict_observations() has run). False when a non-finite number appears; then nothing has
  // been written into the state.
  bool update(const Shape& sh, int c, const Scalar* y, Scalar p, Rng& rng,
              Ensemble<Shape, Scalar>& ens) {
    const int off = sh.offset(c);
    const int n = sh.members(c);
    const int ns = sh.state();
    const int no = sh.observed();
    const Scalar inv_n1 = Scalar(1) / static_cast<Scalar>(n - 1);
    const Scalar inv_n = Scalar(1) / static_cast<Scalar>(n);
    const Scalar* hmean = hmean_[c];
    const Scalar(&Ls)[kDo][kDo] = Ls_[c];
    // The state mean and the cross-covariance P[o][s] = sum_j HA[j][o] (x_j[s] - xmean[s]) /
    // (n - 1), a vector of state entries at a time with the nine sums of each in registers
    // (register blocking: every member row is read once per vector for all of them). The members
    // go in blocks whose HA entries are broadcast once into hb_, not once per vector; a block's
    // rows stay in the cache while it runs over the vectors, and the sums carry over from block
    // to block through P_. Each sum runs over the members in order, as it would one entry at a
    // time: the same bits on every SIMD width.
    const int vectors = (ns + kLanes - 1) / kLanes;
    ens.column_sums(off, n, 0, vectors * kLanes, xmean_);  // whole rows: padded with zeros
    for (int v = 0; v < vectors; ++v)
      L::store(xmean_ + v * kLanes, L::load(xmean_ + v * kLanes) * L::splat(inv_n));
    for (int j0 = 0; j0 < n; j0 += kBlock) {
      const int count = n - j0 < kBlock ? n - j0 : kBlock;
      for (int k = 0; k < count && kBroadcastBlock; ++k) {
        for (int o = 0; o < no; ++o)
          hb_[k][o] = L::splat(H_[off + j0 + k][o]);
      }
      for (int v = 0; v < vectors; ++v) {
        const int s0 = v * kLanes;
        const V xm = L::load(xmean_ + s0);
        V acc[kDo];
        for (int o = 0; o < no; ++o)
          acc[o] = j0 == 0 ? V{} : L::load(P_[o] + s0);
        BBIP_UNROLL_VECTORS
        for (int k = 0; k < count; ++k) {
          const V dx = L::load(ens.member(off + j0 + k) + s0) - xm;
          for (int o = 0; o < no; ++o)
            acc[o] += (kBroadcastBlock ? hb_[k][o] : L::splat(H_[off + j0 + k][o])) * dx;
        }
        for (int o = 0; o < no; ++o)
          L::store(P_[o] + s0, acc[o]);
      }
    }
    // Per member: g_j = p S^-1 (y + e_j - h_j) / (n - 1), then x_j += P^T g_j. The gains of a
    // vector of members at a time, each lane one member's operations in their order (the lanes
    // past the last member compute with the block's first member or zeros, and are not kept);
    // e_j are member j's next observed() normal draws.
    // The class's n x observed() draws, member by member, into G_'s rows (each read before the
    // gains overwrite it).
    rng.normals(G_, n * no);
    for (int j = n - 1; j > 0 && no < kDo; --j) {  // rows of kDo, from the last (no-op if equal)
      for (int o = no - 1; o >= 0; --o)
        G_[j * kDo + o] = G_[j * no + o];
    }
    const Scalar pc = p * inv_n1;
    for (int j0 = 0; j0 < n; j0 += kLanes) {
      const int count = n - j0 < kLanes ? n - j0 : kLanes;
      V e[kDo], h[kDo], g[kDo];
      if constexpr (kGainBlocks) {  // the members' draws and h through 4 x 4 transposes
        const unsigned char *er[kLanes], *hr[kLanes];
        for (int k = 0; k < kLanes; ++k) {
          const int j = j0 + (k < count ? k : 0);  // lanes past the last: not kept
          er[k] = reinterpret_cast<const unsigned char*>(G_ + j * kDo);
          hr[k] = reinterpret_cast<const unsigned char*>(H_[off + j]);
        }
        member_columns<Scalar>(no, er, e);
        member_columns<Scalar>(no, hr, h);
      } else {
        for (int o = 0; o < no; ++o) {
          Scalar ek[kLanes], hk[kLanes];
          for (int k = 0; k < kLanes; ++k) {
            ek[k] = k < count ? G_[(j0 + k) * kDo + o] : Scalar(0);
            hk[k] = k < count ? H_[off + j0 + k][o] : Scalar(0);
          }
          e[o] = L::load(ek);
          h[o] = L::load(hk);
        }
      }
      for (int o = 0; o < no; ++o) {
        V pert = V{};
        for (int m = 0; m <= o; ++m)
          pert += L::splat(Lr_[o][m]) * e[m];
        const V v = L::splat(y[o]) + pert - (h[o] + L::splat(hmean[o]));
        // Solve S g = v with S = Ls Ls^T: forward here, backward below.
        V acc = v;
        for (int m = 0; m < o; ++m)
          acc -= L::splat(Ls[o][m]) * g[m];
        g[o] = acc / L::splat(Ls[o][o]);
      }
      for (int o = no - 1; o >= 0; --o) {
        V acc = g[o];
        for (int m = o + 1; m < no; ++m)
          acc -= L::splat(Ls[m][o]) * g[m];
        g[o] = acc / L::splat(Ls[o][o]);
      }
      for (int o = 0; o < no; ++o)
        g[o] = g[o] * L::splat(pc);
      if constexpr (kGainBlocks) {
        member_rows<Scalar>(no, count, g, G_ + j0 * kDo, kDo);
      } else {
        for (int o = 0; o < no; ++o) {
          Scalar gk[kLanes];
          L::store(gk, g[o]);
          for (int k = 0; k < count; ++k)
            G_[(j0 + k) * kDo + o] = gk[k];
        }
      }
    }
    bool ok = all_finite(G_, n * kDo);  // rows past no hold zeros or draws: finite
    for (int o = 0; o < no; ++o)
      ok = all_finite(P_[o], ns) && ok;
    if (!ok) return false;
    // x_j += P^T g_j: the member's row several vectors at a time (kChains), its nine gains in
    // registers, each entry's terms added in the order of o.
    for (int j = 0; j < n; ++j) {
      Scalar* x = ens.member(off + j);
      V g[kDo];
      for (int o = 0; o < no; ++o)
        g[o] = L::splat(G_[j * kDo + o]);
      int v = 0;
      for (; v + kChains <= vectors; v += kChains)
        add_gains<kChains>(no, g, x, v * kLanes);
      if (kChains > 2 && v + 2 <= vectors) {
        add_gains<2>(no, g, x, v * kLanes);
        v += 2;
      }
      for (; v < vectors; ++v)
        add_gains<1>(no, g, x, v * kLanes);
      ens.bound(c, x);
    }
    return true;
  }

 private:
  // The member update's vectors side by side, each a chain of no dependent additions: four with
  // 256 or 512-bit vectors, so that the chains' latency overlaps (fewer instructions with AVX2,
  // docs/performance.md); two with SSE2's 16 registers; one without SIMD.
  static constexpr int kChains = kSimdBytes >= 32 ? 4 : kSimdBytes > 0 ? 2 : 1;

  // x[s0 .. s0 + U kLanes) += sum_o g[o] P_[o][the same entries], added in the order of o.
  template <int U>
  void add_gains(int no, const V (&g)[kDo], Scalar* x, int s0) const {
    V acc[U];
    for (int u = 0; u < U; ++u)
      acc[u] = L::load(x + s0 + u * kLanes);
    for (int o = 0; o < no; ++o) {
      for (int u = 0; u < U; ++u)
        acc[u] += g[o] * L::load(P_[o] + s0 + u * kLanes);
    }
    for (int u = 0; u < U; ++u)
      L::store(x + s0 + u * kLanes, acc[u]);
  }

  Scalar R_[kDo][kDo] = {};
  Scalar Lr_[kDo][kDo] = {};
  alignas(kVectorAlign<Scalar>) Scalar phi_[Shape::kMaxBasis * kPhiStride] = {};
  // Predicted observations, then their deviations HA; rows of whole vectors (centred_covariance).
  alignas(kVectorAlign<Scalar>) Scalar H_[Shape::kMaxMembers][L::padded(kDo)] = {};
  Scalar hmean_[Shape::kMaxClasses][kDo] = {};
  Scalar Ls_[Shape::kMaxClasses][kDo][kDo] = {};
  alignas(kVectorAlign<Scalar>)
      Scalar G_[Shape::kMaxClassMembers * kDo] = {};  // member j's gains (draws first) from j kDo
  alignas(kVectorAlign<Scalar>) Scalar P_[kDo][kStride] = {};
  alignas(kVectorAlign<Scalar>) Scalar xmean_[kStride] = {};
  V hb_[kBroadcastBlock ? kBlock : 1][kDo] = {};  // a block's HA entries, each broadcast
};

}  // namespace bbip::fw
