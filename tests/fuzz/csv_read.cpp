// libFuzzer target: the dataset CSV reader (host_tools/, bbip::host::read_csv) on any file. A
// malformed file is a DataError naming its line and column; anything else that escapes (another
// exception, a crash) is a bug. A table it accepts has a header starting with t, at least one
// row, rows as wide as the header, finite cells and times that increase.
#include <cstddef>
#include <cstdint>

#include "bbip/host/dataset.hpp"
#include "host_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& path = fuzz_input_file(data, size, ".csv");
  try {
    const bbip::host::CsvTable t = bbip::host::read_csv(path);
    if (t.header.empty() || t.header.front() != "t") __builtin_trap();
    if (t.values.rows() < 1 || t.values.cols() != static_cast<Eigen::Index>(t.header.size()))
      __builtin_trap();
    if (!t.values.allFinite()) __builtin_trap();
    for (Eigen::Index r = 1; r < t.values.rows(); ++r) {
      if (!(t.values(r, 0) > t.values(r - 1, 0))) __builtin_trap();
    }
  } catch (const bbip::host::DataError&) {
    // a clear error: the expected answer to a malformed file
  }
  return 0;
}
