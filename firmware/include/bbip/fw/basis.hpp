// The Gaussian basis of the interaction primitives: phi_b(phase) = exp(-(phase - c_b)^2 / 2w),
// centres c_b and width w from the blob's BASE section (paper Sec. III-A).
#pragma once

#include <cstdint>

#include "bbip/blob/verify.hpp"
#include "bbip/detmath.hpp"

namespace bbip::fw {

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
    for (int b = 0; b < sh.basis(); ++b) {
      const Scalar d = phase - centre_[b];
      phi[b] = detmath::exp(-(d * d) * inv_two_width_);
    }
  }

 private:
  Scalar centre_[Shape::kMaxBasis] = {};
  Scalar inv_two_width_ = Scalar(0);
};

}  // namespace bbip::fw
