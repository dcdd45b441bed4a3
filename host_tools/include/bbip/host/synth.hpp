// bbip synth: the hug demonstration simulator (docs/dataset.md explains the generative model).
//
// The robot plays class-specific hug trajectories open loop (response elicitation, paper
// Section IV-A); a simulated person responds to the robot's end effectors, seen through the
// firmware's forward kinematics, with a reaction lag and their own body and style; a motion
// capture model adds noise. Everything is drawn from counter-based seeded streams, so one seed
// gives byte-identical files, and each demo's stream depends only on (seed, folder, person, demo).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "bbip/host/urdf_model.hpp"

namespace bbip::host {

// Whom the simulator draws: the home model (the training pool and the switching people) or the
// held-out people, a third person model no default is chosen on (docs/dataset.md).
enum class Population { kHome, kHeldOut };
struct PopulationModel;  // what a population draws from (synth.cpp)

struct SynthOptions {
  std::filesystem::path out;
  std::uint64_t seed = 1;
  int participants = 15;           // training-pool people; each does K demos of every class
  int demos_per_class = 15;        // K
  int switching_demos = 25;        // per transition
  int switching_participants = 5;  // new people (not in the training pool)
  double rate_hz = 120.0;
  double outlier_fraction = 0.02;  // non-switching demos that get a marker glitch
  Population population = Population::kHome;
  // When set, each switching demo's unswitched twin is written to
  // <unswitched_out>/<transition>/<name>.csv (same person, draws and noise; the robot never
  // switches): what the demo would have been without the switch, for the information bound
  // of host_tools/scripts/switch_bound.py. Not part of the dataset.
  std::filesystem::path unswitched_out;
  // An output folder that is not empty is refused (a stale demo left there would join the new
  // dataset unnoticed). With overwrite, a folder holding only what bbip synth writes (folders of
  // .csv files) is emptied first; anything else in it is still refused, so no other data is lost.
  bool overwrite = false;
};

// Everything the simulator drew for one demo (also written to <out>/synth_truth.csv).
struct DemoTruth {
  std::string file;   // relative to the dataset root
  std::string label;  // class or transition
  std::string person;
  double duration_s = 0;
  double lag_s = 0;
  double height_m = 0;
  double distance_m = 0;
  double arm_length_m = 0;
  double switch_phase = -1;  // robot phase at which the blend starts; -1: not switching
  std::string glitch;        // "" or "<column>@<t>s+<frames>"
  double min_arm_clearance_m = 0;
  double max_speed_ratio = 0;  // max over joints and time of |qdot| / velocity limit
};

struct SynthResult {
  std::vector<std::string> header;  // t, observed columns, controlled columns
  std::vector<DemoTruth> demos;
  double seconds = 0;
};

// One generated demo in memory: rows = frames, columns = header.
struct GeneratedDemo {
  Eigen::MatrixXd table;
  DemoTruth truth;
  Eigen::MatrixXd unswitched;  // switching demos: the twin without the switch; else empty
};

class HugSimulator {
 public:
  // `robot` must have two 7-joint chains (left, right) in that order.
  explicit HugSimulator(const RobotDescription& robot, double rate_hz = 120.0,
                        Population population = Population::kHome);

  static const std::vector<std::string>& classes();  // left_high, middle, right_high
  std::vector<std::string> header() const;

  // from_class == to_class: a non-switching demo.
  GeneratedDemo generate(std::uint64_t seed, const std::string& stream, int person_index,
                         int demo_index, int from_class, int to_class, bool allow_glitch,
                         double outlier_fraction) const;

 private:
  struct Impl;
  std::vector<std::string> joint_names_;
  fw::ArmChain<double, 7> left_{};
  fw::ArmChain<double, 7> right_{};
  std::vector<fw::Capsule<double>> left_caps_, right_caps_;
  double rate_hz_;
  const PopulationModel* population_;
  double wrap_z_low_ = 0, wrap_z_high_ = 0;
};

// Writes the whole dataset under options.out and returns what it drew.
SynthResult synthesize(const SynthOptions& options, const RobotDescription& robot);

}  // namespace bbip::host
