// The templated replay engine (included by the translation unit that lists compiled-in models).
#pragma once

#include <cmath>
#include <stdexcept>

#include "bbip/host/replay.hpp"

namespace bbip::host {

template <typename Dims>
class FirmwareReplay final : public ReplayEngine {
 public:
  using Filter = fw::BlendedFilter<Dims, float>;

  FirmwareReplay(const char* name, const std::vector<std::uint8_t>& blob,
                 const fw::FilterConfig& cfg)
      : name_(name), blob_(blob), filter_(std::make_unique<Filter>()) {
    const blob::Status st = filter_->init(blob_.data(), blob_.size(), cfg);
    if (st != blob::Status::kOk) {
      throw std::runtime_error(std::string("firmware ") + name + ": " + blob::status_name(st) +
                               ": " + blob::status_message(st));
    }
  }
  const char* model_name() const override { return name_; }
  std::vector<std::string> observed_names() const override {
    return {Dims::kObservedNames.begin(), Dims::kObservedNames.end()};
  }
  std::vector<std::string> controlled_names() const override {
    return {Dims::kControlledNames.begin(), Dims::kControlledNames.end()};
  }
  std::vector<std::string> class_names() const override {
    return {Dims::kClassNames.begin(), Dims::kClassNames.end()};
  }

  ReplayResult run(const CsvTable& demo, double rate_hz) override {
    const Demo d = select_columns(demo, {observed_names(), {}}, "");
    std::vector<int> truth_cols;
    for (const auto& n : controlled_names())
      truth_cols.push_back(demo.column(n));
    bool has_truth = true;
    for (int c : truth_cols)
      has_truth = has_truth && c >= 0;
    filter_->reset();
    const FilterCounters before = filter_->counters();
    ReplayResult res;
    const double t0 = d.t(0), t_end = d.t(d.t.size() - 1), period = 1.0 / rate_hz;
    // The tick nearest the last frame: timestamps written with 6 decimals fall short of whole
    // periods by up to 4e-5 ticks, so flooring would drop the last frame.
    const auto ticks = static_cast<Eigen::Index>(std::lround((t_end - t0) / period)) + 1;
    Eigen::Index frame = 0;
    double se = 0.0;
    std::size_t n_se = 0;
    float y[Dims::kObserved];
    typename Filter::Output out;
    for (Eigen::Index k = 0; k < ticks; ++k) {
      const double t = t0 + static_cast<double>(k) * period;
      while (frame + 1 < d.t.size() && d.t(frame + 1) <= t + 0.5 * period)
        ++frame;
      const bool have = std::abs(d.t(frame) - t) < 0.5 * period;
      if (have) {
        for (int i = 0; i < Dims::kObserved; ++i)
          y[i] = static_cast<float>(d.observed(frame, i));
      }
      ReplayRow row;
      row.t = t;
      row.status = filter_->tick(have ? y : nullptr, &out);
      row.controlled.assign(out.controlled.begin(), out.controlled.end());
      row.class_probability.assign(out.class_probability.begin(), out.class_probability.end());
      row.phase = out.phase;
      row.phase_velocity = out.phase_velocity;
      row.phase_spread = out.phase_spread;
      row.has_truth = have && has_truth;
      if (row.has_truth) {
        for (int j = 0; j < Dims::kControlled; ++j) {
          const double e = row.controlled[static_cast<std::size_t>(j)] -
                           demo.values(frame, truth_cols[static_cast<std::size_t>(j)]);
          se += e * e;
          ++n_se;
        }
      }
      res.rows.push_back(std::move(row));
    }
    if (n_se > 0) res.mse = se / static_cast<double>(n_se);
    const FilterCounters& after = filter_->counters();
    res.counters.ticks = after.ticks - before.ticks;
    res.counters.updates = after.updates - before.updates;
    res.counters.predict_only = after.predict_only - before.predict_only;
    res.counters.rejected_non_finite = after.rejected_non_finite - before.rejected_non_finite;
    res.counters.rejected_implausible = after.rejected_implausible - before.rejected_implausible;
    res.counters.state_faults = after.state_faults - before.state_faults;
    return res;
  }

 private:
  using FilterCounters = fw::FilterCounters;
  const char* name_;
  std::vector<std::uint8_t> blob_;  // the filter reads its prior from here (as from flash)
  std::unique_ptr<Filter> filter_;  // ~0.5 MB: on the heap on the host, static on the board
};

}  // namespace bbip::host
