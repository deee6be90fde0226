// A fixed-size histogram (firmware/scheduler/exec_histogram.hpp) as JSON, in microseconds:
// the percentiles every report quotes, and the non-empty buckets a figure is drawn from.
#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include "firmware/scheduler/exec_histogram.hpp"

namespace gw::sim {

// count, min / p50 / p90 / p99 / p99.9 / max [µs].
inline nlohmann::json percentiles_us(const gw::fw::ExecHistogram& h) {
  return {{"count", h.count()},
          {"min", h.min() / 1e3},
          {"p50", h.percentile(0.50) / 1e3},
          {"p90", h.percentile(0.90) / 1e3},
          {"p99", h.percentile(0.99) / 1e3},
          {"p99_9", h.percentile(0.999) / 1e3},
          {"max", h.max() / 1e3}};
}

// Non-empty buckets as [lower edge µs, upper edge µs, count].
inline nlohmann::json buckets_us(const gw::fw::ExecHistogram& h) {
  nlohmann::json b = nlohmann::json::array();
  for (std::size_t k = 0; k < gw::fw::ExecHistogram::kBuckets; ++k) {
    if (h.bucket_count(k) == 0) continue;
    b.push_back({gw::fw::ExecHistogram::lower_edge(k) / 1e3,
                 (gw::fw::ExecHistogram::upper_edge(k) + 1.0) / 1e3, h.bucket_count(k)});
  }
  return b;
}

}  // namespace gw::sim
