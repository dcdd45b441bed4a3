// bbip-firmware: the board application on Linux (docs/board.md). SocketCAN to the joint drives
// (and, optionally, a second bus for the mocap bridge), CLOCK_MONOTONIC deadlines at the
// model's rate, /dev/watchdog when given, log lines on stderr. Runs until SIGINT or SIGTERM,
// then brings the arms to rest and shuts the drives down.
//   bbip-firmware --can can0 [--mocap-can can1] [--model model.blob] [--first-node 1]
//                 [--counts-per-rev 524288] [--watchdog /dev/watchdog] [--realtime]
#include <fcntl.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "bbip/board/board_app.hpp"
#include "bbip/fw/default_filter.hpp"
#include "bbip/hal/linux/linux_clock.hpp"
#include "bbip/hal/linux/socketcan.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

// A model file is read once at start-up into static storage.
constexpr std::size_t kMaxBlob = 4u << 20;
alignas(16) std::uint8_t g_blob[kMaxBlob];

using App = bbip::board::BoardApp<bbip::fw::DefaultShape>;

int usage() {
  std::fprintf(stderr,
               "usage: bbip-firmware --can IF [--mocap-can IF] [--model FILE] [--first-node N]\n"
               "                     [--counts-per-rev N] [--watchdog DEV] "
               "[--watchdog-timeout S] [--realtime]\n");
  return 2;
}

bool read_blob(const char* path, std::size_t* size) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  std::size_t n = 0;
  for (int guard = 0; guard < (1 << 20); ++guard) {
    const ssize_t r = ::read(fd, g_blob + n, kMaxBlob - n);
    if (r <= 0) break;
    n += static_cast<std::size_t>(r);
    if (n == kMaxBlob) break;
  }
  ::close(fd);
  *size = n;
  return n > 0 && n < kMaxBlob;
}

bool parse_number(const char* s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s, &end);
  return end != s && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  const char* can = nullptr;
  const char* mocap_can = nullptr;
  const char* model = nullptr;
  const char* watchdog_dev = nullptr;
  double first_node = 1, counts_per_rev = 524288, watchdog_timeout = 1;
  bool realtime = false;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has = i + 1 < argc;
    if (std::strcmp(a, "--can") == 0 && has) {
      can = argv[++i];
    } else if (std::strcmp(a, "--mocap-can") == 0 && has) {
      mocap_can = argv[++i];
    } else if (std::strcmp(a, "--model") == 0 && has) {
      model = argv[++i];
    } else if (std::strcmp(a, "--watchdog") == 0 && has) {
      watchdog_dev = argv[++i];
    } else if (std::strcmp(a, "--first-node") == 0 && has) {
      if (!parse_number(argv[++i], &first_node) || first_node < 1 || first_node > 127)
        return usage();
    } else if (std::strcmp(a, "--counts-per-rev") == 0 && has) {
      if (!parse_number(argv[++i], &counts_per_rev) || !(counts_per_rev > 0)) return usage();
    } else if (std::strcmp(a, "--watchdog-timeout") == 0 && has) {
      if (!parse_number(argv[++i], &watchdog_timeout) || watchdog_timeout < 1) return usage();
    } else if (std::strcmp(a, "--realtime") == 0) {
      realtime = true;
    } else {
      return usage();
    }
  }
  if (can == nullptr) return usage();

  bbip::hal::StderrLog log;
  // The model: the embedded default, or a file of the same dimensions.
  bbip::fw::DefaultController& ctrl = bbip::fw::default_controller();
  bbip::blob::Status st = bbip::blob::Status::kOk;
  if (model == nullptr) {
    st = ctrl.init(bbip::model::hug_default::kBlob, bbip::model::hug_default::kBlobSize,
                   bbip::fw::ControllerConfig{});
  } else {
    std::size_t size = 0;
    if (!read_blob(model, &size)) {
      std::fprintf(stderr, "bbip-firmware: %s: cannot read (or larger than %zu bytes)\n", model,
                   kMaxBlob);
      return 1;
    }
    st = ctrl.init(g_blob, size, bbip::fw::ControllerConfig{});
  }
  if (st != bbip::blob::Status::kOk) {
    const bbip::blob::Diagnostic& d = ctrl.filter().diagnostic();
    const char tag[5] = {static_cast<char>(d.tag & 0xFF), static_cast<char>((d.tag >> 8) & 0xFF),
                         static_cast<char>((d.tag >> 16) & 0xFF),
                         static_cast<char>((d.tag >> 24) & 0xFF), '\0'};
    std::fprintf(stderr, "bbip-firmware: the model does not load: %s (%s)%s%s\n",
                 bbip::blob::status_name(st), bbip::blob::status_message(st),
                 d.tag != 0 ? " in section " : "", d.tag != 0 ? tag : "");
    return 1;
  }
  const bbip::blob::ModelView& v = ctrl.filter().model();
  std::fprintf(stderr,
               "bbip-firmware: model %08x (%u classes, %u members, %u+%u DoFs) at %.0f Hz\n",
               v.model_id, v.dims.classes, v.dims.members, v.dims.observed, v.dims.controlled,
               static_cast<double>(v.tick_rate_hz));

  bbip::hal::SocketCanPort port, mocap_port;
  if (!port.open(can)) {
    std::fprintf(stderr, "bbip-firmware: %s\n", port.error());
    return 1;
  }
  if (mocap_can != nullptr && !mocap_port.open(mocap_can)) {
    std::fprintf(stderr, "bbip-firmware: %s\n", mocap_port.error());
    return 1;
  }
  bbip::hal::LinuxWatchdog watchdog;
  if (watchdog_dev != nullptr) {
    if (!watchdog.open(watchdog_dev, static_cast<int>(watchdog_timeout))) {
      std::fprintf(stderr, "bbip-firmware: watchdog %s\n", watchdog.error());
      return 1;
    }
    std::fprintf(stderr, "bbip-firmware: watchdog %s armed, %d s\n", watchdog_dev,
                 watchdog.timeout_s());
  } else {
    std::fprintf(stderr, "bbip-firmware: no watchdog (--watchdog /dev/watchdog to arm one)\n");
  }
  if (realtime) {
    sched_param sp{};
    sp.sched_priority = 80;
    if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0 || ::sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      std::fprintf(stderr, "bbip-firmware: --realtime: %s (running without)\n",
                   std::strerror(errno));
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  bbip::board::BoardConfig cfg;
  cfg.first_node = static_cast<std::uint8_t>(first_node);
  cfg.counts_per_rad = counts_per_rev / 6.283185307179586;
  bbip::hal::LinuxClock clock;
  static App app(&ctrl, &port, &clock, watchdog_dev != nullptr ? &watchdog : nullptr, &log, cfg);
  if (mocap_can != nullptr) app.set_mocap_port(&mocap_port);
  if (!app.start()) return 1;
  // Bounded by the stop: a signal, then at most stop_timeout of braking.
  while (!app.stopped()) {
    if (g_stop != 0) app.request_stop();
    app.run_once();
  }
  if (watchdog_dev != nullptr) watchdog.disarm();
  const bbip::board::BoardCounters& c = app.counters();
  const bbip::hal::CanCounters& b = port.counters();
  std::fprintf(stderr,
               "bbip-firmware: %u ticks, %u overruns (%u deadlines missed), %u hugs, %u samples "
               "used, %u holds, %u e-stops, %u faults, %u restarts\n"
               "bbip-firmware: tick time mean %.3f ms, max %.3f ms (of a %.3f ms period)\n"
               "bbip-firmware: bus %s: %u frames sent, %u received, %u refused by the queue on "
               "%u ticks, %u other send failures, %u error frames, %u dropped by the kernel\n",
               c.ticks, c.overruns, c.missed_deadlines, c.hugs, c.samples_used, c.holds, c.estops,
               c.faults, c.restarts,
               c.ticks > 0 ? static_cast<double>(c.tick_ns_sum) / c.ticks / 1e6 : 0.0,
               static_cast<double>(c.tick_ns_max) / 1e6, static_cast<double>(app.period_ns()) / 1e6,
               bbip::hal::bus_state_name(port.bus_state()), b.sent, b.received, b.back_pressure,
               c.back_pressure_ticks, b.send_failures, b.error_frames, b.rx_dropped);
  const bbip::board::MocapReceiver& m = app.mocap();
  const bbip::fw::TickCounters& t = ctrl.counters();
  std::fprintf(stderr,
               "bbip-firmware: mocap: %u samples complete, %u incomplete, %u never used, %u "
               "stale (out of order), %u resyncs; %u refused by the input check (%u non-finite, "
               "%u implausible)\n",
               m.complete(), m.incomplete(), m.overwritten(), m.stale(), m.resyncs(),
               t.rejected_non_finite + t.rejected_implausible, t.rejected_non_finite,
               t.rejected_implausible);
  return 0;
}
