// Reads a candump log line by line. A malformed line never stops the reader: it is
// counted, remembered with its line number and what is wrong (first kMaxKeptErrors), and
// skipped. Blank lines and lines starting with '#' are ignored.
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "sim_host/trace/candump_format.hpp"

namespace gw::sim::trace {

struct ParseError {
  std::uint64_t line = 0;
  std::string message;
};

class CandumpReader {
 public:
  static constexpr std::size_t kMaxKeptErrors = 100;

  explicit CandumpReader(std::istream& in) : in_(in) {}
  // Next well-formed record; false at end of input.
  bool next(CandumpRecord& rec);

  std::uint64_t lines_read() const { return line_; }
  std::uint64_t malformed() const { return malformed_; }
  const std::vector<ParseError>& errors() const { return errors_; }

 private:
  std::istream& in_;
  std::string text_;
  std::uint64_t line_ = 0;
  std::uint64_t malformed_ = 0;
  std::vector<ParseError> errors_;
};

}  // namespace gw::sim::trace
