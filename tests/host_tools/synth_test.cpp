// The hug simulator: determinism, shapes, joint limits, arm clearance, class structure.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../tools/scratch_dir.hpp"
#include "../tools/synth_truth.hpp"
#include "bbip/fw/collision.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/synth.hpp"
#include "bbip/host/urdf_model.hpp"

namespace {

namespace fs = std::filesystem;
using bbip::host::SynthOptions;
using Q7 = Eigen::Matrix<double, 7, 1>;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), root).generic_string()] = slurp(e.path());
  }
  return out;
}

const bbip::host::RobotDescription& robot() {
  static const auto r = bbip::host::load_default_robot();
  return r;
}

// A small dataset shared by the tests of this file (generated once).
const fs::path& small_dataset() {
  // One folder per process (ctest runs each test of this file as its own process, in parallel),
  // removed at exit.
  static const bbip::test::ScratchDir dir("synth_test_small",
                                          bbip::test::ScratchDir::OnFailure::kRemove);
  static const bool written = [] {
    SynthOptions o;
    o.out = dir.path();
    o.seed = 11;
    o.participants = 4;
    o.demos_per_class = 4;
    o.switching_demos = 6;
    o.switching_participants = 3;
    bbip::host::synthesize(o, robot());
    return true;
  }();
  (void)written;
  return dir.path();
}

bbip::host::ColumnSpec default_columns() {
  bbip::host::HugSimulator sim(robot());
  auto h = sim.header();
  return {{h.begin() + 1, h.begin() + 10}, {h.begin() + 10, h.end()}};
}

TEST(Synth, SameSeedSameBytes) {
  // Per process: two test runs on one machine must not share (and delete) each other's files.
  const bbip::test::ScratchDir sa("synth_det_a"), sb("synth_det_b");
  const fs::path& a = sa.path();
  const fs::path& b = sb.path();
  SynthOptions o;
  o.participants = 2;
  o.demos_per_class = 2;
  o.switching_demos = 2;
  o.seed = 5;
  o.out = a;
  bbip::host::synthesize(o, robot());
  o.out = b;
  bbip::host::synthesize(o, robot());
  const auto ta = tree(a), tb = tree(b);
  ASSERT_EQ(ta.size(), 3u * 4u + 2u * 2u + 1u);
  EXPECT_TRUE(ta == tb);
  // Another seed writes other bytes.
  o.seed = 6;
  o.out = b;
  fs::remove_all(b);
  bbip::host::synthesize(o, robot());
  EXPECT_NE(tree(b).at("middle/p01_d01.csv"), ta.at("middle/p01_d01.csv"));
}

TEST(Synth, DemoDoesNotDependOnDatasetSize) {
  // Counter-based streams: p02_d03 of class `middle` is the same file in any dataset size.
  bbip::host::HugSimulator sim(robot());
  const auto g1 = sim.generate(11, "demo", 1, 2, 1, 1, true, 0.02);
  const auto t = bbip::host::read_csv(small_dataset() / "middle/p02_d03.csv");
  ASSERT_EQ(t.values.rows(), g1.table.rows());
  EXPECT_LT((t.values - g1.table).cwiseAbs().maxCoeff(), 5e-7);  // 6 decimals in the file
}

TEST(Synth, HeldOutPeopleDrawFromTheirOwnModel) {
  // The held-out population (docs/dataset.md): other streams, so other people, and draws inside
  // its own ranges: reaction lags U(0.25, 0.50) s +- N(0, 0.05), heights U(1.45, 2.00) m,
  // durations U(2, 6.5) s.
  bbip::host::HugSimulator home(robot());
  bbip::host::HugSimulator heldout(robot(), 120.0, bbip::host::Population::kHeldOut);
  double lag_sum = 0.0;
  int n = 0;
  for (int p = 0; p < 6; ++p) {
    for (int d = 0; d < 3; ++d) {
      const auto a = home.generate(1, "demo", p, d, 0, 0, false, 0.0);
      const auto b = heldout.generate(1, "demo", p, d, 0, 0, false, 0.0);
      EXPECT_NE(a.truth.height_m, b.truth.height_m);
      EXPECT_GE(b.truth.height_m, 1.45);
      EXPECT_LE(b.truth.height_m, 2.00);
      EXPECT_GE(b.truth.duration_s, 2.0);
      EXPECT_LE(b.truth.duration_s, 6.5);
      EXPECT_GT(b.truth.lag_s, 0.25 - 4 * 0.05);
      EXPECT_LT(b.truth.lag_s, 0.50 + 4 * 0.05);
      EXPECT_LE(b.truth.max_speed_ratio, 1.0);
      EXPECT_GE(b.truth.min_arm_clearance_m, 0.02);
      lag_sum += b.truth.lag_s;
      ++n;
      // Deterministic like the home model.
      const auto again = heldout.generate(1, "demo", p, d, 0, 0, false, 0.0);
      EXPECT_EQ(again.table, b.table);
    }
  }
  // Home lags average about 0.2 s; these people react later.
  EXPECT_GT(lag_sum / n, 0.3);
}

TEST(Synth, ShapesAndTiming) {
  const auto ds = bbip::host::read_dataset(small_dataset(), default_columns());
  EXPECT_EQ(ds.classes, (std::vector<std::string>{"left_high", "middle", "right_high"}));
  EXPECT_EQ(ds.demos.size(), 3u * 16u);
  EXPECT_EQ(ds.transitions,
            (std::vector<std::string>{"left_high_to_right_high", "right_high_to_left_high"}));
  EXPECT_EQ(ds.switching.size(), 12u);
  for (const auto* list : {&ds.demos, &ds.switching}) {
    for (const auto& d : *list) {
      EXPECT_EQ(d.observed.cols(), 9);
      EXPECT_EQ(d.controlled.cols(), 14);
      EXPECT_GE(d.frames(), 241u);  // 2 s at 120 Hz
      EXPECT_LE(d.frames(), 601u);  // 5 s
      EXPECT_EQ(d.t(0), 0.0);
      for (Eigen::Index i = 1; i < d.t.size(); ++i) {
        ASSERT_NEAR(d.t(i) - d.t(i - 1), 1.0 / 120.0, 2e-6);
      }
    }
  }
}

TEST(Synth, WithinJointLimitsAndArmsApart) {
  const auto ds = bbip::host::read_dataset(small_dataset(), default_columns());
  const auto left = robot().chains[0].to_arm_chain<7>();
  const auto right = robot().chains[1].to_arm_chain<7>();
  std::vector<bbip::fw::Capsule<double>> lc, rc;
  for (const auto& c : robot().chains[0].capsules) {
    if (c.capsule.link >= 1) lc.push_back(c.capsule);
  }
  for (const auto& c : robot().chains[1].capsules) {
    if (c.capsule.link >= 1) rc.push_back(c.capsule);
  }
  double min_clear = 1e9;
  for (const auto* list : {&ds.demos, &ds.switching}) {
    for (const auto& d : *list) {
      for (Eigen::Index i = 0; i < d.controlled.rows(); ++i) {
        const Q7 ql = d.controlled.row(i).head<7>().transpose();
        const Q7 qr = d.controlled.row(i).tail<7>().transpose();
        for (std::size_t j = 0; j < 7; ++j) {
          ASSERT_GE(ql(static_cast<int>(j)), left.limit[j].lower) << d.path;
          ASSERT_LE(ql(static_cast<int>(j)), left.limit[j].upper) << d.path;
          ASSERT_GE(qr(static_cast<int>(j)), right.limit[j].lower) << d.path;
          ASSERT_LE(qr(static_cast<int>(j)), right.limit[j].upper) << d.path;
        }
        bbip::fw::ChainFrames<double, 7> fl, fr;
        bbip::fw::forward_kinematics(left, ql, fl);
        bbip::fw::forward_kinematics(right, qr, fr);
        for (const auto& a : lc) {
          for (const auto& b : rc) {
            bbip::fw::Vec3<double> a1, b1, a2, b2;
            bbip::fw::capsule_in_root(fl, a, a1, b1);
            bbip::fw::capsule_in_root(fr, b, a2, b2);
            min_clear = std::min(min_clear,
                                 bbip::fw::capsule_clearance(a1, b1, a.radius, a2, b2, b.radius));
          }
        }
      }
    }
  }
  // The simulator draws again any demo whose commanded arms come within 2 cm (synth.cpp); the
  // file's 6 decimals of radians move a capsule by under 1e-5 m at a 1.2 m reach.
  std::printf("min arm-arm capsule clearance over every frame: %.4f m\n", min_clear);
  EXPECT_GE(min_clear, 0.02 - 1e-5);
}

// Mean (left wrist z - right wrist z) over a window of each demo's frames, per class.
std::map<std::string, std::vector<double>> wrist_height_difference(const bbip::host::Dataset& ds,
                                                                   double from, double to) {
  std::map<std::string, std::vector<double>> out;
  for (const auto& d : ds.demos) {
    const auto n = static_cast<Eigen::Index>(d.frames());
    const auto i0 = static_cast<Eigen::Index>(from * static_cast<double>(n));
    const auto i1 = std::max(i0 + 1, static_cast<Eigen::Index>(to * static_cast<double>(n)));
    double acc = 0.0;
    for (Eigen::Index i = i0; i < i1; ++i)
      acc += d.observed(i, 5) - d.observed(i, 8);
    out[d.label].push_back(acc / static_cast<double>(i1 - i0));
  }
  return out;
}

TEST(Synth, ClassesSeparateLateAndOverlapEarly) {
  const auto ds = bbip::host::read_dataset(small_dataset(), default_columns());
  // Late in the hug the person's hands are at class-specific heights (measured on 6 people x 6
  // demos, seed 1: left_high +0.40 +- 0.06 m, middle -0.01 +- 0.03, right_high -0.39 +- 0.07)...
  const auto late = wrist_height_difference(ds, 0.8, 1.0);
  double middle_mean = 0.0;
  for (double v : late.at("left_high"))
    EXPECT_GT(v, 0.2);
  for (double v : late.at("right_high"))
    EXPECT_LT(v, -0.2);
  for (double v : late.at("middle")) {
    EXPECT_LT(std::abs(v), 0.2);
    middle_mean += v / static_cast<double>(late.at("middle").size());
  }
  EXPECT_LT(std::abs(middle_mean), 0.08);
  // ...while at the very start the classes look alike (the observation does not yet tell).
  const auto early = wrist_height_difference(ds, 0.0, 0.05);
  for (const auto& [label, values] : early) {
    for (double v : values)
      EXPECT_LT(std::abs(v), 0.03) << label;
  }
}

TEST(Synth, SwitchingDemosEndInTheOtherClass) {
  const auto ds = bbip::host::read_dataset(small_dataset(), default_columns());
  const auto left = robot().chains[0].to_arm_chain<7>();
  const auto right = robot().chains[1].to_arm_chain<7>();
  for (const auto& d : ds.switching) {
    const Eigen::Index last = d.controlled.rows() - 1;
    const double zl =
        bbip::fw::tip_position(left, Q7(d.controlled.row(last).head<7>().transpose()))(2);
    const double zr =
        bbip::fw::tip_position(right, Q7(d.controlled.row(last).tail<7>().transpose()))(2);
    const double person = d.observed(last, 5) - d.observed(last, 8);
    if (d.label == "left_high_to_right_high") {
      EXPECT_LT(zl, zr - 0.2) << d.path;  // robot ends right-high
      EXPECT_LT(person, -0.1) << d.path;  // and so does the person
    } else {
      EXPECT_GT(zl, zr + 0.2) << d.path;
      EXPECT_GT(person, 0.1) << d.path;
    }
  }
}

// A switching demo's unswitched twin (bbip synth --unswitched, for the information floor of
// switch_bound.py) is the same demo until the robot starts to switch, every column to the bit;
// the person follows no earlier than their reaction lag later; the twin's robot never switches,
// so it ends where the demo's first class ends, far from the demo's end. A class demo has no twin.
TEST(Synth, UnswitchedTwinDiffersOnlyByTheSwitch) {
  bbip::host::HugSimulator sim(robot());
  for (int d = 0; d < 6; ++d) {
    const auto g =
        sim.generate(4, "switch", d % 3, d, d % 2 == 0 ? 0 : 2, d % 2 == 0 ? 2 : 0, false, 0.0);
    ASSERT_EQ(g.unswitched.rows(), g.table.rows());
    ASSERT_EQ(g.unswitched.cols(), g.table.cols());
    const Eigen::Index n = g.table.rows();
    auto first_difference = [&](Eigen::Index c0, Eigen::Index cols) {
      for (Eigen::Index i = 0; i < n; ++i) {
        for (Eigen::Index c = c0; c < c0 + cols; ++c) {
          if (g.table(i, c) != g.unswitched(i, c)) return i;
        }
      }
      return n;
    };
    const Eigen::Index robot_from = first_difference(10, 14);
    const Eigen::Index person_from = first_difference(1, 9);
    ASSERT_LT(robot_from, n) << "demo " << d;
    ASSERT_LT(person_from, n) << "demo " << d;
    EXPECT_EQ(first_difference(0, 1), n);  // same time stamps
    const auto lag_frames = static_cast<Eigen::Index>(std::floor(g.truth.lag_s * 120.0));
    EXPECT_GE(person_from, robot_from + lag_frames - 1) << "demo " << d;
    const double end_gap =
        (g.table.row(n - 1).segment<14>(10) - g.unswitched.row(n - 1).segment<14>(10)).norm();
    EXPECT_GT(end_gap, 0.5) << "demo " << d;
    std::printf(
        "twin %d: robot differs from %.2f s, person from %.2f s (lag %.2f s), end gap "
        "%.2f rad\n",
        d, static_cast<double>(robot_from) / 120.0, static_cast<double>(person_from) / 120.0,
        g.truth.lag_s, end_gap);
  }
  EXPECT_EQ(sim.generate(4, "demo", 0, 0, 1, 1, false, 0.0).unswitched.size(), 0);
}

// First time (s) a signal is more than `threshold` away from its first value.
double onset(const Eigen::MatrixXd& xyz, double threshold) {
  for (Eigen::Index i = 0; i < xyz.rows(); ++i) {
    if ((xyz.row(i) - xyz.row(0)).norm() > threshold) return static_cast<double>(i) / 120.0;
  }
  return 1e9;
}

TEST(Synth, PersonRespondsAfterTheRobotWithTheDrawnLag) {
  // Over many demos, the person's hands start moving after the robot's end effectors, and the
  // delay grows with the drawn reaction lag.
  bbip::host::HugSimulator sim(robot());
  const auto left = robot().chains[0].to_arm_chain<7>();
  std::vector<double> delay, lag;
  for (int d = 0; d < 80; ++d) {
    auto g = sim.generate(21, "demo", d % 8, d / 8, d % 3, d % 3, false, 0.0);
    const Eigen::Index n = g.table.rows();
    Eigen::MatrixXd ee(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
      ee.row(i) =
          bbip::fw::tip_position(left, Q7(g.table.row(i).segment<7>(10).transpose())).transpose();
    }
    Eigen::MatrixXd wrist = g.table.middleCols(7, 3);
    const double t_robot = onset(ee, 0.025);
    const double t_person = onset(wrist, 0.025);
    EXPECT_GT(t_person, t_robot) << "demo " << d;
    delay.push_back(t_person - t_robot);
    lag.push_back(g.truth.lag_s);
  }
  const Eigen::Map<Eigen::VectorXd> a(delay.data(), static_cast<Eigen::Index>(delay.size()));
  const Eigen::Map<Eigen::VectorXd> b(lag.data(), static_cast<Eigen::Index>(lag.size()));
  const Eigen::VectorXd ac = a.array() - a.mean();
  const Eigen::VectorXd bc = b.array() - b.mean();
  const double corr = ac.dot(bc) / (ac.norm() * bc.norm());
  std::printf("onset delay %.3f s mean, correlation with the drawn lag %.2f\n", a.mean(), corr);
  // The onset also depends on the person's progress warp and geometry, so the relation is
  // r ~ 0.5 by construction; r > 0.35 over 80 demos rejects "no relation" at p < 0.002.
  EXPECT_GT(corr, 0.35);
}

TEST(Synth, PersonChoosesAPlacementAndDoesNotCopyTheArmHeight) {
  // The same person, the same class, many demos: the robot's end effector ends higher or lower
  // with its drawn amplitude and pose noise, but the person's hand goes to the same place on the
  // robot's body. Per (person, class), the slope of the person's final left-hand height on the
  // robot's final left end-effector height; the median over 4 people x 3 classes. Person model 1
  // copied the arm height: its median slope was 0.59. (A single group can have a large slope: when
  // a robot arm meant to be level ends up high, the person reads it as high and goes over.)
  bbip::host::HugSimulator sim(robot());
  const auto left = robot().chains[0].to_arm_chain<7>();
  std::vector<double> slopes;
  for (int p = 0; p < 4; ++p) {
    for (int c = 0; c < 3; ++c) {
      std::vector<double> robot_z, hand_z;
      for (int d = 0; d < 12; ++d) {
        const auto g = sim.generate(5, "demo", p, d, c, c, false, 0.0);
        const Eigen::Index last = g.table.rows() - 1;
        robot_z.push_back(
            bbip::fw::tip_position(left, Q7(g.table.row(last).segment<7>(10).transpose()))(2));
        hand_z.push_back(g.table(last, 6));  // left_wrist_z, paired with the robot's left hand
      }
      const auto n = static_cast<double>(robot_z.size());
      double mx = 0.0, my = 0.0;
      for (std::size_t i = 0; i < robot_z.size(); ++i) {
        mx += robot_z[i] / n;
        my += hand_z[i] / n;
      }
      double sxy = 0.0, sxx = 0.0;
      for (std::size_t i = 0; i < robot_z.size(); ++i) {
        sxy += (robot_z[i] - mx) * (hand_z[i] - my);
        sxx += (robot_z[i] - mx) * (robot_z[i] - mx);
      }
      slopes.push_back(std::abs(sxy / sxx));
    }
  }
  std::sort(slopes.begin(), slopes.end());
  const double median = 0.5 * (slopes[5] + slopes[6]);
  std::printf(
      "hand height on robot end-effector height, within person and class: median |slope| "
      "%.3f (max %.3f)\n",
      median, slopes.back());
  EXPECT_LT(median, 0.2);
}

TEST(Synth, HandsMoveAtHumanSpeeds) {
  // Peak wrist speed over 1/12 s windows (which averages out the 1 mm marker noise), in hugs of
  // every class and in switching hugs, where the person changes placement mid-reach. A person
  // reaching round someone moves a hand at about 1 m/s; person model 2 before its commitment
  // dynamics jumped to a new placement in a few frames (median peak 3.6 m/s in switching hugs).
  bbip::host::HugSimulator sim(robot());
  double peak = 0.0;
  for (int d = 0; d < 24; ++d) {
    const int from = d % 3;
    const int to = d < 12 ? from : (from == 0 ? 2 : 0);
    const auto g = sim.generate(13, "demo", d % 6, d, from, to, false, 0.0);
    for (const Eigen::Index col : {Eigen::Index{4}, Eigen::Index{7}}) {
      for (Eigen::Index i = 10; i < g.table.rows(); ++i) {
        const Eigen::Vector3d step =
            g.table.block<1, 3>(i, col).transpose() - g.table.block<1, 3>(i - 10, col).transpose();
        peak = std::max(peak, step.norm() * 12.0);
      }
    }
  }
  std::printf("peak wrist speed %.2f m/s\n", peak);
  EXPECT_LT(peak, 2.0);
}

TEST(Synth, GlitchesAreInjectedAndRecorded) {
  bbip::host::HugSimulator sim(robot());
  const auto clean = sim.generate(9, "demo", 0, 0, 1, 1, true, 0.0);
  const auto dirty = sim.generate(9, "demo", 0, 0, 1, 1, true, 1.0);
  EXPECT_TRUE(clean.truth.glitch.empty());
  ASSERT_FALSE(dirty.truth.glitch.empty());
  const double jump = (dirty.table - clean.table).cwiseAbs().maxCoeff();
  EXPECT_GE(jump, 0.5);
  EXPECT_LE(jump, 1.0 + 1e-9);
  // Only observed columns, only 4-12 frames.
  const Eigen::MatrixXd diff = (dirty.table - clean.table).cwiseAbs();
  EXPECT_EQ(diff.rightCols(14).maxCoeff(), 0.0);
  const auto changed = (diff.array() > 1e-12).count();
  EXPECT_GE(changed, 4);
  EXPECT_LE(changed, 12);
}

TEST(Synth, TruthFileListsEveryGlitchWhereItIs) {
  // A dataset where half the demos glitch: the truth file has one row per demo, and a row names
  // a glitch (column@start s+frames) exactly when the file differs from the demo drawn without
  // one, and then only in that column and those frames.
  const bbip::test::ScratchDir dir("synth_glitch_truth");
  SynthOptions o;
  o.out = dir.path();
  o.seed = 4;
  o.participants = 3;
  o.demos_per_class = 2;
  o.switching_demos = 1;
  o.outlier_fraction = 0.5;
  bbip::host::synthesize(o, robot());
  bbip::host::HugSimulator sim(robot());
  const auto header = sim.header();
  const auto truth = bbip::test::read_synth_truth(dir / "synth_truth.csv");
  ASSERT_EQ(truth.header.rfind("file,label,person,duration_s,lag_s,height_m,distance_m,"
                               "arm_length_m,switch_phase,glitch,",
                               0),
            0u);
  int rows = 0, glitched = 0;
  for (const auto& cols : truth.rows) {
    ASSERT_GE(cols.size(), 10u);
    ++rows;
    const std::string& file = cols[0];
    const auto demo = bbip::host::read_csv(dir / file);
    if (file.rfind("switching/", 0) == 0) {
      EXPECT_EQ(cols[9], "") << file << ": switching demos never glitch";
      continue;
    }
    // <class>/pPP_dDD.csv
    const auto& classes = bbip::host::HugSimulator::classes();
    const auto c = std::find(classes.begin(), classes.end(), cols[1]) - classes.begin();
    ASSERT_LT(static_cast<std::size_t>(c), classes.size()) << file;
    const int person = std::stoi(file.substr(file.find("/p") + 2, 2)) - 1;
    const int d = std::stoi(file.substr(file.find("_d") + 2, 2)) - 1;
    const auto clean = sim.generate(o.seed, "demo", person, d, static_cast<int>(c),
                                    static_cast<int>(c), true, 0.0);
    ASSERT_EQ(demo.values.rows(), clean.table.rows()) << file;
    const Eigen::MatrixXd diff = (demo.values - clean.table).cwiseAbs();
    if (cols[9].empty()) {
      EXPECT_LT(diff.maxCoeff(), 5e-7)
          << file << " differs from its clean draw but lists no glitch";
      continue;
    }
    ++glitched;
    const auto at = cols[9].find('@'), plus = cols[9].find("s+");
    ASSERT_TRUE(at != std::string::npos && plus != std::string::npos) << cols[9];
    const std::string column = cols[9].substr(0, at);
    const auto col = std::find(header.begin(), header.end(), column) - header.begin();
    ASSERT_LT(static_cast<std::size_t>(col), header.size()) << cols[9];
    const auto start = std::lround(std::stod(cols[9].substr(at + 1, plus - at - 1)) * 120.0);
    const auto len = std::stol(cols[9].substr(plus + 2));
    for (Eigen::Index i = 0; i < diff.rows(); ++i) {
      for (Eigen::Index k = 0; k < diff.cols(); ++k) {
        const bool inside = k == col && i >= start && i < start + len;
        if (inside) {
          EXPECT_GE(diff(i, k), 0.5 - 1e-6) << file << " frame " << i << ": glitch " << cols[9];
        } else {
          ASSERT_LT(diff(i, k), 5e-7)
              << file << " frame " << i << " column " << header[static_cast<std::size_t>(k)]
              << " differs outside the listed glitch " << cols[9];
        }
      }
    }
  }
  EXPECT_EQ(rows, 3 * 3 * 2 + 2 * 1);
  std::printf("%d of %d class demos glitched\n", glitched, 3 * 3 * 2);
  EXPECT_GT(glitched, 0);
  EXPECT_LT(glitched, 18);
}

TEST(Synth, RejectsBadOptions) {
  SynthOptions o;
  o.out = fs::temp_directory_path() / "bbip_synth_bad";
  o.participants = 0;
  EXPECT_THROW(bbip::host::synthesize(o, robot()), std::invalid_argument);
}

}  // namespace
