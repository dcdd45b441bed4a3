// Faults in the mocap stream through the board application (issue 25): dropouts from one frame
// to 2.5 s, samples out of order, a bridge that counts afresh and a spoofed sequence number. The
// in-process bus and the drive simulator's drives (board_rig.hpp); the same on the real kernel's
// SocketCAN is in tests/can/.
#include <gtest/gtest.h>

#include <vector>

#include "board_rig.hpp"

namespace {

using namespace bbip;
using namespace bbip::test;

// Dropouts from one frame to 2.5 s (issue 25): the board holds only once no sample has come for
// the mocap timeout (250 ms: the 31st tick without one) and follows the person again with the
// first sample back; a hold past 2 s at rest ends the interaction, and that sample starts a new
// hug.
TEST(BoardFaults, DropoutsHoldOnlyPastTheMocapTimeoutAndResume) {
  const auto samples = demo_samples();
  for (const int gap : {1, 2, 12, 30, 31, 60, 240, 300}) {
    Rig rig;
    start_hug(rig, samples, 60);
    int held_from = -1;
    for (int k = 0; k < gap; ++k) {
      rig.tick();
      if (held_from < 0 && rig.app.state() == AppState::kHold) held_from = k + 1;
    }
    const std::size_t u = 60 + static_cast<std::size_t>(gap);
    rig.send_sample(samples[u].data(), static_cast<std::uint16_t>(u));
    rig.tick();
    EXPECT_EQ(held_from, gap >= 31 ? 31 : -1) << "gap " << gap;
    EXPECT_EQ(rig.app.state(), AppState::kHugging) << "gap " << gap;
    EXPECT_EQ(rig.app.counters().hugs, gap == 300 ? 2u : 1u) << "gap " << gap;
  }
}

// Samples out of order: a duplicate, a late one and a spoofed older number are dropped; a
// bridge that counts afresh is followed again from its third sample in a row.
TEST(BoardFaults, MocapSamplesOutOfOrderAreDroppedAndARestartResyncs) {
  board::MocapReceiver rx;
  rx.configure(9);
  const float y[9] = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f};
  const auto send = [&](std::uint16_t seq) {
    for (int p = 0; p < board::mocap_parts(9); ++p)
      rx.on_frame(board::mocap_part(seq, p, y, 9));
    float got[9];
    std::uint16_t s = 0;
    return rx.take(got, 9, &s) ? static_cast<int>(s) : -1;
  };
  EXPECT_EQ(send(100), 100);  // the first after configure(): any number
  EXPECT_EQ(send(101), 101);
  EXPECT_EQ(send(101), -1);  // duplicated
  EXPECT_EQ(send(99), -1);   // late
  EXPECT_EQ(send(102), 102);
  EXPECT_EQ(send(65535), -1);  // 103 back, modulo 2^16: older
  EXPECT_EQ(rx.stale(), 3u);
  // Wrapping round: 65535 -> 0 is one step ahead.
  rx.rearm();
  EXPECT_EQ(send(65535), 65535);
  EXPECT_EQ(send(0), 0);
  EXPECT_EQ(send(500), 500);  // samples lost between: ahead is ahead
  // The bridge restarts at 7: two refused, the third in a row taken, and on from there.
  EXPECT_EQ(send(7), -1);
  EXPECT_EQ(send(8), -1);
  EXPECT_EQ(send(9), 9);
  EXPECT_EQ(send(10), 10);
  EXPECT_EQ(rx.resyncs(), 1u);
  // Stale numbers that do not follow one another never resync.
  for (int s : {3, 5, 4, 2, 6, 1})
    EXPECT_EQ(send(static_cast<std::uint16_t>(s)), -1) << s;
  EXPECT_EQ(rx.resyncs(), 1u);
}

// Two senders' samples with their frames interleaved (or a bridge's frames reordered): both
// assemble; a third sample drops the one that started first.
TEST(BoardFaults, InterleavedSamplesBothAssemble) {
  board::MocapReceiver rx;
  rx.configure(9);
  const float a[9] = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f};
  const float b[9] = {0.9f, 0.8f, 0.7f, 0.6f, 0.5f, 0.4f, 0.3f, 0.2f, 0.1f};
  float got[9];
  std::uint16_t seq = 0;
  for (int p = 0; p < 3; ++p) {
    rx.on_frame(board::mocap_part(10, p, a, 9));
    rx.on_frame(board::mocap_part(11, p, b, 9));
  }
  EXPECT_EQ(rx.complete(), 2u);
  EXPECT_EQ(rx.incomplete(), 0u);
  EXPECT_EQ(rx.overwritten(), 1u);  // 10, complete first, was never taken
  ASSERT_TRUE(rx.take(got, 9, &seq));
  EXPECT_EQ(seq, 11);
  EXPECT_NEAR(got[0], 0.9f, 1e-4f);
  // Three at once: 20's first part, 21's, 22's: 20 is dropped, 21 and 22 complete.
  for (int p = 0; p < 3; ++p)
    for (std::uint16_t s : {std::uint16_t{20}, std::uint16_t{21}, std::uint16_t{22}})
      if (p == 0 || s != 20) rx.on_frame(board::mocap_part(s, p, a, 9));
  EXPECT_EQ(rx.incomplete(), 1u);
  EXPECT_EQ(rx.complete(), 4u);
  ASSERT_TRUE(rx.take(got, 9, &seq));
  EXPECT_EQ(seq, 22);
}

// A spoofed sample numbered far ahead of the bridge's: taken once (a CAN bus has no sender
// authentication), then the real stream is back after kResync samples, and the hug goes on.
TEST(BoardFaults, ASpoofedSequenceCostsAFewSamplesNotTheHug) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 60);
  rig.send_sample(samples[60].data(), 20000);  // 19,940 ahead
  rig.tick();
  const std::uint32_t used = rig.app.counters().samples_used;
  for (std::size_t k = 61; k < 120; ++k) {
    rig.send_sample(samples[k].data(), static_cast<std::uint16_t>(k));
    rig.tick();
    EXPECT_EQ(rig.app.state(), AppState::kHugging) << k;
  }
  EXPECT_EQ(rig.app.mocap().resyncs(), 1u);
  EXPECT_EQ(rig.app.counters().samples_used - used, 59u - (board::MocapReceiver::kResync - 1));
}

// A drive that reboots mid-hug (its boot-up message, then pre-operational heartbeats) takes no
// PDOs, and its last statusword is stale: fault in the next tick with a quick stop to every
// drive, then, once its heartbeats have been fresh for the recovery time, the drives start again
// and the next sample starts a new hug.
TEST(BoardFaults, ADriveRebootingMidHugFaultsAndTheDrivesRestart) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 60);
  rig.drives[4].boot(rig.clock.now_ns(), &rig.out);
  rig.send_drive_frames(4);
  rig.tick();
  EXPECT_EQ(rig.app.state(), AppState::kFault);
  EXPECT_EQ(rig.last_rpdos().size(), static_cast<std::size_t>(kDrives));
  for (const auto& [cw, target] : rig.last_rpdos())
    EXPECT_EQ(cw, board::controlword::kQuickStop);
  std::size_t k = 61;
  while (rig.app.state() != AppState::kHugging && k < 400) {
    rig.send_sample(samples[k].data(), static_cast<std::uint16_t>(k));
    rig.tick();
    ++k;
  }
  EXPECT_EQ(rig.app.state(), AppState::kHugging);
  EXPECT_EQ(rig.app.counters().restarts, 1u);
  EXPECT_EQ(rig.app.counters().hugs, 2u);
  for (const auto& d : rig.drives)
    EXPECT_EQ(d.state(), board::DriveState::kOperationEnabled);
}

}  // namespace
