// The filter options of `bbip replay` (fw::FilterConfig), in one place: add_filter_options()
// registers them on the command line, filter_option_args() writes a configuration back as those
// arguments. `bbip eval` runs `bbip replay` of another build (models of other dimensions) with
// them, so the subprocess runs exactly the configuration the evaluator chose.
#pragma once

#include <string>
#include <vector>

#include "bbip/blended_filter.hpp"

namespace CLI {
class App;
}

namespace bbip::host {

// Registers every FilterConfig field on `cmd` as an option writing into `fc` (whose values are
// the defaults shown in --help).
void add_filter_options(CLI::App& cmd, fw::FilterConfig& fc);

// `fc` as the arguments add_filter_options() parses back into the same FilterConfig (floats with
// 9 significant digits: exact), one string per argument.
std::vector<std::string> filter_option_args(const fw::FilterConfig& fc);

}  // namespace bbip::host
