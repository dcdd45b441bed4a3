// The flash image's controller tick (the default model, exact sizes, float), once per frame of a
// demo: the program callgrind counts instructions in (scripts/doc_numbers.py, docs/runtime.md):
//   valgrind --tool=callgrind --toggle-collect='one_tick*' build/release/bin/tick_count DEMO.csv
#include <cstdio>
#include <exception>
#include <memory>
#include <vector>

#include "bbip/fw/controller.hpp"
#include "bbip/fw/shape.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace m = bbip::model::hug_default;
using Controller = bbip::fw::Controller<bbip::fw::ExactShape<m::Dims>, float>;

// Not inlined, so callgrind can count inside it: the tick, and nothing else.
__attribute__((noinline)) bbip::fw::TickStatus one_tick(Controller& c, const float* y,
                                                        Controller::Output* out) {
  return c.tick(y, out);
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tick_count DEMO.csv\n");
    return 2;
  }
  try {
    const bbip::host::CsvTable demo = bbip::host::read_csv(argv[1]);
    std::vector<int> cols;
    for (const char* n : m::Dims::kObservedNames) {
      cols.push_back(demo.column(n));
      if (cols.back() < 0) throw std::runtime_error(std::string(argv[1]) + ": no column " + n);
    }
    auto c = std::make_unique<Controller>();
    if (c->init(m::kBlob, m::kBlobSize, {}) != bbip::blob::Status::kOk) return 1;
    Controller::Output out;
    for (Eigen::Index k = 0; k < demo.values.rows(); ++k) {
      float y[m::Dims::kObserved];
      for (int o = 0; o < m::Dims::kObserved; ++o)
        y[o] = static_cast<float>(demo.values(k, cols[static_cast<std::size_t>(o)]));
      one_tick(*c, y, &out);
    }
    std::printf("%u ticks, %u updated\n", c->counters().ticks, c->counters().updates);
    return c->counters().updates == c->counters().ticks ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tick_count: %s\n", e.what());
    return 1;
  }
}
