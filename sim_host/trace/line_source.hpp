// Streams the lines of a text trace from a file, stdin ("-") or a gzip file (zlib's gzread
// reads plain and gzip-compressed input alike), through one fixed buffer: memory stays flat
// whatever the size of the log. A last line without '\n' is still returned.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace gw::sim::trace {

class LineSource {
 public:
  static constexpr std::size_t kBufferBytes = 1 << 20;
  static constexpr std::size_t kMaxLineBytes = 4096;  // longer lines are returned empty, flagged

  // path "-" = standard input.
  explicit LineSource(const std::string& path);
  ~LineSource();
  LineSource(const LineSource&) = delete;
  LineSource& operator=(const LineSource&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  // The next line without its '\n'; false at the end of the input (or on a read error,
  // then ok() is false). `too_long` is set when the line exceeded kMaxLineBytes.
  bool next(std::string_view& line, bool& too_long);
  std::uint64_t line_number() const { return line_; }

 private:
  bool fill();
  void* gz_ = nullptr;
  std::unique_ptr<char[]> buf_;
  std::size_t begin_ = 0, end_ = 0;
  bool eof_ = false;
  std::uint64_t line_ = 0;
  std::string error_;
};

}  // namespace gw::sim::trace
