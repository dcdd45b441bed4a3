// The replay harness (replay.hpp) and its CSV writer.
#include "bbip/host/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bbip/blob/file_output.hpp"
#include "bbip/blob/writer.hpp"
#include "bbip/fw/shape.hpp"
#include "bbip/host/model.hpp"

namespace bbip::host {

namespace {

// The capacities of the replay's controller: classes, observed, controlled, basis, members,
// state (at most 2 + (32 + 32) x 32 = 2050). About 18 MB of floats, on the heap.
using ReplayShape = fw::CapacityShape<16, 32, 32, 32, 2048, 2050>;
using ReplayController = fw::Controller<ReplayShape, float>;

std::vector<std::string> strings(const blob::StringsView& v, std::uint32_t first,
                                 std::uint32_t count) {
  std::vector<std::string> out;
  for (std::uint32_t i = 0; i < count; ++i)
    out.emplace_back(v.at(first + i));
  return out;
}

class ControllerReplay final : public ReplayEngine {
 public:
  ControllerReplay(const std::vector<std::uint8_t>& blob, const fw::ControllerConfig& cfg)
      : blob_(blob), controller_(std::make_unique<ReplayController>()) {
    const blob::Status st = controller_->init(blob_.data(), blob_.size(), cfg);
    if (st != blob::Status::kOk) {
      throw std::runtime_error("firmware: " +
                               blob::error_text(st, controller_->filter().diagnostic()));
    }
    const blob::ModelView& v = controller_->filter().model();
    char buf[160];
    std::snprintf(buf, sizeof buf, "model %08x (%u class%s, %u members, %u+%u DoFs, %u basis)",
                  v.model_id, v.dims.classes, v.dims.classes == 1 ? "" : "es", v.dims.members,
                  v.dims.observed, v.dims.controlled, v.dims.basis);
    name_ = buf;
    if (v.has_safety()) {
      checker_ = std::make_unique<fw::SafetyGate<ReplayShape>>();
      checker_->configure(v, v.tick_rate_hz);
      for (std::uint32_t j = 0; j < v.dims.controlled; ++j) {
        namespace s = blob::safety;
        lower_.push_back(v.robot_joints(j, s::kJointLower));
        upper_.push_back(v.robot_joints(j, s::kJointUpper));
        vmax_.push_back(v.robot_joints(j, s::kJointVelocity));
        amax_.push_back(v.robot_joints(j, s::kJointAcceleration));
      }
      command_.resize(lower_.size());
    }
    classes_ = strings(v.class_names, 0, v.dims.classes);
    observed_ = strings(v.dof_names, 0, v.dims.observed);
    controlled_ = strings(v.dof_names, v.dims.observed, v.dims.controlled);
  }
  std::string model_name() const override { return name_; }
  std::vector<std::string> observed_names() const override { return observed_; }
  std::vector<std::string> controlled_names() const override { return controlled_; }
  std::vector<std::string> class_names() const override { return classes_; }

  double tick_rate_hz() const override {
    return static_cast<double>(controller_->filter().model().tick_rate_hz);
  }
  bool gated() const override { return controller_->gate().enabled(); }
  std::string pair_name(const fw::PairReport& p) const override {
    if (p.first < 0) return "";
    auto name = [&](int i) {
      return i == controller_->gate().capsules() ? std::string("keep-out")
                                                 : "capsule " + std::to_string(i);
    };
    return name(p.first) + " vs " + name(p.second);
  }

  void set_initial_joints(const std::vector<float>& q) override {
    if (!q.empty() && q.size() != controlled_.size()) {
      throw std::runtime_error("--initial-joints: " + std::to_string(q.size()) + " values for " +
                               std::to_string(controlled_.size()) + " controlled DoFs");
    }
    initial_ = q;
  }

  ReplayResult run(const CsvTable& demo) override {
    const double rate_hz = tick_rate_hz();
    const Demo d = select_columns(demo, {observed_, {}}, "");
    std::vector<int> truth_cols;
    bool has_truth = true;
    for (const auto& n : controlled_) {
      truth_cols.push_back(demo.column(n));
      has_truth = has_truth && truth_cols.back() >= 0;
    }
    const float* q0 = initial_.empty() ? nullptr : initial_.data();
    controller_->reset(q0);
    if (checker_) checker_->reset(q0);
    const fw::TickCounters before = controller_->counters();
    const fw::GateCounters gate_before = controller_->gate().counters();
    ReplayResult res;
    const double t0 = d.t(0), t_end = d.t(d.t.size() - 1), period = 1.0 / rate_hz;
    res.tick_period_s = period;
    const auto ticks = static_cast<Eigen::Index>(tick_of(t0, t_end, period)) + 1;
    Eigen::Index frame = 0;
    double se = 0.0, se_cmd = 0.0;
    std::size_t n_se = 0;
    const auto no = static_cast<Eigen::Index>(observed_.size());
    const auto nc = controlled_.size(), ncls = classes_.size();
    std::vector<float> y(observed_.size());
    ReplayController::Output out;
    for (Eigen::Index k = 0; k < ticks; ++k) {
      const double t = t0 + static_cast<double>(k) * period;
      while (frame + 1 < d.t.size() && d.t(frame + 1) <= t + 0.5 * period)
        ++frame;
      const bool have = std::abs(d.t(frame) - t) < 0.5 * period;
      if (have) {
        for (Eigen::Index i = 0; i < no; ++i)
          y[static_cast<std::size_t>(i)] = static_cast<float>(d.observed(frame, i));
      }
      ReplayRow row;
      row.t = t;
      row.status = controller_->tick(have ? y.data() : nullptr, &out);
      const auto& pred = out.prediction;
      row.controlled.assign(pred.controlled.begin(),
                            pred.controlled.begin() + static_cast<long>(nc));
      row.command.assign(out.gate.command.begin(),
                         out.gate.command.begin() + static_cast<long>(nc));
      row.class_probability.assign(pred.class_probability.begin(),
                                   pred.class_probability.begin() + static_cast<long>(ncls));
      row.phase = pred.phase;
      row.phase_velocity = pred.phase_velocity;
      row.phase_spread = pred.phase_spread;
      row.gate = out.gate.state;
      row.pair = out.gate.pair;
      row.gjk_calls = out.gate.gjk_calls;
      row.has_truth = have && has_truth;
      if (row.has_truth) {
        for (std::size_t j = 0; j < nc; ++j) {
          const double truth = demo.values(frame, truth_cols[j]);
          const double e = row.controlled[j] - truth;
          const double ec = row.command[j] - truth;
          se += e * e;
          se_cmd += ec * ec;
          ++n_se;
        }
      }
      if (checker_) {
        check_command(out.gate, pred.controlled.data(), have ? y.data() : nullptr, period, k == 0,
                      &res);
      }
      res.rows.push_back(std::move(row));
    }
    if (n_se > 0) {
      res.mse = se / static_cast<double>(n_se);
      res.command_mse = se_cmd / static_cast<double>(n_se);
    }
    res.gate = controller_->gate().counters().since(gate_before);
    res.counters = controller_->counters().since(before);
    return res;
  }

 private:
  // The tick's command against the limits and, by a second gate's check, the capsules.
  void check_command(const fw::GateOutput<ReplayShape>& g, const float* prediction,
                     const float* observation, double period, bool first, ReplayResult* res) {
    CommandCheck& c = res->command_check;
    std::vector<double>& q = command_;
    bool outside = false;
    double deviation = 0;
    for (std::size_t j = 0; j < lower_.size(); ++j) {
      const double cmd = g.command[j], v = g.velocity[j];
      deviation = std::max(deviation, std::abs(cmd - static_cast<double>(prediction[j])));
      q[j] = cmd;
      outside = outside || cmd < lower_[j] || cmd > upper_[j];
      c.worst_speed = std::max(c.worst_speed, std::abs(v) / vmax_[j]);
      if (!first) {
        c.worst_acceleration =
            std::max(c.worst_acceleration, std::abs(v - last_velocity_[j]) / period / amax_[j]);
      }
    }
    last_velocity_.assign(g.velocity.begin(),
                          g.velocity.begin() + static_cast<long>(lower_.size()));
    c.outside_position_limits += outside ? 1 : 0;
    checker_->observe(observation);
    std::uint16_t calls = 0;
    c.within_margin += checker_->check(q.data(), &calls).first >= 0 ? 1 : 0;
    c.changed += g.state != fw::GateState::kPassed ? 1 : 0;
    c.deviation_sum += deviation;
  }

  std::vector<std::uint8_t> blob_;  // the controller reads its prior from here (as from flash)
  std::unique_ptr<ReplayController> controller_;
  std::unique_ptr<fw::SafetyGate<ReplayShape>> checker_;  // null without a safety model
  std::vector<double> lower_, upper_, vmax_, amax_, last_velocity_;
  std::vector<double> command_;  // check_command's joint angles, sized once
  std::string name_;
  std::vector<std::string> classes_, observed_, controlled_;
  std::vector<float> initial_;  // where the gate starts (empty: at the first prediction)
};

}  // namespace

void CommandCheck::add(const CommandCheck& o) {
  worst_speed = std::max(worst_speed, o.worst_speed);
  worst_acceleration = std::max(worst_acceleration, o.worst_acceleration);
  outside_position_limits += o.outside_position_limits;
  within_margin += o.within_margin;
  changed += o.changed;
  deviation_sum += o.deviation_sum;
}

SafetyAudit audit_demonstrations(const std::vector<std::uint8_t>& blob,
                                 const std::vector<const Demo*>& demos) {
  const blob::ModelView v = verify_or_throw(blob, "model");
  SafetyAudit a;
  if (!v.has_safety()) return a;
  if (v.dims.controlled > static_cast<std::uint32_t>(ReplayShape::kMaxControlled)) {
    throw std::runtime_error("model: more controlled DoFs than the replay takes");
  }
  auto gate = std::make_unique<fw::SafetyGate<ReplayShape>>();
  gate->configure(v, v.tick_rate_hz);
  a.capsules = gate->capsules();
  std::map<std::pair<int, int>, PairAudit> by_pair;
  std::vector<double> q(v.dims.controlled), y(v.dims.observed);
  for (const Demo* d : demos) {
    gate->reset();
    ++a.demos;
    bool within = false;
    std::set<std::pair<int, int>> seen;
    for (Eigen::Index k = 0; k < d->observed.rows(); ++k) {
      for (Eigen::Index i = 0; i < d->observed.cols(); ++i)
        y[static_cast<std::size_t>(i)] = d->observed(k, i);
      for (Eigen::Index j = 0; j < d->controlled.cols(); ++j)
        q[static_cast<std::size_t>(j)] = d->controlled(k, j);
      gate->observe(y.data());
      std::uint16_t calls = 0;
      const fw::PairReport r = gate->check(q.data(), &calls);
      ++a.frames;
      if (r.first < 0) continue;
      within = true;
      ++a.frames_within;
      const std::pair<int, int> key(r.first, r.second);
      PairAudit& p = by_pair[key];
      if (p.frames == 0) {
        p.first = r.first;
        p.second = r.second;
        p.min_clearance_m = r.clearance_m;
      }
      ++p.frames;
      p.min_clearance_m = std::min(p.min_clearance_m, static_cast<double>(r.clearance_m));
      if (seen.insert(key).second) ++p.demos;
    }
    a.demos_within += within ? 1 : 0;
  }
  for (const auto& [key, p] : by_pair)
    a.pairs.push_back(p);
  std::stable_sort(a.pairs.begin(), a.pairs.end(),
                   [](const PairAudit& x, const PairAudit& y2) { return x.frames > y2.frames; });
  return a;
}

std::string replay_capacity() {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "%d classes, %d observed and %d controlled DoFs, %d basis, %d members, state %d",
                ReplayShape::kMaxClasses, ReplayShape::kMaxObserved, ReplayShape::kMaxControlled,
                ReplayShape::kMaxBasis, ReplayShape::kMaxMembers, ReplayShape::kMaxState);
  return buf;
}

std::unique_ptr<ReplayEngine> make_replay_engine(const std::vector<std::uint8_t>& blob,
                                                 const fw::ControllerConfig& config) {
  const blob::ModelView v = verify_or_throw(blob, "model");
  if (!ReplayShape::fits(v.dims, v.members_per_class)) {
    const blob::Dims& d = v.dims;
    throw std::runtime_error("model: larger than the replay takes (" + std::to_string(d.classes) +
                             " classes, " + std::to_string(d.observed) + "+" +
                             std::to_string(d.controlled) + " DoFs, " + std::to_string(d.basis) +
                             " basis, " + std::to_string(d.members) +
                             " members); the replay takes up to " + replay_capacity() +
                             " (ReplayShape in host_tools/src/replay.cpp)");
  }
  return std::make_unique<ControllerReplay>(blob, config);
}

void write_replay_csv(const std::string& path, const ReplayEngine& engine, const ReplayResult& r) {
  std::ostringstream out;
  out << "t";
  for (const auto& n : engine.controlled_names())
    out << "," << n;
  out << ",phase,phase_velocity,phase_spread";
  for (const auto& n : engine.class_names())
    out << ",p_" << n;
  out << ",status";
  // The gated command and the gate's state (fw::GateState) and offending pair, when gated.
  if (engine.gated()) {
    for (const auto& n : engine.controlled_names())
      out << ",cmd_" << n;
    out << ",gate,gate_pair_a,gate_pair_b";
  }
  out << "\n";
  char buf[64];
  for (const auto& row : r.rows) {
    std::snprintf(buf, sizeof buf, "%.6f", row.t);
    out << buf;
    // %.9g round-trips a float exactly: the file is a bit-exact record of the firmware output.
    for (double v : row.controlled) {
      std::snprintf(buf, sizeof buf, ",%.9g", v);
      out << buf;
    }
    for (double v : {row.phase, row.phase_velocity, row.phase_spread}) {
      std::snprintf(buf, sizeof buf, ",%.9g", v);
      out << buf;
    }
    for (double v : row.class_probability) {
      std::snprintf(buf, sizeof buf, ",%.9g", v);
      out << buf;
    }
    out << "," << static_cast<int>(row.status);
    if (engine.gated()) {
      for (double v : row.command) {
        std::snprintf(buf, sizeof buf, ",%.9g", v);
        out << buf;
      }
      out << "," << static_cast<int>(row.gate) << "," << row.pair.first << "," << row.pair.second;
    }
    out << "\n";
  }
  blob::write_file_atomically(path, out.str());
}

}  // namespace bbip::host
