// A tiny 2-class model with other DoF counts, trained, code-generated and compiled by the build
// (tests/CMakeLists.txt), running through the same firmware filter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "bbip/fw/blended_filter.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/model.hpp"
#include "bbip/model/toy/model_dims.hpp"

namespace {

// The toy's demos last about 1 s (120 ticks), a fifth of a hug, so the look-ahead evidence is
// scaled alike where a test reads its frames: 24 ticks (the default, 0.2 s) become 5.
constexpr float kToyLookahead = 5.0f;

using Dims = bbip::model::toy::Dims;
using Filter = bbip::fw::BlendedFilter<bbip::fw::ExactShape<Dims>, float>;

// The compiled-in toy model, verified, as a host model the tests can change and write back.
bbip::host::TrainedModel toy_model() {
  std::vector<float> ws(64);
  bbip::blob::ModelView v;
  const auto st = bbip::blob::verify(bbip::model::toy::kBlob, bbip::model::toy::kBlobSize, nullptr,
                                     ws.data(), ws.size(), &v);
  EXPECT_EQ(st, bbip::blob::Status::kOk);
  return bbip::host::TrainedModel::from_view(v);
}

// A curve over the hug from per-basis weights w (m.basis of them): sum_b phi_b(phase) w_b, the
// toy model's basis functions at a phase.
double basis_curve(const bbip::host::TrainedModel& m, double phase, const double* w) {
  double acc = 0;
  for (int b = 0; b < m.basis; ++b) {
    const double d = phase - m.basis_centres(b);
    acc += std::exp(-d * d / (2 * m.basis_width)) * w[b];
  }
  return acc;
}

TEST(TinyModel, GeneratedDimensions) {
  EXPECT_EQ(Dims::kClasses, 2);
  EXPECT_EQ(Dims::kObserved, 2);
  EXPECT_EQ(Dims::kControlled, 3);
  EXPECT_EQ(Dims::kBasis, 5);
  EXPECT_EQ(Dims::kLdaRank, 1);
  EXPECT_EQ(Dims::kState, 2 + 5 * 5);
  EXPECT_EQ(bbip::model::toy::ObservedIndex::o1, 1);
  EXPECT_EQ(bbip::model::toy::ControlledIndex::c2, 2);
  EXPECT_STREQ(Dims::kClassNames[1], "k1");
}

TEST(TinyModel, FiltersItsOwnDemosAndTellsTheClasses) {
  auto f = std::make_unique<Filter>();
  ASSERT_EQ(f->init(bbip::model::toy::kBlob, bbip::model::toy::kBlobSize, {}),
            bbip::blob::Status::kOk);
  for (int cls = 0; cls < 2; ++cls) {
    const auto table = bbip::host::read_csv(std::string(BBIP_TOY_DATASET) + "/k" +
                                            std::to_string(cls) + "/d000.csv");
    const auto demo = bbip::host::select_columns(table, {{"o0", "o1"}, {"c0", "c1", "c2"}}, "");
    f->reset();
    Filter::Output out;
    double se = 0, own = 0;
    for (Eigen::Index i = 0; i < demo.observed.rows(); ++i) {
      const float y[2] = {static_cast<float>(demo.observed(i, 0)),
                          static_cast<float>(demo.observed(i, 1))};
      ASSERT_EQ(f->tick(y, &out), bbip::fw::TickStatus::kUpdated);
      for (int k = 0; k < 3; ++k) {
        const double e = out.controlled[static_cast<std::size_t>(k)] - demo.controlled(i, k);
        se += e * e;
      }
      own += out.class_probability[static_cast<std::size_t>(cls)];
    }
    const auto n = static_cast<double>(demo.observed.rows());
    const double mse = se / (3.0 * n);
    const double var =
        (demo.controlled.rowwise() - demo.controlled.colwise().mean()).array().square().mean();
    std::printf(
        "toy class k%d: MSE %.5f (signal variance %.5f), mean p(own class) %.3f, final phase "
        "%.3f\n",
        cls, mse, var, own / n, out.phase);
    // The per-frame LDA is linear in the observation: late in k1's demo its trajectory crosses
    // into k0's side, so the check is on the mean probability, and on the explained variance.
    EXPECT_GT(own / n, 0.6);
    EXPECT_LT(mse, 0.25 * var);
    EXPECT_GT(out.phase, 0.7f);
  }
}

// Two classes whose observed DoF o0 makes the same bump, at different times in the hug: k0 early
// (phase 0.25), k1 late (0.76). Over a whole demo both give the same values equally often, so no
// evidence that looks at a frame alone can tell them apart (a fitted LDA would be blind: here
// its coefficients are zero). Where the hug is tells them apart: the default class evidence reads
// each class's demos at its members' current phases, so at the top of a class's own bump it must
// be sure of that class.
TEST(TinyModel, ClassEvidenceTellsClassesThatDifferOnlyInTiming) {
  bbip::host::TrainedModel m = toy_model();
  const int B = m.basis;
  // o0 weights per class (5 basis functions), o1 flat; members vary by +-10 %.
  const double rise[2][5] = {{0, 1, 0, 0, 0}, {0, 0, 0, 1, 0}};
  for (int c = 0; c < 2; ++c) {
    auto& e = m.ensembles[static_cast<std::size_t>(c)];
    for (Eigen::Index j = 0; j < e.rows(); ++j) {
      const double gain = 1.0 + 0.05 * static_cast<double>(j % 5 - 2);
      for (int b = 0; b < B; ++b) {
        e(j, 2 + b) = gain * rise[c][b];
        e(j, 2 + B + b) = 0.01 * static_cast<double>(j % 3 - 1);
      }
    }
  }
  m.lda.coef.setZero();
  m.lda.intercept = m.class_priors.array().log();
  m.evidence_noise = Eigen::Matrix2d::Identity() * 1e-3;
  const auto bytes = m.to_blob();

  const double flat[5] = {};
  auto truth = [&](int c, double phase, int o) {
    return basis_curve(m, phase, o == 0 ? rise[c] : flat);
  };
  for (const auto evidence :
       {bbip::fw::ClassEvidence::kPriorPredictive, bbip::fw::ClassEvidence::kLda}) {
    for (int cls = 0; cls < 2; ++cls) {
      auto f = std::make_unique<Filter>();
      bbip::fw::FilterConfig cfg;
      cfg.class_evidence = evidence;
      cfg.evidence_lookahead_ticks = kToyLookahead;
      ASSERT_EQ(f->init(bytes.data(), bytes.size(), cfg), bbip::blob::Status::kOk);
      // Demo speed: the class's mean phase velocity; stop at the top of the class's bump.
      const double vel = m.phase_priors(cls, 2);
      const int ticks = static_cast<int>(m.basis_centres(cls == 0 ? 1 : 3) / vel);
      Filter::Output out;
      for (int i = 0; i < ticks; ++i) {
        const double phase = vel * i;
        const float y[2] = {static_cast<float>(truth(cls, phase, 0)),
                            static_cast<float>(truth(cls, phase, 1))};
        ASSERT_EQ(f->tick(y, &out), bbip::fw::TickStatus::kUpdated);
      }
      const float own = out.class_probability[static_cast<std::size_t>(cls)];
      std::printf("evidence %s, class k%d: p(own class) %.4f at phase %.3f\n",
                  evidence == bbip::fw::ClassEvidence::kLda ? "lda" : "prior", cls, own, out.phase);
      if (evidence == bbip::fw::ClassEvidence::kPriorPredictive) {
        EXPECT_GT(own, 0.95f);
      } else {
        EXPECT_NEAR(own, static_cast<float>(m.class_priors(cls)), 1e-5f);
      }
    }
  }
}

// The toy model with two classes whose o0 sits at level 0 (k0) and 1 (k1) all through the hug
// (each member 1 % off), o1 at 0, even priors and evidence noise (1 cm)^2.
bbip::host::TrainedModel two_level_model() {
  bbip::host::TrainedModel m = toy_model();
  const int B = m.basis;
  for (int c = 0; c < 2; ++c) {
    auto& e = m.ensembles[static_cast<std::size_t>(c)];
    for (Eigen::Index j = 0; j < e.rows(); ++j) {
      for (int b = 0; b < B; ++b) {
        e(j, 2 + b) = static_cast<double>(c) * (1.0 + 0.01 * static_cast<double>(j % 5 - 2));
        e(j, 2 + B + b) = 0.01 * static_cast<double>(j % 3 - 1);
      }
    }
  }
  m.class_priors.setConstant(0.5);
  m.evidence_noise = Eigen::Matrix2d::Identity() * 1e-4;
  return m;
}

// The model's basis functions summed at a phase (about 1 in the middle of the hug).
double sum_of_basis(const bbip::host::TrainedModel& m, double phase) {
  const std::vector<double> ones(static_cast<std::size_t>(m.basis), 1.0);
  return basis_curve(m, phase, ones.data());
}

// Two classes whose o0 sits at level 0 (k0) and 1 (k1) all through the hug. A person a quarter
// of the way from k0 to k1 (as in a change of hug) is explained by the blend alpha = 1/4 of the
// pair, so with the blend hypotheses p(k1) is 1/4; the pure-class evidence can only say k0.
TEST(TinyModel, BlendHypothesesReadAFrameBetweenTwoClasses) {
  const bbip::host::TrainedModel m = two_level_model();
  const auto bytes = m.to_blob();
  // The basis functions sum to about 1 in the middle of the hug, so o0 is about the level there;
  // y is 1/4 of the way between the two classes' predictions at the filter's phase.
  for (const int levels : {3, 0}) {
    auto f = std::make_unique<Filter>();
    bbip::fw::FilterConfig cfg;
    cfg.class_blend_levels = levels;
    // The frame alone: with the pure classes, this frame (which follows the filter's own phase)
    // jumps with the posterior, and its slope with it (LookAheadEvidenceReadsWhereTheFrameIsGoing
    // has the look-ahead).
    cfg.evidence_lookahead_ticks = levels > 0 ? cfg.evidence_lookahead_ticks : 0.0f;
    cfg.class_smoothing_ticks = 0.0f;  // this frame's posterior, not a low-pass of the last ones
    ASSERT_EQ(f->init(bytes.data(), bytes.size(), cfg), bbip::blob::Status::kOk);
    Filter::Output out;
    for (int i = 0; i < 40; ++i) {
      const double basis_sum = sum_of_basis(m, static_cast<double>(out.phase));
      const float y[2] = {static_cast<float>(0.25 * basis_sum), 0.0f};
      ASSERT_EQ(f->tick(y, &out), bbip::fw::TickStatus::kUpdated);
    }
    const float p1 = out.class_probability[1];
    std::printf("blend levels %d: p(k1) %.4f at phase %.3f\n", levels, p1, out.phase);
    if (levels > 0) {
      EXPECT_NEAR(p1, 0.25f, 0.03f);
    } else {
      EXPECT_LT(p1, 0.01f);
    }
  }
}

// The same two classes. A person moving steadily from k0 towards k1, a quarter of the way there
// and 0.02 (of the distance) a tick on: the frame alone reads the blend alpha = 1/4, and the frame
// ahead (24 ticks on, 0.73 of the way) reads the blend alpha = 3/4. A person standing still at a
// quarter reads 1/4 with or without the look-ahead. A missing frame restarts the slope, so the
// next frames read the frame alone until the slope has its frames again.
TEST(TinyModel, LookAheadEvidenceReadsWhereTheFrameIsGoing) {
  const bbip::host::TrainedModel m = two_level_model();
  const auto bytes = m.to_blob();
  // p(k1) after 40 ticks of a person at level(i) (times the basis sum at the filter's phase),
  // with a missing frame at tick `gap` (none if negative).
  auto run = [&](float lookahead, double speed, int gap) {
    auto f = std::make_unique<Filter>();
    bbip::fw::FilterConfig cfg;
    cfg.evidence_lookahead_ticks = lookahead;
    cfg.class_smoothing_ticks = 0.0f;  // this frame's posterior, not a low-pass of the last ones
    EXPECT_EQ(f->init(bytes.data(), bytes.size(), cfg), bbip::blob::Status::kOk);
    Filter::Output out;
    for (int i = 0; i < 40; ++i) {
      const double basis_sum = sum_of_basis(m, static_cast<double>(out.phase));
      const double level = 0.25 - speed * static_cast<double>(39 - i);
      const float y[2] = {static_cast<float>(level * basis_sum), 0.0f};
      const auto st = f->tick(i == gap ? nullptr : y, &out);
      EXPECT_EQ(st, i == gap ? bbip::fw::TickStatus::kPredictOnly : bbip::fw::TickStatus::kUpdated);
    }
    return static_cast<double>(out.class_probability[1]);
  };
  const double moving = run(24.0f, 0.02, -1);
  const double moving_frame_alone = run(0.0f, 0.02, -1);
  const double still = run(24.0f, 0.0, -1);
  const double after_gap = run(24.0f, 0.02, 36);     // 3 frames since the gap: the frame alone
  const double gap_refilled = run(24.0f, 0.02, 30);  // 9 frames since: the slope is back
  std::printf(
      "p(k1): moving %.4f (frame alone %.4f), still %.4f, 3 / 9 frames after a gap %.4f / %.4f\n",
      moving, moving_frame_alone, still, after_gap, gap_refilled);
  EXPECT_NEAR(moving_frame_alone, 0.25, 0.03);
  EXPECT_NEAR(moving, 0.75, 0.03);
  EXPECT_NEAR(still, 0.25, 0.03);
  EXPECT_NEAR(after_gap, 0.25, 0.03);
  EXPECT_NEAR(gap_refilled, 0.75, 0.03);
}

// The frame ahead is a straight line, y + T v, so where a motion slows down it overshoots the
// demo's curve. Each member's demo is extrapolated the same way, so a person who follows a class's
// demo exactly still reads that class there. Here o0 rises and slows down in k1 (weights 0, 2.4,
// 4, 4.8, 5) and runs 0.3 above it all the way in k0 (about 0.5: 50 times the evidence noise's
// sigma); o1 is the same ramp in both and pins the phase. Reading k1's demo at phase + T (on its
// curve) against the overshooting line hands the frame to the blends towards k0: p(k1) 0.76 at
// the look-ahead below and 0.60 at twice it (the look-ahead as it was before the extrapolation).
TEST(TinyModel, LookAheadExtrapolatesTheDemosLikeTheFrame) {
  bbip::host::TrainedModel m = toy_model();
  const int B = m.basis;
  const double curve[5] = {0.0, 2.4, 4.0, 4.8, 5.0};
  const double ramp[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
  for (int c = 0; c < 2; ++c) {
    auto& e = m.ensembles[static_cast<std::size_t>(c)];
    for (Eigen::Index j = 0; j < e.rows(); ++j) {
      for (int b = 0; b < B; ++b) {
        e(j, 2 + b) =
            (curve[b] + (c == 0 ? 0.3 : 0.0)) * (1.0 + 0.001 * static_cast<double>(j % 5 - 2));
        e(j, 2 + B + b) = ramp[b];
      }
    }
  }
  m.class_priors.setConstant(0.5);
  m.evidence_noise = Eigen::Matrix2d::Identity() * 1e-4;
  const auto bytes = m.to_blob();
  auto demo = [&](double phase, int o) { return basis_curve(m, phase, o == 0 ? curve : ramp); };
  // The lowest p(k1) from phase 0.4 to 0.8, where the motion slows down most (its speed halves),
  // while a person follows k1's demo at its mean speed.
  auto lowest = [&](float lookahead) {
    auto f = std::make_unique<Filter>();
    bbip::fw::FilterConfig cfg;
    cfg.evidence_lookahead_ticks = lookahead;
    cfg.class_smoothing_ticks = 0.0f;  // this frame's posterior, not a low-pass of the last ones
    EXPECT_EQ(f->init(bytes.data(), bytes.size(), cfg), bbip::blob::Status::kOk);
    const double vel = m.phase_priors(1, 2);
    const int ticks = static_cast<int>(0.8 / vel);
    Filter::Output out;
    double low = 1.0;
    for (int i = 0; i < ticks; ++i) {
      const float y[2] = {static_cast<float>(demo(vel * i, 0)),
                          static_cast<float>(demo(vel * i, 1))};
      EXPECT_EQ(f->tick(y, &out), bbip::fw::TickStatus::kUpdated);
      if (vel * i >= 0.4) low = std::min(low, static_cast<double>(out.class_probability[1]));
    }
    return low;
  };
  const double ahead = lowest(kToyLookahead);
  const double ahead_long = lowest(2 * kToyLookahead);
  const double frame_alone = lowest(0.0f);
  std::printf(
      "lowest p(k1) following k1's demo as it slows: look-ahead %.4f (twice as far %.4f), frame "
      "alone %.4f\n",
      ahead, ahead_long, frame_alone);
  EXPECT_GT(frame_alone, 0.95);
  EXPECT_GT(ahead, 0.95);
  EXPECT_GT(ahead_long, 0.95);
}

}  // namespace
