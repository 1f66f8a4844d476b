// Settings of the wave stage: plain data, parsed from the "Wave" section of a
// parameter file (or filled directly by tests). The fields that an entry
// sets one to one are bound to it (settings_binding.h): their defaults here
// are the declared ones.
#pragma once

#include "common/parameters.h"
#include "common/system.h"
#include "wave/prestress.h"
#include "wave/source_force_table.h"

#include <array>
#include <string>
#include <vector>

namespace cocoa::wave
{
  using Vec3 = std::array<double, 3>;

  struct MeshSettings
  {
    /// "gmsh ball": meshes/ball.geo meshed by gmsh; "built-in ball": deal.II's
    /// balanced ball; "gmsh file": a given .msh/.geo; "cube": the unit-free
    /// cube [0, L]^3 used by verification tests.
    std::string type = "gmsh ball";
    std::string file;            ///< .geo or .msh for "gmsh file"
    std::string shape_file;      ///< .obj or .stl for "shape model"
    std::array<double, 3> ellipsoid_axes = {{88.5, 87, 58}}; ///< [m] semi-axes
    double      radius = 84;     ///< [m] sphere radius (ball types)
    double      element_size = 12; ///< [m] target coarse element size
    double      cube_size = 1;   ///< [m] edge of the cube
    unsigned    cube_subdivisions = 2;
    /// "box" (verification only, not a .prm choice): [0, extents] with
    /// the given cells per direction.
    std::array<double, 3>   box_extents      = {{1, 1, 1}};
    std::array<unsigned, 3> box_subdivisions = {{1, 1, 1}};
    unsigned    global_refinements = 0;
    unsigned    impact_refinements = 0;  ///< extra levels near the impact point
    double      impact_refinement_radius = 30; ///< [m]
    unsigned    surface_boundary_id = 1;
    std::string cache_directory; ///< where generated meshes are kept
  };

  struct MaterialSettings
  {
    /// "constant" or "layered" (a regolith shell over a core).
    std::string model = "constant";
    double      density = 0;     ///< [kg/m^3] (the core's if layered)
    bool        bulk_density = false; ///< density = body mass / mesh volume
    double      p_speed = 100;   ///< [m/s] at the reference frequency
    double      s_speed = 60;    ///< [m/s]
    double      regolith_thickness = 10; ///< [m]
    double      regolith_density = 1500;  ///< [kg/m^3]
    double      regolith_p_speed = 50, regolith_s_speed = 30; ///< [m/s]
  };

  /// Frictional plasticity (Rheology = elastoplastic), Drucker-Prager fitted
  /// to Mohr-Coulomb (wave/plasticity.h), about the self-gravity prestress.
  struct RheologySettings
  {
    bool   plastic            = false; ///< elastic | elastoplastic
    double friction_angle_deg = 33;    ///< phi [deg]
    double cohesion           = 0.5;   ///< c [Pa]
    double dilation_angle_deg = 0;     ///< psi [deg]
    double tensile_strength   = 0.5;   ///< cut-off of the mean stress [Pa]
    double viscous_relaxation_time = 0; ///< Duvaut-Lions tau [s]; 0: rate-independent
    PrestressSettings prestress;
  };

  struct AttenuationSettings
  {
    bool     enabled = false;
    double   Qp = 100, Qs = 50;   ///< [-]
    unsigned mechanisms = 3;
    double   f_min = 0.5, f_max = 50; ///< [Hz] band of constant Q
    double   f_reference = 5;         ///< [Hz] where the wave speeds hold
  };

  struct SourceSettings
  {
    /// "prescribed traction": the force history of the time function;
    /// "projectile contact": the synthetic projectile as a rigid sphere in
    /// Hertzian contact with the patch, so that the force follows from how
    /// the ground yields.
    std::string model = "prescribed traction";
    /// "surface patch" (traction) or "point force".
    std::string type = "surface patch";
    /// Time function: "hertz", "half-sine", "gaussian" or "table".
    std::string time_function = "hertz";
    /// The table's file (Time function = table), relative to the parameter
    /// file; resolved to a path, and its nodes read, by parse_settings.
    std::string force_table_file;
    ForceTable  force_table;
    double      duration = 0.2;   ///< [s] half-sine length; Gaussian: 6 sigma
    double      momentum = 0;     ///< [kg m/s]; 0 = the System's delivered momentum
    double      patch_radius = 0; ///< [m]; 0 = the projectile radius
    /// "radially inward" or a direction vector "x, y, z".
    std::string direction = "radially inward";
    Vec3        direction_vector = {{0, 0, 0}}; ///< that vector, unless radially inward
    Vec3        point = {{0, 0, 0}}; ///< [m] point-force location
    /// Projectile for the Hertz pulse (taken from the System).
    double projectile_mass = 0, projectile_speed = 0, projectile_radius = 0;
    /// f_ke M V^2 / 2 of the System (the energy the synthetic projectile is
    /// meant to leave in the target) [J].
    double residual_energy = 0;
  };

  struct ReceiverSettings
  {
    double              theta_step_deg = 5;  ///< [deg]
    unsigned            n_azimuths = 8;
    double              max_depth = 7;        ///< [m]
    unsigned            n_depths = 3;         ///< 0 ... max_depth
    unsigned            sample_every = 1;     ///< steps
    double              rise_low = 1e-4;      ///< [m/s]
    double              rise_high = 1e-3;     ///< [m/s]
    double              arrival_fraction = 0.05;
    std::vector<double> section_times = {1.0, 2.0}; ///< [s]
    unsigned            section_points = 81;
    double              shaking_threshold = 0; ///< [m/s^2]; 0 = surface gravity
  };

  struct OutputSettings
  {
    double   snapshot_interval = 0.5; ///< [s]; 0 = no snapshots
    unsigned snapshot_subdivisions = 2; ///< 0 = element degree
    /// Simulated time between energy budgets (energy.csv rows) [s]; 0 = at
    /// every receiver sample.
    double energy_interval = 0;
  };

  struct ImplicitSettings
  {
    std::string backend        = "Trilinos"; ///< PETSc or Trilinos
    std::string preconditioner = "ML";       ///< Trilinos: ML or MueLu
    double      tolerance      = 1e-10;
  };

  struct WaveSettings
  {
    MeshSettings     mesh;
    MaterialSettings material;
    RheologySettings rheology;
    AttenuationSettings attenuation;
    SourceSettings   source;
    ReceiverSettings receivers;
    OutputSettings   output;
    unsigned         degree = 4;
    /// Inelastic state at the quadrature points stored as float.
    bool single_precision_state = false;
    double           end_time = 3.0;     ///< [s]
    double           time_step = 0;      ///< [s]; 0 = safety * stable limit
    double           safety_factor = 0.8;
    std::string      scheme = "explicit"; ///< explicit (leapfrog) or implicit (Newmark)
    ImplicitSettings implicit;
    double           progress_interval = 10; ///< [s] of wall time
    double           checkpoint_interval = 0;  ///< [s] simulated; 0 = none
    bool             checkpoint_at_signal = true;
    bool             checkpoint_resume    = true;
    /// Derived from the System.
    double body_radius = 84;
    double body_mass   = 4.83e9;
    double surface_gravity = 0;
    Vec3   impact_direction = {{1, 0, 0}};
  };

  void
  declare_parameters(ParameterHandler &prm);

  /// Read and check the "Wave" section. Throws InputError.
  WaveSettings
  parse_settings(const Parameters &p, const System &system);
} // namespace cocoa::wave
