// Left only for src/wave/wave_solver.cc, which includes it for
// largest_eigenvalue_tridiagonal: include "wave/tridiagonal_eigenvalue.h"
// there instead and delete this file. (The receiver metrics are in
// common/receiver_metrics.h.)
#pragma once

#include "wave/tridiagonal_eigenvalue.h"
