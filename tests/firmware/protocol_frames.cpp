// Prints one frame of every kind the board's protocol encodes (firmware/board/protocol.hpp) as a
// candump -L line, then " | " and the raw signal values the DBC must decode from it
// (firmware/board/bbip.dbc): tests/can/check_bus.py dbc checks each with python3-canmatrix.
#include <cstdio>
#include <string>

#include "bbip/board/protocol.hpp"
#include "bbip/hal/candump.hpp"

namespace {

using namespace bbip::board;
using bbip::hal::CanFrame;

void print(const CanFrame& f, const std::string& expect) {
  char line[bbip::hal::kCandumpLineMax];
  CanFrame g = f;
  g.timestamp_ns = 1000000000;
  const std::size_t n = bbip::hal::format_candump(g, "vcan0", line);
  line[n - 1] = '\0';  // the newline
  std::printf("%s | %s\n", line, expect.c_str());
}

}  // namespace

int main() {
  print(nmt(NmtCommand::kResetCommunication, 0), "NMT_Command=130 NMT_Node=0");
  print(estop(true, 7), "Estop_Engaged=1 Estop_Counter=7");
  const float y[9] = {0.7225f, -0.0334f, 0.9252f, 0.5034f, -0.2203f,
                      0.1637f, 3.3f,     0.3014f, 0.1624f};
  print(mocap_part(513, 0, y, 9),
        "Mocap0_Sequence=513 Mocap0_Value0=7225 Mocap0_Value1=-334 Mocap0_Value2=9252");
  print(mocap_part(513, 2, y, 9),
        "Mocap2_Sequence=513 Mocap2_Value0=-32768 Mocap2_Value1=3014 Mocap2_Value2=1624");
  print(sync(), "");
  print(emcy(3, 0x2310, 0x01), "EMCY3_ErrorCode=8976 EMCY3_ErrorRegister=1 EMCY3_Vendor=0");
  StatusFrame s;
  s.app_state = 3;
  s.gate_state = 1;
  s.phase = 40000;
  s.class_probability[0] = 10;
  s.class_probability[1] = 20;
  s.class_probability[2] = 225;
  s.overruns = 2;
  print(status_frame(s),
        "Status_AppState=3 Status_GateState=1 Status_Phase=40000 Status_P0=10 "
        "Status_P1=20 Status_P2=225 Status_Overruns=2");
  print(tick_frame(123456, 77, 0x21, 14),
        "Tick_Slot=123456 Tick_SequenceUsed=77 Tick_Flags=33 "
        "Tick_DrivesEnabled=14");
  print(tpdo(14, 0x0027, -123456), "TPDO14_Statusword=39 TPDO14_PositionActual=-123456");
  print(rpdo(1, 0x000F, 2147483000), "RPDO1_Controlword=15 RPDO1_TargetPosition=2147483000");
  print(sdo_download(5, 0x6060, 0, 8, 1),
        "SDORX5_Command=47 SDORX5_Index=24672 SDORX5_Subindex=0 SDORX5_Data=8");
  print(sdo_download_ok(5, 0x1017, 0),
        "SDOTX5_Command=96 SDOTX5_Index=4119 SDOTX5_Subindex=0 SDOTX5_Data=0");
  print(heartbeat(9, NmtState::kOperational), "HB9_NmtState=5");
  return 0;
}
