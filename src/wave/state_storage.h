// Storage of the inelastic state at the quadrature points in double or single
// precision, loaded into and stored from VectorizedArray<double> lane by lane
// block (the arithmetic stays in double). Single precision halves the state's
// memory and memory traffic, which dominate the cost of the inelastic step;
// the conversions are the CPU's (round to nearest), so results stay
// deterministic and independent of the partition.
#pragma once

#include <deal.II/base/vectorization.h>

#include <type_traits>

#if defined(__AVX__)
#  include <immintrin.h>
#endif

namespace cocoa::wave
{
  /// The VA::size() values at @p p (stored as S) as one vectorized double.
  template <typename VA, typename S>
  inline VA
  load_lanes(const S *p)
  {
    VA x;
    if constexpr (std::is_same_v<S, double>)
      x.load(p);
    else
      {
        static_assert(std::is_same_v<S, float>, "state storage is double or float");
#if defined(__AVX512F__)
        if constexpr (VA::size() == 8)
          {
            // (the zero-masked forms: GCC 12 warns of the plain ones'
            // undefined pass-through operand)
            x.data = _mm512_maskz_cvtps_pd(0xFF, _mm256_loadu_ps(p));
            return x;
          }
#endif
#if defined(__AVX__)
        if constexpr (VA::size() == 4)
          {
            x.data = _mm256_cvtps_pd(_mm_loadu_ps(p));
            return x;
          }
#endif
        for (unsigned l = 0; l < VA::size(); ++l)
          x[l] = p[l];
      }
    return x;
  }

  /// Store the lanes of @p x at @p p as S (rounded to nearest for float).
  template <typename VA, typename S>
  inline void
  store_lanes(S *p, const VA &x)
  {
    if constexpr (std::is_same_v<S, double>)
      x.store(p);
    else
      {
        static_assert(std::is_same_v<S, float>, "state storage is double or float");
#if defined(__AVX512F__)
        if constexpr (VA::size() == 8)
          {
            _mm256_storeu_ps(p, _mm512_maskz_cvtpd_ps(0xFF, x.data));
            return;
          }
#endif
#if defined(__AVX__)
        if constexpr (VA::size() == 4)
          {
            _mm_storeu_ps(p, _mm256_cvtpd_ps(x.data));
            return;
          }
#endif
        for (unsigned l = 0; l < VA::size(); ++l)
          p[l] = static_cast<S>(x[l]);
      }
  }
} // namespace cocoa::wave
