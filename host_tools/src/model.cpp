#include "bbip/host/model.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "bbip/blob/file_output.hpp"
#include "bbip/blob/writer.hpp"

namespace bbip::host {
namespace {

std::vector<float> to_f32(const Eigen::MatrixXd& m) {  // row-major
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      out.push_back(static_cast<float>(m(r, c)));
  }
  return out;
}

Eigen::MatrixXd from_view_f32(const blob::ArrayView<float>& v) {
  Eigen::MatrixXd m(v.rows(), v.cols());
  for (std::uint32_t r = 0; r < v.rows(); ++r) {
    for (std::uint32_t c = 0; c < v.cols(); ++c)
      m(r, c) = v(r, c);
  }
  return m;
}

std::vector<std::string> strings(const blob::StringsView& s) {
  std::vector<std::string> out;
  for (std::uint32_t i = 0; i < s.count(); ++i)
    out.emplace_back(s.at(i));
  return out;
}

}  // namespace

Eigen::VectorXd LdaModel::project(const Eigen::VectorXd& y) const {
  return projection.transpose() * (y - mean);
}

Eigen::VectorXd LdaModel::posterior(const Eigen::VectorXd& y) const {
  Eigen::VectorXd logit = intercept;
  if (projection.cols() > 0) logit += coef * project(y);
  const double m = logit.maxCoeff();
  Eigen::VectorXd p = (logit.array() - m).exp();
  return p / p.sum();
}

int TrainedModel::members() const {
  int n = 0;
  for (const auto& e : ensembles)
    n += static_cast<int>(e.rows());
  return n;
}

blob::Dims TrainedModel::dims() const {
  blob::Dims d;
  d.classes = static_cast<std::uint32_t>(classes());
  d.observed = static_cast<std::uint32_t>(observed());
  d.controlled = static_cast<std::uint32_t>(controlled());
  d.basis = static_cast<std::uint32_t>(basis);
  d.members = static_cast<std::uint32_t>(members());
  d.lda_rank = static_cast<std::uint32_t>(lda.projection.cols());
  return d;
}

std::vector<std::uint8_t> TrainedModel::to_blob() const {
  namespace t = blob::tag;
  const blob::Dims d = dims();
  blob::Writer w;
  std::vector<std::uint32_t> dims_row = {d.classes, d.observed, d.controlled, d.basis, d.lda_rank};
  for (const auto& e : ensembles)
    dims_row.push_back(static_cast<std::uint32_t>(e.rows()));
  w.add_u32(t::kDims, 0, 1, static_cast<std::uint32_t>(dims_row.size()), dims_row);
  std::vector<std::string> names = class_names;
  names.insert(names.end(), observed_names.begin(), observed_names.end());
  names.insert(names.end(), controlled_names.begin(), controlled_names.end());
  w.add_strings(t::kNames, 0, names);
  Eigen::MatrixXd basis_row(1, basis + 1);
  basis_row.leftCols(basis) = basis_centres.transpose();
  basis_row(0, basis) = basis_width;
  w.add_f32(t::kBasis, 0, 1, d.basis + 1, to_f32(basis_row));
  for (std::size_t c = 0; c < ensembles.size(); ++c) {
    w.add_f32(t::kEnsemble, static_cast<std::uint32_t>(c),
              static_cast<std::uint32_t>(ensembles[c].rows()),
              static_cast<std::uint32_t>(ensembles[c].cols()), to_f32(ensembles[c]));
  }
  Eigen::MatrixXd priors(d.classes, blob::prior::kColumns);
  priors << class_priors, phase_priors;  // column kClass, then kPhaseMean .. kVelocityVariance
  w.add_f32(t::kPriors, 0, d.classes, blob::prior::kColumns, to_f32(priors));
  w.add_f32(t::kMeasurementNoise, 0, d.observed, d.observed, to_f32(measurement_noise));
  w.add_f32(t::kProcessNoise, 0, 2, 2, to_f32(process_noise));
  w.add_f32(t::kLdaMean, 0, 1, d.observed, to_f32(lda.mean.transpose()));
  w.add_f32(t::kLdaProjection, 0, d.observed, d.lda_rank, to_f32(lda.projection));
  w.add_f32(t::kLdaCoef, 0, d.classes, d.lda_rank, to_f32(lda.coef));
  w.add_f32(t::kLdaIntercept, 0, 1, d.classes, to_f32(lda.intercept.transpose()));
  if (!metadata.empty()) w.add_strings(t::kMetadata, 0, metadata, false);
  if (evidence_noise.size() > 0) {
    w.add_f32(t::kEvidenceNoise, 0, d.observed, d.observed, to_f32(evidence_noise), false);
  }
  w.add_f32(t::kTickRate, 0, 1, 1, {static_cast<float>(tick_rate_hz)}, false);
  if (!safety.empty()) {
    namespace s = blob::safety;
    w.add_f32(t::kRobotJoints, 0, d.controlled, s::kJointColumns, safety.joints, false);
    w.add_f32(t::kCapsules, 0, static_cast<std::uint32_t>(safety.capsule_count()),
              s::kCapsuleColumns, safety.capsules, false);
    w.add_u32(t::kCollisionPairs, 0, static_cast<std::uint32_t>(safety.pair_count()), 2,
              safety.pairs, false);
    w.add_f32(t::kSafetyParams, 0, 1, s::kParamColumns,
              {safety.params.begin(), safety.params.end()}, false);
    if (!safety.keepout.empty()) w.add_u32(t::kKeepout, 0, 1, 3, safety.keepout, false);
  }
  return w.finish(d);
}

TrainedModel TrainedModel::from_view(const blob::ModelView& v) {
  TrainedModel m;
  m.class_names = strings(v.class_names);
  const auto dofs = strings(v.dof_names);
  m.observed_names.assign(dofs.begin(), dofs.begin() + v.dims.observed);
  m.controlled_names.assign(dofs.begin() + v.dims.observed, dofs.end());
  m.basis = static_cast<int>(v.dims.basis);
  const Eigen::MatrixXd b = from_view_f32(v.basis);
  m.basis_centres = b.row(0).head(m.basis).transpose();
  m.basis_width = b(0, m.basis);
  for (std::uint32_t c = 0; c < v.dims.classes; ++c)
    m.ensembles.push_back(from_view_f32(v.ensemble[c]));
  const Eigen::MatrixXd priors = from_view_f32(v.priors);
  m.class_priors = priors.col(blob::prior::kClass);
  m.phase_priors = priors.rightCols(blob::prior::kColumns - blob::prior::kPhaseMean);
  m.measurement_noise = from_view_f32(v.measurement_noise);
  m.process_noise = from_view_f32(v.process_noise);
  m.lda.mean = from_view_f32(v.lda_mean).row(0).transpose();
  m.lda.projection = from_view_f32(v.lda_projection);
  m.lda.coef = from_view_f32(v.lda_coef);
  m.lda.intercept = from_view_f32(v.lda_intercept).row(0).transpose();
  m.metadata = strings(v.metadata);
  if (!v.evidence_noise.empty()) m.evidence_noise = from_view_f32(v.evidence_noise);
  m.tick_rate_hz = static_cast<double>(v.tick_rate_hz);
  if (v.has_safety()) {
    auto floats = [](const blob::ArrayView<float>& a) {
      std::vector<float> out(a.size());
      for (std::uint32_t i = 0; i < a.size(); ++i)
        out[i] = a[i];
      return out;
    };
    auto u32s = [](const blob::ArrayView<std::uint32_t>& a) {
      std::vector<std::uint32_t> out(a.size());
      for (std::uint32_t i = 0; i < a.size(); ++i)
        out[i] = a[i];
      return out;
    };
    m.safety.joints = floats(v.robot_joints);
    m.safety.capsules = floats(v.capsules);
    m.safety.pairs = u32s(v.collision_pairs);
    for (std::uint32_t i = 0; i < 3; ++i)
      m.safety.params[i] = v.safety_params[i];
    if (!v.keepout_dofs.empty()) m.safety.keepout = u32s(v.keepout_dofs);
  }
  return m;
}

blob::ModelView verify_or_throw(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  blob::ModelView view;
  blob::Diagnostic diag;
  const blob::Status st = blob::verify_bytes(bytes, &view, &diag);
  if (st != blob::Status::kOk) throw std::runtime_error(what + ": " + blob::error_text(st, diag));
  return view;
}

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  blob::write_file_atomically(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace bbip::host
