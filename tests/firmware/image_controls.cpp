// Positive controls for the Cortex-M7 test images (tests/cortex_m7.cmake): that a failing image
// fails its test, that a processor fault ends it (and does not hang it), and that the image check
// finds an allocator. One program, the control chosen at compile time (BBIP_CONTROL).
#include <cstddef>
#include <cstdlib>

#include "bbip/hal/cortex_m/semihosting.hpp"

#if BBIP_CONTROL == 3
// newlib's malloc takes its memory from _sbrk; an image has no heap unless it provides one.
namespace {
alignas(8) unsigned char g_arena[4096];
std::size_t g_break = 0;
}  // namespace
extern "C" void* _sbrk(std::ptrdiff_t n) {
  const std::size_t at = g_break;
  if (n < 0 || static_cast<std::size_t>(n) > sizeof g_arena - at)
    return reinterpret_cast<void*>(-1);
  g_break += static_cast<std::size_t>(n);
  return g_arena + at;
}
#endif

extern "C" int image_main() {
  bbip::hal::semihosting::write("control image: " BBIP_CONTROL_NAME "\n");
#if BBIP_CONTROL == 1  // a program that fails
  return 1;
#elif BBIP_CONTROL == 2  // a processor fault: an undefined instruction
  __asm__ volatile("udf #0");
  return 0;
#else                    // a heap allocation the image check must refuse
  void* volatile p = std::malloc(16);
  std::free(p);
  return 0;
#endif
}
