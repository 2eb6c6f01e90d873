// Text made in blocks on several threads and consumed in order: stations.csv
// and `incal apply`'s output are formatted on every core while one thread
// writes (and hashes) what is ready.
#ifndef INCAL_ORDERED_BLOCKS_H_
#define INCAL_ORDERED_BLOCKS_H_

#include <cstddef>
#include <functional>
#include <string>

namespace incal {

// Calls make(i, &text) for every i in [0, count) on `threads` worker
// threads (worker w takes i = w, w + threads, ...; text arrives empty, with
// the capacity of an earlier block), and consume(text) for each on the
// calling thread in index order. The workers keep going while at most
// `ahead` blocks per worker wait to be consumed, so they rarely sleep: short
// bursts of work cost more than they gain on a virtual machine, whose idle
// cores take long to wake. make must not throw; an exception from consume
// stops the workers and is rethrown. threads <= 1: all on the calling thread.
void OrderedBlocks(int threads, size_t count, size_t ahead, const std::function<void(size_t, std::string*)>& make,
                   const std::function<void(const std::string&)>& consume);

}  // namespace incal

#endif  // INCAL_ORDERED_BLOCKS_H_
