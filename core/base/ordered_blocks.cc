#include "base/ordered_blocks.h"

namespace incal {

void OrderedBlocks(int threads, size_t count, size_t ahead, const std::function<void(size_t, std::string*)>& make,
                   const std::function<void(const std::string&)>& consume) {
  struct Block {
    size_t index = 0;
    std::string text;
  };
  size_t next = 0;
  OrderedPipeline<Block>(
      static_cast<int>(std::min<size_t>(static_cast<size_t>(std::max(threads, 1)), std::max<size_t>(count, 1))), ahead,
      [&](Block* b) {
        if (next == count) return false;
        b->index = next++;
        return true;
      },
      [&](Block* b) {
        b->text.clear();
        make(b->index, &b->text);
      },
      [&](Block* b) { consume(b->text); });
}

}  // namespace incal
