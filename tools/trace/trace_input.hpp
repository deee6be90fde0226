// The input side every greenwave-trace command shares: one or more traces (files, stdin
// "-", .gz) read one after the other and streamed line by line; malformed lines are
// reported as "FILE:LINE: what" (the first kMaxReported of them), counted and skipped.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "sim_host/trace/line_source.hpp"
#include "sim_host/trace/trace_line.hpp"

namespace gw::tools {

class TraceInput {
 public:
  static constexpr std::uint64_t kMaxReported = 20;

  explicit TraceInput(const std::string& path) : TraceInput(std::vector<std::string>{path}) {}
  // Every file is opened up front, so a missing one is reported before any output.
  explicit TraceInput(const std::vector<std::string>& paths) {
    for (const auto& p : paths) {
      sim::trace::LineSource probe(p);
      if (!probe.ok()) {
        error_ = probe.error();
        return;
      }
    }
    paths_ = paths;
    open_next();
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& name() const { return name_; }
  // The line number reached in the input being read (0 before the first line, after the last input).
  std::uint64_t line_number() const { return src_ ? src_->line_number() : 0; }

  // Next frame or error frame; false at the end of the last input.
  bool next(sim::trace::TraceLine& rec, sim::trace::LineKind& kind) {
    std::string_view line;
    bool too_long = false;
    while (src_) {
      while (src_->next(line, too_long)) {
        const char* why = "line too long";
        kind = too_long ? sim::trace::LineKind::bad : sim::trace::parse_trace_line(line, rec, why);
        if (kind == sim::trace::LineKind::skip) continue;
        if (kind == sim::trace::LineKind::bad) {
          bad(why);
          continue;
        }
        if (!rec.has_timestamp) ++untimed_;
        ++frames_;
        return true;
      }
      if (!src_->ok()) {
        std::fprintf(stderr, "%s: %s\n", name_.c_str(), src_->error().c_str());
        read_failed_ = true;
      }
      open_next();
    }
    return false;
  }
  // Prints the summary; true when nothing was skipped and every input was read whole.
  bool finish() {
    if (malformed_ > kMaxReported)
      std::fprintf(stderr, "... %llu more malformed line(s)\n", static_cast<unsigned long long>(malformed_ - kMaxReported));
    if (malformed_ > 0)
      std::fprintf(stderr, "%llu malformed line(s) skipped\n", static_cast<unsigned long long>(malformed_));
    return malformed_ == 0 && !read_failed_ && ok();
  }
  // As finish(), without printing: for a caller that sums several inputs itself.
  bool whole() const { return malformed_ == 0 && !read_failed_ && ok(); }
  std::uint64_t malformed() const { return malformed_; }
  std::uint64_t untimed() const { return untimed_; }
  std::uint64_t frames() const { return frames_; }  // frames and error frames returned so far
  // Malformed lines up to this line number of the first input are counted, not printed: a
  // second pass over an input whose first pass already reported them.
  void quiet_through(std::uint64_t line) { quiet_through_ = line; }

 private:
  void open_next() {
    src_.reset();
    if (next_file_ >= paths_.size()) return;
    const std::string& p = paths_[next_file_++];
    name_ = p == "-" ? "<stdin>" : p;
    src_ = std::make_unique<sim::trace::LineSource>(p);
    if (!src_->ok()) {
      std::fprintf(stderr, "%s\n", src_->error().c_str());
      read_failed_ = true;
      open_next();
    }
  }
  void bad(const char* why) {
    if (next_file_ == 1 && src_->line_number() <= quiet_through_) {
      ++malformed_;
      return;
    }
    if (++malformed_ <= kMaxReported)
      std::fprintf(stderr, "%s:%llu: %s\n", name_.c_str(), static_cast<unsigned long long>(src_->line_number()), why);
  }
  std::vector<std::string> paths_;
  std::size_t next_file_ = 0;
  std::string name_, error_;
  std::unique_ptr<sim::trace::LineSource> src_;
  std::uint64_t malformed_ = 0;
  std::uint64_t untimed_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t quiet_through_ = 0;
  bool read_failed_ = false;
};

}  // namespace gw::tools
