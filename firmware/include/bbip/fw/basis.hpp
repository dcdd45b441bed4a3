// The Gaussian basis of the interaction primitives: phi_b(phase) = exp(-(phase - c_b)^2 / 2w),
// centres c_b and width w from the blob's BASE section (paper Sec. III-A).
#pragma once

#include <cstdint>

#include "bbip/blob/verify.hpp"
#include "bbip/detmath.hpp"
#include "bbip/fw/lanes.hpp"

namespace bbip::fw {

// One basis function's value at `phase`: exp(-(phase - centre)^2 x inv_two_width), with
// inv_two_width = 1 / 2w. The one basis function of the project: the filter's (float, one phase
// or a vector of them) and the trainer's basis fit (double, host_tools/src/train.cpp).
template <typename V, typename Scalar>
V gaussian_basis(V phase, Scalar centre, Scalar inv_two_width) {
  using L = detmath::detail::Lane<V>;
  const V d = phase - L::splat(centre);
  return detmath::exp(-(d * d) * L::splat(inv_two_width));
}

template <typename Shape, typename Scalar>
class Basis {
 public:
  void load(const Shape& sh, const blob::ModelView& view) {
    for (int b = 0; b < sh.basis(); ++b)
      centre_[b] = static_cast<Scalar>(view.basis[static_cast<std::uint32_t>(b)]);
    inv_two_width_ =
        Scalar(1) /
        (Scalar(2) * static_cast<Scalar>(view.basis[static_cast<std::uint32_t>(sh.basis())]));
  }

  // phi[0..basis()) at `phase`.
  void at(const Shape& sh, Scalar phase, Scalar* phi) const {
    for (int b = 0; b < sh.basis(); ++b)
      phi[b] = gaussian_basis(phase, centre_[b], inv_two_width_);
  }

  // phi[b * stride + j] at phase_of(j) for b < basis(), j < n: basis function by basis function,
  // a vector of members at a time, whole vectors stored (the lanes past n compute phase 0, so
  // stride >= n rounded up to whole vectors): the bits of at() for each member.
  template <typename PhaseOf>
  void at_members(const Shape& sh, int n, const PhaseOf& phase_of, Scalar* phi, int stride) const {
    using L = Lanes<Scalar>;
    constexpr int kK = L::kCount;
    for (int j0 = 0; j0 < n; j0 += kK) {
      Scalar ph[kK];
      for (int k = 0; k < kK; ++k)
        ph[k] = j0 + k < n ? phase_of(j0 + k) : Scalar(0);
      const typename L::V phase = L::load(ph);
      for (int b = 0; b < sh.basis(); ++b)
        L::store(phi + b * stride + j0, gaussian_basis(phase, centre_[b], inv_two_width_));
    }
  }

 private:
  Scalar centre_[Shape::kMaxBasis] = {};
  Scalar inv_two_width_ = Scalar(0);
};

}  // namespace bbip::fw
