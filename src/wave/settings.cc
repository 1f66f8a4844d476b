#include "wave/settings.h"

#include "common/constants.h"
#include "common/error.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cocoa::wave
{
  void
  declare_parameters(ParameterHandler &prm)
  {
    using namespace Patterns;
    auto d = [&](const std::string &path, const std::string &def,
                 const PatternBase &pattern, const std::string &unit,
                 const std::string &doc) {
      cocoa::declare(prm, "Wave/" + path, def, pattern, unit, doc);
    };
    d("Discretization/Degree", "4", Integer(1, 4), "-",
      "Polynomial degree k of the FE_Q(k) spectral elements (Gauss-Lobatto "
      "nodes and quadrature, so the mass matrix is diagonal).");
    d("Discretization/State precision", "double", Selection("double|single"), "-",
      "Storage precision of the inelastic state at the quadrature points (previous "
      "elastic strain, plastic strain, attenuation memory variables); the arithmetic "
      "stays double. single halves the state's memory and memory traffic, which "
      "dominate the cost of the inelastic step; the energy budget then closes to the "
      "float rounding of the state (about 1e-7 relative per step) instead of "
      "round-off. No effect on the elastic rheology without attenuation.");

    d("Time stepping/End time", "3", Double(0), "s",
      "Simulated time after the impact.");
    d("Time stepping/Time step", "0", Double(0), "s",
      "Leapfrog time step; 0 = Safety factor times the stability limit "
      "2/sqrt(lambda_max(M^-1 K)), which cocoa computes from the mesh and "
      "material. A step above that product is refused.");
    d("Time stepping/Safety factor", "0.8", Double(0.01, 1), "-",
      "Fraction of the leapfrog stability limit used (and allowed) as the "
      "time step.");
    d("Time stepping/Scheme", "explicit", Selection("explicit|implicit"), "-",
      "explicit: central differences (leapfrog) with the diagonal mass, at "
      "most the stable step; implicit: Newmark average acceleration "
      "(unconditionally stable) with CG + AMG on assembled matrices, for long, "
      "slow loads (elastic only; assembly is costly above degree 2).");
    d("Time stepping/Implicit/Backend", "Trilinos", Selection("PETSc|Trilinos"), "-",
      "Linear algebra of the implicit scheme: PETSc (CG + hypre BoomerAMG) or "
      "Trilinos (CG + ML or MueLu).");
    d("Time stepping/Implicit/Preconditioner", "ML", Selection("ML|MueLu"), "-",
      "Trilinos' algebraic multigrid (PETSc always uses BoomerAMG). Debian's "
      "deal.II 9.4 has ML but not MueLu.");
    d("Time stepping/Implicit/Tolerance", "1e-10", Double(0), "-",
      "Relative residual at which CG stops in each implicit step.");
    d("Time stepping/Progress interval", "10", Double(0), "s",
      "Wall time between progress lines.");
    d("Checkpoint/Interval", "0", Double(0), "s",
      "Simulated time between checkpoints (0: none): the displacement, velocity (and "
      "the implicit scheme's acceleration), memory variables, plastic state, projectile, "
      "receiver "
      "histories and energy tally after a whole step, in the output directory "
      "(wave_checkpoint.h5 and one wave_checkpoint.stepN.rankK.h5 per rank; removed when "
      "the run completes). A restart on the same number of ranks continues bit for bit; "
      "on another number, each rank takes its cells and receivers from every rank's file "
      "and the results equal an uninterrupted run's on that number to round-off.");
    d("Checkpoint/At signal", "true", Bool(), "-",
      "At SIGTERM or SIGINT (a batch system's time limit, Ctrl-C), write a checkpoint "
      "after the current step and stop (exit code 143 or 130); false: stop without one "
      "(a rerun continues from the last periodic checkpoint, if any).");
    d("Checkpoint/Resume", "true", Bool(), "-",
      "If the output directory holds a checkpoint of this same run (same parameters "
      "and inputs; any number of ranks), continue from it.");

    d("Mesh/Type", "gmsh ball",
      Selection("gmsh ball|built-in ball|gmsh ellipsoid|shape model|gmsh file|cube"), "-",
      "gmsh ball: meshes/ball.geo (transfinite cubed-sphere, all hexahedra) "
      "meshed by gmsh at the given element size; built-in ball: deal.II's "
      "balanced ball; gmsh ellipsoid: the ball mesh stretched to the triaxial "
      "'Ellipsoid extents', with a curved surface; shape model: the closed "
      "triangulated surface in 'Shape file' (OBJ or STL) filled with hexahedra "
      "by gmsh (meshes/shape_model.geo); gmsh file: the .geo or .msh in 'File'; "
      "cube: [0, L]^3 (verification only).");
    d("Mesh/Ellipsoid extents", "177, 174, 116", Anything(), "m",
      "Full extents along x, y, z of the triaxial ellipsoid (pre-impact "
      "Dimorphos: 177 x 174 x 116 m).");
    d("Mesh/Shape file", "", Anything(), "path",
      "Shape model for Type = shape model: a closed, star-shaped triangulated "
      "surface (.obj or .stl) in metres, in the body frame. Relative paths are "
      "relative to the parameter file.");
    d("Mesh/File", "", Anything(), "path",
      "Mesh for Type = gmsh file: a .msh (gmsh 2.2 or 4 format) or a .geo "
      "meshed by gmsh. Relative paths are relative to the parameter file.");
    d("Mesh/Element size", "12", Double(0), "m",
      "Target size of the coarse hexahedra generated by gmsh.");
    d("Mesh/Global refinements", "0", Integer(0, 8), "-",
      "Uniform refinements of the coarse mesh.");
    d("Mesh/Impact refinement levels", "0", Integer(0, 6), "-",
      "Extra refinement levels (hanging nodes) of cells near the impact point.");
    d("Mesh/Impact refinement radius", "30", Double(0), "m",
      "Cells whose centre lies within this distance of the impact point get "
      "the extra levels (the radius halves with each level).");
    d("Mesh/Surface boundary id", "1", Integer(0, 255), "-",
      "Boundary id of the free surface (gmsh: the tag of its Physical "
      "Surface). Every boundary face must carry it.");
    d("Mesh/Cache directory", "", Anything(), "path",
      "Where meshes generated by gmsh are kept, named by a hash of the .geo "
      "and its parameters; empty = the output directory.");
    d("Mesh/Cube size", "1", Double(0), "m", "Edge length of the cube mesh.");
    d("Mesh/Cube subdivisions", "2", Integer(1, 256), "-",
      "Cells per edge of the cube mesh.");

    d("Material/Model", "constant", Selection("constant|layered"), "-",
      "constant: one homogeneous material; layered: a regolith shell over a "
      "stiffer core.");
    d("Material/Density", "bulk", Anything(), "kg/m^3",
      "Density, or 'bulk' for Dimorphos' bulk density (mass / volume).");
    d("Material/Elastic parameters", "wave speeds",
      Selection("wave speeds|moduli"), "-",
      "Whether P speed and S speed, or Young's modulus and Poisson ratio, "
      "define the material.");
    d("Material/P speed", "100", Double(), "m/s", "Compressional wave speed.");
    d("Material/S speed", "60", Double(), "m/s", "Shear wave speed.");
    d("Material/Young's modulus", "1.7e7", Double(), "Pa",
      "Young's modulus E (Elastic parameters = moduli).");
    d("Material/Poisson ratio", "0.22", Double(), "-",
      "Poisson ratio nu, in (-1, 0.5) (Elastic parameters = moduli).");

    d("Material/Regolith/Thickness", "10", Double(0), "m",
      "Model = layered: thickness of the regolith shell, measured from the "
      "local surface; below it the core has Density, P speed and S speed.");
    d("Material/Regolith/Density", "1500", Double(), "kg/m^3",
      "Model = layered: density of the regolith shell.");
    d("Material/Regolith/P speed", "50", Double(), "m/s",
      "Model = layered: P speed in the regolith shell.");
    d("Material/Regolith/S speed", "30", Double(), "m/s",
      "Model = layered: S speed in the regolith shell.");

    d("Material/Rheology", "elastic", Selection("elastic|elastoplastic"), "-",
      "elastic: linear (visco)elastic; elastoplastic: frictional plasticity "
      "(Drucker-Prager fitted to Mohr-Coulomb's compressive meridian, tension "
      "cut-off on the mean stress, perfectly plastic, return mapping at the "
      "quadrature points) about the self-gravity prestress. Combines with "
      "Attenuation. Explicit scheme only.");
    d("Material/Plasticity/Friction angle", "33", Double(), "deg",
      "Mohr-Coulomb friction angle phi, in (0, 90) deg (Dimorphos: 32.7 +/- "
      "2.5 deg from boulder shapes, Robin et al. 2024, Nat. Commun. 15, 6203).");
    d("Material/Plasticity/Cohesion", "0.5", Double(), "Pa",
      "Mohr-Coulomb cohesion c >= 0 (Dimorphos: surface cohesion < 0.9 Pa, "
      "Barnouin et al. 2024, Nat. Commun. 15, 6202; 'less than a few Pa', "
      "Raducan et al. 2024, Nat. Astron. 8, 445).");
    d("Material/Plasticity/Dilation angle", "0", Double(), "deg",
      "Dilation angle psi of the plastic potential, 0 <= psi <= phi (0: "
      "plastic flow without volume change; psi = phi: associated flow).");
    d("Material/Plasticity/Tensile strength", "0.5", Double(), "Pa",
      "Largest mean stress (tension positive) the material carries; capped at "
      "the cone's apex c cot(phi).");
    d("Material/Prestress/Model", "lithostatic",
      Selection("lithostatic|elastic sphere|none"), "-",
      "Stress of the self-gravitating body at rest, seen by the yield "
      "criterion (the wave is the perturbation about it): lithostatic: the "
      "overburden pressure p(r) = int rho g dr (homogeneous sphere: (2 pi / 3) "
      "G rho^2 (R^2 - r^2)) times (K0 I + (1 - K0) e_r e_r); elastic sphere: "
      "Love's solution for a homogeneous elastic self-gravitating sphere; "
      "none. For non-spherical bodies the surface radius along the ray "
      "replaces R (an approximation, doc/wave.md).");
    d("Material/Prestress/Lateral stress ratio", "1", Double(), "-",
      "K0: horizontal over vertical (radial) prestress of the lithostatic "
      "model; 1 = isotropic.");

    d("Attenuation/Model", "none", Selection("none|constant Q"), "-",
      "none: elastic; constant Q: N standard linear solids per modulus "
      "(generalized Maxwell body) fitted to constant Qp and Qs over the band.");
    d("Attenuation/Qp", "100", Double(), "-", "Quality factor of P waves.");
    d("Attenuation/Qs", "50", Double(), "-", "Quality factor of S waves (= Q_mu).");
    d("Attenuation/Mechanisms", "3", Integer(1, 8), "-",
      "Number N of relaxation mechanisms (standard linear solids).");
    d("Attenuation/Band minimum frequency", "0.5", Double(0), "Hz",
      "Lower end of the band over which Q is constant.");
    d("Attenuation/Band maximum frequency", "50", Double(0), "Hz",
      "Upper end of the band over which Q is constant.");
    d("Attenuation/Reference frequency", "5", Double(0), "Hz",
      "Frequency at which the P and S speeds of the material hold (the "
      "medium is dispersive).");

    d("Source/Model", "prescribed traction",
      Selection("prescribed traction|projectile contact"), "-",
      "prescribed traction: the patch force follows the time function, scaled "
      "to the momentum; projectile contact: the synthetic projectile (mass and "
      "speed of System/Projectile) as a rigid sphere in Hertzian contact with "
      "the patch, F = (4/3) E* sqrt(r) delta^(3/2) with delta its approach "
      "to the patch-averaged surface displacement and E* the surface's plane "
      "modulus, so that the momentum and energy it delivers follow from how "
      "the ground yields (surface patch only).");
    d("Source/Type", "surface patch", Selection("surface patch|point force"),
      "-",
      "surface patch: a traction over a circular patch around the impact "
      "point; point force: a force at 'Point' (verification).");
    d("Source/Time function", "hertz", Selection("hertz|half-sine|gaussian"),
      "-",
      "hertz: the Hertzian contact pulse of the synthetic projectile on the "
      "body's material (shape and duration; scaled to the momentum); "
      "half-sine or gaussian of the given duration.");
    d("Source/Duration", "0.2", Double(0), "s",
      "Length of the half-sine; for the Gaussian, 6 standard deviations.");
    d("Source/Momentum", "0", Double(0), "kg m/s",
      "Time integral of the applied force; 0 = the momentum the synthetic "
      "projectile delivers (System/Projectile).");
    d("Source/Patch radius", "0", Double(0), "m",
      "Radius of the loaded patch; 0 = the projectile radius.");
    d("Source/Direction", "radially inward", Anything(), "-",
      "'radially inward' (towards the centre, the projectile's velocity) or a "
      "vector 'x, y, z'.");
    d("Source/Point", "0, 0, 0", Anything(), "m",
      "Location of the point force.");

    d("Receivers/Theta step", "5", Double(0), "deg",
      "Spacing of receivers in angular distance theta from the impact point "
      "(0 to 180 deg).");
    d("Receivers/Azimuths", "8", Integer(1, 360), "-",
      "Receivers per theta ring (one at theta = 0 and 180 deg).");
    d("Receivers/Receiver depth", "7", Double(0), "m",
      "Deepest receiver below the surface.");
    d("Receivers/Depth levels", "3", Integer(1, 100), "-",
      "Receivers from the surface down to Receiver depth, evenly spaced.");
    d("Receivers/Sample every", "1", Integer(1), "-",
      "Record the receivers every n time steps.");
    d("Receivers/Rise low", "1e-4", Double(0), "m/s",
      "Rise time: from the last time |v_r| is below this ...");
    d("Receivers/Rise high", "1e-3", Double(0), "m/s",
      "... to the first time |v_r| exceeds this.");
    d("Receivers/Arrival fraction", "0.05", Double(0, 1), "-",
      "First arrival: first time |v| exceeds this fraction of the receiver's "
      "peak |v|.");
    d("Receivers/Cross-section times", "1, 2", Anything(), "s",
      "Times of the radial-velocity cross-sections (plane through the centre, "
      "the impact point and the spin axis).");
    d("Receivers/Cross-section points", "81", Integer(3, 1001), "-",
      "Grid points per side of the cross-section.");
    d("Receivers/Shaking threshold", "0", Double(0), "m/s^2",
      "Shaken area: where the peak outward radial acceleration exceeds this; "
      "0 = Dimorphos' surface gravity.");

    d("Output/Snapshot interval", "0.5", Double(0), "s",
      "Simulated time between ParaView snapshots (pvtu); 0 = none.");
    d("Output/Snapshot subdivisions", "2", Integer(0, 8), "-",
      "Patch subdivisions per cell in snapshots (curved cells); 0 = the degree "
      "(larger files: a degree-4 snapshot of the nominal mesh is ~75 MB).");
    d("Output/Energy interval", "0", Double(0), "s",
      "Simulated time between energy budgets (rows of energy.csv, with the "
      "NaN, blow-up and plastic-state checks; the last step always has one); "
      "0 = at every receiver sample. The dissipated energies and the source "
      "work are accumulated at every step whatever this is, so that every row "
      "closes; only the pass over the vectors for the kinetic and stored "
      "energy (about 20 % of an elastic step) is skipped between rows.");
  }

  namespace
  {
    Vec3
    parse_vector(const Parameters &p, const std::string &path)
    {
      const auto v = p.get_doubles(path);
      if (v.size() != 3)
        throw p.error(path, "expected three numbers 'x, y, z'.");
      return {{v[0], v[1], v[2]}};
    }
  } // namespace

  WaveSettings
  parse_settings(const Parameters &p, const System &system)
  {
    WaveSettings s;
    s.degree          = p.get_integer("Wave/Discretization/Degree");
    s.single_precision_state = p.get("Wave/Discretization/State precision") == "single";
    s.end_time        = p.positive("Wave/Time stepping/End time");
    s.time_step       = p.non_negative("Wave/Time stepping/Time step");
    s.safety_factor   = p.get_double("Wave/Time stepping/Safety factor");
    s.progress_interval = p.get_double("Wave/Time stepping/Progress interval");
    s.checkpoint_interval  = p.non_negative("Wave/Checkpoint/Interval");
    s.checkpoint_at_signal = p.get_bool("Wave/Checkpoint/At signal");
    s.checkpoint_resume    = p.get_bool("Wave/Checkpoint/Resume");
    s.scheme            = p.get("Wave/Time stepping/Scheme");
    s.implicit.backend  = p.get("Wave/Time stepping/Implicit/Backend");
    s.implicit.preconditioner = p.get("Wave/Time stepping/Implicit/Preconditioner");
#ifndef DEAL_II_TRILINOS_WITH_MUELU
    if (s.implicit.preconditioner == "MueLu")
      throw p.error("Wave/Time stepping/Implicit/Preconditioner",
                    "this deal.II was built with a Trilinos without MueLu; use ML.");
#endif
    s.implicit.tolerance      = p.positive("Wave/Time stepping/Implicit/Tolerance");
    s.body_radius     = system.dimorphos_radius;
    s.surface_gravity = system.surface_gravity();
    s.impact_direction = system.impact_direction();

    auto &m          = s.mesh;
    m.type           = p.get("Wave/Mesh/Type");
    m.file           = p.get("Wave/Mesh/File");
    m.radius         = system.dimorphos_radius;
    m.element_size   = p.positive("Wave/Mesh/Element size",
                                "an element size must be positive.");
    m.global_refinements = p.get_integer("Wave/Mesh/Global refinements");
    m.impact_refinements = p.get_integer("Wave/Mesh/Impact refinement levels");
    m.impact_refinement_radius = p.get_double("Wave/Mesh/Impact refinement radius");
    m.surface_boundary_id = p.get_integer("Wave/Mesh/Surface boundary id");
    m.cache_directory     = p.get("Wave/Mesh/Cache directory");
    m.cube_size           = p.positive("Wave/Mesh/Cube size");
    m.cube_subdivisions   = p.get_integer("Wave/Mesh/Cube subdivisions");
    auto resolve = [&](const std::string &entry, const std::string &what) {
      std::string f = p.get(entry);
      if (f.empty())
        throw p.error(entry, "Mesh/Type = " + m.type + " needs " + what + ".");
      if (f[0] != '/' && !p.origin().file().empty())
        {
          const auto        base = p.origin().file();
          const auto        pos  = base.find_last_of('/');
          const std::string dir  = pos == std::string::npos ? "." : base.substr(0, pos);
          f                      = dir + "/" + f;
        }
      std::ifstream test(f);
      if (!test)
        throw p.error(entry, "the file '" + f + "' does not exist or cannot be read.");
      return f;
    };
    if (m.type == "gmsh file")
      m.file = resolve("Wave/Mesh/File", "a mesh file");
    if (m.type == "shape model")
      {
        m.shape_file = resolve("Wave/Mesh/Shape file", "a shape model (.obj or .stl)");
        const std::string ext = m.shape_file.substr(m.shape_file.find_last_of('.') + 1);
        if (ext != "obj" && ext != "stl" && ext != "OBJ" && ext != "STL")
          throw p.error("Wave/Mesh/Shape file", "a shape model must be .obj or .stl.");
      }
    {
      const auto e = p.get_doubles("Wave/Mesh/Ellipsoid extents");
      if (e.size() != 3 || !(e[0] > 0 && e[1] > 0 && e[2] > 0))
        throw p.error("Wave/Mesh/Ellipsoid extents", "expected three positive extents 'x, y, z'.");
      m.ellipsoid_axes = {{e[0] / 2, e[1] / 2, e[2] / 2}};
      if (m.type == "gmsh ellipsoid")
        m.radius = std::cbrt(m.ellipsoid_axes[0] * m.ellipsoid_axes[1] * m.ellipsoid_axes[2]);
    }
    if (m.element_size > m.radius)
      throw p.error("Wave/Mesh/Element size",
                    "the element size exceeds the body radius; the mesh "
                    "would have no interior.");

    auto &mat    = s.material;
    mat.model    = p.get("Wave/Material/Model");
    const std::string rho = p.get("Wave/Material/Density");
    s.body_mass = system.dimorphos_mass;
    if (rho == "bulk")
      {
        mat.density      = system.bulk_density(); // replaced by mass / mesh volume
        mat.bulk_density = true;
      }
    else
      {
        char * end = nullptr;
        mat.density = std::strtod(rho.c_str(), &end);
        if (end == rho.c_str() || *end != '\0')
          throw p.error("Wave/Material/Density",
                        "expected a number or 'bulk'.");
        if (!(mat.density > 0))
          throw p.error("Wave/Material/Density", "a density must be positive.");
      }
    if (p.get("Wave/Material/Elastic parameters") == "moduli")
      {
        const double E  = p.positive("Wave/Material/Young's modulus",
                                    "Young's modulus must be positive.");
        const double nu = p.in_open_interval("Wave/Material/Poisson ratio", -1,
                                             0.5, "the Poisson ratio");
        const double mu     = E / (2 * (1 + nu));
        const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
        mat.s_speed         = std::sqrt(mu / mat.density);
        mat.p_speed         = std::sqrt((lambda + 2 * mu) / mat.density);
      }
    else
      {
        mat.p_speed = p.positive("Wave/Material/P speed",
                                 "a wave speed must be positive.");
        mat.s_speed = p.positive("Wave/Material/S speed",
                                 "a wave speed must be positive.");
        if (!(mat.p_speed * mat.p_speed > 4.0 / 3.0 * mat.s_speed * mat.s_speed))
          throw p.error("Wave/Material/S speed",
                        "with this P speed the Poisson ratio would be <= -1 "
                        "(the bulk modulus negative): need P speed > "
                        "2/sqrt(3) * S speed.");
      }

    if (mat.model == "layered")
      {
        mat.regolith_thickness = p.positive("Wave/Material/Regolith/Thickness",
                                            "a shell thickness must be positive.");
        if (mat.regolith_thickness >= m.radius)
          throw p.error("Wave/Material/Regolith/Thickness",
                        "the shell would reach the centre of the body.");
        mat.regolith_density = p.positive("Wave/Material/Regolith/Density",
                                          "a density must be positive.");
        mat.regolith_p_speed = p.positive("Wave/Material/Regolith/P speed",
                                          "a wave speed must be positive.");
        mat.regolith_s_speed = p.positive("Wave/Material/Regolith/S speed",
                                          "a wave speed must be positive.");
        if (!(mat.regolith_p_speed * mat.regolith_p_speed >
              4.0 / 3.0 * mat.regolith_s_speed * mat.regolith_s_speed))
          throw p.error("Wave/Material/Regolith/S speed",
                        "the Poisson ratio would be <= -1: need P speed > 2/sqrt(3) "
                        "* S speed.");
      }

    auto &rh   = s.rheology;
    rh.plastic = p.get("Wave/Material/Rheology") == "elastoplastic";
    if (rh.plastic && s.scheme == "implicit")
      throw p.error("Wave/Material/Rheology",
                    "plasticity is implemented for the explicit scheme only; set "
                    "Wave/Time stepping/Scheme = explicit.");
    rh.friction_angle_deg = p.in_open_interval("Wave/Material/Plasticity/Friction angle", 0, 90,
                                               "the friction angle");
    rh.cohesion           = p.non_negative("Wave/Material/Plasticity/Cohesion",
                                           "a cohesion cannot be negative.");
    rh.dilation_angle_deg = p.in_closed_interval("Wave/Material/Plasticity/Dilation angle", 0,
                                                 rh.friction_angle_deg,
                                                 "the dilation angle (0 to the friction angle)");
    rh.tensile_strength   = p.non_negative("Wave/Material/Plasticity/Tensile strength",
                                           "a tensile strength cannot be negative.");
    rh.prestress.model = p.get("Wave/Material/Prestress/Model");
    rh.prestress.lateral_ratio =
      p.positive("Wave/Material/Prestress/Lateral stress ratio", "K0 must be positive.");

    auto &att   = s.attenuation;
    att.enabled = p.get("Wave/Attenuation/Model") == "constant Q";
    if (att.enabled && s.scheme == "implicit")
      throw p.error("Wave/Attenuation/Model",
                    "the implicit scheme is elastic only; use the explicit scheme "
                    "for attenuation.");
    if (att.enabled)
      {
        att.Qs         = p.positive("Wave/Attenuation/Qs", "a quality factor must be positive.");
        att.Qp         = p.positive("Wave/Attenuation/Qp", "a quality factor must be positive.");
        att.mechanisms = p.get_integer("Wave/Attenuation/Mechanisms");
        att.f_min      = p.positive("Wave/Attenuation/Band minimum frequency");
        att.f_max      = p.positive("Wave/Attenuation/Band maximum frequency");
        if (att.f_max <= att.f_min)
          throw p.error("Wave/Attenuation/Band maximum frequency",
                        "must exceed the band minimum frequency.");
        att.f_reference = p.positive("Wave/Attenuation/Reference frequency");
        const double L  = 4.0 / 3.0 * mat.s_speed * mat.s_speed / (mat.p_speed * mat.p_speed);
        if (1.0 / att.Qp < L / att.Qs - 1e-15)
          throw p.error("Wave/Attenuation/Qp",
                        "with this Qs the bulk modulus would need negative loss: "
                        "need 1/Qp >= (4/3)(vs/vp)^2 / Qs, i.e. Qp <= " +
                          std::to_string(att.Qs / L) + ".");
      }

    auto &src          = s.source;
    src.model          = p.get("Wave/Source/Model");
    src.type           = p.get("Wave/Source/Type");
    if (src.model == "projectile contact" && src.type != "surface patch")
      throw p.error("Wave/Source/Model",
                    "the projectile contact needs Wave/Source/Type = surface patch.");
    if (src.model == "projectile contact" && s.scheme == "implicit")
      throw p.error("Wave/Source/Model",
                    "the projectile contact is implemented for the explicit scheme only.");
    src.time_function  = p.get("Wave/Source/Time function");
    src.duration       = p.get_double("Wave/Source/Duration");
    if (src.time_function != "hertz" && !(src.duration > 0))
      throw p.error("Wave/Source/Duration",
                    "a pulse needs a positive duration.");
    src.momentum = p.get_double("Wave/Source/Momentum");
    if (src.momentum == 0)
      src.momentum = system.projectile.momentum;
    src.patch_radius = p.get_double("Wave/Source/Patch radius");
    if (src.patch_radius == 0)
      src.patch_radius = system.projectile.radius;
    if (src.patch_radius > 0.5 * m.radius)
      throw p.error("Wave/Source/Patch radius",
                    "the patch would cover a large part of the body; it must "
                    "be below half the body radius.");
    src.direction = p.get("Wave/Source/Direction");
    if (src.direction != "radially inward")
      {
        const Vec3 v = parse_vector(p, "Wave/Source/Direction");
        if (std::hypot(v[0], v[1], v[2]) == 0)
          throw p.error("Wave/Source/Direction", "a direction cannot be zero.");
        src.direction_vector = v;
      }
    src.point             = parse_vector(p, "Wave/Source/Point");
    src.projectile_mass   = system.projectile.mass;
    src.projectile_speed  = system.projectile.speed;
    src.projectile_radius = system.projectile.radius;
    src.residual_energy   = system.projectile.residual_energy;
    if (src.type == "point force" && m.type != "cube" &&
        std::hypot(src.point[0], src.point[1], src.point[2]) > m.radius)
      throw p.error("Wave/Source/Point",
                    "the point force lies outside the body (radius " +
                      std::to_string(m.radius) + " m).");

    auto &r          = s.receivers;
    r.theta_step_deg = p.positive("Wave/Receivers/Theta step");
    if (r.theta_step_deg > 180)
      throw p.error("Wave/Receivers/Theta step", "must not exceed 180 deg.");
    r.n_azimuths = p.get_integer("Wave/Receivers/Azimuths");
    r.max_depth  = p.non_negative("Wave/Receivers/Receiver depth");
    if (r.max_depth >= m.radius)
      throw p.error("Wave/Receivers/Receiver depth",
                    "receivers must lie above the centre.");
    r.n_depths     = p.get_integer("Wave/Receivers/Depth levels");
    r.sample_every = p.get_integer("Wave/Receivers/Sample every");
    r.rise_low     = p.positive("Wave/Receivers/Rise low");
    r.rise_high    = p.positive("Wave/Receivers/Rise high");
    if (r.rise_high <= r.rise_low)
      throw p.error("Wave/Receivers/Rise high", "must exceed Rise low.");
    r.arrival_fraction = p.get_double("Wave/Receivers/Arrival fraction");
    r.section_times    = p.non_negative_doubles("Wave/Receivers/Cross-section times");
    r.section_points    = p.get_integer("Wave/Receivers/Cross-section points");
    r.shaking_threshold = p.get_double("Wave/Receivers/Shaking threshold");
    if (r.shaking_threshold == 0)
      r.shaking_threshold = system.surface_gravity();

    s.output.snapshot_interval = p.get_double("Wave/Output/Snapshot interval");
    s.output.snapshot_subdivisions =
      p.get_integer("Wave/Output/Snapshot subdivisions");
    s.output.energy_interval = p.get_double("Wave/Output/Energy interval");
    return s;
  }
} // namespace cocoa::wave
