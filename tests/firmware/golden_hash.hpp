// The golden replay's fingerprint, one implementation for every target: the default firmware
// controller (the flash image's ExactShape, embedded blob) runs a demo one frame per tick, and an
// FNV-1a hash goes over every tick's outputs (prediction, class probabilities, phase, the gate's
// command and state). The same hash on x86-64, aarch64 and Cortex-M7 proves bit-identical output
// across them (tests/golden/golden_replay.hash; runtime.golden_hash in each preset). No heap, no
// OS: the Cortex-M7 image (golden_image.cpp) runs this too.
#pragma once

#include <cstdint>
#include <cstring>

#include "bbip/fw/default_filter.hpp"

namespace bbip::test {

inline constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;

inline std::uint64_t fnv(std::uint64_t h, const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

// A demo as a table of floats (row-major, one row per frame) with its columns' names.
struct DemoTable {
  const char* const* names = nullptr;
  int columns = 0;
  int rows = 0;
  const float* values = nullptr;
};

struct GoldenResult {
  bool ok = false;  // false: the model did not load, or the demo lacks an observed column
  const char* error = "";
  std::uint64_t hash = kFnvOffset;
  int ticks = 0;
};

// Runs the demo through the default controller (initialised here with the embedded model).
inline GoldenResult golden_replay(const DemoTable& demo) {
  GoldenResult r;
  fw::DefaultController& c = fw::default_controller();
  if (c.init(model::hug_default::kBlob, model::hug_default::kBlobSize, {}) != blob::Status::kOk) {
    r.error = "the default model does not load";
    return r;
  }
  const auto& v = c.filter().model();
  int col[fw::DefaultShape::kMaxObserved];
  for (std::uint32_t i = 0; i < v.dims.observed; ++i) {
    col[i] = -1;
    for (int j = 0; j < demo.columns; ++j)
      if (std::strcmp(demo.names[j], v.dof_names.at(i)) == 0) col[i] = j;
    if (col[i] < 0) {
      r.error = "the demo lacks an observed column";
      return r;
    }
  }
  fw::DefaultController::Output out;
  float y[fw::DefaultShape::kMaxObserved];
  for (int k = 0; k < demo.rows; ++k) {
    const float* row = demo.values + static_cast<std::ptrdiff_t>(k) * demo.columns;
    for (int i = 0; i < fw::DefaultShape::kMaxObserved; ++i)
      y[i] = row[col[i]];
    (void)fw::default_controller_tick(y, &out);
    std::uint64_t& h = r.hash;
    h = fnv(h, out.prediction.controlled.data(), sizeof(float) * out.prediction.controlled.size());
    h = fnv(h, out.prediction.class_probability.data(),
            sizeof(float) * out.prediction.class_probability.size());
    h = fnv(h, &out.prediction.phase, sizeof(float));
    h = fnv(h, &out.gate, sizeof out.gate);  // no padding (safety_gate.hpp)
    ++r.ticks;
  }
  r.ok = true;
  return r;
}

// The hash as 16 lower-case hex digits and a NUL.
inline void to_hex(std::uint64_t h, char (&hex)[17]) {
  for (int i = 15; i >= 0; --i, h >>= 4)
    hex[i] = "0123456789abcdef"[h & 0xF];
  hex[16] = '\0';
}

}  // namespace bbip::test
