// One filter tick at the default model's scale and at the paper's (3 classes, 439 members,
// 9 + 14 DoFs, 9 basis functions: state 209). Run:
//   build/release/bin/tick_benchmark --benchmark_filter=-Latency --benchmark_repetitions=5
//     --benchmark_report_aggregates_only
// and the latency over 100,000 ticks (median, p99, max): --benchmark_filter=Latency.
// The same code in three builds, side by side in tests/bench/side_by_side.sh: tick_benchmark
// (the bit-exact default, SSE2 on x86-64), tick_benchmark_wide (the host's widest SIMD,
// -march=native, still bit-exact: the same out_hash32) and tick_benchmark_fast (-march=native
// -ffast-math -ffp-contract=fast after the policy's flags: FMA and reassociation, other bits).
// Where the kernel lets a process count its own instructions (perf_event_open, user space only),
// the tick benchmarks also report the median of each tick's retired instructions (instr_p50):
// the count for the builds that valgrind cannot run (AVX-512), and of its CPU cycles
// (cycles_p50), which a shared machine's scheduling does not inflate as it does the time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bbip/blob/writer.hpp"
#include "bbip/fw/controller.hpp"
#include "bbip/fw/safety_gate.hpp"
#include "bbip/model/hug_default/model_dims.hpp"
#include "cpu_counter.hpp"

namespace {

using DefaultDims = bbip::model::hug_default::Dims;

struct PaperDims {
  static constexpr int kClasses = 3, kObserved = 9, kControlled = 14, kBasis = 9, kLdaRank = 2;
  static constexpr int kMembers = 439;
  static constexpr std::array<int, 3> kMembersPerClass = {146, 147, 146};
};

}  // namespace

// The paper-scale blob (paper_blob.cpp: built without -march=native, since it uses the host's
// Eigen types and mixing alignment settings across translation units breaks Eigen).
const std::vector<std::uint8_t>& paper_blob();

namespace {

// Set when a benchmark cannot run; main() then exits 1 (Google Benchmark's own main returns 0
// after SkipWithError, so a smoke run would pass on a blob that does not verify).
bool g_failed = false;

// BBIP_BENCH_CORRUPT_BLOB=1 flips one byte in the middle of the blob before init: the positive
// control that this binary fails on a blob that does not verify (test bench.tick_corrupt_blob).
std::vector<std::uint8_t> blob_copy(const std::uint8_t* blob, std::size_t size) {
  std::vector<std::uint8_t> copy(blob, blob + size);
  const char* corrupt = std::getenv("BBIP_BENCH_CORRUPT_BLOB");
  if (corrupt != nullptr && std::string(corrupt) == "1") copy[size / 2] ^= 0xFFu;
  return copy;
}

// The tick, out of line so that callgrind can count it alone (--toggle-collect='one_tick*',
// docs/performance.md).
template <typename Filter>
[[gnu::noinline]] bbip::fw::TickStatus one_tick(Filter& f, const float* y,
                                                typename Filter::Output* out) {
  return f.tick(y, out);
}

template <typename Dims>
void BM_Tick(benchmark::State& state, const std::uint8_t* blob_bytes, std::size_t size) {
  using Filter = bbip::fw::Controller<bbip::fw::ExactShape<Dims>, float>;
  auto f = std::make_unique<Filter>();
  const std::vector<std::uint8_t> blob = blob_copy(blob_bytes, size);
  if (f->init(blob.data(), blob.size(), {}) != bbip::blob::Status::kOk) {
    state.SkipWithError("blob does not verify");
    g_failed = true;
    return;
  }
  float y[Dims::kObserved] = {0.7f, 0.0f, 0.85f, 0.55f, -0.2f, 0.3f, 0.55f, 0.2f, 0.3f};
  typename Filter::Output out;
  int t = 0;
  // FNV-1a over the first kHashTicks ticks' outputs (the prediction and the gated command):
  // equal between builds that give the same bits.
  constexpr int kHashTicks = 960;
  std::uint32_t hash = 2166136261u;
  auto mix = [&hash](float v) {
    std::uint32_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    for (int k = 0; k < 4; ++k) {
      hash = (hash ^ ((b >> (8 * k)) & 0xFFu)) * 16777619u;
    }
  };
  std::vector<double> us;  // every tick's own duration, for the median, p99 and max
  us.reserve(
      static_cast<std::size_t>(std::max<benchmark::IterationCount>(state.max_iterations, 1 << 16)));
  // Every tick's retired instructions and CPU cycles, where they can be counted.
  std::vector<double> instr, cycles;
  const bbip::test::CpuCounter counter, cycle_counter(bbip::test::CpuEvent::kCycles);
  if (counter.ok()) instr.reserve(us.capacity());
  if (cycle_counter.ok()) cycles.reserve(us.capacity());
  for (auto _ : state) {
    y[5] = 0.1f + 0.4f * static_cast<float>(t % 480) / 480.0f;
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t c0 = cycle_counter.read_count();
    const std::uint64_t i0 = counter.read_count();
    benchmark::DoNotOptimize(one_tick(*f, y, &out));
    benchmark::ClobberMemory();
    const std::uint64_t i1 = counter.read_count();
    const std::uint64_t c1 = cycle_counter.read_count();
    const auto t1 = std::chrono::steady_clock::now();
    if (us.size() < us.capacity())
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (instr.size() < instr.capacity()) instr.push_back(static_cast<double>(i1 - i0));
    if (cycles.size() < cycles.capacity()) cycles.push_back(static_cast<double>(c1 - c0));
    if (t < kHashTicks) {
      for (float v : out.prediction.controlled)
        mix(v);
      for (float v : out.prediction.class_probability)
        mix(v);
      mix(out.prediction.phase);
      for (float v : out.gate.command)
        mix(v);
    }
    if (++t % 480 == 0) f->reset();
  }
  if (t >= kHashTicks) state.counters["out_hash32"] = static_cast<double>(hash);
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    state.counters["p50_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
    state.counters["max_us"] = us.back();
    state.counters["ticks"] = static_cast<double>(us.size());
  }
  if (!instr.empty()) {
    std::sort(instr.begin(), instr.end());
    state.counters["instr_p50"] = instr[instr.size() / 2];
  }
  if (!cycles.empty()) {
    std::sort(cycles.begin(), cycles.end());
    state.counters["cycles_p50"] = cycles[cycles.size() / 2];
  }
  state.counters["members"] = Dims::kMembers;
  state.counters["sizeof_filter_bytes"] = static_cast<double>(sizeof(Filter));
}

void BM_TickDefaultModel(benchmark::State& s) {
  BM_Tick<DefaultDims>(s, bbip::model::hug_default::kBlob, bbip::model::hug_default::kBlobSize);
}
void BM_TickPaperScale(benchmark::State& s) {
  BM_Tick<PaperDims>(s, paper_blob().data(), paper_blob().size());
}
BENCHMARK(BM_TickDefaultModel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TickPaperScale)->Unit(benchmark::kMicrosecond);
// The latency over 100,000 ticks, each timed alone (docs/performance.md; minutes, so the smoke
// test leaves them out: --benchmark_filter=-Latency).
void BM_TickLatencyDefaultModel(benchmark::State& s) {
  BM_TickDefaultModel(s);
}
void BM_TickLatencyPaperScale(benchmark::State& s) {
  BM_TickPaperScale(s);
}
BENCHMARK(BM_TickLatencyDefaultModel)->Iterations(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TickLatencyPaperScale)->Iterations(100000)->Unit(benchmark::kMicrosecond);

// The safety gate's step alone (limits, two FK, the default model's 224 capsule pairs), fed the
// golden switching demo's own robot trajectory and head as prediction and observation: the case
// of a hug that passes the checks. gjk_per_tick is how many pairs the bounding spheres left to GJK.
void BM_SafetyGateHug(benchmark::State& state) {
  using Shape = bbip::fw::ExactShape<DefaultDims>;
  namespace m = bbip::model::hug_default;
  const std::vector<std::uint8_t> blob(m::kBlob, m::kBlob + m::kBlobSize);
  bbip::blob::ModelView v;
  if (bbip::blob::verify_bytes(blob, &v) != bbip::blob::Status::kOk || !v.has_safety()) {
    state.SkipWithError("the default model has no verified safety model");
    g_failed = true;
    return;
  }
  // The demo's columns by name (a plain reader: this file is also built with -march=native, and
  // host code built without it must not share Eigen types with it).
  std::ifstream in(BBIP_SOURCE_DIR "/tests/golden/left_high_to_right_high_s01_d01.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');)
    header.push_back(line);
  auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::vector<float> y, q;
  for (std::string row; std::getline(in, row);) {
    std::vector<double> values;
    for (std::stringstream r(row); std::getline(r, line, ',');)
      values.push_back(std::stod(line));
    if (values.size() != header.size()) break;
    for (const char* n : DefaultDims::kObservedNames)
      y.push_back(static_cast<float>(values[column(n)]));
    for (const char* n : DefaultDims::kControlledNames)
      q.push_back(static_cast<float>(values[column(n)]));
  }
  const auto frames = static_cast<Eigen::Index>(q.size() / DefaultDims::kControlled);
  if (frames == 0) {
    state.SkipWithError("cannot read the golden demo");
    g_failed = true;
    return;
  }
  auto gate = std::make_unique<bbip::fw::SafetyGate<Shape>>();
  gate->configure(v, v.tick_rate_hz);
  bbip::fw::GateOutput<Shape> out;
  Eigen::Index k = 0;
  double gjk = 0, ticks = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gate->step(&q[static_cast<std::size_t>(k * DefaultDims::kControlled)],
                                        &y[static_cast<std::size_t>(k * DefaultDims::kObserved)],
                                        &out));
    gjk += out.gjk_calls;
    ticks += 1;
    if (++k == frames) {
      k = 0;
      gate->reset();
    }
  }
  state.counters["gjk_per_tick"] = ticks > 0 ? gjk / ticks : 0;
  state.counters["pairs"] = gate->pairs();
}
BENCHMARK(BM_SafetyGateHug)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (g_failed || ran == 0) {
    std::fprintf(stderr, "tick_benchmark: %s\n",
                 g_failed ? "a benchmark could not run (see its error)" : "no benchmark ran");
    return 1;
  }
  return 0;
}
