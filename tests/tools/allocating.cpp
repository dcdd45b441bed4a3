// The positive control of tests/tools/check_no_allocators.sh: a translation unit that calls every
// allocator the check looks for, so the check must list each of them.
#include <malloc.h>

#include <cstdlib>
#include <new>
#include <stdexcept>

struct alignas(64) OverAligned {
  float v[16];
};

// Manual memory management is the point here.
// NOLINTBEGIN(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)
void* bbip_allocating_control(int which, void* q) {
  void* p = nullptr;
  switch (which) {
    case 0:
      return std::malloc(8);
    case 1:
      return std::calloc(2, 8);
    case 2:
      return std::realloc(q, 8);
    case 3:
      return std::aligned_alloc(64, 64);
    case 4:
      return posix_memalign(&p, 64, 64) == 0 ? p : nullptr;
    case 5:
      return memalign(64, 64);
    case 6:
      return valloc(64);
    case 7:
      return pvalloc(64);
    case 8:
      return new int(1);
    case 9:
      return new OverAligned();
    case 10:
      std::free(q);
      return nullptr;
    default:
      throw std::runtime_error("no such allocator");
  }
}
// NOLINTEND(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)
