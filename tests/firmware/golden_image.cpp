// The golden replay on a target without an OS or a file system (the Cortex-M7 test image under
// qemu-system-arm -M mps2-an500 -semihosting): the demo is compiled in as a table of floats
// (tests/tools/demo_table.py), golden_hash.hpp runs it, and the hash is compared with the one
// committed for every target (BBIP_GOLDEN_HASH, read from tests/golden/golden_replay.hash).
#include <cstring>

#include "bbip/hal/cortex_m/semihosting.hpp"
#include "golden_demo.hpp"
#include "golden_hash.hpp"

namespace {

// The table's bits as floats, in RAM (what a board would receive frame by frame).
float g_values[bbip::test::demo::kRows * bbip::test::demo::kColumns];

}  // namespace

extern "C" int image_main() {
  namespace sh = bbip::hal::semihosting;
  std::memcpy(g_values, bbip::test::demo::kBits, sizeof g_values);
  const bbip::test::DemoTable demo{bbip::test::demo::kNames, bbip::test::demo::kColumns,
                                   bbip::test::demo::kRows, g_values};
  const bbip::test::GoldenResult r = bbip::test::golden_replay(demo);
  if (!r.ok) {
    sh::write("golden_image: ");
    sh::write(r.error);
    sh::write("\n");
    return 1;
  }
  char hex[17];
  bbip::test::to_hex(r.hash, hex);
  char ticks[12];
  int n = r.ticks, i = 11;
  ticks[i] = '\0';
  do {
    ticks[--i] = static_cast<char>('0' + n % 10);
    n /= 10;
  } while (n > 0 && i > 0);
  sh::write("golden hash ");
  sh::write(hex);
  sh::write(" over ");
  sh::write(ticks + i);
  sh::write(" ticks\n");
  if (std::strcmp(hex, BBIP_GOLDEN_HASH) != 0) {
    sh::write("FAIL: expected " BBIP_GOLDEN_HASH " (tests/golden/golden_replay.hash)\n");
    return 1;
  }
  sh::write("matches tests/golden/golden_replay.hash\n");
  return 0;
}
