// tick_benchmark.cpp built with fast math (-ffast-math -ffp-contract=fast -march=native, set on
// this file in tests/CMakeLists.txt so that they come after the floating-point policy's flags):
// FMA contraction and reassociation, so other bits than the bit-exact builds (out_hash32).
#include "tick_benchmark.cpp"  // NOLINT(bugprone-suspicious-include)
