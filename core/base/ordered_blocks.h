// Work in blocks on several threads, consumed in order: stations.csv and
// `incal apply`'s output are made on every core while the calling thread
// writes (and hashes) what is ready.
#ifndef INCAL_ORDERED_BLOCKS_H_
#define INCAL_ORDERED_BLOCKS_H_

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace incal {

namespace internal {

// The ring of blocks OrderedPipeline's workers fill and its calling thread
// empties. mu_ guards the slots, consumed_, total_, stop_ and error_;
// read_mu_ makes reading one block at a time, in order, and guards next_
// (taken before mu_, never after). The functions are the caller's, alive
// for the whole pipeline.
template <class Block>
class OrderedRing {
 public:
  OrderedRing(size_t size, const std::function<bool(Block*)>& read, const std::function<void(Block*)>& make,
              const std::function<void(Block*)>& consume)
      : slots_(size), read_(read), make_(make), consume_(consume) {}

  // A worker: read the next block, make it, leave it in its slot; until
  // reading ends or anything fails.
  void Work() {
    for (;;) {
      Block b;
      size_t i = 0;
      if (!ReadNext(&b, &i) || !Guarded([&] { make_(&b); })) return;
      {
        std::lock_guard<std::mutex> lock(mu_);
        std::swap(slots_[i % slots_.size()].block, b);
        slots_[i % slots_.size()].ready = true;
      }
      made_.notify_all();
    }
  }

  // The calling thread: each block in read order as soon as it is made.
  void ConsumeInOrder() {
    const size_t ring = slots_.size();
    for (size_t i = 0;; ++i) {
      Block b;
      {
        std::unique_lock<std::mutex> lock(mu_);
        made_.wait(lock, [&] { return stop_ || slots_[i % ring].ready || i >= total_; });
        if (stop_ || i >= total_) return;
        std::swap(b, slots_[i % ring].block);
        slots_[i % ring].ready = false;
      }
      if (!Guarded([&] { consume_(&b); })) return;
      {
        std::lock_guard<std::mutex> lock(mu_);
        std::swap(slots_[i % ring].block, b);  // the capacity goes back with the slot
        consumed_ = i + 1;
      }
      freed_.notify_all();
    }
  }

  // After every thread has been joined.
  void RethrowFirstError() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  struct Slot {
    Block block;
    bool ready = false;
  };

  // The next block into *b (with the capacity of the block a ring earlier)
  // once its slot is free, its number in *index; false when reading has
  // ended or something failed.
  bool ReadNext(Block* b, size_t* index) {
    std::unique_lock<std::mutex> reading(read_mu_);
    const size_t i = next_;
    {
      std::unique_lock<std::mutex> lock(mu_);
      freed_.wait(lock, [&] { return stop_ || i >= total_ || i < consumed_ + slots_.size(); });
      if (stop_ || i >= total_) return false;
      std::swap(*b, slots_[i % slots_.size()].block);
    }
    bool more = false;
    if (!Guarded([&] { more = read_(b); })) return false;
    if (!more) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        total_ = i;
      }
      made_.notify_all();
      freed_.notify_all();
      return false;
    }
    ++next_;
    *index = i;
    return true;
  }

  // Runs f; its exception (the first of any thread) stops everything.
  template <class F>
  bool Guarded(F&& f) {
    try {
      f();
      return true;
    } catch (...) {
      Fail(std::current_exception());
      return false;
    }
  }

  void Fail(std::exception_ptr e) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!error_) error_ = e;
      stop_ = true;
    }
    made_.notify_all();
    freed_.notify_all();
  }

  std::vector<Slot> slots_;
  const std::function<bool(Block*)>& read_;
  const std::function<void(Block*)>& make_;
  const std::function<void(Block*)>& consume_;
  std::mutex mu_, read_mu_;
  std::condition_variable made_, freed_;
  size_t consumed_ = 0, next_ = 0, total_ = static_cast<size_t>(-1);
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace internal

// Blocks are read in order by read(&block) (false: no more), one at a time
// under a lock, then processed by make(&block) on `threads` worker threads,
// and consume(&block) is called on the calling thread in read order. A
// block arrives at read as an earlier one left consume (its capacity
// reused). The workers keep going while at most `ahead` blocks per worker
// wait to be consumed, so they rarely sleep: short bursts of work cost more
// than they gain on a virtual machine, whose idle cores take long to wake.
// The first exception from read, make or consume stops everything and is
// rethrown here. threads <= 1: all on the calling thread.
template <class Block>
void OrderedPipeline(int threads, size_t ahead, const std::function<bool(Block*)>& read,
                     const std::function<void(Block*)>& make, const std::function<void(Block*)>& consume) {
  if (threads <= 1) {
    Block b;
    while (read(&b)) {
      make(&b);
      consume(&b);
    }
    return;
  }
  const size_t workers = static_cast<size_t>(threads);
  internal::OrderedRing<Block> ring(workers * std::max<size_t>(ahead, 1), read, make, consume);
  std::vector<std::thread> pool;
  for (size_t w = 0; w < workers; ++w) pool.emplace_back([&ring] { ring.Work(); });
  ring.ConsumeInOrder();
  for (auto& t : pool) t.join();
  ring.RethrowFirstError();
}

// make(i, &text) for every i in [0, count) (text arrives empty, with the
// capacity of an earlier block) and consume(text) in index order, as
// OrderedPipeline runs them.
void OrderedBlocks(int threads, size_t count, size_t ahead, const std::function<void(size_t, std::string*)>& make,
                   const std::function<void(const std::string&)>& consume);

}  // namespace incal

#endif  // INCAL_ORDERED_BLOCKS_H_
