#include "wave/tridiagonal_eigenvalue.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cocoa::wave
{
  double
  largest_eigenvalue_tridiagonal(const std::vector<double> &alpha, const std::vector<double> &beta)
  {
    const std::size_t n = alpha.size();
    if (n == 0)
      return std::numeric_limits<double>::quiet_NaN();
    // Gershgorin bounds.
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (std::size_t i = 0; i < n; ++i)
      {
        const double r =
          (i > 0 ? std::abs(beta[i - 1]) : 0.0) + (i + 1 < n ? std::abs(beta[i]) : 0.0);
        lo = std::min(lo, alpha[i] - r);
        hi = std::max(hi, alpha[i] + r);
      }
    // Number of eigenvalues below x (Sturm sequence).
    auto count_below = [&](double x) {
      std::size_t count = 0;
      double      d     = 1;
      for (std::size_t i = 0; i < n; ++i)
        {
          const double b2 = i > 0 ? beta[i - 1] * beta[i - 1] : 0.0;
          d               = alpha[i] - x - (i > 0 ? b2 / d : 0.0);
          if (d == 0)
            d = 1e-300;
          if (d < 0)
            ++count;
        }
      return count;
    };
    for (int it = 0; it < 200 && hi - lo > 1e-14 * std::max(std::abs(hi), 1e-300); ++it)
      {
        const double mid = 0.5 * (lo + hi);
        if (count_below(mid) == n)
          hi = mid;
        else
          lo = mid;
      }
    return 0.5 * (lo + hi);
  }
} // namespace cocoa::wave
