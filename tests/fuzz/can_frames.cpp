// libFuzzer target: the board's frame decoders on any frames (firmware/board/: protocol.hpp's
// decode() of the drives' PDOs, EMCY, SDO, heartbeat, NMT, the mocap and e-stop frames, and the
// mocap receiver that assembles samples from the frames decode() calls mocap). The input: one
// byte of settings (how many observed DoFs, the highest node id), then frames of 14 bytes each
// (id little-endian, dlc, flags, 8 data bytes), as a bus could deliver them, malformed included.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "bbip/board/mocap_receiver.hpp"
#include "bbip/board/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using bbip::board::FrameKind;
  if (size == 0) return 0;
  bbip::board::MocapReceiver mocap;
  const int observed = 1 + (data[0] & 0x1F) % bbip::board::MocapReceiver::kMaxObserved;
  const auto max_node = static_cast<std::uint8_t>(1 + (data[0] >> 5) * 4);
  mocap.configure(observed);
  constexpr std::size_t kFrame = 14;
  for (std::size_t at = 1; at + kFrame <= size; at += kFrame) {
    bbip::hal::CanFrame f;
    std::memcpy(&f.id, data + at, 4);
    f.dlc = data[at + 4];
    f.flags = data[at + 5];
    std::memcpy(f.data, data + at + 6, 8);
    const bbip::board::Decoded d = bbip::board::decode(f, max_node);
    if (d.kind == FrameKind::kMocap) mocap.on_frame(f);
    if (d.kind == FrameKind::kTpdo || d.kind == FrameKind::kEmcy ||
        d.kind == FrameKind::kHeartbeat) {
      if (d.node < 1 || d.node > max_node) __builtin_trap();  // a node the bus does not have
    }
    float values[bbip::board::MocapReceiver::kMaxObserved] = {};
    std::uint16_t seq = 0;
    if (mocap.take(values, observed, &seq)) {
      for (int i = 0; i < observed; ++i) {  // metres from int16 tenths of a millimetre, or lost
        if (!std::isnan(values[i]) && !(std::fabs(values[i]) <= 3.3f)) __builtin_trap();
      }
    }
  }
  return 0;
}
