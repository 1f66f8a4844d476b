#include "coupling/ejecta_settings.h"

#include "coupling/crater_zone.h"
#include "coupling/dem_members.h"
#include "dispersion/size_law.h"

namespace cocoa::coupling
{
  namespace
  {
    const std::string C = "Coupling/";
  }

  void
  declare_ejecta_settings(ParameterHandler &prm)
  {
    using namespace Patterns;
    cocoa::declare(prm, C + "Ejecta/Floor bins", "results/floor/floor_bins.csv", Anything(), "path",
                   "floor_bins.csv of the floor stage (the pipeline sets it).");
    cocoa::declare(prm, C + "Ejecta/DEM directory", "results/dem", Anything(), "path",
                   "Folder holding one DEM run per bin, named as the floor tables "
                   "(the pipeline sets it).");
    cocoa::declare(prm, C + "Regolith/Layer thickness", "0.1", Double(0), "m",
                   "Thickness of the loose regolith layer over the shaken surface "
                   "(PHYSICS.md section 4).");
    cocoa::declare(prm, C + "Regolith/Grain density", "3000", Double(0), "kg/m^3",
                   "Density of the regolith grains (also the DEM boxes' grain density).");
    cocoa::declare(prm, C + "Regolith/Porosity", "0.5", Double(0, 1), "-",
                   "Porosity of the regolith layer: its mass per area is thickness x "
                   "grain density x (1 - porosity).");
    cocoa::declare(prm, C + "Ejecta/Number of macro-particles", "4000", Integer(1), "-",
                   "Target number of macro-particles of ejecta.h5, shared over the bins "
                   "in proportion to their lofted mass.");
    cocoa::declare(prm, C + "Ejecta/Minimum per bin", "20", Integer(1), "-",
                   "At least this many macro-particles for every bin that lofts mass.");
    cocoa::declare(prm, C + "Ejecta/Minimum radius", "1e-6", Double(0), "m",
                   "Smallest grain radius of the lofted regolith (PHYSICS.md section 5).");
    cocoa::declare(prm, C + "Ejecta/Maximum radius", "1e-2", Double(0), "m",
                   "Largest grain radius of the lofted regolith.");
    dispersion::declare_size_law(prm, C + "Ejecta", -3.5);
    cocoa::declare(prm, C + "Cohesion/Enabled", "true", Bool(), "-",
                   "Van der Waals cohesion holds the grains smaller than s_c on the floor "
                   "(F_c = A S^2 s / (48 Omega^2) against m (a_in - g), a_in the bin's peak "
                   "inward floor acceleration; Scheeres et al. 2010): they are not lofted. "
                   "The launch velocities of the others do not depend on size.");
    cocoa::declare(prm, C + "Cohesion/Hamaker constant", "4.3e-20", Double(0), "J",
                   "A of the van der Waals force (lunar regolith, Perko et al. 2001, as used "
                   "by Scheeres et al. 2010).");
    cocoa::declare(prm, C + "Cohesion/Cleanliness", "0.1", Double(0, 1), "-",
                   "Cleanliness ratio S (1: clean surfaces in vacuum; adsorbed layers lower "
                   "it; Perko et al. 2001). 0.1 is assumed here, not measured for Dimorphos.");
    cocoa::declare(prm, C + "Cohesion/Interatomic distance", "1.5e-10", Double(0), "m",
                   "Omega, the gap between clean surfaces in contact.");
    const std::string K = C + "Crater ejecta/";
    cocoa::declare(prm, K + "Mass", "0", Double(0), "kg",
                   "Mass of the crater ejecta, a population of its own (population 1 of "
                   "ejecta.h5) propagated with the lofted dust; 0: none.");
    cocoa::declare(prm, K + "Number of macro-particles", "2000", Integer(1), "-",
                   "Macro-particles of the crater ejecta.");
    cocoa::declare(prm, K + "Minimum speed", "0.1", Double(0), "m/s",
                   "Slowest crater ejecta (from the rim).");
    cocoa::declare(prm, K + "Maximum speed", "500", Double(0), "m/s",
                   "Fastest crater ejecta counted (near the impact point).");
    cocoa::declare(prm, K + "Scaling exponent mu", "0.4", Double(0, 1), "-",
                   "mu of the crater scaling M(>v) ~ v^(-3 mu) (Housen & Holsapple 2011: "
                   "0.41 for sand, weakly cemented targets).");
    cocoa::declare(prm, K + "Cone half-angle", "62.5", Double(0, 90), "deg",
                   "Half-angle of the ejecta cone about the impact site's normal (DART: "
                   "opening angle 125 +/- 10 deg, Li et al. 2023).");
    declare_crater_radius(prm); // launch points lie within the crater
    declare_seeds_per_bin(prm); // the members to combine
    cocoa::declare(prm, K + "Seed", "20220927", Integer(0), "-",
                   "Seed of the crater ejecta's macro-particles.");
    cocoa::declare(prm, C + "Ejecta/Seed", "20220926", Integer(0), "-",
                   "Seed of the launch points, azimuths and sizes of the macro-particles.");
    cocoa::declare(prm, C + "Ejecta/Include surface rotation", "true", Bool(), "-",
                   "Add the surface's velocity omega x r of Dimorphos' synchronous rotation "
                   "(at most 0.012 m/s) to the launch velocities (ejecta.h5 is "
                   "non-rotating).");
  }

  EjectaStageSettings
  parse_ejecta_settings(const Parameters &p)
  {
    EjectaStageSettings s;
    s.floor_bins         = p.get(C + "Ejecta/Floor bins");
    s.dem_directory      = p.get(C + "Ejecta/DEM directory");
    s.layer.thickness    = p.positive(C + "Regolith/Layer thickness");
    s.layer.density      = p.positive(C + "Regolith/Grain density");
    s.layer.porosity     = p.in_open_interval(C + "Regolith/Porosity", 0, 1, "a porosity");
    s.ejecta.n_particles = p.get_integer(C + "Ejecta/Number of macro-particles");
    s.ejecta.min_per_bin = p.get_integer(C + "Ejecta/Minimum per bin");
    const double lo      = p.positive(C + "Ejecta/Minimum radius");
    const double hi      = p.positive(C + "Ejecta/Maximum radius");
    if (hi < lo)
      throw p.error(C + "Ejecta/Maximum radius", "must not be below 'Minimum radius'.");
    s.ejecta.law           = dispersion::parse_size_law(p, C + "Ejecta", lo, hi);
    s.cohesion.enabled     = p.get_bool(C + "Cohesion/Enabled");
    s.cohesion.hamaker     = p.positive(C + "Cohesion/Hamaker constant");
    s.cohesion.cleanliness = p.get_double(C + "Cohesion/Cleanliness");
    if (!(s.cohesion.cleanliness > 0 && s.cohesion.cleanliness <= 1))
      throw p.error(C + "Cohesion/Cleanliness", "a cleanliness ratio must lie in (0, 1].");
    s.cohesion.interatomic_distance = p.positive(C + "Cohesion/Interatomic distance");
    const std::string K             = C + "Crater ejecta/";
    s.crater.mass                   = p.non_negative(K + "Mass");
    s.crater.n_particles            = p.get_integer(K + "Number of macro-particles");
    s.crater.speed_min              = p.positive(K + "Minimum speed");
    s.crater.speed_max              = p.positive(K + "Maximum speed");
    if (!(s.crater.speed_max > s.crater.speed_min))
      throw p.error(K + "Maximum speed", "must exceed the minimum speed.");
    s.crater.mu                  = p.in_open_interval(K + "Scaling exponent mu", 0, 1, "mu");
    s.crater.cone_half_angle_deg = p.in_open_interval(K + "Cone half-angle", 0, 90, "a half-angle");
    s.crater.source_radius       = crater_radius(p);
    s.crater.seed                = p.get_integer(K + "Seed");
    s.ejecta.seed                = p.get_integer(C + "Ejecta/Seed");
    s.ejecta.surface_rotation    = p.get_bool(C + "Ejecta/Include surface rotation");
    s.seeds                      = seeds_per_bin(p);
    return s;
  }
} // namespace cocoa::coupling
