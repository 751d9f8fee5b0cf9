#ifndef OBSLAM_SOLVER_BLOCK_ARRAY_H_
#define OBSLAM_SOLVER_BLOCK_ARRAY_H_

// Parameter blocks that Ceres points into: a contiguous array whose size is
// fixed when it is made. Invariant: it never reallocates, so &a[i] is valid
// and unchanged for the array's lifetime (a std::vector keeps that only while
// nobody grows it). Movable (the storage moves with it), not copyable.

#include <algorithm>
#include <cstddef>
#include <memory>

namespace obslam {

template <typename Block>
class BlockArray {
 public:
  BlockArray() = default;
  // Every block set to `value` (Eigen's fixed-size types have no zero default).
  BlockArray(std::size_t size, const Block& value)
      : blocks_(std::make_unique<Block[]>(size)), size_(size) {
    std::fill(begin(), end(), value);
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  Block& operator[](std::size_t i) { return blocks_[i]; }
  const Block& operator[](std::size_t i) const { return blocks_[i]; }
  Block& front() { return blocks_[0]; }
  const Block& front() const { return blocks_[0]; }
  Block& back() { return blocks_[size_ - 1]; }
  const Block& back() const { return blocks_[size_ - 1]; }
  Block* begin() { return blocks_.get(); }
  Block* end() { return blocks_.get() + size_; }
  const Block* begin() const { return blocks_.get(); }
  const Block* end() const { return blocks_.get() + size_; }

 private:
  std::unique_ptr<Block[]> blocks_;
  std::size_t size_ = 0;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_BLOCK_ARRAY_H_
