// The watchdog: armed once, kicked every tick; a loop that stops kicking gets the board reset by
// the hardware (Linux: /dev/watchdog, hal/linux/linux_watchdog.hpp).
#pragma once

#include <cstdint>

namespace bbip::hal {

class Watchdog {
 public:
  virtual void kick() = 0;
  // Disarms it on a clean stop (the Linux driver's magic close), where the hardware allows that.
  virtual void disarm() = 0;

 protected:
  ~Watchdog() = default;
};

}  // namespace bbip::hal
