// The EnKF measurement update of each class's sub-ensemble (paper Sec. III-B, with the blending
// of Sec. III-C): x_j += p_c K_c (y + e_j - h(x_j)), e_j ~ N(0, R), K_c from the sub-ensemble.
#pragma once

#include <cstdint>

#include "bbip/blob/format.hpp"
#include "bbip/blob/verify.hpp"
#include "bbip/fw/basis.hpp"
#include "bbip/fw/ensemble.hpp"
#include "bbip/fw/gaussian.hpp"
#include "bbip/fw/rng.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class EnkfUpdate {
  static constexpr int kDo = Shape::kMaxObserved;
  static constexpr int kPhase = blob::state::kPhase;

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
      for (int o = 0; o < sh.observed(); ++o)
        hmean[o] = Scalar(0);
      for (int j = 0; j < n; ++j) {
        const Scalar* x = ens.member(off + j);
        Scalar* phi = phi_[off + j];
        basis.at(sh, x[kPhase], phi);
        for (int o = 0; o < sh.observed(); ++o) {
          const Scalar* w = x + blob::state::weight(o, 0, sh.basis());
          Scalar acc = Scalar(0);
          for (int b = 0; b < sh.basis(); ++b)
            acc += phi[b] * w[b];
          H_[off + j][o] = acc;
          hmean[o] += acc;
        }
      }
      Scalar Sm[kDo][kDo];
      centred_covariance(H_ + off, n, sh.observed(), hmean, R_, Sm);  // H_ rows become HA
      if (!cholesky_positive(Sm, sh.observed(), Ls_[c])) return false;
    }
    return true;
  }

  // Basis values at member j's phase (predict_observations()).
  const Scalar* member_basis(int j) const { return phi_[j]; }
  const Scalar (&measurement_noise() const)[kDo][kDo] { return R_; }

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
    for (int s = 0; s < ns; ++s)
      xmean_[s] = Scalar(0);
    for (int j = 0; j < n; ++j) {
      const Scalar* __restrict x = ens.member(off + j);
      Scalar* __restrict xm = xmean_;
      for (int s = 0; s < ns; ++s)
        xm[s] += x[s];
    }
    for (int s = 0; s < ns; ++s)
      xmean_[s] *= inv_n;
    // Cross-covariance P[o][s] = sum_j HA[j][o] (x_j[s] - xmean[s]) / (n - 1), member-major.
    for (int o = 0; o < no; ++o) {
      for (int s = 0; s < ns; ++s)
        P_[o][s] = Scalar(0);
    }
    // (__restrict: the rows do not alias, so the compiler vectorises across s; every sum keeps
    // its serial order over members, so the result is the same on every SIMD width.)
    for (int j = 0; j < n; ++j) {
      const Scalar* __restrict x = ens.member(off + j);
      const Scalar* __restrict xm = xmean_;
      Scalar* __restrict dx = dx_;
      for (int s = 0; s < ns; ++s)
        dx[s] = x[s] - xm[s];
      for (int o = 0; o < no; ++o) {
        const Scalar h = H_[off + j][o];
        Scalar* __restrict pr = P_[o];
        for (int s = 0; s < ns; ++s)
          pr[s] += h * dx[s];
      }
    }
    // Per member: g_j = p S^-1 (y + e_j - h_j) / (n - 1), then x_j += P^T g_j.
    const Scalar pc = p * inv_n1;
    bool ok = true;
    for (int j = 0; j < n; ++j) {
      Scalar e[kDo];
      for (int o = 0; o < no; ++o)
        e[o] = rng.template normal<Scalar>();
      Scalar v[kDo];
      for (int o = 0; o < no; ++o) {
        Scalar pert = Scalar(0);
        for (int m = 0; m <= o; ++m)
          pert += Lr_[o][m] * e[m];
        v[o] = y[o] + pert - (H_[off + j][o] + hmean[o]);
      }
      // Solve S g = v with S = Ls Ls^T.
      for (int o = 0; o < no; ++o) {
        Scalar acc = v[o];
        for (int m = 0; m < o; ++m)
          acc -= Ls[o][m] * G_[j][m];
        G_[j][o] = acc / Ls[o][o];
      }
      for (int o = no - 1; o >= 0; --o) {
        Scalar acc = G_[j][o];
        for (int m = o + 1; m < no; ++m)
          acc -= Ls[m][o] * G_[j][m];
        G_[j][o] = acc / Ls[o][o];
      }
      for (int o = 0; o < no; ++o) {
        G_[j][o] *= pc;
        ok = ok && finite(G_[j][o]);
      }
    }
    for (int o = 0; o < no && ok; ++o) {
      for (int s = 0; s < ns; ++s)
        ok = ok && finite(P_[o][s]);
    }
    if (!ok) return false;
    for (int j = 0; j < n; ++j) {
      Scalar* __restrict x = ens.member(off + j);
      for (int o = 0; o < no; ++o) {
        const Scalar g = G_[j][o];
        const Scalar* __restrict pr = P_[o];
        for (int s = 0; s < ns; ++s)
          x[s] += g * pr[s];
      }
      ens.bound(c, x);
    }
    return true;
  }

 private:
  Scalar R_[kDo][kDo] = {};
  Scalar Lr_[kDo][kDo] = {};
  Scalar phi_[Shape::kMaxMembers][Shape::kMaxBasis] = {};
  Scalar H_[Shape::kMaxMembers][kDo] = {};  // predicted observations, then their deviations HA
  Scalar hmean_[Shape::kMaxClasses][kDo] = {};
  Scalar Ls_[Shape::kMaxClasses][kDo][kDo] = {};
  Scalar G_[Shape::kMaxClassMembers][kDo] = {};  // gains
  Scalar P_[kDo][Shape::kMaxState] = {};
  Scalar xmean_[Shape::kMaxState] = {};
  Scalar dx_[Shape::kMaxState] = {};
};

}  // namespace bbip::fw
