#pragma once
// An array that either owns its elements (a LargeArray) or reads elements another object holds
// in place, kept alive with it (a BVH read straight from its mapped cache entry: no copy of tens
// of MB into fresh memory). Reading is the same either way; edit() makes the elements its own
// first.
#include <algorithm>
#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <utility>

#include "core/large_array.h"

namespace vkm {

template <typename T>
class HeldArray {
 public:
  HeldArray() = default;
  HeldArray(LargeArray<T> owned) : owned_(std::move(owned)) {}  // NOLINT: implicit, like the vector it holds
  // Elements `holder` keeps alive (and never changes while this lives).
  HeldArray(std::span<const T> elements, std::shared_ptr<const void> holder)
      : view_(elements), holder_(std::move(holder)) {}

  size_t size() const { return holder_ ? view_.size() : owned_.size(); }
  bool empty() const { return size() == 0; }
  const T* data() const { return holder_ ? view_.data() : owned_.data(); }
  const T* begin() const { return data(); }
  const T* end() const { return data() + size(); }
  const T& operator[](size_t i) const { return data()[i]; }
  const T& at(size_t i) const {
    if (i >= size()) throw std::out_of_range("HeldArray::at");
    return data()[i];
  }
  friend bool operator==(const HeldArray& a, const HeldArray& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }
  // Whether the elements are another object's (read in place).
  bool borrowed() const { return holder_ != nullptr; }

  // The elements to write, made this array's own first (a copy where they were borrowed).
  T* edit() {
    if (holder_) {
      owned_.assign(view_.begin(), view_.end());
      view_ = {};
      holder_.reset();
    }
    return owned_.data();
  }

 private:
  LargeArray<T> owned_;
  std::span<const T> view_;
  std::shared_ptr<const void> holder_;
};

}  // namespace vkm
