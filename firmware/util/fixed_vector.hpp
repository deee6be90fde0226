// A vector of at most N elements in fixed storage: no heap, no exceptions. push_back on a
// full vector refuses (returns false) and leaves it unchanged, so the caller counts the
// overflow; indexing is unchecked, as with a built-in array (the caller keeps i < size()).
// The firmware's stand-in for "an array and its count".
#pragma once

#include <cstddef>
#include <initializer_list>

namespace gw::fw {

template <class T, std::size_t N>
class FixedVector {
 public:
  FixedVector() = default;
  // The list's elements, at most the first N (constant tables, tests).
  FixedVector(std::initializer_list<T> list) {
    for (const T& v : list)
      if (!push_back(v)) break;
  }

  static constexpr std::size_t capacity() { return N; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }

  bool push_back(const T& v) {
    if (size_ == N) return false;
    data_[size_++] = v;
    return true;
  }
  void clear() { size_ = 0; }
  // Sets the size to n (n <= N); elements past the old size are value-initialised. Refuses
  // (returns false, unchanged) a size above the capacity.
  bool resize(std::size_t n) {
    if (n > N) return false;
    for (std::size_t i = size_; i < n; ++i) data_[i] = T{};
    size_ = n;
    return true;
  }

  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& back() { return data_[size_ - 1]; }
  const T& back() const { return data_[size_ - 1]; }


 private:
  T data_[N] = {};
  std::size_t size_ = 0;
};

}  // namespace gw::fw
