// A synthetic dataset of any shape, for tests: class c's DoF d follows
// (0.3 + 0.2 c) sin(3 x + d) + 0.3 c of normalised time x, plus N(0, 0.01) noise; demo
// lengths 80-160 frames at 120 Hz. Columns o0.. (observed) and c0.. (controlled).
// `switching` > 0 also writes switching/k0_to_k1/s000.csv ...: the class parameter c goes from
// 0 to 1 by a smoothstep over x in [0.35, 0.65] (written after the class demos, which therefore
// do not change).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "bbip/host/dataset.hpp"

namespace bbip::test {

inline std::filesystem::path write_toy_dataset(const std::filesystem::path& root, int classes,
                                               int demos, int observed, int controlled,
                                               unsigned seed, int switching = 0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_int_distribution<int> len(80, 160);
  std::vector<std::string> header = {"t"};
  for (int i = 0; i < observed; ++i)
    header.push_back("o" + std::to_string(i));
  for (int i = 0; i < controlled; ++i)
    header.push_back("c" + std::to_string(i));
  for (int c = 0; c < classes; ++c) {
    std::filesystem::create_directories(root / ("k" + std::to_string(c)));
    for (int n = 0; n < demos; ++n) {
      const int T = len(rng);
      Eigen::MatrixXd m(T, 1 + observed + controlled);
      for (int t = 0; t < T; ++t) {
        const double x = static_cast<double>(t) / (T - 1);
        m(t, 0) = t / 120.0;
        for (int d = 0; d < observed + controlled; ++d) {
          m(t, 1 + d) = (0.3 + 0.2 * c) * std::sin(3.0 * x + d) + 0.3 * c + noise(rng);
        }
      }
      char name[32];
      std::snprintf(name, sizeof name, "d%03d.csv", n);
      bbip::host::write_csv(root / ("k" + std::to_string(c)) / name, header, m, 6);
    }
  }
  const auto sw = root / "switching" / "k0_to_k1";
  if (switching > 0) std::filesystem::create_directories(sw);
  for (int n = 0; n < switching; ++n) {
    const int T = len(rng);
    Eigen::MatrixXd m(T, 1 + observed + controlled);
    for (int t = 0; t < T; ++t) {
      const double x = static_cast<double>(t) / (T - 1);
      const double u = std::clamp((x - 0.35) / 0.3, 0.0, 1.0);
      const double c = u * u * (3.0 - 2.0 * u);
      m(t, 0) = t / 120.0;
      for (int d = 0; d < observed + controlled; ++d) {
        m(t, 1 + d) = (0.3 + 0.2 * c) * std::sin(3.0 * x + d) + 0.3 * c + noise(rng);
      }
    }
    char name[32];
    std::snprintf(name, sizeof name, "s%03d.csv", n);
    bbip::host::write_csv(sw / name, header, m, 6);
  }
  return root;
}

}  // namespace bbip::test
