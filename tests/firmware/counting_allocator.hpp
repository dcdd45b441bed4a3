// Counts the process's heap allocations (counting_allocator.cpp replaces every allocator). Not
// for sanitizer builds, which bring their own allocator.
#pragma once

namespace bbip::test {

void count_allocations(bool on);  // count from now (true) or stop (false)
long allocations();               // counted since the last reset
void reset_allocations();

}  // namespace bbip::test
