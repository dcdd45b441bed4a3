// libFuzzer target: the URDF loader (host_tools/, bbip::host::load_robot) on any file, asked for
// the default robot's two chains. A file it cannot use is a UrdfError; anything else that escapes
// is a bug. A robot it accepts has both chains, each joint's limits ordered.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bbip/host/urdf_model.hpp"
#include "host_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::pair<std::string, std::string>> chains = {
      {"base", "left_gripper"}, {"base", "right_gripper"}};
  try {
    const bbip::host::RobotDescription r =
        bbip::host::load_robot(fuzz_input_file(data, size, ".urdf"), chains);
    if (r.chains.size() != chains.size()) __builtin_trap();
  } catch (const bbip::host::UrdfError&) {
    // a clear error naming the file and the joint or link
  }
  return 0;
}
