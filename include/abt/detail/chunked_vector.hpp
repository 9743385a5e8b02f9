#pragma once
/// An indexable sequence stored in fixed-size blocks.
///
/// The solver's history entries are its largest array (millions of elements
/// at 100 ms a step). In a `std::vector`, growing past the capacity copies the
/// whole array while the old and new buffers are both alive: one episode then
/// pays tens of milliseconds, and the process's peak memory reaches three
/// times the array. Here growth adds one block and never moves an element.
/// Indexing costs a shift and a mask more than a vector. Blocks of 4096
/// elements stay under the C library's threshold for mapping memory directly
/// (128 KiB for glibc) for elements up to 32 bytes, so a freed block is reused
/// by the next solver instead of being returned to the system and faulted in
/// again page by page.

#include <cstddef>
#include <memory>
#include <vector>

namespace abt::detail {

template <class T, std::size_t BlockBits = 12>
class ChunkedVector {
  static constexpr std::size_t kBlock = std::size_t{1} << BlockBits;
  static constexpr std::size_t kMask = kBlock - 1;

 public:
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }

  T& operator[](std::size_t i) { return blocks_[i >> BlockBits][i & kMask]; }
  const T& operator[](std::size_t i) const { return blocks_[i >> BlockBits][i & kMask]; }

  T& back() { return (*this)[size_ - 1]; }

  void push_back(const T& value) {
    if ((size_ >> BlockBits) == blocks_.size()) {
      blocks_.push_back(std::make_unique_for_overwrite<T[]>(kBlock));
    }
    (*this)[size_++] = value;
  }

  /// Calls f(i, element) for every element in order, a block at a time (no
  /// index arithmetic per element: for whole-array passes).
  template <class F>
  void for_each(F&& f) const {
    for (std::size_t b = 0, first = 0; first < size_; ++b, first += kBlock) {
      const T* block = blocks_[b].get();
      const std::size_t n = size_ - first < kBlock ? size_ - first : kBlock;
      for (std::size_t i = 0; i < n; ++i) f(first + i, block[i]);
    }
  }

  /// Keeps the first `n` elements (n <= size()) and frees the blocks past them.
  void truncate(std::size_t n) {
    size_ = n;
    blocks_.resize((n + kMask) >> BlockBits);
  }

  /// Empties the sequence and gives all its memory back.
  void reset() {
    size_ = 0;
    std::vector<std::unique_ptr<T[]>>().swap(blocks_);
  }

  /// Bytes held by the blocks.
  [[nodiscard]] std::size_t bytes() const {
    return blocks_.size() * kBlock * sizeof(T) + blocks_.capacity() * sizeof(void*);
  }

 private:
  std::vector<std::unique_ptr<T[]>> blocks_;
  std::size_t size_ = 0;
};

}  // namespace abt::detail
