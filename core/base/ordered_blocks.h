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
  const size_t ring = workers * std::max<size_t>(ahead, 1);
  struct Slot {
    Block block;
    bool ready = false;
  };
  std::vector<Slot> slots(ring);
  std::mutex mu, read_mu;  // mu guards the ring; read_mu makes reading one at a time, in order
  std::condition_variable made, freed;
  size_t consumed = 0, next = 0, total = static_cast<size_t>(-1);
  bool stop = false;
  std::exception_ptr error;
  auto fail = [&](std::exception_ptr e) {
    {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = e;
      stop = true;
    }
    made.notify_all();
    freed.notify_all();
  };
  auto work = [&] {
    for (;;) {
      Block b;
      size_t i;
      {
        std::unique_lock<std::mutex> reading(read_mu);
        i = next;
        {
          std::unique_lock<std::mutex> lock(mu);
          freed.wait(lock, [&] { return stop || i >= total || i < consumed + ring; });
          if (stop || i >= total) return;
          std::swap(b, slots[i % ring].block);  // the capacity of block i - ring
        }
        try {
          if (!read(&b)) {
            {
              std::lock_guard<std::mutex> lock(mu);
              total = i;
            }
            made.notify_all();
            freed.notify_all();
            return;
          }
        } catch (...) {
          fail(std::current_exception());
          return;
        }
        ++next;
      }
      try {
        make(&b);
      } catch (...) {
        fail(std::current_exception());
        return;
      }
      {
        std::lock_guard<std::mutex> lock(mu);
        std::swap(slots[i % ring].block, b);
        slots[i % ring].ready = true;
      }
      made.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (size_t w = 0; w < workers; ++w) pool.emplace_back(work);
  for (size_t i = 0;; ++i) {
    Block b;
    {
      std::unique_lock<std::mutex> lock(mu);
      made.wait(lock, [&] { return stop || slots[i % ring].ready || i >= total; });
      if (stop || i >= total) break;
      std::swap(b, slots[i % ring].block);
      slots[i % ring].ready = false;
    }
    try {
      consume(&b);
    } catch (...) {
      fail(std::current_exception());
      break;
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      std::swap(slots[i % ring].block, b);  // the capacity goes back with the slot
      consumed = i + 1;
    }
    freed.notify_all();
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// make(i, &text) for every i in [0, count) (text arrives empty, with the
// capacity of an earlier block) and consume(text) in index order, as
// OrderedPipeline runs them.
void OrderedBlocks(int threads, size_t count, size_t ahead, const std::function<void(size_t, std::string*)>& make,
                   const std::function<void(const std::string&)>& consume);

}  // namespace incal

#endif  // INCAL_ORDERED_BLOCKS_H_
