#include "bbip/host/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace bbip::host {

double segment_distance(const fw::Vec3<double>& p1, const fw::Vec3<double>& q1,
                        const fw::Vec3<double>& p2, const fw::Vec3<double>& q2) {
  constexpr double kEps = 1e-12;
  const fw::Vec3<double> d1 = q1 - p1;
  const fw::Vec3<double> d2 = q2 - p2;
  const fw::Vec3<double> r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  double s = 0.0;
  double t = 0.0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

}  // namespace bbip::host
