#include "wave/settings.h"

#include "common/error.h"
#include "wave/settings_binding.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <utility>

namespace cocoa::wave
{
  namespace
  {
    const std::string W = "Wave/";

    /// A selection whose names are the values of a text field.
    void
    select(ParameterBinding &b, const std::string &path, std::string &field,
           const std::vector<std::string> &names, const std::string &doc)
    {
      std::vector<std::pair<std::string, std::string>> choices;
      for (const auto &n : names)
        choices.emplace_back(n, n);
      b.choice(path, field, choices, "-", doc);
    }

    /// Three numbers "x, y, z" into an array.
    void
    bind_point(ParameterBinding &b, const std::string &path, Vec3 &field, const std::string &unit,
               const std::string &doc)
    {
      cocoa::Vec3 v{field[0], field[1], field[2]};
      b.vector3(path, v, unit, doc);
      field = {{v.x, v.y, v.z}};
    }

    /// @p bounds (positive or non-negative) checked on reading only, with
    /// its reason; the pattern any number. For an entry whose bad value is
    /// better reported with that reason than by the parser, or that a model
    /// may leave unused (not read, so not refused). The doc shows the bound
    /// after the pattern ("; v > 0", "; v >= 0").
    Bounds
    checked_on_read(Bounds bounds)
    {
      bounds.lo = std::numeric_limits<double>::lowest();
      bounds.hi = std::numeric_limits<double>::max();
      return bounds;
    }

    /// Whether to bind entries a model uses only when @p used: always when
    /// declaring or listing, when reading only if used (else neither read
    /// nor checked).
    bool
    bound(const ParameterBinding &b, bool used)
    {
      return !b.reading() || used;
    }

    void
    bind_discretization(ParameterBinding &b, WaveSettings &s)
    {
      b.integer(W + "Discretization/Degree", s.degree, Patterns::Integer(1, 4), "-",
                "Polynomial degree k of the FE_Q(k) spectral elements (Gauss-Lobatto "
                "nodes and quadrature, so the mass matrix is diagonal).");
      b.choice(W + "Discretization/State precision", s.single_precision_state,
               {{"double", false}, {"single", true}}, "-",
               "Storage precision of the inelastic state at the quadrature points (previous "
               "elastic strain, plastic strain, attenuation memory variables); the arithmetic "
               "stays double. single halves the state's memory and memory traffic, which "
               "dominate the cost of the inelastic step; the energy budget then closes to the "
               "float rounding of the state (about 1e-7 relative per step) instead of "
               "round-off. No effect on the elastic rheology without attenuation.");
    }

    void
    bind_time(ParameterBinding &b, WaveSettings &s)
    {
      const std::string T = W + "Time stepping/";
      b.number(T + "End time", s.end_time, positive(), "s", "Simulated time after the impact.");
      b.number(T + "Time step", s.time_step, non_negative(), "s",
               "Leapfrog time step; 0 = Safety factor times the stability limit "
               "2/sqrt(lambda_max(M^-1 K)), which cocoa computes from the mesh and "
               "material. A step above that product is refused.");
      b.number(T + "Safety factor", s.safety_factor, closed(0.01, 1), "-",
               "Fraction of the leapfrog stability limit used (and allowed) as the "
               "time step.");
      select(b, T + "Scheme", s.scheme, {"explicit", "implicit"},
             "explicit: central differences (leapfrog) with the diagonal mass, at "
             "most the stable step; implicit: Newmark average acceleration "
             "(unconditionally stable) with CG + AMG on assembled matrices, for long, "
             "slow loads (elastic only; assembly is costly above degree 2).");
      select(b, T + "Implicit/Backend", s.implicit.backend, {"PETSc", "Trilinos"},
             "Linear algebra of the implicit scheme: PETSc (CG + hypre BoomerAMG) or "
             "Trilinos (CG + ML or MueLu).");
      select(b, T + "Implicit/Preconditioner", s.implicit.preconditioner, {"ML", "MueLu"},
             "Trilinos' algebraic multigrid (PETSc always uses BoomerAMG). Debian's "
             "deal.II 9.4 has ML but not MueLu.");
      b.number(T + "Implicit/Tolerance", s.implicit.tolerance, positive(), "-",
               "Relative residual at which CG stops in each implicit step.");
      b.number(T + "Progress interval", s.progress_interval, closed(0), "s",
               "Wall time between progress lines.");
    }

    void
    bind_checkpoint(ParameterBinding &b, WaveSettings &s)
    {
      const std::string C = W + "Checkpoint/";
      b.number(C + "Interval", s.checkpoint_interval, non_negative(), "s",
               "Simulated time between checkpoints (0: none): the displacement, velocity (and "
               "the implicit scheme's acceleration), memory variables, plastic state, projectile, "
               "receiver "
               "histories and energy tally after a whole step, in the output directory "
               "(wave_checkpoint.h5 and one wave_checkpoint.stepN.rankK.h5 per rank; removed when "
               "the run completes). A restart on the same number of ranks continues bit for bit; "
               "on another number, each rank takes its cells and receivers from every rank's file "
               "and the results equal an uninterrupted run's on that number to round-off.");
      b.flag(C + "At signal", s.checkpoint_at_signal, "-",
             "At SIGTERM or SIGINT (a batch system's time limit, Ctrl-C), write a checkpoint "
             "after the current step and stop (exit code 143 or 130); false: stop without one "
             "(a rerun continues from the last periodic checkpoint, if any).");
      b.flag(C + "Resume", s.checkpoint_resume, "-",
             "If the output directory holds a checkpoint of this same run (same parameters "
             "and inputs; any number of ranks), continue from it.");
    }

    void
    bind_mesh_body(ParameterBinding &b, MeshSettings &m, WaveInputs &in)
    {
      const std::string M = W + "Mesh/";
      select(b, M + "Type", m.type,
             {"gmsh ball", "built-in ball", "gmsh ellipsoid", "shape model", "gmsh file", "cube"},
             "gmsh ball: meshes/ball.geo (transfinite cubed-sphere, all hexahedra) "
             "meshed by gmsh at the given element size; built-in ball: deal.II's "
             "balanced ball; gmsh ellipsoid: the ball mesh stretched to the triaxial "
             "'Ellipsoid extents', with a curved surface; shape model: the closed "
             "triangulated surface in 'Shape file' (OBJ or STL) filled with hexahedra "
             "by gmsh (meshes/shape_model.geo); gmsh file: the .geo or .msh in 'File'; "
             "cube: [0, L]^3 (verification only).");
      b.numbers(M + "Ellipsoid extents", in.ellipsoid_extents, positive(), "m",
                "Full extents along x, y, z of the triaxial ellipsoid (pre-impact "
                "Dimorphos: 177 x 174 x 116 m).");
      b.text(M + "Shape file", m.shape_file, "path",
             "Shape model for Type = shape model: a closed, star-shaped triangulated "
             "surface (.obj or .stl) in metres, in the body frame. Relative paths are "
             "relative to the parameter file.");
      b.text(M + "File", m.file, "path",
             "Mesh for Type = gmsh file: a .msh (gmsh 2.2 or 4 format) or a .geo "
             "meshed by gmsh. Relative paths are relative to the parameter file.");
      b.number(M + "Cube size", m.cube_size, positive(), "m", "Edge length of the cube mesh.");
      b.integer(M + "Cube subdivisions", m.cube_subdivisions, Patterns::Integer(1, 256), "-",
                "Cells per edge of the cube mesh.");
    }

    void
    bind_mesh_resolution(ParameterBinding &b, MeshSettings &m)
    {
      const std::string M = W + "Mesh/";
      b.number(M + "Element size", m.element_size, positive("an element size must be positive."),
               "m", "Target size of the coarse hexahedra generated by gmsh.");
      b.integer(M + "Global refinements", m.global_refinements, Patterns::Integer(0, 8), "-",
                "Uniform refinements of the coarse mesh.");
      b.integer(M + "Impact refinement levels", m.impact_refinements, Patterns::Integer(0, 6), "-",
                "Extra refinement levels (hanging nodes) of cells near the impact point.");
      b.number(M + "Impact refinement radius", m.impact_refinement_radius, closed(0), "m",
               "Cells whose centre lies within this distance of the impact point get "
               "the extra levels (the radius halves with each level).");
      b.integer(M + "Surface boundary id", m.surface_boundary_id, Patterns::Integer(0, 255), "-",
                "Boundary id of the free surface (gmsh: the tag of its Physical "
                "Surface). Every boundary face must carry it.");
      b.text(M + "Cache directory", m.cache_directory, "path",
             "Where meshes generated by gmsh are kept, named by a hash of the .geo "
             "and its parameters; empty = the output directory.");
    }

    void
    bind_wave_speeds(ParameterBinding &b, MaterialSettings &mat)
    {
      const Bounds speed = checked_on_read(positive("a wave speed must be positive."));
      b.number(W + "Material/P speed", mat.p_speed, speed, "m/s", "Compressional wave speed.");
      b.number(W + "Material/S speed", mat.s_speed, speed, "m/s", "Shear wave speed.");
    }

    void
    bind_moduli(ParameterBinding &b, WaveInputs &in)
    {
      b.number(W + "Material/Young's modulus", in.young,
               checked_on_read(positive("Young's modulus must be positive.")), "Pa",
               "Young's modulus E (Elastic parameters = moduli).");
      // -1 < nu < 0.5: checked when used (resolve_material).
      b.number(W + "Material/Poisson ratio", in.poisson, any_number(), "-",
               "Poisson ratio nu, in (-1, 0.5) (Elastic parameters = moduli).");
    }

    void
    bind_regolith(ParameterBinding &b, MaterialSettings &mat)
    {
      const std::string R     = W + "Material/Regolith/";
      const Bounds      speed = checked_on_read(positive("a wave speed must be positive."));
      b.number(R + "Thickness", mat.regolith_thickness,
               positive("a shell thickness must be positive."), "m",
               "Model = layered: thickness of the regolith shell, measured from the "
               "local surface; below it the core has Density, P speed and S speed.");
      b.number(R + "Density", mat.regolith_density,
               checked_on_read(positive("a density must be positive.")), "kg/m^3",
               "Model = layered: density of the regolith shell.");
      b.number(R + "P speed", mat.regolith_p_speed, speed, "m/s",
               "Model = layered: P speed in the regolith shell.");
      b.number(R + "S speed", mat.regolith_s_speed, speed, "m/s",
               "Model = layered: S speed in the regolith shell.");
    }

    void
    bind_material(ParameterBinding &b, MaterialSettings &mat, WaveInputs &in)
    {
      select(b, W + "Material/Model", mat.model, {"constant", "layered"},
             "constant: one homogeneous material; layered: a regolith shell over a "
             "stiffer core.");
      b.text(W + "Material/Density", in.density, "kg/m^3",
             "Density, or 'bulk' for Dimorphos' bulk density (mass / volume).");
      b.choice(W + "Material/Elastic parameters", in.moduli,
               {{"wave speeds", false}, {"moduli", true}}, "-",
               "Whether P speed and S speed, or Young's modulus and Poisson ratio, "
               "define the material.");
      if (bound(b, !in.moduli))
        bind_wave_speeds(b, mat);
      if (bound(b, in.moduli))
        bind_moduli(b, in);
      if (bound(b, mat.model == "layered"))
        bind_regolith(b, mat);
    }

    void
    bind_plasticity(ParameterBinding &b, RheologySettings &rh)
    {
      const std::string P = W + "Material/Plasticity/";
      b.choice(W + "Material/Rheology", rh.plastic, {{"elastic", false}, {"elastoplastic", true}},
               "-",
               "elastic: linear (visco)elastic; elastoplastic: frictional plasticity "
               "(Drucker-Prager fitted to Mohr-Coulomb's compressive meridian, tension "
               "cut-off on the mean stress, perfectly plastic, return mapping at the "
               "quadrature points) about the self-gravity prestress. Combines with "
               "Attenuation. Explicit scheme only.");
      // 0 < phi < 90 deg: checked with the rheology (check_rheology).
      b.number(P + "Friction angle", rh.friction_angle_deg, any_number(), "deg",
               "Mohr-Coulomb friction angle phi, in (0, 90) deg (Dimorphos: 32.7 +/- "
               "2.5 deg from boulder shapes, Robin et al. 2024, Nat. Commun. 15, 6203).");
      b.number(P + "Cohesion", rh.cohesion,
               checked_on_read(non_negative("a cohesion cannot be negative.")), "Pa",
               "Mohr-Coulomb cohesion c >= 0 (Dimorphos: surface cohesion < 0.9 Pa, "
               "Barnouin et al. 2024, Nat. Commun. 15, 6202; 'less than a few Pa', "
               "Raducan et al. 2024, Nat. Astron. 8, 445).");
      // 0 <= psi <= phi: checked with the friction angle (check_rheology).
      b.number(P + "Dilation angle", rh.dilation_angle_deg, any_number(), "deg",
               "Dilation angle psi of the plastic potential, 0 <= psi <= phi (0: "
               "plastic flow without volume change; psi = phi: associated flow).");
      b.number(P + "Tensile strength", rh.tensile_strength,
               checked_on_read(non_negative("a tensile strength cannot be negative.")), "Pa",
               "Largest mean stress (tension positive) the material carries; capped at "
               "the cone's apex c cot(phi).");
      b.number(P + "Viscous relaxation time", rh.viscous_relaxation_time,
               checked_on_read(non_negative("a relaxation time cannot be negative.")), "s",
               "Duvaut-Lions relaxation time tau >= 0 of a viscoplastic regularisation: "
               "the stress relaxes towards the yield surface as (sigma - P(sigma)) / "
               "tau, which gives the law the length v_s tau. 0: rate-independent "
               "(perfectly plastic); large tau tends to the elastic law (doc/wave.md, "
               "viscoplastic refinement).");
    }

    void
    bind_prestress(ParameterBinding &b, PrestressSettings &ps)
    {
      select(b, W + "Material/Prestress/Model", ps.model, {"lithostatic", "elastic sphere", "none"},
             "Stress of the self-gravitating body at rest, seen by the yield "
             "criterion (the wave is the perturbation about it): lithostatic: the "
             "overburden pressure p(r) = int rho g dr (homogeneous sphere: (2 pi / 3) "
             "G rho^2 (R^2 - r^2)) times (K0 I + (1 - K0) e_r e_r); elastic sphere: "
             "Love's solution for a homogeneous elastic self-gravitating sphere; "
             "none. For non-spherical bodies the surface radius along the ray "
             "replaces R (an approximation, doc/wave.md).");
      b.number(W + "Material/Prestress/Lateral stress ratio", ps.lateral_ratio,
               checked_on_read(positive("K0 must be positive.")), "-",
               "K0: horizontal over vertical (radial) prestress of the lithostatic "
               "model; 1 = isotropic.");
    }

    void
    bind_attenuation(ParameterBinding &b, AttenuationSettings &att)
    {
      const std::string A = W + "Attenuation/";
      b.choice(A + "Model", att.enabled, {{"none", false}, {"constant Q", true}}, "-",
               "none: elastic; constant Q: N standard linear solids per modulus "
               "(generalized Maxwell body) fitted to constant Qp and Qs over the band.");
      if (!bound(b, att.enabled))
        return;
      const Bounds q = checked_on_read(positive("a quality factor must be positive."));
      b.number(A + "Qs", att.Qs, q, "-", "Quality factor of S waves (= Q_mu).");
      b.number(A + "Qp", att.Qp, q, "-", "Quality factor of P waves.");
      b.integer(A + "Mechanisms", att.mechanisms, Patterns::Integer(1, 8), "-",
                "Number N of relaxation mechanisms (standard linear solids).");
      b.number(A + "Band minimum frequency", att.f_min, positive(), "Hz",
               "Lower end of the band over which Q is constant.");
      b.number(A + "Band maximum frequency", att.f_max, positive(), "Hz",
               "Upper end of the band over which Q is constant.");
      b.number(A + "Reference frequency", att.f_reference, positive(), "Hz",
               "Frequency at which the P and S speeds of the material hold (the "
               "medium is dispersive).");
    }

    void
    bind_source_model(ParameterBinding &b, SourceSettings &src)
    {
      const std::string S = W + "Source/";
      select(b, S + "Model", src.model, {"prescribed traction", "projectile contact"},
             "prescribed traction: the patch force follows the time function, scaled "
             "to the momentum; projectile contact: the synthetic projectile (mass and "
             "speed of System/Projectile) as a rigid sphere in Hertzian contact with "
             "the patch, F = (4/3) E* sqrt(r) delta^(3/2) with delta its approach "
             "to the patch-averaged surface displacement and E* the surface's plane "
             "modulus, so that the momentum and energy it delivers follow from how "
             "the ground yields (surface patch only).");
      select(b, S + "Type", src.type, {"surface patch", "point force"},
             "surface patch: a traction over a circular patch around the impact "
             "point; point force: a force at 'Point' (verification).");
      select(b, S + "Time function", src.time_function, {"hertz", "half-sine", "gaussian", "table"},
             "hertz: the Hertzian contact pulse of the synthetic projectile on the "
             "body's material (shape and duration; scaled to the momentum); "
             "half-sine or gaussian of the given duration; table: the total force "
             "of 'Force table', as given (its integral is the momentum).");
      b.text(S + "Force table", src.force_table_file, "-",
             "Time function = table: a CSV file (relative to the parameter file) "
             "of the total force on the patch along Direction, F(t) [N], e.g. an "
             "aggregate's measured projectile contact force "
             "(tools/aggregate_force_table.py). '#' lines are comments; the header "
             "names the columns time_s [s] and force_N [N] (others are ignored); "
             "at least two rows, times strictly increasing from t >= 0, forces "
             "finite and >= 0. The force is linear between the rows and zero "
             "outside the table.");
      b.number(S + "Duration", src.duration, closed(0), "s",
               "Length of the half-sine; for the Gaussian, 6 standard deviations.");
    }

    void
    bind_source_load(ParameterBinding &b, SourceSettings &src)
    {
      const std::string S = W + "Source/";
      b.number(S + "Momentum", src.momentum, closed(0), "kg m/s",
               "Time integral of the applied force; 0 = the momentum the synthetic "
               "projectile delivers (System/Projectile).");
      b.number(S + "Patch radius", src.patch_radius, closed(0), "m",
               "Radius of the loaded patch; 0 = the projectile radius.");
      b.text(S + "Direction", src.direction, "-",
             "'radially inward' (towards the centre, the projectile's velocity) or a "
             "vector 'x, y, z'.");
      bind_point(b, S + "Point", src.point, "m", "Location of the point force.");
    }

    void
    bind_receiver_layout(ParameterBinding &b, ReceiverSettings &r)
    {
      const std::string R = W + "Receivers/";
      b.number(R + "Theta step", r.theta_step_deg, positive_at_most(180), "deg",
               "Spacing of receivers in angular distance theta from the impact point "
               "(0 to 180 deg).");
      b.integer(R + "Azimuths", r.n_azimuths, Patterns::Integer(1, 360), "-",
                "Receivers per theta ring (one at theta = 0 and 180 deg).");
      b.number(R + "Receiver depth", r.max_depth, non_negative(), "m",
               "Deepest receiver below the surface.");
      b.integer(R + "Depth levels", r.n_depths, Patterns::Integer(1, 100), "-",
                "Receivers from the surface down to Receiver depth, evenly spaced.");
      b.integer(R + "Sample every", r.sample_every, Patterns::Integer(1), "-",
                "Record the receivers every n time steps.");
      b.numbers(R + "Cross-section times", r.section_times, non_negative(), "s",
                "Times of the radial-velocity cross-sections (plane through the centre, "
                "the impact point and the spin axis).");
      b.integer(R + "Cross-section points", r.section_points, Patterns::Integer(3, 1001), "-",
                "Grid points per side of the cross-section.");
    }

    void
    bind_receiver_metrics(ParameterBinding &b, ReceiverSettings &r)
    {
      const std::string R = W + "Receivers/";
      b.number(R + "Rise low", r.rise_low, positive(), "m/s",
               "Rise time: from the last time |v_r| is below this ...");
      b.number(R + "Rise high", r.rise_high, positive(), "m/s",
               "... to the first time |v_r| exceeds this.");
      b.number(R + "Arrival fraction", r.arrival_fraction, closed(0, 1), "-",
               "First arrival: first time |v| exceeds this fraction of the receiver's "
               "peak |v|.");
      b.number(R + "Shaking threshold", r.shaking_threshold, closed(0), "m/s^2",
               "Shaken area: where the peak outward radial acceleration exceeds this; "
               "0 = Dimorphos' surface gravity.");
    }

    void
    bind_output(ParameterBinding &b, OutputSettings &o)
    {
      const std::string O = W + "Output/";
      b.number(O + "Snapshot interval", o.snapshot_interval, closed(0), "s",
               "Simulated time between ParaView snapshots (pvtu); 0 = none.");
      b.integer(O + "Snapshot subdivisions", o.snapshot_subdivisions, Patterns::Integer(0, 8), "-",
                "Patch subdivisions per cell in snapshots (curved cells); 0 = the degree "
                "(larger files: a degree-4 snapshot of the nominal mesh is ~75 MB).");
      b.number(O + "Energy interval", o.energy_interval, closed(0), "s",
               "Simulated time between energy budgets (rows of energy.csv, with the "
               "NaN, blow-up and plastic-state checks; the last step always has one); "
               "0 = at every receiver sample. The dissipated energies and the source "
               "work are accumulated at every step whatever this is, so that every row "
               "closes; only the pass over the vectors for the kinetic and stored "
               "energy (about 20 % of an elastic step) is skipped between rows.");
    }

    /// The mesh or shape file of @p entry: needed by the mesh type, relative
    /// to the parameter file, readable.
    std::string
    resolve_file(const Parameters &p, const std::string &entry, const std::string &type,
                 const std::string &what)
    {
      std::string f = p.get(entry);
      if (f.empty())
        throw p.error(entry, type + " needs " + what + ".");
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
    }

    /// The files the mesh type reads, the ellipsoid's semi-axes, the body
    /// radius, and an element size the body can hold.
    void
    resolve_mesh(const Parameters &p, MeshSettings &m, const WaveInputs &in, double body_radius)
    {
      m.radius = body_radius;
      if (m.type == "gmsh file")
        m.file = resolve_file(p, W + "Mesh/File", "Mesh/Type = " + m.type, "a mesh file");
      if (m.type == "shape model")
        {
          m.shape_file          = resolve_file(p, W + "Mesh/Shape file", "Mesh/Type = " + m.type,
                                               "a shape model (.obj or .stl)");
          const std::string ext = m.shape_file.substr(m.shape_file.find_last_of('.') + 1);
          if (ext != "obj" && ext != "stl" && ext != "OBJ" && ext != "STL")
            throw p.error(W + "Mesh/Shape file", "a shape model must be .obj or .stl.");
        }
      const auto &e = in.ellipsoid_extents;
      if (e.size() != 3 || !(e[0] > 0 && e[1] > 0 && e[2] > 0))
        throw p.error(W + "Mesh/Ellipsoid extents", "expected three positive extents 'x, y, z'.");
      m.ellipsoid_axes = {{e[0] / 2, e[1] / 2, e[2] / 2}};
      if (m.type == "gmsh ellipsoid")
        m.radius = std::cbrt(m.ellipsoid_axes[0] * m.ellipsoid_axes[1] * m.ellipsoid_axes[2]);
      if (m.element_size > m.radius)
        throw p.error(W + "Mesh/Element size", "the element size exceeds the body radius; the mesh "
                                               "would have no interior.");
    }

    /// Material/Density: a positive number, or "bulk" (the System's bulk
    /// density until the solver divides the mass by the mesh volume).
    void
    resolve_density(const Parameters &p, MaterialSettings &mat, const std::string &rho,
                    const System &system)
    {
      if (rho == "bulk")
        {
          mat.density      = system.bulk_density(); // replaced by mass / mesh volume
          mat.bulk_density = true;
          return;
        }
      char *end   = nullptr;
      mat.density = std::strtod(rho.c_str(), &end);
      if (end == rho.c_str() || *end != '\0')
        throw p.error(W + "Material/Density", "expected a number or 'bulk'.");
      if (!(mat.density > 0))
        throw p.error(W + "Material/Density", "a density must be positive.");
    }

    /// A P speed above 2/sqrt(3) S speed: a positive bulk modulus.
    bool
    positive_bulk_modulus(double p_speed, double s_speed)
    {
      return p_speed * p_speed > 4.0 / 3.0 * s_speed * s_speed;
    }

    /// The wave speeds (from the moduli if given) and the regolith shell.
    void
    resolve_material(const Parameters &p, MaterialSettings &mat, const WaveInputs &in,
                     const System &system, double body_radius)
    {
      resolve_density(p, mat, in.density, system);
      if (in.moduli)
        {
          p.in_open_interval(W + "Material/Poisson ratio", -1, 0.5, "the Poisson ratio");
          const double E = in.young, nu = in.poisson;
          const double mu     = E / (2 * (1 + nu));
          const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
          mat.s_speed         = std::sqrt(mu / mat.density);
          mat.p_speed         = std::sqrt((lambda + 2 * mu) / mat.density);
        }
      else if (!positive_bulk_modulus(mat.p_speed, mat.s_speed))
        throw p.error(W + "Material/S speed", "with this P speed the Poisson ratio would be <= -1 "
                                              "(the bulk modulus negative): need P speed > "
                                              "2/sqrt(3) * S speed.");
      if (mat.model != "layered")
        return;
      if (mat.regolith_thickness >= body_radius)
        throw p.error(W + "Material/Regolith/Thickness",
                      "the shell would reach the centre of the body.");
      if (!positive_bulk_modulus(mat.regolith_p_speed, mat.regolith_s_speed))
        throw p.error(W + "Material/Regolith/S speed",
                      "the Poisson ratio would be <= -1: need P speed > 2/sqrt(3) "
                      "* S speed.");
    }

    /// The implicit scheme's preconditioner this deal.II has.
    void
    check_time(const Parameters &p, const WaveSettings &s)
    {
#ifndef DEAL_II_TRILINOS_WITH_MUELU
      if (s.implicit.preconditioner == "MueLu")
        throw p.error(W + "Time stepping/Implicit/Preconditioner",
                      "this deal.II was built with a Trilinos without MueLu; use ML.");
#else
      (void)p;
      (void)s;
#endif
    }

    /// Plasticity with the explicit scheme; psi within [0, phi].
    void
    check_rheology(const Parameters &p, const WaveSettings &s)
    {
      if (s.rheology.plastic && s.scheme == "implicit")
        throw p.error(W + "Material/Rheology",
                      "plasticity is implemented for the explicit scheme only; set "
                      "Wave/Time stepping/Scheme = explicit.");
      p.in_open_interval(W + "Material/Plasticity/Friction angle", 0, 90, "the friction angle");
      p.in_closed_interval(W + "Material/Plasticity/Dilation angle", 0,
                           s.rheology.friction_angle_deg,
                           "the dilation angle (0 to the friction angle)");
    }

    /// Attenuation with the explicit scheme, over a band, with a bulk loss
    /// that is not negative.
    void
    check_attenuation(const Parameters &p, const WaveSettings &s)
    {
      const auto &att = s.attenuation;
      if (!att.enabled)
        return;
      if (s.scheme == "implicit")
        throw p.error(W + "Attenuation/Model",
                      "the implicit scheme is elastic only; use the explicit scheme "
                      "for attenuation.");
      if (att.f_max <= att.f_min)
        throw p.error(W + "Attenuation/Band maximum frequency",
                      "must exceed the band minimum frequency.");
      const auto  &mat = s.material;
      const double L   = 4.0 / 3.0 * mat.s_speed * mat.s_speed / (mat.p_speed * mat.p_speed);
      if (1.0 / att.Qp < L / att.Qs - 1e-15)
        throw p.error(W + "Attenuation/Qp",
                      "with this Qs the bulk modulus would need negative loss: "
                      "need 1/Qp >= (4/3)(vs/vp)^2 / Qs, i.e. Qp <= " +
                        std::to_string(att.Qs / L) + ".");
    }

    /// A source model its scheme and type support; a pulse's duration.
    void
    check_source_model(const Parameters &p, const WaveSettings &s)
    {
      const auto &src = s.source;
      if (src.model == "projectile contact" && src.type != "surface patch")
        throw p.error(W + "Source/Model",
                      "the projectile contact needs Wave/Source/Type = surface patch.");
      if (src.model == "projectile contact" && s.scheme == "implicit")
        throw p.error(W + "Source/Model",
                      "the projectile contact is implemented for the explicit scheme only.");
      if (src.time_function == "table" && src.model != "prescribed traction")
        throw p.error(
          W + "Source/Time function",
          "a force table drives the prescribed traction only; with Model = " + src.model +
            " the force follows from the contact. Set Wave/Source/Model = "
            "prescribed traction to apply the table.");
      if ((src.time_function == "half-sine" || src.time_function == "gaussian") &&
          !(src.duration > 0))
        throw p.error(W + "Source/Duration", "a pulse needs a positive duration.");
    }

    /// Time function = table: the table read and checked (its problems named
    /// with the entry), its integral the momentum.
    void
    read_source_table(const Parameters &p, SourceSettings &src)
    {
      const std::string entry = W + "Source/Force table";
      src.force_table_file    = resolve_file(p, entry, "Time function = table", "a force table");
      try
        {
          src.force_table = read_force_table(src.force_table_file);
        }
      catch (const InputError &e)
        {
          throw p.error(entry, e.what());
        }
      if (src.momentum != 0)
        throw p.error(W + "Source/Momentum",
                      "with Time function = table the force is applied as tabulated "
                      "(its integral is the momentum); leave Momentum at 0.");
      src.momentum = force_table_impulse(src.force_table);
    }

    /// The System's projectile, the zeros that stand for it, the direction
    /// vector, and a patch and a point inside the body.
    void
    resolve_source(const Parameters &p, SourceSettings &src, const MeshSettings &m,
                   const System &system)
    {
      if (src.model == "prescribed traction" && src.time_function == "table")
        read_source_table(p, src);
      if (src.momentum == 0)
        src.momentum = system.projectile.momentum;
      if (src.patch_radius == 0)
        src.patch_radius = system.projectile.radius;
      if (src.patch_radius > 0.5 * m.radius)
        throw p.error(W + "Source/Patch radius",
                      "the patch would cover a large part of the body; it must "
                      "be below half the body radius.");
      if (src.direction != "radially inward")
        {
          const auto v = p.get_doubles(W + "Source/Direction");
          if (v.size() != 3)
            throw p.error(W + "Source/Direction", "expected three numbers 'x, y, z'.");
          if (std::hypot(v[0], v[1], v[2]) == 0)
            throw p.error(W + "Source/Direction", "a direction cannot be zero.");
          src.direction_vector = {{v[0], v[1], v[2]}};
        }
      src.projectile_mass   = system.projectile.mass;
      src.projectile_speed  = system.projectile.speed;
      src.projectile_radius = system.projectile.radius;
      src.residual_energy   = system.projectile.residual_energy;
      if (src.type == "point force" && m.type != "cube" &&
          std::hypot(src.point[0], src.point[1], src.point[2]) > m.radius)
        throw p.error(W + "Source/Point", "the point force lies outside the body (radius " +
                                            std::to_string(m.radius) + " m).");
    }

    /// Receivers above the centre, a rise window, the System's gravity as
    /// the shaking threshold unless given.
    void
    resolve_receivers(const Parameters &p, ReceiverSettings &r, double body_radius,
                      const System &system)
    {
      if (r.max_depth >= body_radius)
        throw p.error(W + "Receivers/Receiver depth", "receivers must lie above the centre.");
      if (r.rise_high <= r.rise_low)
        throw p.error(W + "Receivers/Rise high", "must exceed Rise low.");
      if (r.shaking_threshold == 0)
        r.shaking_threshold = system.surface_gravity();
    }
  } // namespace

  void
  bind_wave(ParameterBinding &b, WaveSettings &s, WaveInputs &in)
  {
    bind_discretization(b, s);
    bind_time(b, s);
    bind_checkpoint(b, s);
    bind_mesh_body(b, s.mesh, in);
    bind_mesh_resolution(b, s.mesh);
    bind_material(b, s.material, in);
    bind_plasticity(b, s.rheology);
    bind_prestress(b, s.rheology.prestress);
    bind_attenuation(b, s.attenuation);
    bind_source_model(b, s.source);
    bind_source_load(b, s.source);
    bind_receiver_layout(b, s.receivers);
    bind_receiver_metrics(b, s.receivers);
    bind_output(b, s.output);
  }

  void
  declare_parameters(ParameterHandler &prm)
  {
    ParameterBinding b(prm);
    WaveSettings     s;
    WaveInputs       in;
    bind_wave(b, s, in);
  }

  WaveSettings
  parse_settings(const Parameters &p, const System &system)
  {
    WaveSettings     s;
    WaveInputs       in;
    ParameterBinding b(p);
    bind_wave(b, s, in);
    s.body_radius      = system.dimorphos_radius;
    s.body_mass        = system.dimorphos_mass;
    s.surface_gravity  = system.surface_gravity();
    s.impact_direction = system.impact_direction();
    check_time(p, s);
    resolve_mesh(p, s.mesh, in, system.dimorphos_radius);
    resolve_material(p, s.material, in, system, s.mesh.radius);
    check_rheology(p, s);
    check_attenuation(p, s);
    check_source_model(p, s);
    resolve_source(p, s.source, s.mesh, system);
    resolve_receivers(p, s.receivers, s.mesh.radius, system);
    return s;
  }
} // namespace cocoa::wave
