// Semihosting on a Cortex-M (ARM's debug channel: `bkpt 0xAB`): how a test image on QEMU's
// qemu-system-arm -semihosting, or on a board under a debug probe, reports its lines and its exit
// status to the host. Nothing here allocates or blocks on anything but the debugger.
#pragma once

#include <cstdint>

#include "bbip/hal/log.hpp"

namespace bbip::hal::semihosting {

// Writes a NUL-terminated string to the host's console (SYS_WRITE0).
void write(const char* text);
// Ends the program: QEMU exits with status 0 when `success`, 1 otherwise (SYS_EXIT).
[[noreturn]] void exit(bool success);

// The log sink over semihosting: one line per call.
class Log final : public LogSink {
 public:
  void line(const char* text) override;
};

}  // namespace bbip::hal::semihosting
