// The log sink: one line per call, the firmware formats it into its own buffer.
#pragma once

namespace bbip::hal {

class LogSink {
 public:
  virtual void line(const char* text) = 0;

 protected:
  ~LogSink() = default;
};

}  // namespace bbip::hal
