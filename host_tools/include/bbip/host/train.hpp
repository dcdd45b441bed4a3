// bbip train: demonstrations -> a B-BIP model (paper Sections III-A..C, IV-A; DESIGN.md 4).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/model.hpp"
#include "bbip/host/outliers.hpp"

namespace bbip::host {

// Gaussian basis, intprim's form: Phi(x)_b = exp(-(x - c_b)^2 / (2 s)), not normalised.
// Rows: phases, columns: basis functions.
Eigen::MatrixXd basis_matrix(const Eigen::VectorXd& phases, const Eigen::VectorXd& centres,
                             double width);
Eigen::VectorXd default_basis_centres(int count);  // linspace(0, 1.01, count)

// Least-squares weights of one demo (T x D values at phases linspace(0, 1, T)), B x D, with a
// ridge added to Phi^T Phi. `residual_ms` (optional): per-DoF mean squared residual.
Eigen::MatrixXd fit_weights(const Eigen::MatrixXd& values, const Eigen::VectorXd& centres,
                            double width, double ridge, Eigen::VectorXd* residual_ms = nullptr);

// Reduced-rank linear discriminant analysis (scikit-learn's SVD solver, tol 1e-4), with given
// class priors. X: N x Do frames, labels in [0, C).
LdaModel fit_lda(const Eigen::MatrixXd& X, const std::vector<int>& labels,
                 const Eigen::VectorXd& priors);

struct ClassSplit {
  std::vector<std::string> train, validation, dropped;  // paths relative to the dataset root
  std::vector<OutlierReason> dropped_why;               // one per dropped demo
};

struct TrainReport {
  std::size_t demos_read = 0;
  std::map<std::string, ClassSplit> split;  // by class
  Eigen::VectorXd fit_rms;                  // per DoF (observed then controlled), over train demos
  std::vector<std::string> dof_names;
  double seconds = 0;
};

struct TrainOptions {
  bool single_class = false;  // merge every class: the plain BIP baseline
};

TrainedModel train(const Dataset& data, const Config& config, const TrainOptions& options,
                   TrainReport* report);

// The split manifest next to a blob: model.blob -> model.split.yaml.
std::filesystem::path split_manifest_path(const std::filesystem::path& blob);
void write_split_manifest(const std::filesystem::path& path, const std::filesystem::path& data,
                          const Config& config, const TrainOptions& options,
                          const TrainReport& report, std::uint32_t model_id);
// Reads one back: class -> split.
std::map<std::string, ClassSplit> read_split_manifest(const std::filesystem::path& path);

}  // namespace bbip::host
