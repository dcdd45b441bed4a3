// The bus tools that stand in for the robot's other devices on a CAN interface (docs/board.md):
//   bbip drive-sim   a set of simulated CiA 402 joint drives (NMT, SDO, the drive state
//                    machine, cyclic synchronous position on SYNC, TPDO, heartbeat, EMCY), with
//                    faults on request;
//   bbip mocap-play  a demo's observed DoFs sent as the mocap bridge's frames at the demo's rate.
// Host code over the HAL's SocketCAN backend and the board's protocol encoders.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bbip/board/protocol.hpp"
#include "bbip/hal/can.hpp"

namespace bbip::host {

// One drive, as a real one behaves on the bus. Time in ns of the caller's clock.
class SimulatedDrive {
 public:
  SimulatedDrive(std::uint8_t node, std::int32_t initial_counts, std::int32_t max_step_counts);
  // Power-on (and a reboot): the boot-up message, pre-operational, switch on disabled.
  void boot(std::int64_t now, std::vector<hal::CanFrame>* out);
  // A frame from the bus, decoded once for every drive (board::decode(f, 127)); the answers go
  // to `out`.
  void on_frame(const board::Decoded& d, std::int64_t now, std::vector<hal::CanFrame>* out);
  // The heartbeat when due.
  void poll(std::int64_t now, std::vector<hal::CanFrame>* out);
  // A fault (EMCY `code`, state fault), e.g. an overcurrent.
  void inject_fault(std::uint16_t code, std::vector<hal::CanFrame>* out);

  std::uint8_t node() const { return node_; }
  // When the next heartbeat is due (INT64_MAX: none configured).
  std::int64_t next_heartbeat_ns() const;
  board::DriveState state() const { return state_; }
  board::NmtState nmt() const { return nmt_; }
  std::int32_t actual() const { return actual_; }
  std::uint32_t syncs() const { return syncs_; }
  std::uint32_t targets_applied() const { return applied_; }
  std::int32_t largest_step() const { return largest_step_; }

 private:
  void apply_controlword(std::uint16_t cw, std::vector<hal::CanFrame>* out);
  std::uint8_t node_;
  board::NmtState nmt_ = board::NmtState::kBootUp;
  board::DriveState state_ = board::DriveState::kSwitchOnDisabled;
  std::int8_t mode_ = 0;
  std::uint16_t heartbeat_ms_ = 0;
  std::int64_t next_heartbeat_ = 0;
  std::uint16_t controlword_ = 0, last_controlword_ = 0;
  std::int32_t target_ = 0, actual_ = 0, max_step_ = 0;
  bool have_rpdo_ = false;
  std::uint32_t syncs_ = 0, applied_ = 0;
  std::int32_t largest_step_ = 0;
};

// A fault on request: at `at_s` after start, node `node` does `what`.
struct DriveEvent {
  enum class What { kFault, kSilence, kReboot } what = What::kFault;
  int node = 0;
  double at_s = 0, for_s = -1;  // kSilence: how long (-1: to the end)
};
DriveEvent parse_drive_event(const std::string& what, const std::string& spec);  // "3@2.5[:1]"

struct DriveSimArgs {
  std::string can;
  std::string nodes = "1-14";
  std::int32_t initial_counts = 0;
  double max_speed = 0;  // rad/s; a target step faster than this faults the drive (0: off)
  double counts_per_rev = 524288;
  double tick_hz = 120;   // the SYNC rate the step check assumes
  double duration_s = 0;  // 0: until SIGINT/SIGTERM
  std::vector<std::string> faults, silences, reboots;
};
int run_drive_sim(const DriveSimArgs& a);

struct MocapPlayArgs {
  std::string can, demo, model;  // model: "" for the firmware's embedded default
  double start_delay_s = 0;
  double pause_at_s = -1, pause_for_s = 0;  // a mocap loss in the middle
  std::uint16_t first_sequence = 0;
};
int run_mocap_play(const MocapPlayArgs& a);

}  // namespace bbip::host
