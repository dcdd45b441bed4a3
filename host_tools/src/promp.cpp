// ProMP with DTW phase estimation (see promp.hpp for exactly what is implemented).
#include "bbip/host/promp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <limits>
#include <stdexcept>

#include "bbip/host/train.hpp"

namespace bbip::host {

PrompModel::PrompModel(const std::vector<const Demo*>& training, const PrompSettings& settings)
    : s_(settings) {
  if (training.size() < 2) throw std::runtime_error("ProMP: needs at least two training demos");
  do_ = training.front()->observed.cols();
  dc_ = training.front()->controlled.cols();
  b_ = s_.basis_centres.size();
  if (s_.measurement_noise.size() != do_) throw std::runtime_error("ProMP: R size");
  const Eigen::Index D = do_ + dc_, n = static_cast<Eigen::Index>(training.size());
  Eigen::MatrixXd W(n, D * b_);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Demo& d = *training[static_cast<std::size_t>(i)];
    Eigen::MatrixXd all(d.observed.rows(), D);
    all << d.observed, d.controlled;
    const Eigen::MatrixXd w = fit_weights(all, s_.basis_centres, s_.basis_width, s_.ridge);
    W.row(i) = Eigen::Map<const Eigen::VectorXd>(w.data(), w.size()).transpose();
  }
  mean_ = W.colwise().mean().transpose();
  const Eigen::MatrixXd A = W.rowwise() - mean_.transpose();
  Eigen::MatrixXd cov = A.transpose() * A / static_cast<double>(n - 1);
  const double shrink = 1e-6 * cov.diagonal().mean();
  cov.diagonal().array() += shrink;
  const Eigen::Index no = do_ * b_, nc = dc_ * b_;
  const Eigen::MatrixXd coo = cov.topLeftCorner(no, no);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(coo);
  cov_oo_inv_ = ldlt.solve(Eigen::MatrixXd::Identity(no, no));
  gain_co_ = cov.bottomLeftCorner(nc, no) * cov_oo_inv_;
  const Eigen::VectorXd ph = Eigen::VectorXd::LinSpaced(s_.reference_points, 0.0, 1.0);
  ref_basis_ = basis_matrix(ph, s_.basis_centres, s_.basis_width);
  reference_.resize(s_.reference_points, do_);
  for (Eigen::Index o = 0; o < do_; ++o)
    reference_.col(o) = ref_basis_ * mean_.segment(o * b_, b_);
}

Eigen::MatrixXd PrompModel::predict(const Demo& demo) const {
  if (demo.observed.cols() != do_) throw std::runtime_error("ProMP: observed DoF count");
  const Eigen::Index T = demo.observed.rows(), M = reference_.rows();
  const Eigen::Index no = do_ * b_, nc = dc_ * b_;
  const Eigen::VectorXd rinv = s_.measurement_noise.cwiseInverse();
  const double inf = std::numeric_limits<double>::infinity();
  // Accumulated DTW cost, T x M; step 0 = match (k-1, j-1), 1 = insertion (k-1, j), 2 = deletion
  // (k, j-1).
  Eigen::MatrixXd cost(T, M);
  Eigen::Matrix<unsigned char, Eigen::Dynamic, Eigen::Dynamic> step(T, M);
  Eigen::MatrixXd out(T, dc_);
  Eigen::VectorXi frame_ref(T);
  const Eigen::VectorXd prior_o = mean_.head(no);
  const Eigen::VectorXd info_prior = cov_oo_inv_ * prior_o;
  for (Eigen::Index k = 0; k < T; ++k) {
    const Eigen::RowVectorXd y = demo.observed.row(k);
    for (Eigen::Index j = 0; j < M; ++j) {
      const double d = (reference_.row(j) - y).squaredNorm();
      double best = inf;
      unsigned char st = 0;
      if (k == 0 && j == 0) {
        best = 0.0;
      } else {
        if (k > 0 && j > 0 && cost(k - 1, j - 1) < best) best = cost(k - 1, j - 1), st = 0;
        if (k > 0 && cost(k - 1, j) < best) best = cost(k - 1, j), st = 1;
        if (j > 0 && cost(k, j - 1) < best) best = cost(k, j - 1), st = 2;
      }
      cost(k, j) = best + d;
      step(k, j) = st;
    }
    // Open end: the cheapest end point of the query so far; backtrack to give every past frame
    // its phase (the last reference index it is matched with).
    Eigen::Index jend = 0;
    cost.row(k).minCoeff(&jend);
    Eigen::Index kk = k, jj = jend;
    frame_ref.head(k + 1).setConstant(-1);
    while (kk >= 0 && jj >= 0) {
      if (frame_ref(kk) < 0) frame_ref(kk) = static_cast<int>(jj);
      if (kk == 0 && jj == 0) break;
      const unsigned char st = step(kk, jj);
      if (st == 0) {
        --kk, --jj;
      } else if (st == 1) {
        --kk;
      } else {
        --jj;
      }
    }
    // Condition the observed weights on frames 0..k at their phases (information form: the
    // basis Gram matrix G and the data vector per DoF), then the controlled weights.
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(b_, b_);
    Eigen::MatrixXd bvec = Eigen::MatrixXd::Zero(b_, do_);
    for (Eigen::Index f = 0; f <= k; ++f) {
      const Eigen::VectorXd phi = ref_basis_.row(frame_ref(f)).transpose();
      G.noalias() += phi * phi.transpose();
      bvec.noalias() += phi * demo.observed.row(f);
    }
    Eigen::MatrixXd L = cov_oo_inv_;
    Eigen::VectorXd rhs = info_prior;
    for (Eigen::Index o = 0; o < do_; ++o) {
      L.block(o * b_, o * b_, b_, b_) += rinv(o) * G;
      rhs.segment(o * b_, b_) += rinv(o) * bvec.col(o);
    }
    const Eigen::VectorXd wo = L.llt().solve(rhs);
    const Eigen::VectorXd wc = mean_.tail(nc) + gain_co_ * (wo - prior_o);
    const Eigen::RowVectorXd phi_now = ref_basis_.row(jend);
    for (Eigen::Index c = 0; c < dc_; ++c)
      out(k, c) = phi_now.dot(wc.segment(c * b_, b_));
  }
  return out;
}

}  // namespace bbip::host
