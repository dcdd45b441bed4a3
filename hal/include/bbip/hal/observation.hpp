// The observation source: the person's latest motion sample (the model's observed DoFs), each
// sample given out once. The board application's source decodes the mocap bridge's frames
// (firmware/board); a host source may read a file.
#pragma once

#include <cstdint>

namespace bbip::hal {

class ObservationSource {
 public:
  // A complete sample newer than the last one taken: its `count` values into `values` (NaN for a
  // value the source lost) and its sequence number; false when there is none.
  virtual bool take(float* values, int count, std::uint16_t* sequence) = 0;

 protected:
  ~ObservationSource() = default;
};

}  // namespace bbip::hal
