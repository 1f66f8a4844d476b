# The coupling between stages and the pipeline driver (`cocoa FILE.prm`).
add_library(cocoa_coupling STATIC
  aggregate_source.cc
  box_log.cc
  box_placement.cc
  collective_error.cc
  crater_zone.cc
  dem_bins_stage.cc
  dem_ensemble.cc
  dem_launches.cc
  dem_members.cc
  ejecta_builder.cc
  ejecta_cohesion.cc
  ejecta_crater.cc
  ejecta_lofting.cc
  ejecta_settings.cc
  ejecta_stage.cc
  ensemble_spread.cc
  fixed_width_bins.cc
  floor_pulse.cc
  floor_settings.cc
  floor_stage.cc
  local_gravity.cc
  parameter_tools.cc
  pipeline.cc
  pipeline_steps.cc
  pipeline_timing.cc
  report_stage.cc
  run_summary.cc
  surface_history.cc)
target_link_libraries(cocoa_coupling cocoa_wave cocoa_dem cocoa_dispersion cocoa_photometry
                      cocoa_common)
cocoa_setup_target(cocoa_coupling)
target_compile_options(cocoa_coupling PRIVATE -Wall -Wextra)
