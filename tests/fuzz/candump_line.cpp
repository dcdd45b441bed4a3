// libFuzzer target: the candump -L log line reader and writer (hal/, bbip::hal::parse_candump,
// format_candump) on any line. A line it accepts must write back to a line that reads as the same
// frame (the writer keeps microseconds, as candump does); the writer, given the whole input as
// the interface name, writes a line within kCandumpLineMax or none.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "bbip/hal/candump.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);  // NUL-terminated copy
  bbip::hal::CanFrame f;
  {
    char out[bbip::hal::kCandumpLineMax];
    const std::size_t n = bbip::hal::format_candump(f, line.c_str(), out);
    if (n >= sizeof out || std::strlen(out) != n) __builtin_trap();
  }
  char interface[16] = {};
  if (!bbip::hal::parse_candump(line.c_str(), &f, interface, sizeof interface)) return 0;
  char out[bbip::hal::kCandumpLineMax] = {};
  const std::size_t n = bbip::hal::format_candump(f, interface, out);
  if (n == 0 || n >= sizeof out) __builtin_trap();
  bbip::hal::CanFrame g;
  char interface2[16] = {};
  if (!bbip::hal::parse_candump(out, &g, interface2, sizeof interface2)) __builtin_trap();
  if (g.id != f.id || g.dlc != f.dlc || g.flags != f.flags ||
      g.timestamp_ns != f.timestamp_ns / 1000 * 1000 ||
      std::memcmp(g.data, f.data, sizeof f.data) != 0 || std::strcmp(interface, interface2) != 0)
    __builtin_trap();
  return 0;
}
