// The image's text console on UART1 (QEMU: the second -serial): report lines of the form
// "key value ..." that the host's runner parses (docs/target.md "Console"). Integers in
// decimal, doubles as the hexadecimal bits of their IEEE 754 binary64 form (exact, and no
// floating-point printf, which would pull newlib's heap-using dtoa into the image).
#pragma once

#include <cstdint>

namespace gw::board {

class Console {
 public:
  void start();
  Console& text(const char* s);
  Console& dec(std::uint64_t v);
  Console& sdec(std::int64_t v);
  Console& hex64(std::uint64_t v);
  Console& bits(double v);  // "0x" + 16 hex digits of the double's bits
  Console& end();           // "\n"
};

Console& console();

}  // namespace gw::board
