// The Gaussian basis of the interaction primitives: phi_b(phase) = exp(-(phase - c_b)^2 / 2w),
// centres c_b and width w from the blob's BASE section (paper Sec. III-A).
#pragma once

#include <cstdint>

#include "bbip/blob/verify.hpp"
#include "bbip/detmath.hpp"

namespace bbip::fw {

// One basis function's value at `phase`: exp(-(phase - centre)^2 x inv_two_width), with
// inv_two_width = 1 / 2w. The one basis function of the project: the filter's (float) and the
// trainer's basis fit (double, host_tools/src/train.cpp).
template <typename Scalar>
Scalar gaussian_basis(Scalar phase, Scalar centre, Scalar inv_two_width) {
  const Scalar d = phase - centre;
  return detmath::exp(-(d * d) * inv_two_width);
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

 private:
  Scalar centre_[Shape::kMaxBasis] = {};
  Scalar inv_two_width_ = Scalar(0);
};

}  // namespace bbip::fw
