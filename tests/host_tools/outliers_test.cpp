// The trainer's outlier rule keeps honest timing variation and still drops glitches (issue 20):
// an early hand is no outlier, every injected glitch of the default dataset goes and at most 1 %
// of its natural demos, no demo of a small clean set goes, nor of the held-out people.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>

#include "../tools/scratch_dir.hpp"
#include "../tools/synth_truth.hpp"
#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/outliers.hpp"
#include "bbip/host/synth.hpp"
#include "bbip/host/urdf_model.hpp"

namespace {

using namespace bbip::host;

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// A reach: each DoF moves from 0 to its goal between arrive - 0.15 and arrive + 0.15 of the
// demo; the partner (controlled DoFs) moves the same way at its own time. Goals differ by 2 cm
// (sd) between demos, as bodies do; 1 mm noise.
Demo reach(int frames, double arrive, double partner_arrive, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.001);
  std::normal_distribution<double> body(0.0, 0.02);
  const double goal = body(rng);
  Demo d;
  d.label = "k";
  d.t.resize(frames);
  d.observed.resize(frames, 3);
  d.controlled.resize(frames, 2);
  for (int i = 0; i < frames; ++i) {
    const double x = static_cast<double>(i) / (frames - 1);
    d.t(i) = i / 120.0;
    for (int k = 0; k < 3; ++k)
      d.observed(i, k) =
          (0.3 + 0.1 * k + goal) * smoothstep((x - arrive + 0.15) / 0.3) + noise(rng);
    for (int k = 0; k < 2; ++k)
      d.controlled(i, k) =
          (0.5 + 0.2 * k + goal) * smoothstep((x - partner_arrive + 0.15) / 0.3) + noise(rng);
  }
  return d;
}

TEST(Outliers, AnEarlyHandIsTimingNotAGlitch) {
  std::mt19937 rng(3);
  std::normal_distribution<double> spread(0.0, 0.02);
  std::vector<Demo> demos;
  for (int i = 0; i < 20; ++i)
    demos.push_back(reach(240 + 7 * i, 0.5 + spread(rng), 0.55 + spread(rng), rng));
  demos[4] = reach(300, 0.35, 0.55, rng);  // this person's hands arrive early
  std::vector<const Demo*> ptr;
  for (const auto& d : demos)
    ptr.push_back(&d);
  const double threshold = outlier_threshold(4.0, 20, 5);

  // The control: at the same normalised time (no alignment) the early demo is far outside its
  // class, so the case can tell the two rules apart.
  double same_time = 0.0;
  for (int p = 0; p < 100; ++p) {
    const double x = p / 99.0;
    auto at = [&](const Demo& d) {
      return d.observed(std::lround(x * static_cast<double>(d.frames() - 1)), 0);
    };
    double s = 0, s2 = 0;
    for (std::size_t i = 0; i < demos.size(); ++i) {
      if (i == 4) continue;
      s += at(demos[i]);
      s2 += at(demos[i]) * at(demos[i]);
    }
    const double m = s / 19.0, sd = std::sqrt(std::max(0.0, (s2 - 19.0 * m * m) / 18.0));
    same_time = std::max(same_time, std::abs(at(demos[4]) - m) / std::max(sd, 1e-9));
  }
  std::printf("the early hand at the same normalised time: %.1f sd (threshold %.2f)\n", same_time,
              threshold);
  EXPECT_GT(same_time, 2.0 * threshold);

  std::vector<OutlierReason> why;
  EXPECT_TRUE(find_outliers(ptr, 4.0, &why).empty())
      << "dropped " << why.size() << ", first at " << (why.empty() ? 0.0 : why[0].sd) << " sd";

  // A glitch of four frames in another demo is still found, where it is.
  demos[11].observed.block(100, 1, 4, 1).array() += 0.3;
  why.clear();
  EXPECT_EQ(find_outliers(ptr, 4.0, &why), std::vector<std::size_t>{11});
  ASSERT_EQ(why.size(), 1u);
  EXPECT_EQ(why[0].dof, 1);
  const double at = 100.0 / static_cast<double>(demos[11].frames() - 1);
  EXPECT_NEAR(why[0].phase, at, 0.02);
  EXPECT_EQ(why[0].threshold, threshold);
}

// The dropped demos of every class of a dataset.
std::set<std::string> dropped_demos(const Dataset& ds, double sigma) {
  std::set<std::string> out;
  for (const auto& cls : ds.classes) {
    const auto demos = ds.demos_of(cls);
    for (const auto i : find_outliers(demos, sigma))
      out.insert(demos[i]->path.lexically_relative(ds.root).generic_string());
  }
  return out;
}

TEST(Outliers, DefaultDatasetLosesEveryGlitchAndAtMostOnePercentOfTheRest) {
  const bbip::test::ScratchDir dir("outliers_default");
  SynthOptions o;
  o.out = dir.path() / "ds";
  synthesize(o, load_default_robot());
  const Config cfg = load_config(default_config_path());
  const Dataset ds = read_dataset(o.out, cfg.columns, false);
  const auto dropped = dropped_demos(ds, cfg.train.outlier_sigma);
  const auto truth = bbip::test::read_synth_truth(o.out / "synth_truth.csv");
  const auto d = bbip::test::tally_drops(truth, dropped);
  for (const auto& g : d.glitches_kept)
    ADD_FAILURE() << g << " was kept";
  std::printf("glitches %d, kept %zu; natural demos dropped %d of %d\n", d.glitched,
              d.glitches_kept.size(), d.natural_dropped, d.natural);
  EXPECT_EQ(d.glitched, 14);
  EXPECT_EQ(d.glitched + d.natural, 675);
  EXPECT_LE(d.natural_dropped, d.natural / 100);
}

TEST(Outliers, SmallCleanSetsLoseNoDemo) {
  // Eight demos per class (eight people, one demo each), no glitch, for ten seeds.
  const bbip::test::ScratchDir dir("outliers_small");
  const Config cfg = load_config(default_config_path());
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SynthOptions o;
    o.out = dir.path() / ("s" + std::to_string(seed));
    o.seed = seed;
    o.participants = 8;
    o.demos_per_class = 1;
    o.switching_demos = 0;
    o.outlier_fraction = 0.0;
    synthesize(o, load_default_robot());
    const Dataset ds = read_dataset(o.out, cfg.columns, false);
    for (const auto& d : dropped_demos(ds, cfg.train.outlier_sigma))
      ADD_FAILURE() << "seed " << seed << ": dropped " << d;
  }
}

TEST(Outliers, HeldOutPeopleLoseNoDemo) {
  // Data no default was chosen on, with more timing spread than the home model.
  const bbip::test::ScratchDir dir("outliers_heldout");
  SynthOptions o;
  o.out = dir.path() / "ds";
  o.population = Population::kHeldOut;
  o.participants = 6;
  o.demos_per_class = 4;
  o.switching_demos = 0;
  o.outlier_fraction = 0.0;
  synthesize(o, load_default_robot());
  const Config cfg = load_config(default_config_path());
  const Dataset ds = read_dataset(o.out, cfg.columns, false);
  for (const auto& d : dropped_demos(ds, cfg.train.outlier_sigma))
    ADD_FAILURE() << "dropped " << d;
}

}  // namespace
