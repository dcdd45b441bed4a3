// A trained B-BIP model on the host (double precision), and its blob form.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "bbip/blob/verify.hpp"
#include "bbip/host/safety_model.hpp"

namespace bbip::host {

struct LdaModel {
  Eigen::VectorXd mean;        // xbar, Do
  Eigen::MatrixXd projection;  // Do x k: z = projection^T (y - mean)
  Eigen::MatrixXd coef;        // C x k: beta_c
  Eigen::VectorXd intercept;   // C: beta_c0 = -1/2 |beta_c|^2 + log pi_c

  // Class posterior of one observation (softmax of beta_c . z + beta_c0).
  Eigen::VectorXd posterior(const Eigen::VectorXd& y) const;
  Eigen::VectorXd project(const Eigen::VectorXd& y) const;
};

struct TrainedModel {
  std::vector<std::string> class_names;
  std::vector<std::string> observed_names;
  std::vector<std::string> controlled_names;
  int basis = 0;                           // B per DoF
  Eigen::VectorXd basis_centres;           // B
  double basis_width = 0;                  // variance s of exp(-(x - c)^2 / (2 s))
  std::vector<Eigen::MatrixXd> ensembles;  // per class: E_c x (2 + D B)
  Eigen::VectorXd class_priors;            // C
  Eigen::MatrixXd phase_priors;            // C x 4: phase mean, var, velocity mean, var
  Eigen::MatrixXd measurement_noise;       // Do x Do: R of the ensemble update
  Eigen::MatrixXd evidence_noise;          // Do x Do: one frame's noise in the class evidence
                                           // (empty: not written, as in format 1.0)
  Eigen::Matrix2d process_noise;
  double tick_rate_hz = 120.0;  // the phase velocities are per tick of this rate (TICK)
  LdaModel lda;
  std::vector<std::string> metadata;  // "key=value"
  SafetyModel safety;                 // empty: none written (a model without a gate)

  int classes() const { return static_cast<int>(class_names.size()); }
  int observed() const { return static_cast<int>(observed_names.size()); }
  int controlled() const { return static_cast<int>(controlled_names.size()); }
  int state_size() const { return blob::state::size(observed() + controlled(), basis); }
  int members() const;
  blob::Dims dims() const;

  std::vector<std::uint8_t> to_blob() const;
  // From a verified view (floats widened to double).
  static TrainedModel from_view(const blob::ModelView& v);
};

// Verifies a blob with no expectations (host tools); throws std::runtime_error with the status
// name and message on failure.
blob::ModelView verify_or_throw(const std::vector<std::uint8_t>& bytes, const std::string& what);

std::vector<std::uint8_t> read_file_bytes(const std::string& path);
void write_file_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes);

}  // namespace bbip::host
