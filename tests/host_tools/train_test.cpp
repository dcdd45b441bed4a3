// The trainer: basis fit, LDA (against scikit-learn), outliers, split, ensembles, end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "../tools/scratch_dir.hpp"
#include "../tools/synth_truth.hpp"
#include "../tools/toy_dataset.hpp"
#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/model.hpp"
#include "bbip/host/synth.hpp"
#include "bbip/host/train.hpp"
#include "bbip/host/urdf_model.hpp"

namespace {

namespace fs = std::filesystem;
using namespace bbip::host;

bbip::test::ScratchDir scratch(
    const std::string& name,
    bbip::test::ScratchDir::OnFailure on_failure = bbip::test::ScratchDir::OnFailure::kKeep) {
  return bbip::test::ScratchDir("train_" + name, on_failure);
}

using bbip::test::write_toy_dataset;

Config toy_config(const fs::path& dir, int Do, int Dc, const std::string& extra = "") {
  std::string y = "dataset:\n  observed: [";
  for (int i = 0; i < Do; ++i)
    y += (i != 0 ? ", o" : "o") + std::to_string(i);
  y += "]\n  controlled: [";
  for (int i = 0; i < Dc; ++i)
    y += (i != 0 ? ", c" : "c") + std::to_string(i);
  y += "]\n" + extra;
  std::ofstream(dir / "toy.yaml") << y;
  return load_config(dir / "toy.yaml");
}

TEST(Train, BasisMatrixIsIntprimsGaussian) {
  const Eigen::VectorXd c = default_basis_centres(9);
  EXPECT_DOUBLE_EQ(c(0), 0.0);
  EXPECT_DOUBLE_EQ(c(8), 1.01);
  const Eigen::MatrixXd phi = basis_matrix(Eigen::VectorXd::Constant(1, 0.5), c, 0.012);
  EXPECT_NEAR(phi(0, 4), std::exp(-(0.5 - 0.505) * (0.5 - 0.505) / 0.024), 1e-15);
}

TEST(Train, FitRecoversWeightsOfARepresentableTrajectory) {
  const Eigen::VectorXd c = default_basis_centres(9);
  Eigen::MatrixXd W(9, 2);
  W.col(0) = Eigen::VectorXd::LinSpaced(9, -1.0, 1.0);
  W.col(1) = Eigen::VectorXd::LinSpaced(9, 0.5, 0.1).array().square();
  const Eigen::MatrixXd phi = basis_matrix(Eigen::VectorXd::LinSpaced(300, 0.0, 1.0), c, 0.012);
  Eigen::VectorXd res;
  const Eigen::MatrixXd got = fit_weights(phi * W, c, 0.012, 0.0, &res);
  EXPECT_LT((got - W).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(res.maxCoeff(), 1e-20);
  // A ridge shrinks a little and leaves a small residual.
  fit_weights(phi * W, c, 0.012, 1e-6, &res);
  EXPECT_LT(res.maxCoeff(), 1e-8);
}

TEST(Train, LdaMatchesScikitLearn) {
  // Three Gaussian classes in 5-D with shared covariance, unequal priors.
  std::mt19937 rng(4);
  std::normal_distribution<double> n01;
  const int C = 3, D = 5, per = 400;
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(D, D);
  Eigen::MatrixXd X(C * per, D);
  std::vector<int> labels;
  for (int c = 0; c < C; ++c) {
    for (int i = 0; i < per; ++i) {
      Eigen::VectorXd z(D);
      for (int d = 0; d < D; ++d)
        z(d) = n01(rng);
      X.row(c * per + i) = (A * z).transpose() + Eigen::RowVectorXd::Constant(D, 0.8 * c);
      X(c * per + i, c) += 1.5;
      labels.push_back(c);
    }
  }
  Eigen::VectorXd priors(3);
  priors << 0.5, 0.3, 0.2;
  const LdaModel lda = fit_lda(X, labels, priors);
  ASSERT_EQ(lda.projection.cols(), 2);
  const auto dir = scratch("lda");
  {
    std::ofstream f(dir / "frames.csv");
    f.precision(17);
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      f << labels[static_cast<std::size_t>(i)];
      for (int d = 0; d < D; ++d)
        f << "," << X(i, d);
      f << "\n";
    }
    std::ofstream pr(dir / "priors.csv");
    pr.precision(17);
    for (int c = 0; c < C; ++c)
      pr << priors(c) << "\n";
    std::ofstream q(dir / "query.csv"), o(dir / "ours.csv");
    q.precision(17);
    o.precision(17);
    for (int i = 0; i < 200; ++i) {
      Eigen::VectorXd y(D);
      for (int d = 0; d < D; ++d)
        y(d) = 1.5 * n01(rng) + 0.8;
      const Eigen::VectorXd p = lda.posterior(y);
      const Eigen::VectorXd z = lda.project(y);
      for (int d = 0; d < D; ++d)
        q << (d != 0 ? "," : "") << y(d);
      q << "\n";
      for (int c = 0; c < C; ++c)
        o << (c != 0 ? "," : "") << p(c);
      for (Eigen::Index j = 0; j < z.size(); ++j)
        o << "," << z(j);
      o << "\n";
    }
  }
  const std::string cmd = "/usr/bin/python3 " + std::string(BBIP_SOURCE_DIR) +
                          "/tests/host_tools/check_lda.py " + dir.path().string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(Train, OutlierThresholdIsTheStudentTPredictionInterval) {
  // Reference values: scipy.stats.t.isf(p / 2, n - 2) * sqrt(1 + 1 / (n - 1)),
  // p = 2 * scipy.stats.norm.sf(4).
  EXPECT_NEAR(outlier_threshold(4.0, 5), 36.46624038354671, 1e-6);
  EXPECT_NEAR(outlier_threshold(4.0, 8), 10.523848478254129, 1e-7);
  EXPECT_NEAR(outlier_threshold(4.0, 20), 5.311889780266684, 1e-8);
  EXPECT_NEAR(outlier_threshold(4.0, 225), 4.08663069275812, 1e-8);
  EXPECT_NEAR(outlier_threshold(4.0, 100000), 4.000190010813062, 1e-8);
  // Shared among D = 23 DoFs: p / 23.
  EXPECT_NEAR(outlier_threshold(4.0, 8, 23), 18.05492423803796, 1e-6);
  EXPECT_NEAR(outlier_threshold(4.0, 20, 23), 6.8781586220335695, 1e-7);
  EXPECT_NEAR(outlier_threshold(4.0, 225, 23), 4.8226435905292275, 1e-8);
  EXPECT_NEAR(outlier_threshold(4.0, 100000, 23), 4.688653651402702, 1e-8);
}

TEST(Train, LeaveOneOutOutliersFindAGlitchInASmallClass) {
  const auto dir = scratch("outl");
  write_toy_dataset(dir / "ds", 1, 8, 2, 1, 3);
  const Config cfg = toy_config(dir, 2, 1);
  Dataset ds = read_dataset(dir / "ds", cfg.columns);
  std::vector<const Demo*> demos = ds.demos_of("k0");
  EXPECT_TRUE(find_outliers(demos, 4.0).empty());
  ds.demos[5].observed.block(30, 1, 6, 1).array() += 0.4;  // a glitching marker
  demos = ds.demos_of("k0");
  EXPECT_EQ(find_outliers(demos, 4.0), std::vector<std::size_t>{5});
  // And it says why: the glitched column, where the glitch is, and how far.
  std::vector<OutlierReason> why;
  find_outliers(demos, 4.0, &why);
  ASSERT_EQ(why.size(), 1u);
  EXPECT_EQ(why[0].dof, 1);
  const double frames = static_cast<double>(demos[5]->frames() - 1);
  EXPECT_GE(why[0].phase, 30.0 / frames - 0.02);
  EXPECT_LE(why[0].phase, 36.0 / frames + 0.02);
  EXPECT_GT(why[0].sd, why[0].threshold);
  EXPECT_EQ(why[0].threshold, outlier_threshold(4.0, 8, 3));  // 2 observed + 1 controlled DoF
  EXPECT_TRUE(find_outliers(demos, 0.0).empty());             // disabled
}

struct Trained {
  Dataset ds;
  Config cfg;
  TrainReport report;
  TrainedModel model;
};

const Trained& synth_trained() {
  static const Trained t = [] {
    // Static: Train.InjectedGlitchesAreDropped reads its synth_truth.csv later.
    static const auto dir = scratch("synth", bbip::test::ScratchDir::OnFailure::kRemove);
    SynthOptions o;
    o.out = dir / "ds";
    // 15 people as in the default dataset (the between-person spread decides what a 4-sigma
    // rule can see), 5 demos each, and many glitches.
    o.participants = 15;
    o.demos_per_class = 5;
    o.switching_demos = 0;
    o.outlier_fraction = 0.1;
    synthesize(o, load_default_robot());
    Trained r;
    r.cfg = load_config(default_config_path());
    r.ds = read_dataset(o.out, r.cfg.columns, false);
    r.model = train(r.ds, r.cfg, {}, &r.report);
    return r;
  }();
  return t;
}

TEST(Train, SplitIsDisjointCompleteAndDeterministic) {
  const auto& t = synth_trained();
  for (const auto& [cls, s] : t.report.split) {
    std::set<std::string> seen;
    for (const auto* list : {&s.train, &s.validation, &s.dropped}) {
      for (const auto& f : *list)
        EXPECT_TRUE(seen.insert(f).second) << f << " twice";
    }
    EXPECT_EQ(seen.size(), 75u) << cls;
    const std::size_t kept = s.train.size() + s.validation.size();
    EXPECT_EQ(s.validation.size(),
              static_cast<std::size_t>(std::floor(0.2 * static_cast<double>(kept))));
  }
  TrainReport again;
  const TrainedModel m2 = train(t.ds, t.cfg, {}, &again);
  EXPECT_EQ(m2.to_blob(), t.model.to_blob());
  for (const auto& [cls, s] : t.report.split)
    EXPECT_EQ(again.split.at(cls).validation, s.validation);
  // Another split seed gives another split.
  Config other = t.cfg;
  other.train.split_seed = 99;
  TrainReport r3;
  train(t.ds, other, {}, &r3);
  bool differs = false;
  for (const auto& [cls, s] : t.report.split)
    differs |= r3.split.at(cls).validation != s.validation;
  EXPECT_TRUE(differs);
}

TEST(Train, InjectedGlitchesAreDropped) {
  const auto& t = synth_trained();
  // The simulator's truth file lists the glitched demos.
  const auto truth = bbip::test::read_synth_truth(t.ds.root / "synth_truth.csv");
  std::set<std::string> dropped;
  for (const auto& [cls, s] : t.report.split)
    dropped.insert(s.dropped.begin(), s.dropped.end());
  const auto d = bbip::test::tally_drops(truth, dropped);
  for (const auto& g : d.glitches_kept)
    ADD_FAILURE() << g << " was not dropped";
  std::printf("glitched demos %d, kept %zu; natural demos dropped %d of %d\n", d.glitched,
              d.glitches_kept.size(), d.natural_dropped, d.natural);
  EXPECT_GT(d.glitched, 0);
  EXPECT_EQ(d.glitched + d.natural, 225);
  // A rule that dropped everything would drop every glitch too. The rule also drops some natural
  // tails of 15 people's spread: 3 of the default dataset's 661 natural demos, and 1 of 202 here.
  // The bound is issue 20's: at most 1 % of the natural demos.
  EXPECT_LE(d.natural_dropped, d.natural / 100);
}

TEST(Train, ModelStructure) {
  const auto& t = synth_trained();
  const TrainedModel& m = t.model;
  ASSERT_EQ(m.classes(), 3);
  EXPECT_EQ(m.state_size(), 2 + 23 * 9);
  double psum = 0;
  for (int c = 0; c < 3; ++c) {
    const auto& s = t.report.split.at(m.class_names[static_cast<std::size_t>(c)]);
    EXPECT_EQ(m.ensembles[static_cast<std::size_t>(c)].rows(),
              static_cast<Eigen::Index>(s.train.size()));
    EXPECT_NEAR(m.class_priors(c), static_cast<double>(s.train.size()) / m.members(), 1e-15);
    psum += m.class_priors(c);
    // Phase velocity prior: per tick, 1/(T-1) of 2-5 s demos at 120 Hz.
    EXPECT_GT(m.phase_priors(c, 2), 1.0 / 600.0);
    EXPECT_LT(m.phase_priors(c, 2), 1.0 / 240.0);
    EXPECT_GE(m.phase_priors(c, 3), 0.0);
    // Members' phase drawn around 0 with the prior variance.
    EXPECT_LT(m.ensembles[static_cast<std::size_t>(c)].col(0).cwiseAbs().maxCoeff(), 0.06);
  }
  EXPECT_NEAR(psum, 1.0, 1e-12);
  // R: diagonal, the configured scale times the mean squared fit residual of each observed DoF.
  EXPECT_TRUE(m.measurement_noise.isDiagonal());
  for (int d = 0; d < 9; ++d) {
    const double want =
        t.cfg.train.measurement_noise_scale * t.report.fit_rms(d) * t.report.fit_rms(d);
    EXPECT_NEAR(m.measurement_noise(d, d), want, 1e-12 * want);
  }
  EXPECT_GT(m.measurement_noise.diagonal().minCoeff(), 1e-8);
  // The class evidence's noise: the same residual, not inflated (one frame at a time).
  ASSERT_EQ(m.evidence_noise.rows(), 9);
  EXPECT_TRUE(m.evidence_noise.isDiagonal());
  for (int d = 0; d < 9; ++d) {
    const double want = t.report.fit_rms(d) * t.report.fit_rms(d);
    EXPECT_NEAR(m.evidence_noise(d, d), want, 1e-12 * want);
  }
  EXPECT_EQ(m.lda.projection.cols(), 2);
  // The blob verifies against the dimensions the firmware would be built with.
  const auto bytes = m.to_blob();
  bbip::blob::Expected ex;
  ex.dims = m.dims();
  std::vector<float> ws(81);
  bbip::blob::ModelView v;
  EXPECT_EQ(bbip::blob::verify(bytes.data(), bytes.size(), &ex, ws.data(), ws.size(), &v),
            bbip::blob::Status::kOk);
  EXPECT_LT(t.report.seconds, 30.0);
}

TEST(Train, SingleClassIsPlainBip) {
  const auto& t = synth_trained();
  TrainOptions o;
  o.single_class = true;
  const TrainedModel m = train(t.ds, t.cfg, o, nullptr);
  ASSERT_EQ(m.classes(), 1);
  EXPECT_EQ(m.members(), t.model.members());
  EXPECT_EQ(m.lda.projection.cols(), 0);
  EXPECT_DOUBLE_EQ(m.class_priors(0), 1.0);
  EXPECT_NEAR(m.lda.posterior(Eigen::VectorXd::Zero(9))(0), 1.0, 1e-15);
  const auto v = verify_or_throw(m.to_blob(), "single-class");
  EXPECT_EQ(v.dims.classes, 1u);
}

TEST(Train, CapacitySubsamplesDeterministically) {
  const auto& t = synth_trained();
  Config cfg = t.cfg;
  cfg.train.ensemble_capacity = 5;
  const TrainedModel a = train(t.ds, cfg, {}, nullptr);
  const TrainedModel b = train(t.ds, cfg, {}, nullptr);
  for (const auto& e : a.ensembles)
    EXPECT_EQ(e.rows(), 5);
  EXPECT_EQ(a.to_blob(), b.to_blob());
}

TEST(Train, OtherDimensionsEndToEnd) {
  // 2 classes, 2 observed and 3 controlled DoFs, 5 basis functions: nothing assumes the hug.
  const auto dir = scratch("toy");
  write_toy_dataset(dir / "ds", 2, 10, 2, 3, 8);
  const Config cfg = toy_config(dir, 2, 3, "basis: {count: 5, width: 0.03}\n");
  const Dataset ds = read_dataset(dir / "ds", cfg.columns);
  TrainReport rep;
  const TrainedModel m = train(ds, cfg, {}, &rep);
  const auto v = verify_or_throw(m.to_blob(), "toy");
  EXPECT_EQ(v.dims.classes, 2u);
  EXPECT_EQ(v.dims.observed, 2u);
  EXPECT_EQ(v.dims.controlled, 3u);
  EXPECT_EQ(v.dims.basis, 5u);
  EXPECT_EQ(v.dims.lda_rank, 1u);
  EXPECT_EQ(v.dims.state(), 2u + 5u * 5u);
  // The manifest round-trips.
  const fs::path blob = dir / "toy.blob";
  write_file_bytes(blob.string(), m.to_blob());
  write_split_manifest(split_manifest_path(blob), dir / "ds", cfg, {}, rep, v.model_id);
  const auto back = read_split_manifest(split_manifest_path(blob));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.at("k1").validation, rep.split.at("k1").validation);
  EXPECT_EQ(back.at("k0").train, rep.split.at("k0").train);
}

TEST(Train, ConfigSettingsAreValidated) {
  const auto dir = scratch("cfg");
  EXPECT_THROW(toy_config(dir, 1, 1, "basis: {count: 0}\n"), ConfigError);
  EXPECT_THROW(toy_config(dir, 1, 1, "basis: {count: 2.5}\n"), ConfigError);
  EXPECT_THROW(toy_config(dir, 1, 1, "basis: {widht: 0.1}\n"), ConfigError);
  EXPECT_THROW(toy_config(dir, 1, 1, "training: {validation_fraction: x}\n"), ConfigError);
  const Config ok =
      toy_config(dir, 1, 1, "filter: {process_noise: 1.0e-8}\ntraining: {split_seed: 7}\n");
  EXPECT_DOUBLE_EQ(ok.train.process_noise, 1e-8);
  EXPECT_EQ(ok.train.split_seed, 7u);
}

}  // namespace
