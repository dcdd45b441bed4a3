// The ProMP baseline of the paper's Table II (Maeda et al. 2017, "Probabilistic movement
// primitives for coordination of multiple human-robot collaborative tasks"), host only.
//
// What is implemented (docs/results.md says the same):
//  - one primitive over every training demo (all classes pooled, as the paper's baselines);
//  - each demo's weights are the trainer's basis fit (same basis, ridge and DoF-major layout as
//    the BIP models); the weight prior is N(mean, covariance) over the demos, the covariance
//    shrunk by 1e-6 x its mean diagonal so it is invertible;
//  - phase by dynamic time warping: the observed frames so far are aligned to the mean observed
//    trajectory (the prior mean at `reference_points` phases in [0, 1]) with the symmetric
//    step pattern (match, insertion, deletion) and an open end; the current phase is the end of
//    the cheapest path, and every past frame gets the phase the backtracked path gives it;
//  - Gaussian conditioning of the weights on every observed frame so far at its DTW phase, with
//    the BIP models' measurement noise R (information form on the observed block, then the
//    controlled weights through the prior's cross-covariance);
//  - the prediction at each frame: the controlled DoFs of the conditioned mean at the current
//    phase.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "bbip/host/dataset.hpp"

namespace bbip::host {

struct PrompSettings {
  Eigen::VectorXd basis_centres;
  double basis_width = 0.012;
  double ridge = 1e-6;
  Eigen::VectorXd measurement_noise;  // per observed DoF (variance)
  int reference_points = 200;
};

class PrompModel {
 public:
  PrompModel(const std::vector<const Demo*>& training, const PrompSettings& settings);
  // Controlled-DoF predictions for every frame of `demo` (T x Dc), each from the frames up to it.
  Eigen::MatrixXd predict(const Demo& demo) const;
  int observed() const { return static_cast<int>(do_); }
  int controlled() const { return static_cast<int>(dc_); }

 private:
  PrompSettings s_;
  Eigen::Index do_ = 0, dc_ = 0, b_ = 0;
  Eigen::VectorXd mean_;        // D*B, DoF-major
  Eigen::MatrixXd cov_oo_inv_;  // (Do*B)^2
  Eigen::MatrixXd gain_co_;     // Sigma_co Sigma_oo^-1: (Dc*B) x (Do*B)
  Eigen::MatrixXd reference_;   // reference_points x Do, the mean observed trajectory
  Eigen::MatrixXd ref_basis_;   // reference_points x B
};

}  // namespace bbip::host
