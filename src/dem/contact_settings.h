// The contact model chosen in the .prm, as plain numbers.
#pragma once

#include "dem/cohesion_law.h"
#include "dem/contact_law.h"

namespace cocoa::dem
{
  struct ContactSettings
  {
    ContactLawType law = ContactLawType::hertz_viscoelastic;
    // Viscoelastic Hertz (grain material)
    double young   = 1e10; ///< Y [Pa]
    double poisson = 0.3;  ///< nu [-]
    double damping = 2e-7; ///< A [s]
    // Linear spring-dashpot
    double normal_stiffness = 1e4; ///< k_n [N/m]
    double restitution      = 0.3; ///< e [-]
    double stiffness_ratio  = 0.2857142857; ///< k_t / k_n [-] (2/7 as declared)
    // Tangential and rolling
    double friction           = 0.6; ///< mu [-]
    double tangential_damping = 0;   ///< eta_t / eta_n [-]
    double rolling_friction   = 0;   ///< mu_r [-]
    bool   rotation           = true;
    // Walls (floor, lateral walls, lid)
    double wall_young    = 5e9;  ///< [Pa]
    double wall_poisson  = 0.3;  ///< [-]
    double wall_damping  = 0;    ///< A of grain-wall contacts [s]
    double wall_friction = 0.6;  ///< [-]
    // Van der Waals cohesion of grain-grain and grain-wall contacts (off by
    // default)
    CohesionSettings cohesion;
  };
} // namespace cocoa::dem
