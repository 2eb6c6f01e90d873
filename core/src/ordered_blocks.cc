#include "incal/ordered_blocks.h"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace incal {

void OrderedBlocks(int threads, size_t count, size_t ahead, const std::function<void(size_t, std::string*)>& make,
                   const std::function<void(const std::string&)>& consume) {
  if (threads <= 1 || count <= 1) {
    std::string text;
    for (size_t i = 0; i < count; ++i) {
      text.clear();
      make(i, &text);
      consume(text);
    }
    return;
  }
  const size_t workers = std::min<size_t>(static_cast<size_t>(threads), count);
  const size_t ring = workers * std::max<size_t>(ahead, 1);
  struct Slot {
    std::string text;
    bool ready = false;
  };
  std::vector<Slot> slots(ring);
  std::mutex mu;
  std::condition_variable made, freed;
  size_t consumed = 0;  // blocks [0, consumed) are done with
  bool stop = false;
  auto work = [&](size_t w) {
    std::string text;
    for (size_t i = w; i < count; i += workers) {
      {
        std::unique_lock<std::mutex> lock(mu);
        freed.wait(lock, [&] { return stop || i < consumed + ring; });
        if (stop) return;
        text.swap(slots[i % ring].text);  // reuse the slot's capacity
      }
      text.clear();
      make(i, &text);  // outside the lock, into this thread's own string
      {
        std::lock_guard<std::mutex> lock(mu);
        slots[i % ring].text.swap(text);
        slots[i % ring].ready = true;
      }
      made.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (size_t w = 0; w < workers; ++w) pool.emplace_back(work, w);
  auto finish = [&] {
    {
      std::lock_guard<std::mutex> lock(mu);
      stop = true;
    }
    freed.notify_all();
    for (auto& t : pool) t.join();
  };
  try {
    std::string text;
    for (size_t i = 0; i < count; ++i) {
      {
        std::unique_lock<std::mutex> lock(mu);
        made.wait(lock, [&] { return slots[i % ring].ready; });
        text.swap(slots[i % ring].text);
      }
      consume(text);
      {
        std::lock_guard<std::mutex> lock(mu);
        slots[i % ring].text.swap(text);  // the capacity goes back with the slot
        slots[i % ring].ready = false;
        consumed = i + 1;
      }
      freed.notify_all();
    }
  } catch (...) {
    finish();
    throw;
  }
  finish();
}

}  // namespace incal
