# cocoa_dispersion: ejecta populations, Kepler propagation, the Gauss-Radau
# N-body integrator, forces, and the dispersion stage.
add_library(cocoa_dispersion STATIC
  binary_ephemeris.cc
  dispersion_outputs.cc
  dispersion_stage.cc
  early_phase.cc
  ejecta_population.cc
  force_model.cc
  gauss_radau.cc
  grain_sizes.cc
  heliocentric_orbit.cc
  kepler_propagator.cc
  late_checkpoint.cc
  late_phase.cc
  late_run.cc
  late_stepper.cc
  late_tracks.cc
  parametric_ejecta.cc
  shadow.cc
  size_law.cc
  speed_distribution.cc
  spherical_cap.cc
  states_xdmf.cc
  surface_return.cc
  weighted_statistics.cc)
target_link_libraries(cocoa_dispersion cocoa_common)
cocoa_setup_target(cocoa_dispersion)
