#include "bbip/board/protocol.hpp"

#include <cmath>
#include <limits>

namespace bbip::board {
namespace {

void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFF);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
}
std::uint16_t get16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
CanFrame frame(std::uint32_t id, std::uint8_t dlc) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

}  // namespace

DriveState drive_state(std::uint16_t sw) {
  // CiA 402 statusword, bits 0-3, 5 and 6.
  if ((sw & 0x4F) == 0x00) return DriveState::kNotReadyToSwitchOn;
  if ((sw & 0x4F) == 0x40) return DriveState::kSwitchOnDisabled;
  if ((sw & 0x6F) == 0x21) return DriveState::kReadyToSwitchOn;
  if ((sw & 0x6F) == 0x23) return DriveState::kSwitchedOn;
  if ((sw & 0x6F) == 0x27) return DriveState::kOperationEnabled;
  if ((sw & 0x6F) == 0x07) return DriveState::kQuickStopActive;
  if ((sw & 0x4F) == 0x0F) return DriveState::kFaultReactionActive;
  if ((sw & 0x4F) == 0x08) return DriveState::kFault;
  return DriveState::kUnknown;
}

std::uint16_t statusword_of(DriveState s) {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn:
      return 0x0000;
    case DriveState::kSwitchOnDisabled:
      return 0x0040;
    case DriveState::kReadyToSwitchOn:
      return 0x0021;
    case DriveState::kSwitchedOn:
      return 0x0023;
    case DriveState::kOperationEnabled:
      return 0x0027;
    case DriveState::kQuickStopActive:
      return 0x0007;
    case DriveState::kFaultReactionActive:
      return 0x000F;
    case DriveState::kFault:
      return 0x0008;
    case DriveState::kUnknown:
      break;
  }
  return 0x0000;
}

const char* drive_state_name(DriveState s) {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case DriveState::kSwitchOnDisabled:
      return "switch on disabled";
    case DriveState::kReadyToSwitchOn:
      return "ready to switch on";
    case DriveState::kSwitchedOn:
      return "switched on";
    case DriveState::kOperationEnabled:
      return "operation enabled";
    case DriveState::kQuickStopActive:
      return "quick stop active";
    case DriveState::kFaultReactionActive:
      return "fault reaction active";
    case DriveState::kFault:
      return "fault";
    case DriveState::kUnknown:
      break;
  }
  return "unknown";
}

CanFrame nmt(NmtCommand c, std::uint8_t node) {
  CanFrame f = frame(id::kNmt, 2);
  f.data[0] = static_cast<std::uint8_t>(c);
  f.data[1] = node;
  return f;
}

CanFrame sync() {
  return frame(id::kSync, 0);
}

CanFrame rpdo(std::uint8_t node, std::uint16_t controlword, std::int32_t target) {
  CanFrame f = frame(id::kRpdo1 + node, 6);
  put16(f.data, controlword);
  put32(f.data + 2, static_cast<std::uint32_t>(target));
  return f;
}

CanFrame tpdo(std::uint8_t node, std::uint16_t statusword, std::int32_t actual) {
  CanFrame f = frame(id::kTpdo1 + node, 6);
  put16(f.data, statusword);
  put32(f.data + 2, static_cast<std::uint32_t>(actual));
  return f;
}

CanFrame heartbeat(std::uint8_t node, NmtState s) {
  CanFrame f = frame(id::kHeartbeat + node, 1);
  f.data[0] = static_cast<std::uint8_t>(s);
  return f;
}

CanFrame emcy(std::uint8_t node, std::uint16_t code, std::uint8_t error_register) {
  CanFrame f = frame(id::kEmcy + node, 8);
  put16(f.data, code);
  f.data[2] = error_register;
  return f;
}

CanFrame sdo_download(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                      int size) {
  CanFrame f = frame(id::kSdoRx + node, 8);
  // Expedited download with the size given: 0x23 (4 bytes), 0x2B (2), 0x2F (1).
  f.data[0] = size == 1 ? 0x2F : (size == 2 ? 0x2B : 0x23);
  put16(f.data + 1, index);
  f.data[3] = sub;
  put32(f.data + 4, value);
  return f;
}

CanFrame sdo_download_ok(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  CanFrame f = frame(id::kSdoTx + node, 8);
  f.data[0] = 0x60;
  put16(f.data + 1, index);
  f.data[3] = sub;
  return f;
}

CanFrame sdo_abort(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  CanFrame f = frame(id::kSdoTx + node, 8);
  f.data[0] = 0x80;
  put16(f.data + 1, index);
  f.data[3] = sub;
  put32(f.data + 4, code);
  return f;
}

Decoded decode(const CanFrame& f, std::uint8_t max_node) {
  Decoded d;
  if ((f.flags & CanFrame::kError) != 0) {
    d.kind = FrameKind::kError;
    return d;
  }
  if ((f.flags & (CanFrame::kExtended | CanFrame::kRemote)) != 0) return d;
  const std::uint32_t i = f.id;
  auto node_in = [&](std::uint32_t base) { return i > base && i <= base + max_node; };
  auto need = [&](FrameKind k, std::uint8_t dlc) {
    d.kind = f.dlc == dlc ? k : FrameKind::kMalformed;
    return f.dlc == dlc;
  };
  if (i == id::kNmt) {
    if (need(FrameKind::kNmt, 2)) {
      d.byte = f.data[0];
      d.sub = f.data[1];
    }
  } else if (i == id::kEstop) {
    if (need(FrameKind::kEstop, 2)) d.byte = f.data[0];
  } else if (i >= id::kMocapFirst && i < id::kMocapFirst + id::kMocapParts) {
    if (need(FrameKind::kMocap, 8)) {
      d.sub = static_cast<std::uint8_t>(i - id::kMocapFirst);
      d.word = get16(f.data);
    }
  } else if (i == id::kSync) {
    d.kind = f.dlc == 0 ? FrameKind::kSync : FrameKind::kMalformed;
  } else if (node_in(id::kEmcy)) {
    d.node = static_cast<std::uint8_t>(i - id::kEmcy);
    if (need(FrameKind::kEmcy, 8)) {
      d.word = get16(f.data);
      d.byte = f.data[2];
    }
  } else if (i == id::kStatus) {
    need(FrameKind::kStatus, 8);
  } else if (i == id::kTick) {
    need(FrameKind::kTick, 8);
  } else if (node_in(id::kTpdo1) || node_in(id::kRpdo1)) {
    const bool t = node_in(id::kTpdo1);
    d.node = static_cast<std::uint8_t>(i - (t ? id::kTpdo1 : id::kRpdo1));
    if (need(t ? FrameKind::kTpdo : FrameKind::kRpdo, 6)) {
      d.word = get16(f.data);
      d.position = static_cast<std::int32_t>(get32(f.data + 2));
    }
  } else if (node_in(id::kSdoTx) || node_in(id::kSdoRx)) {
    const bool t = node_in(id::kSdoTx);
    d.node = static_cast<std::uint8_t>(i - (t ? id::kSdoTx : id::kSdoRx));
    if (need(t ? FrameKind::kSdoResponse : FrameKind::kSdoRequest, 8)) {
      d.byte = f.data[0];
      d.word = get16(f.data + 1);
      d.sub = f.data[3];
      d.value = get32(f.data + 4);
    }
  } else if (node_in(id::kHeartbeat)) {
    d.node = static_cast<std::uint8_t>(i - id::kHeartbeat);
    if (need(FrameKind::kHeartbeat, 1)) d.byte = f.data[0];
  }
  return d;
}

std::int16_t mocap_raw(float metres) {
  if (!(metres == metres)) return kMocapLost;
  const float units = metres / kMocapUnitM;
  if (!(units > -32767.5f && units < 32767.5f)) return kMocapLost;
  return static_cast<std::int16_t>(std::lround(units));
}

int mocap_parts(int observed) {
  return (observed + 2) / 3;
}

CanFrame mocap_part(std::uint16_t seq, int part, const float* values, int count) {
  CanFrame f = frame(id::kMocapFirst + static_cast<std::uint32_t>(part), 8);
  put16(f.data, seq);
  for (int k = 0; k < 3; ++k) {
    const int i = 3 * part + k;
    const std::int16_t raw = i < count ? mocap_raw(values[i]) : kMocapLost;
    put16(f.data + 2 + static_cast<std::ptrdiff_t>(2 * k), static_cast<std::uint16_t>(raw));
  }
  return f;
}

float mocap_value(const CanFrame& f, int i) {
  const auto raw =
      static_cast<std::int16_t>(get16(f.data + 2 + static_cast<std::ptrdiff_t>(2 * i)));
  if (raw == kMocapLost) return std::numeric_limits<float>::quiet_NaN();
  return static_cast<float>(raw) * kMocapUnitM;
}

std::uint16_t mocap_sequence(const CanFrame& f) {
  return get16(f.data);
}

CanFrame estop(bool engaged, std::uint8_t counter) {
  CanFrame f = frame(id::kEstop, 2);
  f.data[0] = engaged ? 1 : 0;
  f.data[1] = counter;
  return f;
}

CanFrame status_frame(const StatusFrame& s) {
  CanFrame f = frame(id::kStatus, 8);
  f.data[0] = s.app_state;
  f.data[1] = s.gate_state;
  put16(f.data + 2, s.phase);
  f.data[4] = s.class_probability[0];
  f.data[5] = s.class_probability[1];
  f.data[6] = s.class_probability[2];
  f.data[7] = s.overruns;
  return f;
}

CanFrame tick_frame(std::uint32_t slot, std::uint16_t sequence_used, std::uint8_t flags,
                    std::uint8_t drives_enabled) {
  CanFrame f = frame(id::kTick, 8);
  put32(f.data, slot);
  put16(f.data + 4, sequence_used);
  f.data[6] = flags;
  f.data[7] = drives_enabled;
  return f;
}

bool to_counts(float radians, double counts_per_rad, std::int32_t* counts) {
  // floor(x + 0.5) in double: the same integer on every target and in the checking scripts.
  const double x = std::floor(static_cast<double>(radians) * counts_per_rad + 0.5);
  if (!(x >= -2147483648.0 && x <= 2147483647.0)) return false;
  *counts = static_cast<std::int32_t>(x);
  return true;
}

float to_radians(std::int32_t counts, double counts_per_rad) {
  return static_cast<float>(static_cast<double>(counts) / counts_per_rad);
}

}  // namespace bbip::board
