#pragma once
// Rows shared by the LP/MILP models of cbc.cpp and global.cpp (private; includes Coin headers, so
// only those two translation units include it).

#include <CoinPackedMatrix.hpp>

#include <cstddef>
#include <vector>

namespace twtlkit::alloc {

/// Appends constraint (3c), Σ_k P[i][k] = 1, for each of `robots` rows of `cols` = K+1 variables
/// laid out row-major (variable i·cols + k).
inline void append_simplex_rows(CoinPackedMatrix& matrix, std::vector<double>& row_lo,
                                std::vector<double>& row_hi, std::size_t robots, std::size_t cols) {
  std::vector<int> idx(cols);
  const std::vector<double> val(cols, 1.0);
  for (std::size_t i = 0; i < robots; ++i) {
    for (std::size_t k = 0; k < cols; ++k) idx[k] = static_cast<int>(i * cols + k);
    matrix.appendRow(static_cast<int>(cols), idx.data(), val.data());
    row_lo.push_back(1.0);
    row_hi.push_back(1.0);
  }
}

}  // namespace twtlkit::alloc
