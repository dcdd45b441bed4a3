// bbip-replay: the replay harness on its own, the same command as `bbip replay` (the firmware's
// controller over recorded demos). Built where the training tools are not: the aarch64 board's
// build runs it under qemu against the golden replay.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "bbip/host/replay_command.hpp"

int main(int argc, char** argv) {
  try {
    CLI::App app{
        "bbip-replay: run the firmware's controller over recorded demos (at the model's tick "
        "rate); the same as `bbip replay`"};
    bbip::host::ReplayArgs a;
    bbip::host::add_replay_options(app, a);
    CLI11_PARSE(app, argc, argv);
    return bbip::host::run_replay(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bbip-replay: error: %s\n", e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "bbip-replay: error\n");
    return 1;
  }
}
