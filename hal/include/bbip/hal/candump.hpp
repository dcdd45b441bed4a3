// The candump -L log line, "(1718000000.123456) can0 123#DEADBEEF": one frame per line, as
// can-utils' candump writes it and canplayer and python-can read it. Error frames carry the
// error flag in the id (20000040#...), extended ids have 8 hex digits, remote frames "#R".
#pragma once

#include <cstddef>

#include "bbip/hal/can.hpp"

namespace bbip::hal {

// Writes the line (with '\n') into `out` (at least kCandumpLineMax bytes); returns its length,
// or 0 (and an empty string) when the interface name is too long for the line.
constexpr std::size_t kCandumpLineMax = 80;
std::size_t format_candump(const CanFrame& f, const char* interface, char* out);

// Parses one line (with or without '\n'); the interface name goes to `interface` (at most
// `interface_size` bytes with its NUL) when given. False on anything malformed.
bool parse_candump(const char* line, CanFrame* f, char* interface = nullptr,
                   std::size_t interface_size = 0);

}  // namespace bbip::hal
