// bbip tune (issue 20): folds by person or by demo, the coordinate-descent rule as documented, and
// a tuned config that reads back to what was chosen.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <map>

#include "../tools/scratch_dir.hpp"
#include "../tools/toy_dataset.hpp"
#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/synth.hpp"
#include "bbip/host/tune.hpp"
#include "bbip/host/urdf_model.hpp"

namespace {

using namespace bbip::host;

TEST(Tune, ThePersonComesFromTheFileName) {
  Demo d;
  d.path = "ds/left_high/p03_d07.csv";
  EXPECT_EQ(person_of(d), "p03");
  d.path = "ds/k0/d007.csv";
  EXPECT_EQ(person_of(d), "");
}

// Checks the trials of one method against the documented rule: per parameter, the taken
// candidate is the lowest and lowers the best so far by more than 1 %; none is taken otherwise.
void expect_rule(const TuneResult& r, const std::string& method, const TrainSettings& chosen) {
  double best = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, std::vector<const TuneTrial*>> by_parameter;
  std::vector<std::string> order;
  for (const auto& t : r.trials) {
    if (t.method != method) continue;
    if (t.parameter == "start") {
      best = t.cv_mse;
      continue;
    }
    if (by_parameter[t.parameter].empty()) order.push_back(t.parameter);
    by_parameter[t.parameter].push_back(&t);
  }
  ASSERT_EQ(order.size(), 4u) << method;
  for (const auto& p : order) {
    const TuneTrial* low = nullptr;
    int taken = 0;
    for (const auto* t : by_parameter[p]) {
      if (low == nullptr || t->cv_mse < low->cv_mse) low = t;
      taken += t->taken ? 1 : 0;
    }
    if (low->cv_mse < best * 0.99) {
      EXPECT_EQ(taken, 1) << method << " " << p;
      EXPECT_TRUE(low->taken) << method << " " << p;
      best = low->cv_mse;
    } else {
      EXPECT_EQ(taken, 0) << method << " " << p;
    }
  }
  const double cv = method == "BIP" ? r.bip_cv_mse : r.bbip_cv_mse;
  EXPECT_EQ(cv, best) << method;
  for (const auto* t : by_parameter["basis.count"]) {
    if (t->taken) {
      EXPECT_EQ(chosen.basis_count, static_cast<int>(t->value));
    }
  }
  for (const auto* t : by_parameter["filter.measurement_noise_scale"]) {
    if (t->taken) {
      EXPECT_EQ(chosen.measurement_noise_scale, t->value);
    }
  }
}

TEST(Tune, FoldsByPersonFollowTheRuleAndTheConfigReadsBack) {
  const bbip::test::ScratchDir dir("tune_people");
  SynthOptions o;
  o.out = dir.path() / "ds";
  o.participants = 4;
  o.demos_per_class = 1;
  o.switching_demos = 0;
  o.outlier_fraction = 0.0;
  synthesize(o, load_default_robot());
  const Config cfg = load_config(default_config_path());
  const Dataset ds = read_dataset(o.out, cfg.columns, false);
  TuneOptions opt;
  opt.folds = 2;
  const TuneResult r = tune(ds, cfg, opt);
  EXPECT_EQ(r.folds, "2 folds by person (4 people)");
  EXPECT_EQ(r.demos, 12u);
  expect_rule(r, "B-BIP", r.bbip);
  expect_rule(r, "BIP", r.bip);

  // The tuned config carries both choices (its file form: Config.WrittenConfigReadsBack).
  const Config tuned = tuned_config(cfg, r);
  EXPECT_EQ(tuned.train.basis_count, r.bbip.basis_count);
  EXPECT_EQ(tuned.train.measurement_noise_scale, r.bbip.measurement_noise_scale);
  ASSERT_TRUE(tuned.single_class_train.has_value());
  EXPECT_EQ(tuned.settings(true).basis_width, r.bip.basis_width);
  EXPECT_EQ(tuned.settings(true).process_noise, r.bip.process_noise);
}

TEST(Tune, FoldsByDemoWhenTheNamesDoNotSayWho) {
  const bbip::test::ScratchDir dir("tune_demos");
  bbip::test::write_toy_dataset(dir.path() / "ds", 2, 6, 2, 1, 5);
  std::ofstream(dir.path() / "toy.yaml") << "dataset: {observed: [o0, o1], controlled: [c0]}\n";
  const Config cfg = load_config(dir.path() / "toy.yaml");
  const Dataset ds = read_dataset(dir.path() / "ds", cfg.columns, false);
  TuneOptions opt;
  opt.bip = false;
  const TuneResult r = tune(ds, cfg, opt);
  EXPECT_EQ(r.folds, "5 folds by demo (the file names do not say who)");
  expect_rule(r, "B-BIP", r.bbip);
  for (const auto& t : r.trials)
    EXPECT_NE(t.method, "BIP");
  // The same folds and scores again: deterministic although the folds run in parallel.
  const TuneResult again = tune(ds, cfg, opt);
  ASSERT_EQ(again.trials.size(), r.trials.size());
  for (std::size_t i = 0; i < r.trials.size(); ++i)
    EXPECT_EQ(again.trials[i].cv_mse, r.trials[i].cv_mse) << i;
}

}  // namespace
