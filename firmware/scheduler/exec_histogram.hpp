// Fixed-size log-scale histogram of execution times [ns] (no heap; a few kB of counters).
//
// Buckets are log-linear, as in HdrHistogram (G. Tene, "HdrHistogram: a high dynamic range
// histogram"): values below kSub are counted exactly; above, each power of two [2^e, 2^(e+1))
// is split into kSub equal sub-buckets, so a bucket is at most 1/kSub = 6.25 % wide relative
// to its lower edge. Values from 2^kMaxExp ns (≈ 1.07 s) up go to one overflow bucket.
// A percentile is the upper edge of the bucket holding the q-quantile sample (nearest-rank
// definition, NIST/SEMATECH e-Handbook §7.2.6.2: the smallest value with at least ⌈q·n⌉
// samples at or below it), clamped to the exact min and max: a conservative estimate, never
// below the true quantile, at most one bucket width above it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::fw {

class ExecHistogram {
 public:
  static constexpr unsigned kSubBits = 4;
  static constexpr std::uint64_t kSub = std::uint64_t{1} << kSubBits;  // sub-buckets per octave
  static constexpr unsigned kMaxExp = 30;                               // 2^30 ns ≈ 1.07 s
  // Exact buckets 0..kSub-1, then octaves e = kSubBits..kMaxExp-1 of kSub each, then overflow.
  static constexpr std::size_t kBuckets = kSub + (kMaxExp - kSubBits) * kSub + 1;

  void clear() {
    for (auto& c : counts_) c = 0;
    count_ = 0;
    min_ = 0;
    max_ = 0;
  }

  void add(std::uint64_t ns) {
    const std::size_t b = bucket_of(ns);
    if (counts_[b] < UINT32_MAX) ++counts_[b];
    if (count_ == 0 || ns < min_) min_ = ns;
    if (ns > max_) max_ = ns;
    if (count_ < UINT32_MAX) ++count_;
  }

  std::uint32_t count() const { return count_; }
  std::uint64_t min() const { return min_; }
  std::uint64_t max() const { return max_; }
  std::uint32_t bucket_count(std::size_t b) const { return b < kBuckets ? counts_[b] : 0U; }

  // q in [0, 1]; 0 when empty. q = 1 gives max().
  std::uint64_t percentile(double q) const {
    if (count_ == 0) return 0;
    if (q <= 0.0) return min_;
    if (q >= 1.0) return max_;
    // Nearest rank ⌈q·n⌉, in integers (q·n is rounded up unless it is a whole number).
    const double qn = q * static_cast<double>(count_);
    auto rank = static_cast<std::uint64_t>(qn);
    if (static_cast<double>(rank) < qn) ++rank;
    if (rank == 0) rank = 1;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      seen += counts_[b];
      if (seen >= rank) {
        const std::uint64_t hi = upper_edge(b);
        if (hi > max_) return max_;
        return hi < min_ ? min_ : hi;
      }
    }
    return max_;
  }

  static std::size_t bucket_of(std::uint64_t ns) {
    if (ns < kSub) return static_cast<std::size_t>(ns);
    const unsigned e = msb(ns);  // ≥ kSubBits
    if (e >= kMaxExp) return kBuckets - 1;
    const std::uint64_t sub = (ns >> (e - kSubBits)) & (kSub - 1);
    return static_cast<std::size_t>(kSub + (e - kSubBits) * kSub + sub);
  }
  // Smallest value of bucket b; upper_edge(b) is the largest value in it.
  static std::uint64_t lower_edge(std::size_t b) {
    if (b < kSub) return b;
    if (b >= kBuckets - 1) return std::uint64_t{1} << kMaxExp;
    const std::uint64_t k = b - kSub;
    const unsigned e = kSubBits + static_cast<unsigned>(k / kSub);
    return (std::uint64_t{1} << e) + (k % kSub) * (std::uint64_t{1} << (e - kSubBits));
  }
  static std::uint64_t upper_edge(std::size_t b) {
    if (b >= kBuckets - 1) return UINT64_MAX;
    return lower_edge(b + 1) - 1;
  }

 private:
  // Index of the highest set bit, v > 0 (constant time: the cost of add() does not depend
  // on the value measured).
  static unsigned msb(std::uint64_t v) { return 63U - static_cast<unsigned>(__builtin_clzll(v)); }

  std::uint32_t counts_[kBuckets] = {};
  std::uint32_t count_ = 0;
  std::uint64_t min_ = 0;
  std::uint64_t max_ = 0;
};

}  // namespace gw::fw
