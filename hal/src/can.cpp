#include <cstdint>
#include <cstdio>
#include <cstring>

#include "bbip/hal/can.hpp"
#include "bbip/hal/candump.hpp"

namespace bbip::hal {

const char* bus_state_name(BusState s) {
  switch (s) {
    case BusState::kActive:
      return "error-active";
    case BusState::kWarning:
      return "error-warning";
    case BusState::kPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
  }
  return "?";
}

BusState bus_state_after(BusState s, const CanFrame& f) {
  if ((f.flags & CanFrame::kError) == 0) return s;
  if ((f.id & error_class::kBusOff) != 0) return BusState::kBusOff;
  if ((f.id & error_class::kRestarted) != 0) return BusState::kActive;
  if ((f.id & error_class::kController) != 0 && f.dlc >= 2) {
    const std::uint8_t c = f.data[1];
    namespace ec = error_controller;
    if ((c & (ec::kRxPassive | ec::kTxPassive)) != 0) return BusState::kPassive;
    if ((c & (ec::kRxWarning | ec::kTxWarning)) != 0) return BusState::kWarning;
    if ((c & ec::kActive) != 0) return BusState::kActive;
  }
  return s;
}

void account_received(const CanFrame& f, BusState* state, CanCounters* c) {
  if ((f.flags & CanFrame::kError) == 0) {
    ++c->received;
    return;
  }
  ++c->error_frames;
  const BusState before = *state;
  *state = bus_state_after(before, f);
  if (*state == BusState::kBusOff && before != BusState::kBusOff) ++c->bus_off;
  if (before == BusState::kBusOff && *state != BusState::kBusOff) ++c->restarts;
}

namespace {
constexpr std::uint32_t kErrFlag = 0x20000000u;  // CAN_ERR_FLAG in a candump id

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

std::size_t format_candump(const CanFrame& f, const char* interface, char* out) {
  const std::int64_t s = f.timestamp_ns / 1000000000;
  const std::int64_t us = (f.timestamp_ns % 1000000000) / 1000;
  int n = std::snprintf(out, kCandumpLineMax, "(%lld.%06lld) %s ", static_cast<long long>(s),
                        static_cast<long long>(us), interface);
  // The rest takes at most 27 bytes: an 8-digit id and '#', 16 hex digits, '\n' and the NUL.
  constexpr int kRest = 27;
  if (n < 0 || n > static_cast<int>(kCandumpLineMax) - kRest) {
    out[0] = '\0';
    return 0;  // an interface name too long for the line
  }
  auto pos = static_cast<std::size_t>(n);
  const bool extended = (f.flags & (CanFrame::kExtended | CanFrame::kError)) != 0;
  const std::uint32_t id = (f.flags & CanFrame::kError) != 0 ? (f.id | kErrFlag) : f.id;
  n = std::snprintf(out + pos, kCandumpLineMax - pos, extended ? "%08X#" : "%03X#",
                    static_cast<unsigned>(id));
  pos += static_cast<std::size_t>(n);
  if ((f.flags & CanFrame::kRemote) != 0) {
    out[pos++] = 'R';
    if (f.dlc > 0 && f.dlc <= 8) out[pos++] = static_cast<char>('0' + f.dlc);  // a remote's DLC
  } else {
    static const char kHex[] = "0123456789ABCDEF";
    for (int i = 0; i < f.dlc && i < 8; ++i) {
      out[pos++] = kHex[f.data[i] >> 4];
      out[pos++] = kHex[f.data[i] & 0xF];
    }
  }
  out[pos++] = '\n';
  out[pos] = '\0';
  return pos;
}

bool parse_candump(const char* line, CanFrame* f, char* interface, std::size_t interface_size) {
  CanFrame r;
  const char* p = line;
  if (*p != '(') return false;
  ++p;
  std::int64_t sec = 0, frac = 0;
  int digits = 0, frac_digits = 0;
  // Seconds that fit the nanosecond timestamp (int64: up to 9,223,372,035 s, the year 2262).
  constexpr std::int64_t kMaxSeconds = INT64_MAX / 1000000000 - 1;
  for (; *p >= '0' && *p <= '9' && digits < 11; ++p, ++digits)
    sec = sec * 10 + (*p - '0');
  if (digits == 0 || *p != '.' || sec > kMaxSeconds) return false;
  ++p;
  for (; *p >= '0' && *p <= '9' && frac_digits < 9; ++p, ++frac_digits)
    frac = frac * 10 + (*p - '0');
  if (frac_digits == 0 || *p != ')') return false;
  for (int k = frac_digits; k < 9; ++k)
    frac *= 10;
  r.timestamp_ns = sec * 1000000000 + frac;
  ++p;
  if (*p != ' ') return false;
  ++p;
  const char* name = p;
  while (*p != '\0' && *p != ' ')
    ++p;
  if (*p != ' ' || p == name) return false;
  if (interface != nullptr && interface_size > 0) {
    const auto len = static_cast<std::size_t>(p - name);
    if (len + 1 > interface_size) return false;
    std::memcpy(interface, name, len);
    interface[len] = '\0';
  }
  ++p;
  std::uint32_t id = 0;
  int id_digits = 0;
  for (int v = 0; (v = hex_value(*p)) >= 0 && id_digits < 8; ++p, ++id_digits)
    id = (id << 4) | static_cast<std::uint32_t>(v);
  if (*p != '#' || (id_digits != 3 && id_digits != 8)) return false;
  ++p;
  if (id_digits == 8) {
    if ((id & kErrFlag) != 0) {
      r.flags |= CanFrame::kError;
      id &= 0x1FFFFFFFu;
    } else {
      r.flags |= CanFrame::kExtended;
    }
    if (id > 0x1FFFFFFFu) return false;
  } else if (id > 0x7FFu) {
    return false;
  }
  r.id = id;
  if (*p == 'R') {
    r.flags |= CanFrame::kRemote;
    ++p;
    if (*p >= '0' && *p <= '8') r.dlc = static_cast<std::uint8_t>(*p++ - '0');
  } else {
    int n = 0;
    while (hex_value(p[0]) >= 0) {
      const int hi = hex_value(p[0]), lo = hex_value(p[1]);
      if (lo < 0 || n == 8) return false;
      r.data[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
      p += 2;
    }
    r.dlc = static_cast<std::uint8_t>(n);
  }
  while (*p == '\r' || *p == '\n')
    ++p;
  if (*p != '\0') return false;
  *f = r;
  return true;
}

}  // namespace bbip::hal
