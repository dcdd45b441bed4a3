// The controller tick on the default model: init checks, input handling, determinism, precision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "bbip/fw/controller.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/model.hpp"
#include "bbip/model/hug_default/model_dims.hpp"
#include "bbip/model/hug_default_bip/model_dims.hpp"

namespace {

using Dims = bbip::model::hug_default::Dims;
using BipDims = bbip::model::hug_default_bip::Dims;
using Filter = bbip::fw::Controller<bbip::fw::ExactShape<Dims>, float>;
using FilterD = bbip::fw::Controller<bbip::fw::ExactShape<Dims>, double>;
using bbip::fw::TickStatus;
namespace blob = bbip::blob;

const std::uint8_t* kBlob = bbip::model::hug_default::kBlob;
const std::size_t kBlobSize = bbip::model::hug_default::kBlobSize;

// The committed switching demo used by the golden replay.
const bbip::host::Demo& demo() {
  static const bbip::host::Demo d = bbip::host::select_columns(
      bbip::host::read_csv(std::string(BBIP_SOURCE_DIR) +
                           "/tests/golden/left_high_to_right_high_s01_d01.csv"),
      {{Dims::kObservedNames.begin(), Dims::kObservedNames.end()},
       {Dims::kControlledNames.begin(), Dims::kControlledNames.end()}},
      "");
  return d;
}

// The default model on the host, to derive variants of it.
bbip::host::TrainedModel default_model() {
  std::vector<float> ws(blob::verify_workspace_floats(Dims::kObserved));
  blob::ModelView v;
  EXPECT_EQ(blob::verify(kBlob, kBlobSize, nullptr, ws.data(), ws.size(), &v), blob::Status::kOk);
  return bbip::host::TrainedModel::from_view(v);
}

template <typename F>
std::unique_ptr<F> make(const bbip::fw::ControllerConfig& cfg = {}) {
  auto f = std::make_unique<F>();
  EXPECT_EQ(f->init(kBlob, kBlobSize, cfg), blob::Status::kOk);
  return f;
}

template <typename F, typename S>
void run(F& f, std::vector<typename F::Output>& out) {
  const auto& d = demo();
  S y[Dims::kObserved];
  for (Eigen::Index i = 0; i < d.observed.rows(); ++i) {
    for (int k = 0; k < Dims::kObserved; ++k)
      y[k] = static_cast<S>(d.observed(i, k));
    typename F::Output o;
    EXPECT_EQ(f.tick(y, &o), TickStatus::kUpdated);
    out.push_back(o);
  }
}

TEST(Runtime, VerifiesTheBlobAgainstItsCompileTimeDimensions) {
  auto f = std::make_unique<Filter>();
  // The plain-BIP blob has other dimensions: refused.
  EXPECT_EQ(
      f->init(bbip::model::hug_default_bip::kBlob, bbip::model::hug_default_bip::kBlobSize, {}),
      blob::Status::kDimensionMismatch);
  Filter::Output o;
  EXPECT_EQ(f->tick(nullptr, &o), TickStatus::kNotInitialised);
  // A corrupted copy: refused with the CRC status.
  std::vector<std::uint8_t> bad(kBlob, kBlob + kBlobSize);
  bad[kBlobSize / 2] ^= 0x40;
  EXPECT_EQ(f->init(bad.data(), bad.size(), {}), blob::Status::kSectionCrcMismatch);
  EXPECT_EQ(f->init(kBlob, kBlobSize - 1, {}), blob::Status::kSizeMismatch);
  EXPECT_EQ(f->init(kBlob, kBlobSize, {}), blob::Status::kOk);
}

TEST(Runtime, RepeatedRunsAreBitIdentical) {
  auto a = make<Filter>();
  auto b = make<Filter>();
  std::vector<Filter::Output> oa, ob;
  run<Filter, float>(*a, oa);
  run<Filter, float>(*b, ob);
  ASSERT_EQ(oa.size(), ob.size());
  EXPECT_EQ(std::memcmp(oa.data(), ob.data(), oa.size() * sizeof(Filter::Output)), 0);
  // reset() returns to exactly the same prior and noise stream.
  a->reset();
  std::vector<Filter::Output> oc;
  run<Filter, float>(*a, oc);
  EXPECT_EQ(std::memcmp(oa.data(), oc.data(), oa.size() * sizeof(Filter::Output)), 0);
  // Another seed draws other noise.
  bbip::fw::ControllerConfig cfg;
  cfg.filter.seed = 2;
  auto d = make<Filter>(cfg);
  std::vector<Filter::Output> od;
  run<Filter, float>(*d, od);
  EXPECT_NE(std::memcmp(oa.data(), od.data(), oa.size() * sizeof(Filter::Output)), 0);
}

TEST(Runtime, DoublePrecisionInstantiationAgreesWithFloat) {
  auto f = make<Filter>();
  auto g = make<FilterD>();
  std::vector<Filter::Output> of;
  std::vector<FilterD::Output> og;
  run<Filter, float>(*f, of);
  run<FilterD, double>(*g, og);
  double worst = 0, worst_p = 0, worst_phase = 0;
  for (std::size_t i = 0; i < of.size(); ++i) {
    for (int k = 0; k < Dims::kControlled; ++k) {
      worst = std::max(worst, std::abs(of[i].prediction.controlled[static_cast<std::size_t>(k)] -
                                       og[i].prediction.controlled[static_cast<std::size_t>(k)]));
    }
    for (int c = 0; c < Dims::kClasses; ++c) {
      worst_p = std::max(worst_p,
                         std::abs(of[i].prediction.class_probability[static_cast<std::size_t>(c)] -
                                  og[i].prediction.class_probability[static_cast<std::size_t>(c)]));
    }
    worst_phase = std::max(worst_phase, std::abs(of[i].prediction.phase - og[i].prediction.phase));
  }
  std::printf(
      "float vs double over %zu ticks: controlled %.3g rad, class probability %.3g, phase %.3g\n",
      of.size(), worst, worst_p, worst_phase);
  // Measured (docs/runtime.md): 3.1e-6 rad, 1.7e-5 and 1.8e-6: float rounding (6e-8 relative)
  // amplified by the gain over a few hundred ticks. Both runs are deterministic, so the numbers
  // move only when the code does; the bounds are about three times them. A precision bug (a
  // constant or an accumulator kept in float where the double path differs) shows at 1e-4+.
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(worst_p, 5e-5);
  EXPECT_LT(worst_phase, 5e-6);
}

TEST(Runtime, MissingObservationIsPredictOnly) {
  auto f = make<Filter>();
  Filter::Output o;
  EXPECT_EQ(f->tick(nullptr, &o), TickStatus::kPredictOnly);
  EXPECT_EQ(f->counters().predict_only, 1u);
  EXPECT_GT(o.prediction.phase, 0.0f);  // phase still propagates
}

TEST(Runtime, BadObservationsAreRejectedAndNeverReachTheState) {
  // A NaN or an impossible value must leave exactly the state a predict-only tick leaves.
  for (const float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 42.0f}) {
    auto a = make<Filter>();
    auto b = make<Filter>();
    float y[Dims::kObserved];
    for (int k = 0; k < Dims::kObserved; ++k)
      y[k] = static_cast<float>(demo().observed(0, k));
    y[4] = bad;
    Filter::Output oa, ob;
    const TickStatus st = a->tick(y, &oa);
    EXPECT_EQ(st, std::isnan(bad) || std::isinf(bad) ? TickStatus::kRejectedNonFinite
                                                     : TickStatus::kRejectedImplausible);
    EXPECT_EQ(b->tick(nullptr, &ob), TickStatus::kPredictOnly);
    EXPECT_EQ(std::memcmp(&oa, &ob, sizeof oa), 0);
    for (int j = 0; j < Dims::kMembers; j += 37) {
      EXPECT_EQ(
          std::memcmp(a->filter().member(j), b->filter().member(j), sizeof(float) * Dims::kState),
          0);
    }
    const auto& c = a->counters();
    EXPECT_EQ(c.rejected_non_finite + c.rejected_implausible, 1u);
  }
}

// A marker that moved faster than a hand can (a swap, a glitch) is rejected like a value out of
// range (input_check.hpp).
TEST(Runtime, AMarkerFasterThanAHandIsRejectedUntilAHandCouldBeThere) {
  float y0[Dims::kObserved];
  for (int k = 0; k < Dims::kObserved; ++k)
    y0[k] = static_cast<float>(demo().observed(0, k));
  float jumped[Dims::kObserved];
  std::memcpy(jumped, y0, sizeof y0);
  jumped[4] += 1.0f;  // the left wrist 1 m away from one frame to the next
  // A glitch of one frame: refused, exactly a predict-only tick, and the next frame is used.
  {
    auto a = make<Filter>();
    auto b = make<Filter>();
    Filter::Output oa, ob;
    ASSERT_EQ(a->tick(y0, &oa), TickStatus::kUpdated);
    ASSERT_EQ(b->tick(y0, &ob), TickStatus::kUpdated);
    EXPECT_FALSE(a->usable(jumped));
    EXPECT_EQ(a->tick(jumped, &oa), TickStatus::kRejectedImplausible);
    EXPECT_EQ(b->tick(nullptr, &ob), TickStatus::kPredictOnly);
    EXPECT_EQ(std::memcmp(&oa, &ob, sizeof oa), 0);
    EXPECT_EQ(a->tick(y0, &oa), TickStatus::kUpdated);
    EXPECT_EQ(a->counters().rejected_implausible, 1u);
  }
  // The jump stays: not a hand that got there (10 m/s at 120 Hz allows 1/12 m per tick since the
  // last used frame), but a marker elsewhere. The frames that go on from it are refused with it
  // for reacquire_s (1 s, 120 ticks): the 120th is taken. A frame back where the marker was is
  // taken at once.
  {
    auto f = make<Filter>();
    Filter::Output o;
    ASSERT_EQ(f->tick(y0, &o), TickStatus::kUpdated);
    int refused = 0;
    while (f->tick(jumped, &o) == TickStatus::kRejectedImplausible && refused < 1000)
      ++refused;
    EXPECT_EQ(refused, 119);
    auto g = make<Filter>();
    ASSERT_EQ(g->tick(y0, &o), TickStatus::kUpdated);
    for (int k = 0; k < 50; ++k)
      ASSERT_EQ(g->tick(jumped, &o), TickStatus::kRejectedImplausible);
    EXPECT_EQ(g->tick(y0, &o), TickStatus::kUpdated);
    // A frame refused for its speed does not capture the marker: 20 cm off once, then two
    // ticks without data, then the marker where it was. Within three ticks' motion of the refused
    // frame too, it is nearer to the last used one, and taken.
    auto near = make<Filter>();
    float off[Dims::kObserved];
    std::memcpy(off, y0, sizeof y0);
    off[4] += 0.2f;
    ASSERT_EQ(near->tick(y0, &o), TickStatus::kUpdated);
    ASSERT_EQ(near->tick(off, &o), TickStatus::kRejectedImplausible);
    ASSERT_EQ(near->tick(nullptr, &o), TickStatus::kPredictOnly);
    ASSERT_EQ(near->tick(nullptr, &o), TickStatus::kPredictOnly);
    EXPECT_EQ(near->tick(y0, &o), TickStatus::kUpdated);
    // A dropout is time a hand could move in: after 12 ticks without data the jump is taken.
    auto h = make<Filter>();
    ASSERT_EQ(h->tick(y0, &o), TickStatus::kUpdated);
    for (int k = 0; k < 11; ++k)
      ASSERT_EQ(h->tick(nullptr, &o), TickStatus::kPredictOnly);
    EXPECT_EQ(h->tick(jumped, &o), TickStatus::kUpdated);
  }
  // After a reset (a new hug) there is no earlier frame to judge by; 0 turns the check off.
  {
    auto f = make<Filter>();
    Filter::Output o;
    ASSERT_EQ(f->tick(y0, &o), TickStatus::kUpdated);
    f->reset();
    EXPECT_EQ(f->tick(jumped, &o), TickStatus::kUpdated);
    bbip::fw::ControllerConfig off;
    off.input.max_marker_speed = 0.0f;
    auto g = make<Filter>(off);
    ASSERT_EQ(g->tick(y0, &o), TickStatus::kUpdated);
    EXPECT_EQ(g->tick(jumped, &o), TickStatus::kUpdated);
  }
}

TEST(Runtime, NumericalBlowUpIsDetectedAndReset) {
  // Let absurd values through the plausibility gate: the filter must notice the non-finite
  // numbers, reset to the prior and report it, never output NaN.
  bbip::fw::ControllerConfig cfg;
  cfg.input.max_abs_observation = 3e38f;
  auto f = make<Filter>(cfg);
  float y[Dims::kObserved];
  for (int k = 0; k < Dims::kObserved; ++k)
    y[k] = 3e38f;
  Filter::Output o;
  EXPECT_EQ(f->tick(y, &o), TickStatus::kStateFault);
  EXPECT_EQ(f->counters().state_faults, 1u);
  EXPECT_TRUE(std::isfinite(o.prediction.phase));
  for (float v : o.prediction.controlled)
    EXPECT_TRUE(std::isfinite(v));
  // And it carries on normally.
  for (int k = 0; k < Dims::kObserved; ++k)
    y[k] = static_cast<float>(demo().observed(0, k));
  EXPECT_EQ(f->tick(y, &o), TickStatus::kUpdated);
}

TEST(Runtime, ClassProbabilitiesFollowTheSwitch) {
  auto f = make<Filter>();
  std::vector<Filter::Output> out;
  run<Filter, float>(*f, out);
  for (const auto& o : out) {
    float sum = 0;
    for (float p : o.prediction.class_probability)
      sum += p;
    ASSERT_NEAR(sum, 1.0f, 1e-5f);
    ASSERT_GE(o.prediction.phase, 0.0f);
    ASSERT_LE(o.prediction.phase, 1.0f);
    ASSERT_GE(o.prediction.phase_velocity, 0.0f);
  }
  // left_high_to_right_high: ends right-high (index 2 in the default model).
  EXPECT_EQ(std::string(Dims::kClassNames[2]), "right_high");
  EXPECT_GT(out.back().prediction.class_probability[2], 0.5f);
}

TEST(Runtime, PlainBipIsTheOneClassCaseOfTheSameCode) {
  auto f = std::make_unique<bbip::fw::Controller<bbip::fw::ExactShape<BipDims>, float>>();
  ASSERT_EQ(
      f->init(bbip::model::hug_default_bip::kBlob, bbip::model::hug_default_bip::kBlobSize, {}),
      blob::Status::kOk);
  float y[BipDims::kObserved];
  bbip::fw::Controller<bbip::fw::ExactShape<BipDims>, float>::Output o;
  for (Eigen::Index i = 0; i < demo().observed.rows(); ++i) {
    for (int k = 0; k < BipDims::kObserved; ++k)
      y[k] = static_cast<float>(demo().observed(i, k));
    ASSERT_EQ(f->tick(y, &o), TickStatus::kUpdated);
    ASSERT_EQ(o.prediction.class_probability[0], 1.0f);
  }
  EXPECT_GT(o.prediction.phase, 0.5f);
}

TEST(Runtime, CollapsedEnsembleStaysHealthy) {
  // Every member identical: the innovation covariance is R alone; the filter must stay finite.
  bbip::host::TrainedModel m = default_model();
  for (auto& e : m.ensembles) {
    for (Eigen::Index r = 1; r < e.rows(); ++r)
      e.row(r) = e.row(0);
  }
  const auto bytes = m.to_blob();
  auto f = std::make_unique<Filter>();
  ASSERT_EQ(f->init(bytes.data(), bytes.size(), {}), blob::Status::kOk);
  float y[Dims::kObserved];
  Filter::Output o;
  for (Eigen::Index i = 0; i < demo().observed.rows(); ++i) {
    for (int k = 0; k < Dims::kObserved; ++k)
      y[k] = static_cast<float>(demo().observed(i, k));
    ASSERT_EQ(f->tick(y, &o), TickStatus::kUpdated) << "tick " << i;
  }
  EXPECT_TRUE(std::isfinite(o.prediction.phase));
}

// A blob without ENOI (as format 1.0 wrote it) loads, and its class evidence takes R as the
// frame noise: bit for bit the same as a blob whose ENOI is R. The default model's own ENOI (the
// uninflated residual) gives other probabilities.
TEST(Runtime, BlobWithoutEvidenceNoiseUsesR) {
  bbip::host::TrainedModel without = default_model();
  ASSERT_GT(without.evidence_noise.size(), 0);
  without.evidence_noise.resize(0, 0);
  bbip::host::TrainedModel with_r = default_model();
  with_r.evidence_noise = with_r.measurement_noise;
  const auto a = without.to_blob(), b = with_r.to_blob();
  auto fa = std::make_unique<Filter>(), fb = std::make_unique<Filter>();
  ASSERT_EQ(fa->init(a.data(), a.size(), {}), blob::Status::kOk);
  ASSERT_EQ(fb->init(b.data(), b.size(), {}), blob::Status::kOk);
  std::vector<Filter::Output> oa, ob, od;
  run<Filter, float>(*fa, oa);
  run<Filter, float>(*fb, ob);
  run<Filter, float>(*make<Filter>(), od);
  ASSERT_EQ(oa.size(), ob.size());
  double differs = 0;
  for (std::size_t i = 0; i < oa.size(); ++i) {
    ASSERT_EQ(std::memcmp(&oa[i], &ob[i], sizeof(Filter::Output)), 0) << "tick " << i;
    differs =
        std::max(differs, static_cast<double>(std::fabs(oa[i].prediction.class_probability[0] -
                                                        od[i].prediction.class_probability[0])));
  }
  EXPECT_GT(differs, 0.1);
}

// The low-pass on the class probabilities (default 5 ticks, 6 here): no tick moves a probability
// by more than a = 1 - exp(-1/tau) (the posterior of a frame is in [0, 1]); without it the default
// evidence moves a probability by more than twice that within one tick on the golden switching
// demo (0.60 with the look-ahead; 0.44 with the frame alone, 0.88 with the pure classes).
TEST(Runtime, ClassSmoothingBoundsTheChangePerTick) {
  auto max_step = [](const std::vector<Filter::Output>& out) {
    double m = 0;
    for (std::size_t i = 1; i < out.size(); ++i) {
      for (std::size_t c = 0; c < out[i].prediction.class_probability.size(); ++c) {
        m = std::max(m, static_cast<double>(std::fabs(out[i].prediction.class_probability[c] -
                                                      out[i - 1].prediction.class_probability[c])));
      }
    }
    return m;
  };
  std::vector<Filter::Output> sharp, smooth;
  bbip::fw::ControllerConfig none;
  none.filter.class_smoothing_ticks = 0.0f;
  run<Filter, float>(*make<Filter>(none), sharp);
  bbip::fw::ControllerConfig cfg;
  cfg.filter.class_smoothing_ticks = 6.0f;
  run<Filter, float>(*make<Filter>(cfg), smooth);
  const double a = 1.0 - std::exp(-1.0 / 6.0);
  std::printf(
      "largest change of a class probability in one tick: %.3f sharp, %.3f smoothed "
      "(bound %.3f)\n",
      max_step(sharp), max_step(smooth), a);
  EXPECT_GT(max_step(sharp), 2.0 * a);
  EXPECT_LE(max_step(smooth), a + 1e-5);
  EXPECT_GT(smooth.back().prediction.class_probability[2], 0.9f);  // still ends right-high
}

}  // namespace
