// Several traces as one timeline: a k-way merge by timestamp of the frames of every input,
// streaming (one pending line per input in a binary heap, one 1 MiB read buffer per input:
// memory grows with the number of logs, not with their length). Ties go to the input given
// first, so one input comes out exactly in its own order, and the per-channel logs of a
// lockstep run interleave as the bus ticks. Each input must be in time order itself, as
// candump and the host write them; the merge does not reorder lines within one input.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tools/trace/trace_input.hpp"

namespace gw::tools {

class MergedTraceInput {
 public:
  // Every input is opened up front, so a missing one is reported before any output.
  explicit MergedTraceInput(const std::vector<std::string>& paths) {
    for (const auto& p : paths) {
      inputs_.push_back(std::make_unique<TraceInput>(p));
      if (!inputs_.back()->ok()) {
        error_ = inputs_.back()->error();
        return;
      }
    }
    if (inputs_.size() == 1) return;  // one input is read straight through (next() below)
    heads_.resize(inputs_.size());
    for (std::size_t i = 0; i < inputs_.size(); ++i) advance(i);
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  std::size_t inputs() const { return inputs_.size(); }
  // See TraceInput::quiet_through (one input only).
  void quiet_through(std::uint64_t line) {
    if (inputs_.size() == 1) inputs_[0]->quiet_through(line);
  }
  std::uint64_t line_number(std::size_t input) const { return inputs_[input]->line_number(); }
  // The channels of the inputs' pending frames, in the order next() will return those frames,
  // each once: before the first next(), the channel each log starts with (several inputs only:
  // one is not read ahead).
  std::vector<std::string> pending_channels() const {
    std::vector<std::size_t> order = heap_;
    std::sort(order.begin(), order.end(), [this](std::size_t a, std::size_t b) { return Later{heads_}(b, a); });
    std::vector<std::string> out;
    for (std::size_t i : order) {
      const std::string c(heads_[i].rec.iface);
      if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
    }
    return out;
  }

  // The pending frame or error frame with the earliest timestamp; false when every input is
  // at its end. `rec.iface` stays valid until the next call. `source` = the input's index.
  bool next(sim::trace::TraceLine& rec, sim::trace::LineKind& kind, std::size_t& source) {
    if (inputs_.size() == 1) {
      source = 0;
      return inputs_[0]->next(rec, kind);
    }
    if (returned_ != kNone) {
      advance(returned_);
      returned_ = kNone;
    }
    if (heap_.empty()) return false;
    std::pop_heap(heap_.begin(), heap_.end(), Later{heads_});
    source = returned_ = heap_.back();
    heap_.pop_back();
    rec = heads_[source].rec;
    kind = heads_[source].kind;
    return true;
  }

  // Prints the summary of every input; true when nothing was skipped and all were read whole.
  bool finish() {
    std::uint64_t malformed = 0;
    bool whole = true;
    for (const auto& in : inputs_) {
      if (in->malformed() > TraceInput::kMaxReported)
        std::fprintf(stderr, "%s: ... %llu more malformed line(s)\n", in->name().c_str(),
                     static_cast<unsigned long long>(in->malformed() - TraceInput::kMaxReported));
      malformed += in->malformed();
      whole = in->whole() && whole;
    }
    if (malformed > 0) std::fprintf(stderr, "%llu malformed line(s) skipped\n", static_cast<unsigned long long>(malformed));
    return whole && ok();
  }
  std::uint64_t untimed() const {
    std::uint64_t n = 0;
    for (const auto& in : inputs_) n += in->untimed();
    return n;
  }

 private:
  static constexpr std::size_t kNone = SIZE_MAX;
  struct Head {
    sim::trace::TraceLine rec;
    sim::trace::LineKind kind = sim::trace::LineKind::frame;
  };
  // Heap order: the later timestamp (then the later input) sinks, so the front is the earliest.
  struct Later {
    const std::vector<Head>& heads;
    bool operator()(std::size_t a, std::size_t b) const {
      const std::uint64_t ta = heads[a].rec.timestamp_us, tb = heads[b].rec.timestamp_us;
      return ta != tb ? ta > tb : a > b;
    }
  };
  void advance(std::size_t i) {
    if (!inputs_[i]->next(heads_[i].rec, heads_[i].kind)) return;
    heap_.push_back(i);
    std::push_heap(heap_.begin(), heap_.end(), Later{heads_});
  }
  std::vector<std::unique_ptr<TraceInput>> inputs_;
  std::vector<Head> heads_;
  std::vector<std::size_t> heap_;
  std::size_t returned_ = kNone;
  std::string error_;
};

}  // namespace gw::tools
