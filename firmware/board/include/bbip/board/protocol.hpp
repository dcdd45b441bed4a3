// The robot's CAN protocol (every frame is in firmware/board/bbip.dbc): the joint drives as
// CANopen CiA 402 nodes in cyclic synchronous position mode (DESIGN.md section 6), the mocap
// bridge's frames, the e-stop and the firmware's status. Encoders and decoders only: no state,
// no OS, no heap. Multi-byte fields are little-endian, as CANopen's.
#pragma once

#include <cstdint>

#include "bbip/hal/can.hpp"

namespace bbip::board {

using hal::CanFrame;

namespace id {
constexpr std::uint32_t kNmt = 0x000;
constexpr std::uint32_t kEstop = 0x001;       // from the e-stop controller
constexpr std::uint32_t kMocapFirst = 0x020;  // mocap part k: 0x020 + k (3 DoFs each)
constexpr std::uint32_t kMocapParts = 11;     // up to 33 observed DoFs
constexpr std::uint32_t kSync = 0x080;
constexpr std::uint32_t kEmcy = 0x080;       // + node
constexpr std::uint32_t kStatus = 0x101;     // the firmware's state (each tick)
constexpr std::uint32_t kTick = 0x102;       // the firmware's tick record (each tick)
constexpr std::uint32_t kTpdo1 = 0x180;      // + node: statusword, position actual value
constexpr std::uint32_t kRpdo1 = 0x200;      // + node: controlword, target position
constexpr std::uint32_t kSdoTx = 0x580;      // + node: the drive's SDO response
constexpr std::uint32_t kSdoRx = 0x600;      // + node: the firmware's SDO request
constexpr std::uint32_t kHeartbeat = 0x700;  // + node
}  // namespace id

// NMT commands (CiA 301) and the NMT states a heartbeat reports.
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

// CiA 402 controlwords and the drive states its statusword reports.
namespace controlword {
constexpr std::uint16_t kDisableVoltage = 0x0000, kQuickStop = 0x0002, kShutdown = 0x0006,
                        kSwitchOn = 0x0007, kEnableOperation = 0x000F, kFaultReset = 0x0080;
}  // namespace controlword
enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,
};
DriveState drive_state(std::uint16_t statusword);
std::uint16_t statusword_of(DriveState s);  // the drive simulator's statusword (bits 0-6)
const char* drive_state_name(DriveState s);

// CANopen objects the firmware writes by SDO at start-up.
namespace object {
constexpr std::uint16_t kHeartbeatProducer = 0x1017;  // u16 ms
constexpr std::uint16_t kModesOfOperation = 0x6060;   // i8; 8: cyclic synchronous position
constexpr std::int8_t kCyclicSynchronousPosition = 8;
}  // namespace object

CanFrame nmt(NmtCommand c, std::uint8_t node);  // node 0: every node
CanFrame sync();
CanFrame rpdo(std::uint8_t node, std::uint16_t controlword, std::int32_t target);
CanFrame tpdo(std::uint8_t node, std::uint16_t statusword, std::int32_t actual);
CanFrame heartbeat(std::uint8_t node, NmtState s);
CanFrame emcy(std::uint8_t node, std::uint16_t code, std::uint8_t error_register);
// An expedited SDO download (write) of `size` bytes (1, 2 or 4) and the drive's answers.
CanFrame sdo_download(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                      int size);
CanFrame sdo_download_ok(std::uint8_t node, std::uint16_t index, std::uint8_t sub);
CanFrame sdo_abort(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t code);

// What a received frame is. Decoding checks id ranges and lengths; anything else is kOther.
enum class FrameKind : std::uint8_t {
  kOther,
  kNmt,
  kEstop,
  kMocap,
  kSync,
  kEmcy,
  kTpdo,
  kRpdo,
  kSdoResponse,
  kSdoRequest,
  kHeartbeat,
  kStatus,
  kTick,
  kError,
  kMalformed,
};
struct Decoded {
  FrameKind kind = FrameKind::kOther;
  std::uint8_t node = 0;      // the drive's node id (EMCY, PDOs, SDO, heartbeat)
  std::uint16_t word = 0;     // controlword / statusword / EMCY code / SDO index
  std::int32_t position = 0;  // target / actual position (counts)
  std::uint8_t byte = 0;      // NMT state or command, SDO command byte, EMCY register, e-stop
  std::uint8_t sub = 0;       // SDO subindex, NMT target node, mocap part
  std::uint32_t value = 0;    // SDO value / abort code
};
// `max_node`: the highest drive node id on this bus.
Decoded decode(const CanFrame& f, std::uint8_t max_node);

// The mocap bridge's sample: part k of sequence `seq` carries observed DoFs 3k..3k+2 in units of
// 0.1 mm (int16; -32768: lost); a sample is complete when every part of one sequence arrived.
constexpr float kMocapUnitM = 1.0e-4f;
constexpr std::int16_t kMocapLost = -32768;
CanFrame mocap_part(std::uint16_t seq, int part, const float* values, int count);
// The value of DoF `i` of part `part` (NaN when lost), float(raw) * kMocapUnitM.
float mocap_value(const CanFrame& f, int i);
std::uint16_t mocap_sequence(const CanFrame& f);
// The raw value a metre value goes out as (kMocapLost for NaN or out of range).
std::int16_t mocap_raw(float metres);
int mocap_parts(int observed);  // ceil(observed / 3)

CanFrame estop(bool engaged, std::uint8_t counter);

// The firmware's status frames.
struct StatusFrame {
  std::uint8_t app_state = 0, gate_state = 0;
  std::uint16_t phase = 0;                        // phase x 65535
  std::uint8_t class_probability[3] = {0, 0, 0};  // x 255, the first three classes
  std::uint8_t overruns = 0;                      // saturating
};
CanFrame status_frame(const StatusFrame& s);
namespace tick_flag {
constexpr std::uint8_t kObservationUsed = 0x01, kHolding = 0x02, kEstop = 0x04,
                       kBackPressure = 0x08, kOverrun = 0x10, kResetThisTick = 0x20;
}  // namespace tick_flag
constexpr std::uint16_t kNoSequence = 0xFFFF;
// `slot`: the tick's deadline, in periods since start (a skipped deadline skips a number).
CanFrame tick_frame(std::uint32_t slot, std::uint16_t sequence_used, std::uint8_t flags,
                    std::uint8_t drives_enabled);

// Radians to drive counts (floor(x + 0.5) in double) and back (scaling from the board's
// configuration). False, *counts untouched, when the value is not finite or out of int32's range.
bool to_counts(float radians, double counts_per_rad, std::int32_t* counts);
float to_radians(std::int32_t counts, double counts_per_rad);

}  // namespace bbip::board
