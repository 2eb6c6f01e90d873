#include "problem/objective.h"

#include "incal/plugin_abi.h"

namespace incal {

size_t GroupColumns(const ResidualGroup& g, const ModelBatch& b) {
  return (g.triads & INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY) ? b.cols_g : 0) +
         (g.triads & INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC) ? b.cols_b : 0) + g.reference_columns.size();
}

}  // namespace incal
