# Warning and floating-point policy shared by every project target.
#
# bbip_warnings     : -Wall -Wextra -Wpedantic -Wconversion -Werror (project code only;
#                     third-party headers come in as SYSTEM includes through imported targets).
# bbip_fp_policy    : what makes float results bit-identical across x86-64, aarch64 and
#                     Cortex-M (DESIGN.md section 5): no FMA contraction, no Eigen SIMD paths,
#                     never -ffast-math or -march=native. Own exp/sin/cos live in firmware/.
# bbip_firmware_flags: firmware translation units: no exceptions, no RTTI.

add_library(bbip_warnings INTERFACE)
target_compile_options(bbip_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror)
# GCC 12 reports false -Wrestrict errors inside libstdc++'s std::string operator+ at -O2/-O3
# (GCC bug 105651); it is not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(bbip_warnings INTERFACE -Wno-restrict)
endif()

add_library(bbip_fp_policy INTERFACE)
if(BBIP_DETERMINISTIC)
  target_compile_options(bbip_fp_policy INTERFACE -ffp-contract=off -fno-fast-math)
  target_compile_definitions(bbip_fp_policy INTERFACE EIGEN_DONT_VECTORIZE BBIP_DETERMINISTIC=1)
endif()

add_library(bbip_firmware_flags INTERFACE)
target_compile_options(bbip_firmware_flags INTERFACE -fno-exceptions -fno-rtti)
# Stack use per function and the call graph (GCC: <object>.su and <object>.ci beside each object
# file), read by scripts/size_report.py for the deepest tick path. On in the cross presets.
option(BBIP_STACK_REPORT "Write GCC's stack use and call graph for the firmware code" OFF)
if(BBIP_STACK_REPORT)
  target_compile_options(bbip_firmware_flags INTERFACE -fstack-usage -fcallgraph-info=su)
endif()
