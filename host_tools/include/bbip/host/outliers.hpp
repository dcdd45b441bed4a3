// The trainer's outlier rule: which demos of a class to drop before fitting (docs/training.md).
#pragma once

#include <cstddef>
#include <vector>

#include "bbip/host/dataset.hpp"

namespace bbip::host {

// Why a demo is an outlier: where it lies farthest from its class (the other demos at the best
// aligned time), in their standard deviations.
struct OutlierReason {
  int dof = 0;       // observed DoFs first, then controlled
  double phase = 0;  // the demo's own normalised time, 0..1
  double sd = 0;     // its distance there
  double threshold = 0;
};

// Indices of the outlier demos among `demos` (all of one class). The paper's rule -- a demo is
// an outlier when a DoF leaves `sigma` standard deviations of its class at the same time -- made
// to keep honest timing variation, and sound for small classes and many DoFs:
//  - flag only what no time shift explains. Around each point p of the demo (+-10 % of its
//    length) the shift of up to +-15 % that fits the demo best is found, separately for its
//    observed and its controlled DoFs (the two partners keep their own timing): the least mean
//    of the group's largest z, capped at the threshold so that a glitch of a few frames cannot
//    choose the shift. The demo's distance at p is what that shift, or none, leaves unexplained.
//    A hand that arrives early is compared with the others when they arrive; a marker that jumps
//    for a few frames and comes back is explained by no shift. The rule never drops a demo the
//    same-time rule would keep;
//  - leave-one-out: the demo is compared with the mean and sd of the *other* demos (with plain
//    statistics a class of N demos can never show more than (N-1)/sqrt(N) sd);
//  - the threshold is the prediction interval with the Gaussian rule's false-alarm rate, shared
//    among the D DoFs (a 4-sigma test per DoF drops more demos the more DoFs are recorded): the
//    Student-t quantile for N - 2 degrees of freedom at erfc(sigma/sqrt 2) / D, times
//    sqrt(1 + 1/(N-1)) (outlier_threshold; for D = 23: 4.82 at N = 225, 6.88 at N = 20, 18.1 at
//    N = 8; checked against scipy).
// Demos are resampled to as many points as the longest has frames (100 to 250), so a glitch of
// four frames is never stepped over up to 6.5 s at 120 Hz. sigma <= 0 or fewer than 3 demos: none.
std::vector<std::size_t> find_outliers(const std::vector<const Demo*>& demos, double sigma,
                                       std::vector<OutlierReason>* why = nullptr);
double outlier_threshold(double sigma, std::size_t n, std::size_t dofs = 1);

}  // namespace bbip::host
