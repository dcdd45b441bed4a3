// The golden replay's hash on a target with an OS (x86-64, aarch64 under qemu): reads the demo's
// CSV, runs golden_hash.hpp, and compares with the committed hash.
//   golden_hash DEMO.csv [EXPECTED_HASH_FILE]
#include "golden_hash.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: golden_hash DEMO.csv [EXPECTED_HASH_FILE]\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  std::string line;
  if (!std::getline(in, line)) {
    std::fprintf(stderr, "golden_hash: %s: empty\n", argv[1]);
    return 1;
  }
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      header.push_back(cell);
  }
  // Every cell as the float the firmware is given (the Cortex-M7 image's table holds the same).
  std::vector<float> values;
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::size_t n = 0;
    while (std::getline(ss, cell, ',')) {
      values.push_back(static_cast<float>(std::strtod(cell.c_str(), nullptr)));
      ++n;
    }
    if (n != header.size()) {
      std::fprintf(stderr, "golden_hash: %s: row %d has %zu cells, not %zu\n", argv[1], rows + 2, n,
                   header.size());
      return 1;
    }
    ++rows;
  }
  std::vector<const char*> names;
  names.reserve(header.size());
  for (const std::string& h : header)
    names.push_back(h.c_str());
  const bbip::test::DemoTable demo{names.data(), static_cast<int>(names.size()), rows,
                                   values.data()};
  const bbip::test::GoldenResult r = bbip::test::golden_replay(demo);
  if (!r.ok) {
    std::fprintf(stderr, "golden_hash: %s\n", r.error);
    return 1;
  }
  char hex[17];
  bbip::test::to_hex(r.hash, hex);
  std::printf("golden hash %s over %d ticks\n", hex, r.ticks);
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
