// HugePageAllocator / BigVector: storage for the exact structures' large per-triangle and
// per-node arrays. A block of 4 MiB or more is 2 MiB-aligned and advised to be backed by
// transparent huge pages (Linux madvise MADV_HUGEPAGE; the kernel may decline). On a virtual
// machine the first touch of each page costs several microseconds (about 0.8-2 ms per MiB on
// the 2-core CI machine): a 1M-triangle scene's structures (~240 MiB) spent half their build
// in page faults. So freed blocks are kept (BlockCache, up to 1 GiB in all) and handed to the
// next structures: a press after the first (or after prepare_exact_memory at load,
// geometry/exact/exact.h) faults no page. Smaller blocks use operator new. Not under AddressSanitizer
// (it would hide a use after free).
#pragma once
#include <cstddef>
#include <cstdlib>
#include <map>
#include <mutex>
#include <new>
#include <unordered_map>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "geometry/sanitizer.h"

namespace ofs {

// The process's freed big blocks (2 MiB multiples, 2 MiB-aligned), thread-safe. A request takes
// the smallest cached block that holds it, if that is at most twice its size.
class BlockCache {
 public:
  static constexpr std::size_t kCap = std::size_t(1) << 30;  // bytes kept at most
  static BlockCache& instance() {
    static BlockCache* c = new BlockCache;  // never destroyed: static structures may outlive it
    return *c;
  }
  // A block of at least `bytes` (a 2 MiB multiple): cached, or new.
  void* take(std::size_t bytes) {
    {
      std::lock_guard<std::mutex> lock(m_);
      auto it = free_.lower_bound(bytes);
      if (it != free_.end() && it->first <= 2 * bytes) {
        void* p = it->second;
        cached_ -= it->first;
        live_[p] = it->first;
        free_.erase(it);
        return p;
      }
    }
    void* p = std::aligned_alloc(kHuge, bytes);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, bytes, MADV_HUGEPAGE);  // advice only: failure leaves 4 KiB pages
#endif
    std::lock_guard<std::mutex> lock(m_);
    live_[p] = bytes;
    return p;
  }
  // Returns a block from take: kept for reuse while the cache holds less than kCap.
  void give(void* p) noexcept {
    std::lock_guard<std::mutex> lock(m_);
    auto it = live_.find(p);
    const std::size_t bytes = it == live_.end() ? 0 : it->second;
    if (it != live_.end()) live_.erase(it);
    if (bytes == 0 || kAddressSanitizer || cached_ + bytes > kCap) return std::free(p);
    try {
      free_.emplace(bytes, p);
      cached_ += bytes;
    } catch (...) {
      std::free(p);
    }
  }
  std::size_t cached_bytes() {
    std::lock_guard<std::mutex> lock(m_);
    return cached_;
  }
  static constexpr std::size_t kHuge = std::size_t(2) << 20;  // 2 MiB

 private:
  BlockCache() = default;
  std::mutex m_;
  std::multimap<std::size_t, void*> free_;       // size -> block
  std::unordered_map<void*, std::size_t> live_;  // handed out: block -> its size
  std::size_t cached_ = 0;
};

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = BlockCache::kHuge;
  static constexpr std::size_t kMin = std::size_t(4) << 20;  // blocks from 4 MiB

  HugePageAllocator() noexcept = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kMin) return static_cast<T*>(::operator new(bytes));
    return static_cast<T*>(BlockCache::instance().take((bytes + kHuge - 1) / kHuge * kHuge));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kMin)
      ::operator delete(p);
    else
      BlockCache::instance().give(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept {
    return false;
  }
};

template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace ofs
