// Start-up for test images on QEMU's MPS2 AN500 (Cortex-M7, mps2_an500.ld): the vector table,
// the reset handler (the FPU on, .data copied from flash, .bss zeroed, static constructors run,
// then image_main), and fault handlers that report through semihosting and stop with a failure, so
// a faulting image ends its test instead of hanging it. A real board's vendor start-up does the
// same before main (and sets its clocks, caches and MPU).
#include <cstdint>

#include "bbip/hal/cortex_m/semihosting.hpp"

extern "C" {
extern std::uint32_t __data_start[], __data_end[], __data_load[];
extern std::uint32_t __bss_start[], __bss_end[];
extern std::uint32_t __stack_top[];
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int image_main();  // the test image's program (a C++ program may not call main)
[[noreturn]] void Reset_Handler();
[[noreturn]] void Fault_Handler();
}

namespace {

// The System Control Block's coprocessor access register: CP10 and CP11 (the FPU) full access.
volatile std::uint32_t* const kCpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);

}  // namespace

// Initial stack pointer, reset, NMI, hard fault, memory management, bus and usage faults.
__attribute__((section(".vectors"), used)) const void* const g_vectors[] = {
    __stack_top,
    reinterpret_cast<const void*>(&Reset_Handler),
    reinterpret_cast<const void*>(&Fault_Handler),
    reinterpret_cast<const void*>(&Fault_Handler),
    reinterpret_cast<const void*>(&Fault_Handler),
    reinterpret_cast<const void*>(&Fault_Handler),
    reinterpret_cast<const void*>(&Fault_Handler),
};

void Reset_Handler() {
  *kCpacr = *kCpacr | (0xFu << 20);
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  // Bounded by the linker script's symbols.
  const std::uint32_t* from = __data_load;
  for (std::uint32_t* to = __data_start; to < __data_end; ++to, ++from)
    *to = *from;
  for (std::uint32_t* p = __bss_start; p < __bss_end; ++p)
    *p = 0;
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f)
    (*f)();
  const int rc = image_main();
  bbip::hal::semihosting::exit(rc == 0);
}

void Fault_Handler() {
  bbip::hal::semihosting::write("fault: the image stopped on a processor fault\n");
  bbip::hal::semihosting::exit(false);
}
