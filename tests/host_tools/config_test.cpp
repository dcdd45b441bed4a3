// One set of defaults: the code's and the default config's are the same, a key left out gets the
// documented default and is named, and a config without its dataset section says what it needs.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "../tools/scratch_dir.hpp"
#include "bbip/host/config.hpp"

namespace {

using bbip::host::Config;
using bbip::host::ConfigError;
using bbip::host::load_config;
using bbip::host::TrainSettings;

void expect_same(const TrainSettings& a, const TrainSettings& b) {
  EXPECT_EQ(a.basis_count, b.basis_count);
  EXPECT_EQ(a.basis_width, b.basis_width);
  EXPECT_EQ(a.ridge, b.ridge);
  EXPECT_EQ(a.phase_prior_variance, b.phase_prior_variance);
  EXPECT_EQ(a.process_noise, b.process_noise);
  EXPECT_EQ(a.tick_rate_hz, b.tick_rate_hz);
  EXPECT_EQ(a.measurement_noise_scale, b.measurement_noise_scale);
  EXPECT_EQ(a.ensemble_capacity, b.ensemble_capacity);
  EXPECT_EQ(a.split_seed, b.split_seed);
  EXPECT_EQ(a.validation_fraction, b.validation_fraction);
  EXPECT_EQ(a.outlier_sigma, b.outlier_sigma);
}

std::filesystem::path write(const bbip::test::ScratchDir& dir, const std::string& text) {
  const auto p = dir.path() / "c.yaml";
  std::ofstream(p) << text;
  return p;
}

TEST(Config, CodeDefaultsAreTheDefaultConfig) {
  const Config cfg = load_config(bbip::host::default_config_path());
  expect_same(cfg.train, TrainSettings{});
  EXPECT_TRUE(cfg.defaulted.empty());  // the default config sets every key
  EXPECT_EQ(cfg.units.observed, "m");
  EXPECT_EQ(cfg.units.controlled, "rad");
}

// A config of columns only trains like the default config and names each key it left out.
TEST(Config, KeysLeftOutGetTheDefaultsAndAreNamed) {
  const bbip::test::ScratchDir dir("config_defaults");
  const Config cfg = load_config(write(dir, "dataset: {observed: [a], controlled: [b]}\n"));
  expect_same(cfg.train, load_config(bbip::host::default_config_path()).train);
  ASSERT_EQ(cfg.defaulted.size(), 11u);
  EXPECT_NE(
      std::find(cfg.defaulted.begin(), cfg.defaulted.end(), "filter.measurement_noise_scale 300"),
      cfg.defaulted.end());
  EXPECT_TRUE(cfg.units.controlled.empty());
  const Config some = load_config(write(dir,
                                        "dataset: {observed: [a], controlled: [b]}\n"
                                        "filter: {measurement_noise_scale: 30}\n"));
  EXPECT_EQ(some.train.measurement_noise_scale, 30.0);
  EXPECT_EQ(some.defaulted.size(), 10u);
}

TEST(Config, NoDatasetSectionShowsTheExpectedForm) {
  const bbip::test::ScratchDir dir("config_dataset");
  for (const char* yaml : {"observed: [a]\ncontrolled: [b]\n", "basis: {count: 5}\n",
                           "dataset: {observed: [a], controlled: [b], unit: m}\n"}) {
    try {
      load_config(write(dir, yaml));
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("expected a section of this form:\n  dataset:\n    observed: ["),
                std::string::npos)
          << what;
    }
  }
}

// Found by fuzz.config_yaml: a key that is a list or a mapping made yaml-cpp throw its own
// exception past the parse, not a ConfigError naming the file.
TEST(Config, AKeyThatIsNotANameIsTheFilesError) {
  const bbip::test::ScratchDir dir("config_key");
  for (const char* yaml : {"[a, b]: 1\n", "dataset:\n  {x: 1}: [a]\n",
                           "dataset: {observed: [a, [b]], controlled: [c]}\n"}) {
    try {
      load_config(write(dir, yaml));
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("c.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(Config, UnitsAreRead) {
  const bbip::test::ScratchDir dir("config_units");
  const Config cfg = load_config(
      write(dir, "dataset: {observed: [a], controlled: [b], units: {controlled: m}}\n"));
  EXPECT_EQ(cfg.units.controlled, "m");
  EXPECT_TRUE(cfg.units.observed.empty());
  EXPECT_THROW(load_config(write(dir,
                                 "dataset: {observed: [a], controlled: [b], "
                                 "units: {speed: m/s}}\n")),
               ConfigError);
}

TEST(Config, WrittenConfigReadsBack) {
  // write_config (bbip tune's output) reads back to the same values, single_class included;
  // without that section BIP trains with B-BIP's settings.
  const bbip::test::ScratchDir dir("config_written");
  Config cfg = load_config(bbip::host::default_config_path());
  EXPECT_FALSE(cfg.single_class_train.has_value());
  EXPECT_EQ(&cfg.settings(true), &cfg.train);
  cfg.train.basis_count = 7;
  cfg.train.process_noise = 1.0 / 3.0 * 1e-7;
  TrainSettings bip = cfg.train;
  bip.basis_count = 11;
  bip.basis_width = 0.006;
  bip.measurement_noise_scale = 30.0;
  cfg.single_class_train = bip;
  const auto path = dir.path() / "tuned.yaml";
  bbip::host::write_config(cfg, path, "written by a test\nsecond line");
  const Config back = load_config(path);
  expect_same(back.train, cfg.train);
  ASSERT_TRUE(back.single_class_train.has_value());
  expect_same(*back.single_class_train, bip);
  EXPECT_EQ(back.columns.observed, cfg.columns.observed);
  EXPECT_EQ(back.columns.controlled, cfg.columns.controlled);
  EXPECT_EQ(back.units.observed, "m");
  EXPECT_EQ(back.units.controlled, "rad");
  EXPECT_EQ(back.robot.urdf, cfg.robot.urdf);
  EXPECT_EQ(back.robot.chains, cfg.robot.chains);
  ASSERT_TRUE(back.safety.enabled);
  EXPECT_EQ(back.safety.margin_m, cfg.safety.margin_m);
  EXPECT_EQ(back.safety.time_to_full_speed_s, cfg.safety.time_to_full_speed_s);
  EXPECT_EQ(back.safety.gjk_iterations, cfg.safety.gjk_iterations);
  EXPECT_EQ(back.safety.keepout_centre, cfg.safety.keepout_centre);
  EXPECT_EQ(back.safety.keepout_radius_m, cfg.safety.keepout_radius_m);
  EXPECT_TRUE(back.defaulted.empty());
}

TEST(Config, TheSafetySectionIsCheckedAndItsDefaultsAreTheDefaultConfigs) {
  // Issue 21: the default config's safety section is what a bare one gives, and a malformed one
  // is refused.
  const bbip::test::ScratchDir dir("config_safety");
  const Config def = load_config(bbip::host::default_config_path());
  const Config bare = load_config(
      write(dir,
            "dataset: {observed: [head_x, head_y, head_z], controlled: [b]}\nsafety: {keepout: "
            "{centre: [head_x, head_y, head_z]}}\n"));
  ASSERT_TRUE(bare.safety.enabled);
  EXPECT_EQ(bare.safety.margin_m, def.safety.margin_m);
  EXPECT_EQ(bare.safety.time_to_full_speed_s, def.safety.time_to_full_speed_s);
  EXPECT_EQ(bare.safety.gjk_iterations, def.safety.gjk_iterations);
  EXPECT_EQ(bare.safety.keepout_radius_m, def.safety.keepout_radius_m);
  EXPECT_FALSE(
      load_config(write(dir, "dataset: {observed: [a], controlled: [b]}\n")).safety.enabled);
  for (const char* bad :
       {"safety: {margin: 0.02}\n", "safety: {gjk_iterations: 2.5}\n",
        "safety: {keepout: {centre: [a, a]}}\n", "safety: {keepout: {centre: [a, b, c]}}\n",
        "safety: {keepout: {centre: [a, a, a]}}\n",
        "safety: {keepout: {centre: [a, a, a], size: 1}}\n"}) {
    const std::string yaml = std::string("dataset: {observed: [a], controlled: [b]}\n") + bad;
    EXPECT_THROW(load_config(write(dir, yaml)), ConfigError) << bad;
  }
}

}  // namespace
