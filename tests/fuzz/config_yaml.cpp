// libFuzzer target: the YAML config loader (host_tools/, bbip::host::load_config) on any file.
// A malformed or wrong config is a ConfigError; anything else that escapes (yaml-cpp's own
// exceptions, a crash) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "bbip/host/config.hpp"
#include "host_file.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // load_config prints a line about the defaults it used; not for every input.
  if (std::freopen("/dev/null", "w", stdout) == nullptr) __builtin_trap();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)bbip::host::load_config(fuzz_input_file(data, size, ".yaml"));
  } catch (const bbip::host::ConfigError&) {
    // a clear error naming the file and the key
  }
  return 0;
}
