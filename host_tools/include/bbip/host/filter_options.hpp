// The options of `bbip replay` that configure the firmware's controller tick
// (fw::ControllerConfig: the filter and the input check), in one place.
#pragma once

#include "bbip/fw/controller.hpp"

namespace CLI {
class App;
}

namespace bbip::host {

// Registers every ControllerConfig field on `cmd` as an option writing into `config` (whose
// values are the defaults shown in --help).
void add_filter_options(CLI::App& cmd, fw::ControllerConfig& config);

}  // namespace bbip::host
