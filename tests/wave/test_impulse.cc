// Verification 4: the applied impulse equals the prescribed momentum to
// 1e-10 relative for every time function, and the body's total linear
// momentum after the pulse equals it to 1e-6, with the patch source on a
// curved gmsh mesh with hanging nodes near the impact point.
#include "wave/wave_solver.h"
#include "wave_test_settings.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace cocoa::wave;

TEST(Impulse, MomentumDeliveredExactly)
{
  for (const char *tf : {"hertz", "half-sine", "gaussian"})
    {
      WaveSettings s         = small_ball_settings();
      s.source.time_function = tf;
      s.source.duration      = 0.2;
      s.source.momentum      = 3.63e6;
      s.end_time                    = 0.3;
      WaveSolver solver(s, MPI_COMM_WORLD, "impulse_mesh", false);
      solver.setup();
      const RunSummary r = solver.run(nullptr);
      double           along = 0, p_along = 0, across = 0;
      for (unsigned d = 0; d < 3; ++d)
        {
          along -= r.impulse[d] * s.impact_direction[d];
          p_along -= r.momentum[d] * s.impact_direction[d];
        }
      across = std::hypot(r.impulse[1], r.impulse[0] * std::sin(-20 * M_PI / 180) -
                                          r.impulse[2] * std::cos(-20 * M_PI / 180));
      if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        std::cout << tf << ": impulse " << along << " kg m/s (error "
                  << along / s.source.momentum - 1 << "), momentum after the pulse "
                  << p_along << " (error " << p_along / along - 1 << "), transverse "
                  << across << std::endl;
      EXPECT_NEAR(along / s.source.momentum, 1.0, 1e-10) << tf;
      EXPECT_LT(across / s.source.momentum, 1e-10) << tf;
      EXPECT_NEAR(p_along / along, 1.0, 1e-6) << tf;
    }
}
