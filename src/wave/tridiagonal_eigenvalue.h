// The largest eigenvalue of a symmetric tridiagonal matrix: the Lanczos
// estimate of the largest eigenvalue of M^-1 K behind the stable time step.
#pragma once

#include <vector>

namespace cocoa::wave
{
  /// Largest eigenvalue of the symmetric tridiagonal matrix with diagonal
  /// @p alpha and off-diagonal @p beta (size alpha.size() - 1), by Sturm
  /// sequence bisection to relative accuracy 1e-14.
  double
  largest_eigenvalue_tridiagonal(const std::vector<double> &alpha, const std::vector<double> &beta);
} // namespace cocoa::wave
