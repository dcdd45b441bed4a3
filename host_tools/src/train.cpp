#include "bbip/host/train.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

#include "bbip/blob/file_output.hpp"
#include "bbip/fw/basis.hpp"
#include "bbip/host/random.hpp"

namespace bbip::host {
namespace {

// A seed per (split seed, class name, salt): the split, the subsample and the phase draws each
// have their own stream.
std::uint64_t class_seed(std::uint64_t seed, const std::string& name, std::uint64_t salt) {
  return name_hash(name, 1469598103934665603ull ^ seed) ^ (salt * 0x9E3779B97F4A7C15ull);
}

template <typename T>
void seeded_shuffle(std::vector<T>& v, std::uint64_t seed) {
  RandomStream(seed).shuffle(v);
}

std::string relative_to(const std::filesystem::path& p, const std::filesystem::path& root) {
  return p.lexically_relative(root).generic_string();  // no symlink resolution
}

}  // namespace

Eigen::VectorXd default_basis_centres(int count) {
  if (count == 1) return Eigen::VectorXd::Constant(1, 0.0);
  return Eigen::VectorXd::LinSpaced(count, 0.0, 1.01);
}

Eigen::MatrixXd basis_matrix(const Eigen::VectorXd& phases, const Eigen::VectorXd& centres,
                             double width) {
  Eigen::MatrixXd phi(phases.size(), centres.size());
  const double inv_two_width = 1.0 / (2.0 * width);
  for (Eigen::Index i = 0; i < phases.size(); ++i) {
    for (Eigen::Index b = 0; b < centres.size(); ++b)
      phi(i, b) = fw::gaussian_basis(phases(i), centres(b), inv_two_width);
  }
  return phi;
}

Eigen::MatrixXd fit_weights(const Eigen::MatrixXd& values, const Eigen::VectorXd& centres,
                            double width, double ridge, Eigen::VectorXd* residual_ms) {
  const Eigen::Index T = values.rows();
  Eigen::VectorXd phases = Eigen::VectorXd::Zero(T);
  if (T > 1) phases = Eigen::VectorXd::LinSpaced(T, 0.0, 1.0);
  const Eigen::MatrixXd phi = basis_matrix(phases, centres, width);
  Eigen::MatrixXd A = phi.transpose() * phi;
  A.diagonal().array() += ridge;
  const Eigen::MatrixXd W = A.ldlt().solve(phi.transpose() * values);
  if (residual_ms) {
    *residual_ms = (phi * W - values).array().square().colwise().mean().transpose();
  }
  return W;
}

LdaModel fit_lda(const Eigen::MatrixXd& X, const std::vector<int>& labels,
                 const Eigen::VectorXd& priors) {
  const Eigen::Index n = X.rows();
  const Eigen::Index D = X.cols();
  const Eigen::Index C = priors.size();
  constexpr double kTol = 1e-4;  // scikit-learn's default
  LdaModel lda;
  Eigen::MatrixXd means = Eigen::MatrixXd::Zero(C, D);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(C);
  for (Eigen::Index i = 0; i < n; ++i) {
    means.row(labels[static_cast<std::size_t>(i)]) += X.row(i);
    counts(labels[static_cast<std::size_t>(i)]) += 1.0;
  }
  for (Eigen::Index c = 0; c < C; ++c) {
    if (counts(c) == 0) throw std::invalid_argument("LDA: a class has no frames");
    means.row(c) /= counts(c);
  }
  lda.mean = (priors.transpose() * means).transpose();
  if (C < 2) {
    lda.projection = Eigen::MatrixXd::Zero(D, 0);
    lda.coef = Eigen::MatrixXd::Zero(C, 0);
    lda.intercept = priors.array().log();
    return lda;
  }
  // 1) Within-class scaling.
  Eigen::MatrixXd Xc(n, D);
  for (Eigen::Index i = 0; i < n; ++i)
    Xc.row(i) = X.row(i) - means.row(labels[static_cast<std::size_t>(i)]);
  Eigen::VectorXd std_dev =
      ((Xc.rowwise() - Xc.colwise().mean()).array().square().colwise().mean()).sqrt().transpose();
  for (Eigen::Index d = 0; d < D; ++d) {
    if (std_dev(d) == 0.0) std_dev(d) = 1.0;
  }
  const double fac = 1.0 / static_cast<double>(n - C);
  Eigen::MatrixXd Xs =
      std::sqrt(fac) * (Xc.array().rowwise() / std_dev.transpose().array()).matrix();
  // SVD of the tall N x D matrix Xs through the eigendecomposition of its D x D Gram matrix
  // (D is the observed DoF count, small): singular values sqrt(lambda), right vectors V.
  // Sorted descending as an SVD would give them.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Xs.transpose() * Xs);
  const Eigen::Index nd = eig.eigenvalues().size();
  Eigen::VectorXd S1(nd);
  Eigen::MatrixXd V1(D, nd);
  for (Eigen::Index i = 0; i < nd; ++i) {
    S1(i) = std::sqrt(std::max(0.0, eig.eigenvalues()(nd - 1 - i)));
    V1.col(i) = eig.eigenvectors().col(nd - 1 - i);
  }
  Eigen::Index rank = 0;
  while (rank < S1.size() && S1(rank) > kTol)
    ++rank;
  if (rank == 0) throw std::invalid_argument("LDA: observed DoFs have no within-class variance");
  // scalings = (Vt[:rank] / std).T / S[:rank]  (D x rank)
  Eigen::MatrixXd scalings = V1.leftCols(rank);
  for (Eigen::Index d = 0; d < D; ++d)
    scalings.row(d) /= std_dev(d);
  for (Eigen::Index r = 0; r < rank; ++r)
    scalings.col(r) /= S1(r);
  // 2) Between-class scaling.
  const double fac2 = 1.0 / static_cast<double>(C - 1);
  Eigen::MatrixXd Mb(C, D);
  for (Eigen::Index c = 0; c < C; ++c) {
    Mb.row(c) = std::sqrt(static_cast<double>(n) * priors(c) * fac2) *
                (means.row(c) - lda.mean.transpose());
  }
  const Eigen::MatrixXd Xb = Mb * scalings;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd2(Xb, Eigen::ComputeThinV);  // C x rank: small
  const Eigen::VectorXd S2 = svd2.singularValues();
  Eigen::Index rank2 = 0;
  while (rank2 < S2.size() && S2(rank2) > kTol * S2(0))
    ++rank2;
  lda.projection = scalings * svd2.matrixV().leftCols(rank2);            // D x k
  lda.coef = (means.rowwise() - lda.mean.transpose()) * lda.projection;  // C x k
  lda.intercept = -0.5 * lda.coef.rowwise().squaredNorm() + priors.array().log().matrix();
  return lda;
}

namespace {

// Outliers dropped per class, then a seeded split of the rest into training and validation demos
// (TrainReport::split); returns the training demos per class.
std::map<std::string, std::vector<const Demo*>> split_classes(const Dataset& data,
                                                              const TrainSettings& ts,
                                                              TrainReport& rep) {
  std::map<std::string, std::vector<const Demo*>> train_by_class;
  for (const auto& cls : data.classes) {
    const auto demos = data.demos_of(cls);
    ClassSplit split;
    const auto outliers = find_outliers(demos, ts.outlier_sigma, &split.dropped_why);
    const std::set<std::size_t> bad(outliers.begin(), outliers.end());
    std::vector<const Demo*> kept;
    for (std::size_t i = 0; i < demos.size(); ++i) {
      if (bad.count(i)) {
        split.dropped.push_back(relative_to(demos[i]->path, data.root));
      } else {
        kept.push_back(demos[i]);
      }
    }
    if (kept.empty()) throw std::runtime_error("train: class '" + cls + "' has no demos left");
    seeded_shuffle(kept, class_seed(ts.split_seed, cls, 1));
    const auto n_val = static_cast<std::size_t>(
        std::floor(ts.validation_fraction * static_cast<double>(kept.size())));
    std::vector<const Demo*> tr(kept.begin(), kept.end() - static_cast<std::ptrdiff_t>(n_val));
    std::vector<const Demo*> va(kept.end() - static_cast<std::ptrdiff_t>(n_val), kept.end());
    auto by_path = [](const Demo* a, const Demo* b) { return a->path < b->path; };
    std::sort(tr.begin(), tr.end(), by_path);
    std::sort(va.begin(), va.end(), by_path);
    for (const auto* d : tr)
      split.train.push_back(relative_to(d->path, data.root));
    for (const auto* d : va)
      split.validation.push_back(relative_to(d->path, data.root));
    rep.split[cls] = split;
    train_by_class[cls] = tr;
  }

  return train_by_class;
}

// The basis fit of every training demo (double): one member each, its weights DoF-major, and the
// mean squared fit residual per DoF.
struct Members {
  std::vector<std::vector<const Demo*>> demos;        // per class
  std::vector<std::vector<Eigen::VectorXd>> weights;  // per class, per member
  Eigen::VectorXd residual_ms;
};

Members fit_members(const Dataset& data, const TrainSettings& ts, const TrainOptions& options,
                    const std::map<std::string, std::vector<const Demo*>>& train_by_class,
                    const TrainedModel& m, Eigen::Index D) {
  const auto C = static_cast<std::size_t>(m.class_names.size());
  Members out;
  out.demos.resize(C);
  out.weights.resize(C);
  auto& members = out.demos;
  auto& weights = out.weights;
  Eigen::VectorXd res_sum = Eigen::VectorXd::Zero(D);
  std::size_t n_fit = 0;
  for (std::size_t c = 0; c < data.classes.size(); ++c) {
    const std::size_t target = options.single_class ? 0 : c;
    for (const auto* d : train_by_class.at(data.classes[c])) {
      Eigen::MatrixXd all(d->observed.rows(), D);
      all << d->observed, d->controlled;
      Eigen::VectorXd rms;
      const Eigen::MatrixXd W = fit_weights(all, m.basis_centres, m.basis_width, ts.ridge, &rms);
      res_sum += rms;
      ++n_fit;
      // DoF-major layout: [w_dof0 (B), w_dof1 (B), ...].
      weights[target].push_back(Eigen::Map<const Eigen::VectorXd>(W.data(), W.size()));
      members[target].push_back(d);
    }
  }
  out.residual_ms = res_sum / static_cast<double>(n_fit);
  return out;
}

// The ticks from a demo's first frame to its last at `rate` Hz, as the replay counts them: frames
// - 1 for a demo recorded at the tick rate.
double ticks_spanned(const Demo& d, double rate) {
  return static_cast<double>(std::max(1L, tick_of(d.t(0), d.t(d.t.size() - 1), 1.0 / rate)));
}

// Class priors from the demo counts, phase priors, and per class the ensemble: one member per
// training demo (a deterministic subsample over capacity), phase ~ N(0, prior variance), its own
// demo's phase velocity and weights.
void build_ensembles(const TrainSettings& ts, const Members& mem, TrainedModel& m, Eigen::Index D,
                     int B) {
  const auto C = static_cast<Eigen::Index>(m.class_names.size());
  const auto& members = mem.demos;
  const auto& weights = mem.weights;
  m.class_priors.resize(C);
  m.phase_priors.resize(C, 4);
  double total_demos = 0;
  for (const auto& v : members)
    total_demos += static_cast<double>(v.size());
  RandomStream phase_rng(class_seed(ts.split_seed, "phase", 2));
  const int S = blob::state::size(static_cast<int>(D), static_cast<int>(B));
  for (Eigen::Index c = 0; c < C; ++c) {
    const auto& list = members[static_cast<std::size_t>(c)];
    const auto& w = weights[static_cast<std::size_t>(c)];
    m.class_priors(c) = static_cast<double>(list.size()) / total_demos;
    Eigen::VectorXd vel(static_cast<Eigen::Index>(list.size()));
    for (std::size_t i = 0; i < list.size(); ++i) {
      vel(static_cast<Eigen::Index>(i)) = 1.0 / ticks_spanned(*list[i], ts.tick_rate_hz);
    }
    const double vmean = vel.mean();
    const double vvar = list.size() > 1 ? (vel.array() - vmean).square().sum() /
                                              static_cast<double>(list.size() - 1)
                                        : 0.0;
    m.phase_priors.row(c) << 0.0, ts.phase_prior_variance, vmean, vvar;
    // Members: one per training demo; a deterministic subsample when over capacity.
    std::vector<std::size_t> idx(list.size());
    for (std::size_t i = 0; i < idx.size(); ++i)
      idx[i] = i;
    if (ts.ensemble_capacity > 0 && idx.size() > static_cast<std::size_t>(ts.ensemble_capacity)) {
      seeded_shuffle(idx, class_seed(ts.split_seed, m.class_names[static_cast<std::size_t>(c)], 3));
      idx.resize(static_cast<std::size_t>(ts.ensemble_capacity));
      std::sort(idx.begin(), idx.end());
    }
    Eigen::MatrixXd ens(static_cast<Eigen::Index>(idx.size()), S);
    for (std::size_t r = 0; r < idx.size(); ++r) {
      // Phase ~ N(0, prior variance).
      const double z = phase_rng.normal();
      const auto row = static_cast<Eigen::Index>(r);
      ens(row, blob::state::kPhase) = z * std::sqrt(ts.phase_prior_variance);
      ens(row, blob::state::kPhaseVelocity) = vel(static_cast<Eigen::Index>(idx[r]));
      ens.row(row).tail(S - blob::state::kWeights) = w[idx[r]].transpose();
    }
    m.ensembles.push_back(ens);
  }
}

// The LDA on every observed training frame, priors from the demo counts (paper); rank 0 for one
// class (plain BIP: the posterior is 1 for every observation).
void fit_class_lda(const Members& mem, TrainedModel& m, Eigen::Index Do) {
  const auto C = static_cast<Eigen::Index>(m.class_names.size());
  const auto& members = mem.demos;
  if (C >= 2) {
    Eigen::Index frames = 0;
    for (const auto& list : members) {
      for (const auto* d : list)
        frames += static_cast<Eigen::Index>(d->frames());
    }
    Eigen::MatrixXd X(frames, Do);
    std::vector<int> labels;
    labels.reserve(static_cast<std::size_t>(frames));
    Eigen::Index row = 0;
    for (Eigen::Index c = 0; c < C; ++c) {
      for (const auto* d : members[static_cast<std::size_t>(c)]) {
        X.middleRows(row, d->observed.rows()) = d->observed;
        row += d->observed.rows();
        labels.insert(labels.end(), d->frames(), static_cast<int>(c));
      }
    }
    m.lda = fit_lda(X, labels, m.class_priors);
  } else {
    // One class (plain BIP): rank 0, the posterior is 1 for every observation.
    m.lda.mean = Eigen::VectorXd::Zero(Do);
    m.lda.projection = Eigen::MatrixXd::Zero(Do, 0);
    m.lda.coef = Eigen::MatrixXd::Zero(1, 0);
    m.lda.intercept = Eigen::VectorXd::Zero(1);
  }
}

}  // namespace

TrainedModel train(const Dataset& data, const Config& config, const TrainOptions& options,
                   TrainReport* report) {
  const auto start = std::chrono::steady_clock::now();
  const TrainSettings& ts = config.settings(options.single_class);
  TrainReport rep;
  rep.demos_read = data.demos.size();
  const Eigen::Index Do = static_cast<Eigen::Index>(config.columns.observed.size());
  const Eigen::Index Dc = static_cast<Eigen::Index>(config.columns.controlled.size());
  const Eigen::Index D = Do + Dc;
  const int B = ts.basis_count;
  const auto train_by_class = split_classes(data, ts, rep);

  TrainedModel m;
  m.observed_names = config.columns.observed;
  m.controlled_names = config.columns.controlled;
  m.basis = B;
  m.basis_centres = default_basis_centres(B);
  m.basis_width = ts.basis_width;
  m.tick_rate_hz = ts.tick_rate_hz;
  m.class_names = options.single_class ? std::vector<std::string>{"all"} : data.classes;
  const Members mem = fit_members(data, ts, options, train_by_class, m, D);
  rep.fit_rms = mem.residual_ms.cwiseSqrt();
  rep.dof_names = m.observed_names;
  rep.dof_names.insert(rep.dof_names.end(), m.controlled_names.begin(), m.controlled_names.end());
  build_ensembles(ts, mem, m, D, B);
  // R is the residual inflated (filter.measurement_noise_scale). The class evidence looks at one
  // frame at a time, so it takes the residual as it is (floored at (1 um)^2 so that a perfectly
  // fitted DoF still gives a positive definite matrix).
  const Eigen::VectorXd res = mem.residual_ms.head(Do);
  m.measurement_noise = (ts.measurement_noise_scale * res).asDiagonal();
  m.evidence_noise = res.cwiseMax(1e-12).asDiagonal();
  m.process_noise << 0.25, 0.5, 0.5, 1.0;
  m.process_noise *= ts.process_noise;
  fit_class_lda(mem, m, Do);
  m.safety = build_safety_model(config);
  m.metadata = {"trainer=bbip " + std::string("0.1.0"), "dataset=" + data.root.filename().string(),
                "config=" + config.path.filename().string(),
                "split_seed=" + std::to_string(ts.split_seed),
                std::string("single_class=") + (options.single_class ? "1" : "0")};
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report) *report = std::move(rep);
  return m;
}

std::filesystem::path split_manifest_path(const std::filesystem::path& blob) {
  std::filesystem::path p = blob;
  p.replace_extension(".split.yaml");
  return p;
}

void write_split_manifest(const std::filesystem::path& path, const std::filesystem::path& data,
                          const Config& config, const TrainOptions& options,
                          const TrainReport& report, std::uint32_t model_id) {
  YAML::Emitter e;
  char id[16];
  std::snprintf(id, sizeof id, "%08x", model_id);
  e << YAML::BeginMap;
  e << YAML::Key << "model_id" << YAML::Value << id;
  // As given on the command line: the manifest stays meaningful when committed or moved.
  e << YAML::Key << "dataset" << YAML::Value << data.lexically_normal().generic_string();
  e << YAML::Key << "config" << YAML::Value << config.path.filename().generic_string();
  e << YAML::Key << "split_seed" << YAML::Value << config.train.split_seed;
  e << YAML::Key << "single_class" << YAML::Value << options.single_class;
  e << YAML::Key << "classes" << YAML::Value << YAML::BeginMap;
  for (const auto& [cls, s] : report.split) {
    e << YAML::Key << cls << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "train" << YAML::Value << YAML::Flow << s.train;
    e << YAML::Key << "validation" << YAML::Value << YAML::Flow << s.validation;
    e << YAML::Key << "dropped" << YAML::Value << YAML::Flow << s.dropped;
    e << YAML::EndMap;
  }
  e << YAML::EndMap << YAML::EndMap;
  blob::write_file_atomically(
      path, std::string("# bbip train split: validation demos are never trained on (bbip eval "
                        "reuses this).\n") +
                e.c_str() + "\n");
}

std::map<std::string, ClassSplit> read_split_manifest(const std::filesystem::path& path) {
  std::map<std::string, ClassSplit> out;
  try {
    const YAML::Node root = YAML::LoadFile(path.string());
    for (const auto& kv : root["classes"]) {
      ClassSplit s;
      s.train = kv.second["train"].as<std::vector<std::string>>();
      s.validation = kv.second["validation"].as<std::vector<std::string>>();
      s.dropped = kv.second["dropped"].as<std::vector<std::string>>();
      out[kv.first.as<std::string>()] = s;
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path.string() + ": bad split manifest: " + e.what());
  }
  return out;
}

}  // namespace bbip::host
