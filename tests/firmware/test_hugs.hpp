// Whole hugs for the tests that run the controller over them (fault injection, the soak): the
// committed golden switching demo and a held-out person's demos (Population::kHeldOut: a
// population the default model was not trained on), as the observations and the robot's
// demonstrated joints, tick by tick, in the default model's column order.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "bbip/host/dataset.hpp"
#include "bbip/host/synth.hpp"
#include "bbip/host/urdf_model.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace bbip::test {

struct Hug {
  using Dims = model::hug_default::Dims;
  std::string name;
  std::vector<std::array<float, Dims::kObserved>> y;
  std::vector<std::array<double, Dims::kControlled>> q;
};

// A table with t, then the observed, then the controlled columns.
inline Hug hug_from_table(const std::string& name, const Eigen::MatrixXd& t) {
  using Dims = Hug::Dims;
  Hug h;
  h.name = name;
  for (Eigen::Index k = 0; k < t.rows(); ++k) {
    std::array<float, Dims::kObserved> y{};
    std::array<double, Dims::kControlled> q{};
    for (int o = 0; o < Dims::kObserved; ++o)
      y[static_cast<std::size_t>(o)] = static_cast<float>(t(k, 1 + o));
    for (int j = 0; j < Dims::kControlled; ++j)
      q[static_cast<std::size_t>(j)] = t(k, 1 + Dims::kObserved + j);
    h.y.push_back(y);
    h.q.push_back(q);
  }
  return h;
}

inline std::vector<std::string> hug_columns() {
  using Dims = Hug::Dims;
  std::vector<std::string> cols{"t"};
  cols.insert(cols.end(), Dims::kObservedNames.begin(), Dims::kObservedNames.end());
  cols.insert(cols.end(), Dims::kControlledNames.begin(), Dims::kControlledNames.end());
  return cols;
}

inline Hug golden_hug() {
  const auto cols = hug_columns();
  const auto golden = host::read_csv(std::string(BBIP_SOURCE_DIR) +
                                     "/tests/golden/left_high_to_right_high_s01_d01.csv");
  Eigen::MatrixXd t(golden.values.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c)
    t.col(static_cast<Eigen::Index>(c)) = golden.values.col(golden.column(cols[c]));
  return hug_from_table("golden switch", t);
}

// Held-out person 1's demo `demo` from class `from` to class `to` (the same class: no switch).
inline Hug held_out_hug(const std::string& name, const std::string& stream, int demo, int from,
                        int to) {
  static const host::HugSimulator sim(host::load_default_robot(), Hug::Dims::kTickRateHz,
                                      host::Population::kHeldOut);
  const auto cols = hug_columns();
  const auto header = sim.header();
  EXPECT_TRUE(std::equal(cols.begin(), cols.end(), header.begin())) << "the columns' order";
  return hug_from_table(name, sim.generate(25, stream, 1, demo, from, to, false, 0.0).table);
}

}  // namespace bbip::test
