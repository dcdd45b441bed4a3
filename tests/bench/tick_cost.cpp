// Instructions of single controller ticks under callgrind, across demos, classes and what a tick
// can meet: a clean update, a dropout (no observation), a rejected NaN, a rejected implausible
// value, the person's head close enough for the gate to brake, hold or escape, the first tick and
// (with --long, on the first demo looped) the ten-thousandth. The flash image's code: the
// firmware's default controller (firmware flags, exact sizes). tests/tools/tick_cost.py runs it
// twice:
//   tick_cost plan [--long] DEMO...      natively: which ticks to measure (first, last, the first
//                                        of each input outcome and gate state, the fewest and the
//                                        most GJK calls), one line each
//   tick_cost measure PLAN [--long] DEMO...
//                                        under valgrind --tool=callgrind --instr-atstart=no: the
//                                        same scenarios again, each planned tick counted alone
//                                        and dumped (client requests); stdout names each dump
// Outside valgrind the client requests do nothing.
#include <valgrind/callgrind.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bbip/fw/default_filter.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace {

namespace m = bbip::model::hug_default;
using bbip::fw::DefaultController;

constexpr int kObs = m::Dims::kObserved;
constexpr int kLongTicks = 10000;

struct Frame {
  bool present = true;
  float y[kObs] = {};
};

struct Scenario {
  std::string name;
  std::vector<Frame> frames;
};

// The variants of one demo: what a tick can meet.
std::vector<Scenario> scenarios_of(const std::string& path, bool long_run) {
  const bbip::host::CsvTable t = bbip::host::read_csv(path);
  std::vector<int> col;
  for (const char* n : m::Dims::kObservedNames) {
    col.push_back(t.column(n));
    if (col.back() < 0) throw std::runtime_error(path + ": no column " + n);
  }
  std::vector<Frame> clean(static_cast<std::size_t>(t.values.rows()));
  for (std::size_t k = 0; k < clean.size(); ++k)
    for (int o = 0; o < kObs; ++o)
      clean[k].y[o] = static_cast<float>(
          t.values(static_cast<Eigen::Index>(k), col[static_cast<std::size_t>(o)]));
  std::string stem = path.substr(path.find_last_of('/') + 1);
  stem = stem.substr(0, stem.rfind('.'));
  const std::string parent = [&] {
    const std::string dir = path.substr(0, path.find_last_of('/'));
    return dir.substr(dir.find_last_of('/') + 1);
  }();
  const std::string base = parent + "/" + stem;
  const std::size_t at = clean.size() / 3;  // where the faults start: mid-reach
  std::vector<Scenario> s;
  s.push_back({base + "/clean", clean});
  Scenario drop{base + "/dropout", clean};
  for (std::size_t k = at; k < at + 30 && k < drop.frames.size(); ++k)
    drop.frames[k].present = false;
  s.push_back(drop);
  Scenario nan{base + "/nan", clean};
  for (std::size_t k = at; k < at + 3 && k < nan.frames.size(); ++k)
    nan.frames[k].y[0] = std::numeric_limits<float>::quiet_NaN();
  s.push_back(nan);
  Scenario jump{base + "/implausible", clean};
  if (at < jump.frames.size()) jump.frames[at].y[3] += 1000.0f;
  s.push_back(jump);
  // The person's head 0.4 m lower and 0.4 m nearer the robot: the keep-out sphere in the arms'
  // way (the gate brakes, holds or escapes on some ticks).
  Scenario head{base + "/head_close", clean};
  for (Frame& f : head.frames) {
    f.y[0] -= 0.4f;
    f.y[2] -= 0.4f;
  }
  s.push_back(head);
  if (long_run) {
    Scenario lng{base + "/long", {}};
    while (lng.frames.size() < static_cast<std::size_t>(kLongTicks))
      lng.frames.insert(lng.frames.end(), clean.begin(), clean.end());
    lng.frames.resize(kLongTicks);
    s.push_back(lng);
  }
  return s;
}

std::string describe(const Scenario& s, std::size_t k, bbip::fw::TickStatus st,
                     const DefaultController::Output& out) {
  std::ostringstream d;
  d << s.name << " tick " << k + 1 << " status " << static_cast<int>(st) << " gate "
    << static_cast<int>(out.gate.state) << " gjk " << out.gate.gjk_calls;
  return d.str();
}

// Native: the ticks worth counting in each scenario.
int plan(const std::vector<Scenario>& all) {
  DefaultController& c = bbip::fw::default_controller();
  DefaultController::Output out;
  for (const Scenario& s : all) {
    if (c.init(m::kBlob, m::kBlobSize, {}) != bbip::blob::Status::kOk) return 1;
    std::set<std::size_t> pick = {0, s.frames.size() - 1};
    std::set<std::pair<int, int>> seen;
    std::size_t fewest = 1, most = 1;
    int fewest_n = 1 << 30, most_n = -1;
    for (std::size_t k = 0; k < s.frames.size(); ++k) {
      const Frame& f = s.frames[k];
      const bbip::fw::TickStatus st =
          bbip::fw::default_controller_tick(f.present ? f.y : nullptr, &out);
      if (seen.insert({static_cast<int>(st), static_cast<int>(out.gate.state)}).second)
        pick.insert(k);
      const int n = out.gate.gjk_calls;
      if (k > 0 && n < fewest_n) fewest_n = n, fewest = k;
      if (k > 0 && n > most_n) most_n = n, most = k;
    }
    pick.insert(fewest);
    pick.insert(most);
    for (const std::size_t k : pick)
      std::printf("%s %zu\n", s.name.c_str(), k);
  }
  return 0;
}

// Under callgrind: each planned tick counted alone.
int measure(const std::vector<Scenario>& all, const std::string& plan_path) {
  std::set<std::pair<std::string, std::size_t>> planned;
  std::ifstream in(plan_path);
  std::string name;
  std::size_t k = 0;
  while (in >> name >> k)
    planned.insert({name, k});
  if (planned.empty()) throw std::runtime_error(plan_path + ": no planned ticks");
  DefaultController& c = bbip::fw::default_controller();
  DefaultController::Output out;
  // One tick first, not counted: the dynamic linker binds libm's and libccd's symbols on their
  // first call, which is the host program's start-up, not a tick's work (the flash image is
  // linked statically).
  if (c.init(m::kBlob, m::kBlobSize, {}) != bbip::blob::Status::kOk) return 1;
  (void)bbip::fw::default_controller_tick(all.front().frames.front().y, &out);
  int measured = 0;
  for (const Scenario& s : all) {
    if (c.init(m::kBlob, m::kBlobSize, {}) != bbip::blob::Status::kOk) return 1;
    for (std::size_t t = 0; t < s.frames.size(); ++t) {
      const Frame& f = s.frames[t];
      const bool count = planned.count({s.name, t}) > 0;
      if (count) {
        CALLGRIND_START_INSTRUMENTATION;
        CALLGRIND_ZERO_STATS;
      }
      const bbip::fw::TickStatus st =
          bbip::fw::default_controller_tick(f.present ? f.y : nullptr, &out);
      if (count) {
        // A constant label, so nothing but the tick is counted; the description goes to stdout
        // with the dump's number (callgrind numbers the dumps 1, 2, ... in order).
        CALLGRIND_DUMP_STATS_AT("tick");
        CALLGRIND_STOP_INSTRUMENTATION;
        ++measured;
        std::printf("dump %d: %s\n", measured, describe(s, t, st, out).c_str());
      }
    }
  }
  std::printf("tick_cost: %d ticks measured\n", measured);
  return measured == static_cast<int>(planned.size()) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || (args[0] != "plan" && args[0] != "measure")) {
      std::fprintf(stderr,
                   "usage: tick_cost plan [--long] DEMO... | measure PLAN [--long] DEMO...\n");
      return 2;
    }
    const bool measuring = args[0] == "measure";
    std::size_t i = measuring ? 2 : 1;
    if (measuring && args.size() < 3) throw std::runtime_error("measure: PLAN and demos needed");
    bool long_run = false;
    if (i < args.size() && args[i] == "--long") long_run = true, ++i;
    std::vector<Scenario> all;
    for (const std::size_t first = i; i < args.size(); ++i)  // --long: the first demo's
      for (Scenario& s : scenarios_of(args[i], long_run && i == first))
        all.push_back(std::move(s));
    if (all.empty()) throw std::runtime_error("no demos");
    return measuring ? measure(all, args[1]) : plan(all);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tick_cost: %s\n", e.what());
    return 1;
  }
}
