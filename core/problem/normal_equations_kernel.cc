#include "problem/normal_equations_kernel.h"

#include <immintrin.h>

#include <cstring>

namespace incal {
namespace internal {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Fixed sizes the compiler unrolls and vectorises (two products at a time
// with the baseline's SSE2). The full outer product is faster here than a
// lower-triangle one: variable-length column tails defeat vectorisation
// (measured: 150 vs 240 ns per station).
template <int N>
void AccumulateFixed(const double* J, const double* r, size_t rows, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  Eigen::Matrix<double, N, N> a = A;
  Eigen::Matrix<double, N, 1> g = b;
  for (size_t i = 0; i < rows; ++i) {
    const Eigen::Map<const Eigen::Matrix<double, N, 1>> row(J + i * N);
    a.noalias() += row * row.transpose();
    g.noalias() += row * r[i];
  }
  A = a;
  b = g;
}

// The same with AVX2, four products at a time: each element is still
// a(k, c) + row(k) * row(c), row after row, as a separate multiply and add
// (what the portable version computes), so the bits do not depend on the
// CPU. The loops are turned around to keep sums in registers: for a group of
// up to four columns c, every row's products are added to 4 x V running
// sums, instead of loading and storing all of A once per row.
template <int N, int C>
__attribute__((target("avx2"), always_inline)) inline void ColumnsAvx2(const double* J, size_t rows, int c0,
                                                                        double* a) {
  constexpr int V = (N + 3) / 4, W = 4 * V;
  const __m256i tail = _mm256_set_epi64x(N % 4 > 3 ? -1 : 0, N % 4 > 2 ? -1 : 0, N % 4 > 1 ? -1 : 0, -1);
  __m256d sum[C][V];
  for (int c = 0; c < C; ++c)
    for (int v = 0; v < V; ++v) sum[c][v] = _mm256_load_pd(a + (c0 + c) * W + 4 * v);
  for (size_t i = 0; i < rows; ++i) {
    const double* row = J + i * N;
    __m256d x[V];
    for (int v = 0; v < V; ++v)
      x[v] = 4 * v + 4 <= N ? _mm256_loadu_pd(row + 4 * v) : _mm256_maskload_pd(row + 4 * v, tail);  // zeros beyond N
    for (int c = 0; c < C; ++c) {
      const __m256d rc = _mm256_broadcast_sd(row + c0 + c);
      for (int v = 0; v < V; ++v) sum[c][v] = _mm256_add_pd(sum[c][v], _mm256_mul_pd(x[v], rc));
    }
  }
  for (int c = 0; c < C; ++c)
    for (int v = 0; v < V; ++v) _mm256_store_pd(a + (c0 + c) * W + 4 * v, sum[c][v]);
}

template <int N>
__attribute__((target("avx2"))) void AccumulateFixedAvx2(const double* J, const double* r, size_t rows,
                                                          Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  constexpr int V = (N + 3) / 4, W = 4 * V;
  constexpr int C = V == 1 ? 4 : V == 2 ? 4 : 3;  // columns per pass: C x V sums within 16 registers
  alignas(32) double a[N * W] = {};
  for (int c = 0; c < N; ++c) std::memcpy(a + c * W, A.data() + c * N, N * sizeof(double));
  constexpr int whole = N / C * C;
  for (int c0 = 0; c0 < whole; c0 += C) ColumnsAvx2<N, C>(J, rows, c0, a);
  if constexpr (whole < N) ColumnsAvx2<N, N - whole>(J, rows, whole, a);
  for (int c = 0; c < N; ++c) std::memcpy(A.data() + c * N, a + c * W, N * sizeof(double));
  // b: the products row(k) * r(i), row after row (scalar: a small share).
  for (size_t i = 0; i < rows; ++i)
    for (int k = 0; k < N; ++k) b[k] += J[i * N + k] * r[i];
}

void AccumulateDynamic(const double* J, const double* r, size_t rows, size_t nc, Eigen::MatrixXd& A,
                       Eigen::VectorXd& b) {
  Eigen::Map<const RowMatrix> Jm(J, rows, nc);
  Eigen::Map<const Eigen::VectorXd> rv(r, rows);
  A.selfadjointView<Eigen::Lower>().rankUpdate(Jm.transpose());
  A.triangularView<Eigen::StrictlyUpper>() = A.transpose();
  b.noalias() += Jm.transpose() * rv;
}

#define INCAL_SIZES(X) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11) X(12) X(13) X(14) X(15) X(16)

template <bool kAvx2>
void BySize(const double* J, const double* r, size_t rows, size_t nc, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  switch (nc) {
#define INCAL_CASE(N)                                                     \
  case N:                                                                 \
    if constexpr (kAvx2) return AccumulateFixedAvx2<N>(J, r, rows, A, b); \
    else return AccumulateFixed<N>(J, r, rows, A, b);
    INCAL_SIZES(INCAL_CASE)
#undef INCAL_CASE
    default: return AccumulateDynamic(J, r, rows, nc, A, b);
  }
}

}  // namespace

void AccumulateNormalEquationsPortable(const double* J, const double* r, size_t rows, size_t nc, Eigen::MatrixXd& A,
                                       Eigen::VectorXd& b) {
  BySize<false>(J, r, rows, nc, A, b);
}

bool NormalEquationsUseAvx2() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}

void AccumulateNormalEquations(const double* J, const double* r, size_t rows, size_t nc, Eigen::MatrixXd& A,
                               Eigen::VectorXd& b) {
  if (NormalEquationsUseAvx2()) return BySize<true>(J, r, rows, nc, A, b);
  BySize<false>(J, r, rows, nc, A, b);
}

}  // namespace internal
}  // namespace incal
