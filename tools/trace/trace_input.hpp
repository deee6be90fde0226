// The input side every greenwave-trace command shares: a streamed trace (file, stdin or
// .gz), parsed line by line; malformed lines are reported as "FILE:LINE: what" (the first
// kMaxReported of them), counted and skipped.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "sim_host/trace/line_source.hpp"
#include "sim_host/trace/trace_line.hpp"

namespace gw::tools {

class TraceInput {
 public:
  static constexpr std::uint64_t kMaxReported = 20;

  explicit TraceInput(const std::string& path) : path_(path == "-" ? "<stdin>" : path), src_(path) {}
  bool ok() const { return src_.ok(); }
  const std::string& error() const { return src_.error(); }
  const std::string& name() const { return path_; }

  // Next frame or error frame; false at the end of the input.
  bool next(sim::trace::TraceLine& rec, sim::trace::LineKind& kind) {
    std::string_view line;
    bool too_long = false;
    while (src_.next(line, too_long)) {
      const char* why = "line too long";
      kind = too_long ? sim::trace::LineKind::kBad : sim::trace::parse_trace_line(line, rec, why);
      if (kind == sim::trace::LineKind::kSkip) continue;
      if (kind == sim::trace::LineKind::kBad) {
        bad(why);
        continue;
      }
      if (!rec.has_timestamp) ++untimed_;
      return true;
    }
    return false;
  }
  // Prints the summary; true when nothing was skipped and the input was read whole.
  bool finish() {
    if (!src_.ok()) std::fprintf(stderr, "%s: %s\n", path_.c_str(), src_.error().c_str());
    if (malformed_ > kMaxReported)
      std::fprintf(stderr, "%s: ... %llu more malformed line(s)\n", path_.c_str(),
                   static_cast<unsigned long long>(malformed_ - kMaxReported));
    if (malformed_ > 0)
      std::fprintf(stderr, "%s: %llu malformed line(s) skipped\n", path_.c_str(), static_cast<unsigned long long>(malformed_));
    return malformed_ == 0 && src_.ok();
  }
  std::uint64_t malformed() const { return malformed_; }
  std::uint64_t untimed() const { return untimed_; }
  std::uint64_t line_number() const { return src_.line_number(); }

 private:
  void bad(const char* why) {
    if (++malformed_ <= kMaxReported)
      std::fprintf(stderr, "%s:%llu: %s\n", path_.c_str(), static_cast<unsigned long long>(src_.line_number()), why);
  }
  std::string path_;
  sim::trace::LineSource src_;
  std::uint64_t malformed_ = 0;
  std::uint64_t untimed_ = 0;
};

}  // namespace gw::tools
