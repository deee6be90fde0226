// Vector table, start-up after the reset handler (startup.S), fault handlers and the few
// C-library hooks a bare-metal image needs. Armv7-M exception numbers: B1.5.2.
#include <cstddef>
#include <cstdint>

#include "hal/board/mps2_an500/board.hpp"
#include "hal/board/mps2_an500/registers.hpp"
#include "hal/board/mps2_an500/semihosting.hpp"

extern "C" {
void gw_reset_handler();
void gw_systick_handler();
extern std::uint32_t __main_stack_top;
extern std::uint32_t __main_stack_limit;
extern std::uint8_t __calibration_start;
extern std::uint8_t __calibration_end;
using InitFn = void (*)();
extern InitFn __init_array_start[];
extern InitFn __init_array_end[];
}

namespace gw::board {

namespace {
SysTickClock g_clock;
CmsdkUart g_uart0(kUart0);

[[noreturn]] void fault(const char* name, const std::uint32_t* frame) {
  console()
      .text("fault ")
      .text(name)
      .text(" pc ")
      .hex64(frame != nullptr ? frame[6] : 0U)
      .text(" lr ")
      .hex64(frame != nullptr ? frame[5] : 0U)
      .text(" cfsr ")
      .hex64(reg(kScbCfsr))
      .text(" hfsr ")
      .hex64(reg(kScbHfsr))
      .text(" mmfar ")
      .hex64(reg(kScbMmfar))
      .text(" bfar ")
      .hex64(reg(kScbBfar))
      .end();
  semihosting_exit(3);
}
}  // namespace

void board_init() {
  console().start();
  g_clock.start();
  g_uart0.start(true, kUart0RxIrq);
}
SysTickClock& clock() { return g_clock; }
CmsdkUart& can_uart() { return g_uart0; }
const std::uint8_t* calibration_sector() { return &__calibration_start; }
std::size_t calibration_sector_size() {
  return static_cast<std::size_t>(&__calibration_end - &__calibration_start);
}

bool read_calibration(fw::CalibrationImage& image) {
  fw::CalibrationError err{};
  if (fw::decode_calibration(calibration_sector(), calibration_sector_size(), image, err)) return true;
  console().text("error calibration ").text(fw::to_string(err)).end();
  return false;
}

std::size_t main_stack_size() {
  return static_cast<std::size_t>(&__main_stack_top - &__main_stack_limit) * sizeof(std::uint32_t);
}
std::size_t main_stack_high_water() {
  const std::uint32_t* w = &__main_stack_limit;
  while (w < &__main_stack_top && *w == 0xA5A5A5A5U) ++w;
  return static_cast<std::size_t>(&__main_stack_top - w) * sizeof(std::uint32_t);
}

}  // namespace gw::board

extern "C" {

// The stacked exception frame (r0-r3, r12, lr, pc, xpsr) is on the stack the fault used.
__attribute__((naked)) void gw_fault_entry() {
  __asm volatile(
      "tst lr, #4\n"
      "ite eq\n"
      "mrseq r0, msp\n"
      "mrsne r0, psp\n"
      "mrs r1, ipsr\n"
      "b gw_fault_report\n");
}

void gw_fault_report(const std::uint32_t* frame, std::uint32_t ipsr) {
  const char* name = "unknown";
  switch (ipsr & 0x1FFU) {
    case 2: name = "NMI"; break;
    case 3: name = "HardFault"; break;
    case 4: name = "MemManage"; break;
    case 5: name = "BusFault"; break;
    case 6: name = "UsageFault"; break;
    default: break;
  }
  gw::board::fault(name, frame);
}

void gw_unexpected_irq() { gw::board::fault("unexpected interrupt", nullptr); }

void gw_uart0_rx_handler() { gw::board::g_uart0.on_rx_interrupt(); }

void gw_board_start() {
  for (InitFn* f = __init_array_start; f != __init_array_end; ++f) (*f)();
  gw::board::board_init();
  gw::board::semihosting_exit(gw_image_main());
}

// C-library hooks. The image never exits through the C library and has no processes;
// abort() (a failed libstdc++ check under -fno-exceptions) ends up here.
void _exit(int code) { gw::board::semihosting_exit(code == 0 ? 4 : code); }
int _kill(int, int) { gw::board::semihosting_exit(5); }
int _getpid() { return 1; }
void __cxa_pure_virtual() { gw::board::fault("pure virtual call", nullptr); }

}  // extern "C"

// The deleting destructors of classes with a virtual destructor reference operator delete;
// nothing in the image is allocated with new (no operator new is linked), so it is never
// called, and defining it here keeps libstdc++'s, and with it malloc/free, out of the image.
void operator delete(void*) noexcept { gw::board::fault("operator delete", nullptr); }
void operator delete(void*, std::size_t) noexcept { gw::board::fault("operator delete", nullptr); }

extern "C" {
using Handler = void (*)();
constexpr std::size_t kIrqCount = 32;
__attribute__((section(".isr_vector"), used)) const Handler gw_vector_table[16 + kIrqCount] = {
    reinterpret_cast<Handler>(&__main_stack_top),
    gw_reset_handler,
    gw_fault_entry,  // NMI
    gw_fault_entry,  // HardFault
    gw_fault_entry,  // MemManage
    gw_fault_entry,  // BusFault
    gw_fault_entry,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    gw_unexpected_irq,  // SVCall
    gw_unexpected_irq,  // DebugMonitor
    nullptr,
    gw_unexpected_irq,  // PendSV
    gw_systick_handler,
    gw_uart0_rx_handler,  // IRQ 0: UART0 RX
    gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq,
    gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq,
    gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq,
    gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq,
    gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq,
    gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq, gw_unexpected_irq,
    gw_unexpected_irq,
};
}
