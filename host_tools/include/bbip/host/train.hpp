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

// Indices of the outlier demos among `demos` (all of one class). The paper's rule: a demo is an
// outlier when any DoF, at any of 100 points of normalised time, leaves `sigma` standard
// deviations of the class there. Made sound for small classes in two ways:
//  - leave-one-out: the demo is compared with the mean and sd of the *other* demos (with plain
//    statistics a class of N demos can never show more than (N-1)/sqrt(N) sigma, so an outlier
//    hides in a small class by inflating the spread);
//  - the threshold is the prediction interval with the Gaussian rule's false-alarm rate: the
//    Student-t quantile for N - 2 degrees of freedom times sqrt(1 + 1/(N-1)) (outlier_threshold;
//    4.00 for large N, 4.09 for N = 225, 5.31 for N = 20, 10.5 for N = 8; checked against scipy).
// Why a demo is an outlier: where it lies farthest from its class (the other demos at the same
// normalised time), in their standard deviations.
struct OutlierReason {
  int dof = 0;       // observed DoFs first, then controlled
  double phase = 0;  // normalised time, 0..1
  double sd = 0;     // its distance there
  double threshold = 0;
};
std::vector<std::size_t> find_outliers(const std::vector<const Demo*>& demos, double sigma,
                                       std::vector<OutlierReason>* why = nullptr);
double outlier_threshold(double sigma, std::size_t n);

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
