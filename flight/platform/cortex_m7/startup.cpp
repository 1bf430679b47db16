// Bare-metal start-up for the Cortex-M7 test image (qemu-system-arm -machine mps2-an500):
// vector table, FPU enable, .data copy, .bss zero, C++ constructors, main, semihosting exit.
#include <cstdint>

#include "platform.hpp"

extern "C" {
extern std::uint32_t _sidata;  // .data load address (flash)
extern std::uint32_t _sdata;
extern std::uint32_t _edata;
extern std::uint32_t _sbss;
extern std::uint32_t _ebss;
extern std::uint32_t _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
void Reset_Handler();
void Fault_Handler();
}

namespace {

// Arm semihosting (bkpt 0xAB on M-profile): r0 = operation, r1 = argument.
int semihost(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

constexpr int kSysWrite0 = 0x04;
constexpr int kSysGetCmdline = 0x15;
constexpr int kSysExit = 0x18;
constexpr std::uintptr_t kApplicationExit = 0x20026;  // exit status 0
constexpr std::uintptr_t kRunTimeError = 0x20023;     // exit status 1

// The command line the debugger/emulator passes (qemu: -semihosting-config
// arg=flight_hash,arg=count,arg=f32,arg=3), split at spaces into argv, so that the
// image runs the same modes as the hosted program (count for instructions per step).
// Without arguments qemu passes the kernel's file name: argc 1, the default run.
constexpr int kMaxArgs = 8;
char g_cmdline[128];
char* g_argv[kMaxArgs + 1];

int command_line_args() {
  struct {
    char* buf;
    int len;
  } block = {g_cmdline, static_cast<int>(sizeof g_cmdline) - 1};
  if (semihost(kSysGetCmdline, &block) != 0) {
    return 0;
  }
  int argc = 0;
  bool in_word = false;
  for (int i = 0; i < block.len && g_cmdline[i] != '\0'; ++i) {
    if (g_cmdline[i] == ' ') {
      g_cmdline[i] = '\0';
      in_word = false;
    } else if (!in_word && argc < kMaxArgs) {
      g_argv[argc++] = &g_cmdline[i];
      in_word = true;
    }
  }
  g_argv[argc] = nullptr;
  return argc;
}

}  // namespace

namespace pinpoint::flight::platform {

void write(const char* text) { (void)semihost(kSysWrite0, text); }

void exit(int code) {
  const std::uintptr_t reason = code == 0 ? kApplicationExit : kRunTimeError;
  (void)semihost(kSysExit, reinterpret_cast<const void*>(reason));
  for (;;) {}
}

}  // namespace pinpoint::flight::platform

extern "C" void Reset_Handler() {
  // CPACR: full access to CP10/CP11 (the FPU) before any floating-point instruction.
  volatile std::uint32_t* const cpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  *cpacr = *cpacr | (0xFu << 20);
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  const std::uint32_t* src = &_sidata;
  for (std::uint32_t* dst = &_sdata; dst < &_edata; ++dst, ++src) {
    *dst = *src;
  }
  for (std::uint32_t* dst = &_sbss; dst < &_ebss; ++dst) {
    *dst = 0u;
  }
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) {
    (*f)();
  }
  const int argc = command_line_args();
  const int rc = flight_hash_main(argc, g_argv);
  pinpoint::flight::platform::exit(rc);
}

extern "C" void Fault_Handler() {
  pinpoint::flight::platform::write("flight_hash: hard fault\n");
  pinpoint::flight::platform::exit(3);
}

// Initial SP, reset, NMI, HardFault, MemManage, BusFault, UsageFault.
__attribute__((section(".isr_vector"), used)) void* const g_vector_table[] = {
    &_estack,
    reinterpret_cast<void*>(&Reset_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
};
