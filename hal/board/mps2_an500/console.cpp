#include "hal/board/mps2_an500/console.hpp"

#include <cstring>

#include "hal/board/mps2_an500/cmsdk_uart.hpp"
#include "hal/board/mps2_an500/registers.hpp"

namespace gw::board {

namespace {
CmsdkUart g_uart1(kUart1);
Console g_console;

void put(const char* s, std::size_t n) { (void)g_uart1.write(reinterpret_cast<const std::uint8_t*>(s), n); }
}  // namespace

Console& console() { return g_console; }

void Console::start() { g_uart1.start(false, 0); }

Console& Console::text(const char* s) {
  put(s, std::strlen(s));
  return *this;
}

Console& Console::dec(std::uint64_t v) {
  char buf[24];
  std::size_t i = sizeof buf;
  do {
    buf[--i] = static_cast<char>('0' + static_cast<int>(v % 10U));
    v /= 10U;
  } while (v != 0U);
  put(buf + i, sizeof buf - i);
  return *this;
}

Console& Console::sdec(std::int64_t v) {
  if (v < 0) {
    put("-", 1);
    return dec(static_cast<std::uint64_t>(-(v + 1)) + 1U);
  }
  return dec(static_cast<std::uint64_t>(v));
}

Console& Console::hex64(std::uint64_t v) {
  char buf[18] = {'0', 'x'};
  for (int i = 0; i < 16; ++i) {
    const auto nib = static_cast<unsigned>((v >> (60 - 4 * i)) & 0xFU);
    buf[2 + i] = static_cast<char>(nib < 10 ? '0' + static_cast<int>(nib) : 'a' + static_cast<int>(nib - 10));
  }
  put(buf, sizeof buf);
  return *this;
}

Console& Console::bits(double v) {
  std::uint64_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  return hex64(u);
}

Console& Console::end() {
  put("\n", 1);
  return *this;
}

}  // namespace gw::board
