// Lock-free single-producer single-consumer ring buffer (bounded, power-of-two capacity).
// The control thread pushes log rows, the logging thread pops them: no lock, no allocation
// after construction, wait-free on both sides. Indices grow monotonically; acquire/release
// ordering publishes each slot before its index.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>

namespace softgrip::rt {

template <class T>
class SpscRing {
 public:
  /// capacity is rounded up to a power of two; allocates once, here.
  explicit SpscRing(std::size_t capacity) {
    std::size_t c = 1;
    while (c < capacity) c <<= 1;
    mask_ = c - 1;
    slots_ = std::make_unique<T[]>(c);
  }
  std::size_t capacity() const { return mask_ + 1; }

  /// Producer side. False (and nothing written) if full.
  bool push(const T& v) {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_cache_ > mask_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (h - tail_cache_ > mask_) return false;
    }
    slots_[h & mask_] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }
  /// Consumer side. False if empty.
  bool pop(T& out) {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (t == head_cache_) return false;
    }
    out = slots_[t & mask_];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }
  std::size_t sizeApprox() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  std::unique_ptr<T[]> slots_;
  std::size_t mask_ = 0;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::size_t tail_cache_ = 0;  // producer's view of tail
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::size_t head_cache_ = 0;  // consumer's view of head
};

}  // namespace softgrip::rt
