// The golden replay's fingerprint: the switching golden demo through the default firmware
// controller (the flash image's ExactShape, embedded blob), one frame per tick, and an FNV-1a
// hash over every tick's outputs (prediction, class probabilities, phase, the gate's command and
// state). The same hash on every target proves bit-identical output across them
// (tests/golden/golden_replay.hash; test runtime.golden_hash in each preset).
//   golden_hash DEMO.csv [EXPECTED_HASH_FILE]
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bbip/fw/default_filter.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace {

std::uint64_t fnv(std::uint64_t h, const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: golden_hash DEMO.csv [EXPECTED_HASH_FILE]\n");
    return 2;
  }
  bbip::fw::DefaultController& c = bbip::fw::default_controller();
  if (c.init(bbip::model::hug_default::kBlob, bbip::model::hug_default::kBlobSize, {}) !=
      bbip::blob::Status::kOk) {
    std::fprintf(stderr, "golden_hash: the default model does not load\n");
    return 1;
  }
  const auto& v = c.filter().model();
  std::ifstream in(argv[1]);
  std::string line;
  if (!std::getline(in, line)) {
    std::fprintf(stderr, "golden_hash: %s: empty\n", argv[1]);
    return 1;
  }
  // The observed columns by name.
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      header.push_back(cell);
  }
  std::vector<int> col;
  for (std::uint32_t i = 0; i < v.dims.observed; ++i) {
    int k = -1;
    for (std::size_t j = 0; j < header.size(); ++j)
      if (header[j] == v.dof_names.at(i)) k = static_cast<int>(j);
    if (k < 0) {
      std::fprintf(stderr, "golden_hash: no column %s\n", v.dof_names.at(i));
      return 1;
    }
    col.push_back(k);
  }
  std::uint64_t h = 1469598103934665603ull;
  int ticks = 0;
  bbip::fw::DefaultController::Output out;
  float y[bbip::fw::DefaultShape::kMaxObserved];
  while (std::getline(in, line)) {
    std::vector<double> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      cells.push_back(std::strtod(cell.c_str(), nullptr));
    for (std::size_t i = 0; i < col.size(); ++i)
      y[i] = static_cast<float>(cells.at(static_cast<std::size_t>(col[i])));
    (void)c.tick(y, &out);
    h = fnv(h, out.prediction.controlled.data(), sizeof(float) * out.prediction.controlled.size());
    h = fnv(h, out.prediction.class_probability.data(),
            sizeof(float) * out.prediction.class_probability.size());
    h = fnv(h, &out.prediction.phase, sizeof(float));
    h = fnv(h, &out.gate, sizeof out.gate);  // no padding (safety_gate.hpp)
    ++ticks;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  std::printf("golden hash %s over %d ticks\n", hex, ticks);
  if (argc > 2) {
    std::ifstream e(argv[2]);
    std::string want;
    e >> want;
    if (want != hex) {
      std::printf("FAIL: expected %s (%s)\n", want.c_str(), argv[2]);
      return 1;
    }
    std::printf("matches %s\n", argv[2]);
  }
  return 0;
}
