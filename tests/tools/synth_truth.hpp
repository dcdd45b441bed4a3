// Reads a dataset's synth_truth.csv (bbip synth's record of what it drew) for the tests: the
// header line and each row split at its commas (the simulator writes no quoted fields).
#pragma once

#include <filesystem>
#include <fstream>
#include <set>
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

// The class demos of a truth file (switching demos are never trained on) against the demos a
// trainer dropped: the glitched demos it kept, with their glitch, and how many natural demos it
// dropped.
struct DropTally {
  int glitched = 0, natural = 0, natural_dropped = 0;
  std::vector<std::string> glitches_kept;  // "<file> (<glitch>)"
};

inline DropTally tally_drops(const SynthTruth& t, const std::set<std::string>& dropped) {
  DropTally d;
  for (const auto& cols : t.rows) {
    if (cols.size() < 10 || cols[0].rfind("switching/", 0) == 0) continue;
    if (!cols[9].empty()) {
      ++d.glitched;
      if (dropped.count(cols[0]) == 0) d.glitches_kept.push_back(cols[0] + " (" + cols[9] + ")");
    } else {
      ++d.natural;
      d.natural_dropped += static_cast<int>(dropped.count(cols[0]));
    }
  }
  return d;
}

}  // namespace bbip::test
