// Reads a dataset's synth_truth.csv (bbip synth's record of what it drew) for the tests: the
// header line and each row split at its commas (the simulator writes no quoted fields).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace bbip::test {

struct SynthTruth {
  std::string header;
  std::vector<std::vector<std::string>> rows;
};

inline SynthTruth read_synth_truth(const std::filesystem::path& file) {
  SynthTruth t;
  std::ifstream in(file);
  std::getline(in, t.header);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');)
      cols.push_back(c);
    t.rows.push_back(cols);
  }
  return t;
}

}  // namespace bbip::test
