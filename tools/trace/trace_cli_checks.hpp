// Command-line checks of greenwave-trace beyond sim_host/cli/cli_checks.hpp: numbers in a
// closed interval and integers in a range, worded as the greenwave commands word them
// ("--late-tolerance: '2' is not a finite number in [0, 0.5]"), and a time window whose
// ends are in order.
#pragma once

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "sim_host/cli/cli_checks.hpp"

namespace gw::tools {

inline std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A finite number in [lo, hi].
inline CLI::Validator finite_in(double lo, double hi) {
  const std::string rule = "a finite number in [" + number_text(lo) + ", " + number_text(hi) + "]";
  return CLI::Validator(
      [lo, hi, rule](std::string& text) -> std::string {
        double v = 0.0;
        return gw::cli::parse_finite(text, v) && v >= lo && v <= hi ? std::string() : "'" + text + "' is not " + rule;
      },
      rule, "finite_in");
}

// A decimal integer (no sign, no exponent) in [lo, hi].
inline CLI::Validator integer_in(long lo, long hi) {
  const std::string rule = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, rule](std::string& text) -> std::string {
        bool ok = !text.empty() && text.size() <= 9;
        long v = 0;
        for (char c : text) {
          ok = ok && c >= '0' && c <= '9';
          v = v * 10 + (c - '0');
        }
        return ok && v >= lo && v <= hi ? std::string() : "'" + text + "' is not " + rule;
      },
      rule, "integer_in");
}

// "" when the window [from_s, to_s] is in order (a negative end is open), else the message.
inline std::string check_window(double from_s, double to_s) {
  if (from_s >= 0 && to_s >= 0 && to_s < from_s)
    return "--to " + number_text(to_s) + " is before --from " + number_text(from_s) + ": the window holds no time";
  return {};
}

}  // namespace gw::tools
