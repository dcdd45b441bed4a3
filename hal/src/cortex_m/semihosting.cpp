#include "bbip/hal/cortex_m/semihosting.hpp"

namespace bbip::hal::semihosting {

namespace {

// ARM semihosting operations and the exit reasons (ARM's "Semihosting for AArch32 and AArch64").
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysExit = 0x18;
constexpr std::uint32_t kApplicationExit = 0x20026;
constexpr std::uint32_t kRunTimeErrorUnknown = 0x20023;

std::uint32_t call(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void write(const char* text) {
  (void)call(kSysWrite0, text);
}

void exit(bool success) {
  // On AArch32 the reason is passed in r1 itself, not through a parameter block.
  const std::uintptr_t reason = success ? kApplicationExit : kRunTimeErrorUnknown;
  for (;;)  // a debugger may resume the target: stay stopped
    (void)call(kSysExit, reinterpret_cast<const void*>(reason));
}

void Log::line(const char* text) {
  write(text);
  write("\n");
}

}  // namespace bbip::hal::semihosting
