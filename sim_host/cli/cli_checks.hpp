// CLI11 validators for the greenwave commands: numbers must be finite and in range, integers
// must be written as integers. The message names the value and the rule in plain words
// (CLI11's own Range validators print their bounds with up to 310 digits).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

namespace gw::cli {

// Parses a whole decimal number; false for "", "1x", "nan", "inf".
inline bool parse_finite(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno == 0 && std::isfinite(out);
}

enum class Bound { positive, non_negative, unit_interval };

inline CLI::Validator finite_number(Bound b) {
  const char* rule = b == Bound::positive ? "a finite number > 0"
                     : b == Bound::non_negative ? "a finite number >= 0"
                                                : "a probability in [0, 1]";
  return CLI::Validator(
      [b, rule](std::string& text) -> std::string {
        double v = 0.0;
        const bool ok = parse_finite(text, v) && (b == Bound::positive       ? v > 0.0
                                                  : b == Bound::non_negative ? v >= 0.0
                                                                             : v >= 0.0 && v <= 1.0);
        return ok ? std::string() : "'" + text + "' is not " + rule;
      },
      rule, "finite");
}

// Any finite number (gains may be negative).
inline CLI::Validator finite_any() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        return parse_finite(text, v) ? std::string() : "'" + text + "' is not a finite number";
      },
      "a finite number", "finite");
}

// A non-negative decimal integer (no sign, no exponent): "-3" is refused, not wrapped.
inline CLI::Validator decimal_unsigned() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        bool ok = !text.empty() && text.size() <= 19;
        for (char c : text) ok = ok && c >= '0' && c <= '9';
        return ok ? std::string() : "'" + text + "' is not a non-negative integer";
      },
      "a non-negative integer", "unsigned");
}

}  // namespace gw::cli
