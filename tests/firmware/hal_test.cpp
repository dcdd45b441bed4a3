// The HAL's portable parts: the candump -L line format, the replay backend, the in-process bus,
// the bus state from error frames, the simulated clock. (SocketCAN: tests/can/, on a real kernel.)
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "bbip/hal/candump.hpp"
#include "bbip/hal/clock.hpp"
#include "bbip/hal/memory_bus.hpp"
#include "bbip/hal/replay_port.hpp"

namespace {

using namespace bbip::hal;

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> data, std::uint8_t flags = 0) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  for (const auto b : data)
    f.data[f.dlc++] = b;
  return f;
}

TEST(Candump, LinesRoundTrip) {
  const CanFrame frames[] = {
      frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}),
      frame(0x080, {}),
      frame(0x1ABCDEF0, {1, 2, 3, 4, 5, 6, 7, 8}, CanFrame::kExtended),
      frame(0x040, {0, 0, 0, 0, 0, 0, 0, 0}, CanFrame::kError),
      frame(0x7FF, {}, CanFrame::kRemote),
  };
  for (CanFrame f : frames) {
    f.timestamp_ns = 1718000000123456000;
    char line[kCandumpLineMax];
    const std::size_t n = format_candump(f, "vcan0", line);
    ASSERT_GT(n, 0u);
    CanFrame g;
    char ifname[16];
    ASSERT_TRUE(parse_candump(line, &g, ifname, sizeof ifname)) << line;
    EXPECT_STREQ(ifname, "vcan0");
    EXPECT_EQ(g.id, f.id) << line;
    EXPECT_EQ(g.flags, f.flags) << line;
    EXPECT_EQ(g.dlc, f.dlc) << line;
    EXPECT_EQ(std::memcmp(g.data, f.data, f.dlc), 0) << line;
    EXPECT_EQ(g.timestamp_ns, f.timestamp_ns) << line;
  }
  char line[kCandumpLineMax];
  format_candump(frames[3], "can0", line);
  EXPECT_NE(std::string(line).find("20000040#"), std::string::npos) << "the error flag in the id";
}

TEST(Candump, MalformedLinesAreRefused) {
  const char* bad[] = {
      "",
      "vcan0 123#00",
      "(1.5) vcan0 123#0",                   // odd hex digits
      "(1.5) vcan0 12#00",                   // two-digit id
      "(1.5) vcan0 800#00",                  // 11-bit id out of range
      "(1.5) vcan0 123#001122334455667788",  // nine bytes
      "(1.5) vcan0 123#00 trailing",
      "(1.) vcan0 123#00",
      "(1.5)vcan0 123#00",
      "(1.5) vcan0 123",
      // Found by fuzz.candump_line: seconds past the int64 nanosecond timestamp (year 2262).
      "(171800002010.3456) vcan0 123#00",
      "(9223372036.0) vcan0 123#00",
  };
  for (const char* l : bad) {
    CanFrame f;
    EXPECT_FALSE(parse_candump(l, &f)) << l;
  }
  CanFrame f;
  EXPECT_TRUE(parse_candump("(9223372035.999999) vcan0 123#00", &f));
  EXPECT_EQ(f.timestamp_ns, 9223372035999999000);
}

// Found by fuzz.candump_line: a remote frame's DLC was lost on the way back out, and the writer
// wrote past its line for a long interface name.
TEST(Candump, RemoteFramesKeepTheirDlcAndLongNamesWriteNoLine) {
  CanFrame f;
  ASSERT_TRUE(parse_candump("(0.0000) can1 701#R7", &f));
  EXPECT_EQ(f.dlc, 7);
  char line[kCandumpLineMax];
  ASSERT_GT(format_candump(f, "can1", line), 0u);
  EXPECT_STREQ(line, "(0.000000) can1 701#R7\n");
  const std::string name(60, 'x');
  EXPECT_EQ(format_candump(f, name.c_str(), line), 0u);
  EXPECT_STREQ(line, "");
}

TEST(ReplayPort, FramesArriveAtTheirTimeAndSentFramesAreLogged) {
  const std::string in_path = ::testing::TempDir() + "/hal_replay_in.log";
  {
    std::ofstream in(in_path);
    in << "(100.000000) can0 181#270000000000\n(100.010000) can0 080#\n"
       << "(100.020000) can0 20000040#0000000000000000\n";
  }
  SimulatedClock clock(5000000000);
  const std::string out_path = ::testing::TempDir() + "/hal_replay_out.log";
  std::FILE* out = std::fopen(out_path.c_str(), "w");
  ASSERT_NE(out, nullptr);
  ReplayPort port(read_candump_file(in_path), &clock, out, "can0");
  CanFrame f;
  ASSERT_TRUE(port.receive(&f));
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_FALSE(port.receive(&f)) << "the next frame is 10 ms later";
  clock.advance(10000000);
  ASSERT_TRUE(port.receive(&f));
  EXPECT_EQ(f.id, 0x080u);
  EXPECT_EQ(f.timestamp_ns, 5010000000);
  EXPECT_EQ(port.send(frame(0x201, {0x0F, 0, 1, 0, 0, 0})), SendStatus::kSent);
  clock.advance(10000000);
  ASSERT_TRUE(port.receive(&f));
  EXPECT_EQ(port.bus_state(), BusState::kBusOff);
  EXPECT_EQ(port.send(frame(0x201, {})), SendStatus::kDown) << "no sends while bus-off";
  EXPECT_TRUE(port.finished());
  std::fclose(out);
  std::ifstream back(out_path);
  std::string line;
  std::getline(back, line);
  EXPECT_EQ(line, "(5.010000) can0 201#0F0001000000");
}

TEST(ReplayPort, AMalformedLogNamesItsLine) {
  const std::string path = ::testing::TempDir() + "/hal_replay_bad.log";
  {
    std::ofstream in(path);
    in << "(1.000000) can0 080#\n(1.000001) can0 zzz#\n";
  }
  try {
    (void)read_candump_file(path);
    FAIL() << "a malformed log was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
}

TEST(BusState, FollowsTheControllersErrorFrames) {
  CanFrame passive = frame(error_class::kController,
                           {0, error_controller::kTxPassive, 0, 0, 0, 0, 0, 0}, CanFrame::kError);
  CanFrame warning = frame(error_class::kController,
                           {0, error_controller::kRxWarning, 0, 0, 0, 0, 0, 0}, CanFrame::kError);
  CanFrame off = frame(error_class::kBusOff, {0, 0, 0, 0, 0, 0, 0, 0}, CanFrame::kError);
  CanFrame restarted = frame(error_class::kRestarted, {0, 0, 0, 0, 0, 0, 0, 0}, CanFrame::kError);
  EXPECT_EQ(bus_state_after(BusState::kActive, warning), BusState::kWarning);
  EXPECT_EQ(bus_state_after(BusState::kWarning, passive), BusState::kPassive);
  EXPECT_EQ(bus_state_after(BusState::kPassive, off), BusState::kBusOff);
  EXPECT_EQ(bus_state_after(BusState::kBusOff, restarted), BusState::kActive);
  EXPECT_EQ(bus_state_after(BusState::kPassive, frame(0x123, {1})), BusState::kPassive);
  BusState s = BusState::kActive;
  CanCounters c;
  account_received(off, &s, &c);
  account_received(restarted, &s, &c);
  account_received(frame(0x181, {0}), &s, &c);
  EXPECT_EQ(c.bus_off, 1u);
  EXPECT_EQ(c.restarts, 1u);
  EXPECT_EQ(c.error_frames, 2u);
  EXPECT_EQ(c.received, 1u);
}

TEST(MemoryBus, DeliversToEveryOtherPortAndLimitsTheQueue) {
  SimulatedClock clock(42);
  MemoryBus bus(&clock);
  MemoryPort* a = bus.open();
  MemoryPort* b = bus.open(2);
  EXPECT_EQ(a->send(frame(0x080, {})), SendStatus::kSent);
  CanFrame f;
  EXPECT_FALSE(a->receive(&f)) << "no echo of its own frames";
  ASSERT_TRUE(b->receive(&f));
  EXPECT_EQ(f.timestamp_ns, 42);
  for (int i = 0; i < 3; ++i)
    (void)a->send(frame(0x100 + static_cast<std::uint32_t>(i), {}));
  EXPECT_EQ(b->counters().rx_dropped, 1u) << "a full receive queue drops";
  a->limit_tx(1);
  a->drain_tx();
  EXPECT_EQ(a->send(frame(0x080, {})), SendStatus::kSent);
  EXPECT_EQ(a->send(frame(0x080, {})), SendStatus::kBackPressure);
  int sent = -1;
  const CanFrame two[] = {frame(1, {}), frame(2, {})};
  a->drain_tx();
  EXPECT_EQ(a->send_batch(two, 2, &sent), SendStatus::kBackPressure);
  EXPECT_EQ(sent, 1);
  EXPECT_EQ(a->counters().back_pressure, 2u);
}

TEST(SimulatedClock, MovesOnlyWhenTold) {
  SimulatedClock c(100);
  EXPECT_EQ(c.now_ns(), 100);
  EXPECT_TRUE(c.wait_until(50));
  EXPECT_EQ(c.now_ns(), 100) << "a past deadline returns at once";
  EXPECT_TRUE(c.wait_until(250));
  EXPECT_EQ(c.now_ns(), 250);
  c.advance(-5);
  EXPECT_EQ(c.now_ns(), 250);
  c.advance(5);
  EXPECT_EQ(c.now_ns(), 255);
}

}  // namespace
