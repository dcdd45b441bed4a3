#include "bbip/host/outliers.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace bbip::host {
namespace {

// A demo's observed and controlled DoFs at `points` evenly spaced times (linear interpolation).
Eigen::MatrixXd resample(const Demo& d, int points) {
  const Eigen::Index n = static_cast<Eigen::Index>(d.frames());
  const Eigen::Index D = d.observed.cols() + d.controlled.cols();
  Eigen::MatrixXd all(n, D);
  all << d.observed, d.controlled;
  Eigen::MatrixXd out(points, D);
  for (int i = 0; i < points; ++i) {
    const double x = static_cast<double>(i) / (points - 1) * static_cast<double>(n - 1);
    const auto i0 = static_cast<Eigen::Index>(std::floor(x));
    const Eigen::Index i1 = std::min(i0 + 1, n - 1);
    const double f = x - static_cast<double>(i0);
    out.row(i) = (1.0 - f) * all.row(i0) + f * all.row(i1);
  }
  return out;
}

// Regularised incomplete beta I_x(a, b) (continued fraction, Lentz; bounded iterations).
double beta_cf(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return h;
}

double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double bt = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                             a * std::log(x) + b * std::log(1.0 - x));
  if (x < (a + 1.0) / (a + b + 2.0)) return bt * beta_cf(a, b, x) / a;
  return 1.0 - bt * beta_cf(b, a, 1.0 - x) / b;
}

// P(|T| > x) for Student's t with nu degrees of freedom.
double t_two_sided_tail(double x, double nu) {
  return incomplete_beta(nu / 2.0, 0.5, nu / (nu + x * x));
}

}  // namespace

double outlier_threshold(double sigma, std::size_t n, std::size_t dofs) {
  // A new demo compared with the mean and sd of k = n - 1 others: (x - mean) / (sd sqrt(1 + 1/k))
  // is Student-t with k - 1 degrees of freedom. Keep the Gaussian rule's false-alarm rate, shared
  // among the DoFs.
  const double p =
      std::erfc(sigma / std::sqrt(2.0)) / static_cast<double>(std::max<std::size_t>(1, dofs));
  const double k = static_cast<double>(n - 1);
  const double nu = k - 1.0;
  double lo = 0.0, hi = 1e7;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (t_two_sided_tail(mid, nu) > p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi) * std::sqrt(1.0 + 1.0 / k);
}

std::vector<std::size_t> find_outliers(const std::vector<const Demo*>& demos, double sigma,
                                       std::vector<OutlierReason>* why) {
  std::vector<std::size_t> out;
  const std::size_t n = demos.size();
  if (sigma <= 0.0 || n < 3) return out;
  const auto dofs =
      static_cast<std::size_t>(demos[0]->observed.cols() + demos[0]->controlled.cols());
  const double threshold = outlier_threshold(sigma, n, dofs);
  std::size_t longest = 0;
  for (const auto* d : demos)
    longest = std::max(longest, d->frames());
  const int points = static_cast<int>(std::clamp<std::size_t>(longest, 100, 250));
  const auto P = static_cast<Eigen::Index>(points);
  // How far a demo may be early or late: 15 % of its duration.
  const Eigen::Index shift = std::max<Eigen::Index>(1, (15 * P + 50) / 100);
  const Eigen::Index half = std::max<Eigen::Index>(1, (10 * P + 50) / 100);
  std::vector<Eigen::MatrixXd> r;
  r.reserve(n);
  for (const auto* d : demos)
    r.push_back(resample(*d, points));
  const Eigen::Index D = r[0].cols();
  const Eigen::Index n_obs = demos[0]->observed.cols();
  const Eigen::Index group_start[2] = {0, n_obs};
  const Eigen::Index group_end[2] = {n_obs, D};

  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(P, D);
  Eigen::MatrixXd sq = sum;
  for (const auto& m : r) {
    sum += m;
    sq += m.cwiseProduct(m);
  }
  const double k = static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    // The other demos' mean and sd at each point of normalised time.
    const Eigen::MatrixXd mean = (sum - r[i]) / k;
    const Eigen::MatrixXd sd =
        (((sq - r[i].cwiseProduct(r[i])) / k - mean.cwiseProduct(mean)).cwiseMax(0.0) *
         (k / (k - 1.0)))
            .cwiseSqrt()
            .cwiseMax(1e-9);
    // Per group and point p: the time shift that best explains the demo around p -- the least
    // mean, over the points within +-10 % of p, of the group's largest z capped at the
    // threshold -- and what that shift, or none, leaves unexplained at p. A person who is early or
    // late is explained around p as at p; a glitch of a few frames adds at most the cap per point
    // to its window, so it cannot choose the shift that would explain it.
    double worst = 0.0;
    Eigen::Index worst_point = 0, worst_dof = 0;
    const Eigen::Index shifts = 2 * shift + 1;
    for (int g = 0; g < 2; ++g) {
      if (group_end[g] == group_start[g]) continue;
      // Z(q, s): the group's largest z at point q against the others at q + s - shift;
      // capped(q, s) its running sum over q, capped at the threshold (a shift past either end
      // counts as the cap).
      Eigen::MatrixXd Z = Eigen::MatrixXd::Constant(P, shifts, -1.0);
      Eigen::MatrixXi Zdof = Eigen::MatrixXi::Zero(P, shifts);
      Eigen::MatrixXd capped = Eigen::MatrixXd::Zero(P + 1, shifts);
      for (Eigen::Index q = 0; q < P; ++q) {
        for (Eigen::Index s = 0; s < shifts; ++s) {
          const Eigen::Index at = q + s - shift;
          double c = threshold;
          if (at >= 0 && at < P) {
            double z = 0.0;
            for (Eigen::Index d = group_start[g]; d < group_end[g]; ++d) {
              const double zd = std::abs(r[i](q, d) - mean(at, d)) / sd(at, d);
              if (zd > z) {
                z = zd;
                Zdof(q, s) = static_cast<int>(d);
              }
            }
            Z(q, s) = z;
            c = std::min(z, threshold);
          }
          capped(q + 1, s) = capped(q, s) + c;
        }
      }
      for (Eigen::Index p = 0; p < P; ++p) {
        const Eigen::Index q0 = std::max<Eigen::Index>(0, p - half);
        const Eigen::Index q1 = std::min<Eigen::Index>(P - 1, p + half);
        double best_cost = std::numeric_limits<double>::infinity();
        Eigen::Index best = shift;
        for (Eigen::Index o = 0; o <= 2 * shift; ++o) {  // no shift first, then +-1, +-2, ...
          const Eigen::Index s = shift + ((o % 2 == 0) ? o / 2 : -(o + 1) / 2);
          if (Z(p, s) < 0.0) continue;
          const double cost = capped(q1 + 1, s) - capped(q0, s);
          if (cost < best_cost) {
            best_cost = cost;
            best = s;
          }
        }
        // Unshifted, or at the window's shift, whichever explains p better: the rule never drops
        // a demo the same-time rule would keep.
        if (Z(p, shift) <= Z(p, best)) best = shift;
        if (Z(p, best) > worst) {
          worst = Z(p, best);
          worst_point = p;
          worst_dof = Zdof(p, best);
        }
      }
    }
    if (worst > threshold) {
      out.push_back(i);
      if (why != nullptr) {
        why->push_back({static_cast<int>(worst_dof),
                        static_cast<double>(worst_point) / static_cast<double>(P - 1), worst,
                        threshold});
      }
    }
  }
  return out;
}

}  // namespace bbip::host
