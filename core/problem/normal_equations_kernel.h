// The inner loop of the normal equations (internal header): A += J^T J and
// b += J^T r over a block of Jacobian rows.
#ifndef INCAL_CORE_SRC_NORMAL_EQUATIONS_KERNEL_H_
#define INCAL_CORE_SRC_NORMAL_EQUATIONS_KERNEL_H_

#include <cstddef>

#include <Eigen/Core>

namespace incal {
namespace internal {

// `rows` rows of `nc` columns (row-major J). With AVX2 at run time, four
// products at a time instead of two; the same products and sums in the same
// order (no fused multiply-add), so the same bits on any x86-64.
void AccumulateNormalEquations(const double* J, const double* r, size_t rows, size_t nc, Eigen::MatrixXd& A,
                               Eigen::VectorXd& b);

// The portable version alone (for the test that both give the same bits).
void AccumulateNormalEquationsPortable(const double* J, const double* r, size_t rows, size_t nc, Eigen::MatrixXd& A,
                                       Eigen::VectorXd& b);

// Whether AccumulateNormalEquations takes the AVX2 path on this CPU.
bool NormalEquationsUseAvx2();

}  // namespace internal
}  // namespace incal

#endif  // INCAL_CORE_SRC_NORMAL_EQUATIONS_KERNEL_H_
