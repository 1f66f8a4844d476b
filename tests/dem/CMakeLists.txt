# DEM verification (issue 5): physics asserted, not printouts.
cocoa_unit_test(NAME dem_collision SOURCES test_collision.cc LIBS cocoa_dem)
cocoa_unit_test(NAME dem_energy SOURCES test_energy.cc LIBS cocoa_dem)
cocoa_unit_test(NAME dem_floor SOURCES test_floor.cc LIBS cocoa_dem)
cocoa_unit_test(NAME dem_friction SOURCES test_friction.cc LIBS cocoa_dem)
# Issue 19, item 2: van der Waals cohesion of the contacts (the kernel, two
# grains, a grain on a floor pulled away, the entries).
cocoa_unit_test(NAME dem_cohesion SOURCES test_cohesion.cc LIBS cocoa_dem)
# The threaded pair loop's work units: complete and conflict-free.
cocoa_unit_test(NAME dem_work_units SOURCES test_work_units.cc LIBS cocoa_dem)
# Verification 5: same results for 1 and 2 threads; restart equals an
# uninterrupted run (a real SIGKILL after the first checkpoint).
cocoa_script_test(NAME dem.determinism NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_determinism.py)

# Issue 15, item 5: the tiny box's quantiles.csv against its reference
# (tests/dem/prm/dem.tiny_box.expected/), so that a change meant to leave the
# results alone shows if it does not. Tolerance: the file's 10 printed
# digits. The run is bit for bit the same for a given build and any number
# of threads, but chaotic: 1e-13 relative on the grain density moves the
# quantiles by up to 17 % of their range (1 % on the damping constant, by
# up to 1.4 %), so another compiler, CPU or order of the sums moves it too;
# regenerate it then with tools/update-references (README, "Tests").
set(_tiny ${CMAKE_CURRENT_SOURCE_DIR}/prm/tiny_box.prm)
cocoa_prm_test(NAME dem.tiny_box EXE cocoa-dem PRM ${_tiny}
  TOLERANCE "-r 1e-9" OUTPUTS quantiles.csv)

# Bad input stops the run before any work, naming the entry and the limit.
cocoa_error_test(NAME dem.input.step_above_limit
  REGEX "Entry 'DEM/Time/Time step' = '1e-6'.*exceeds the stability limit 9\\.9[0-9]*e-08 s.*impact speed 5\\.23"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${_tiny} --set "DEM/Time/Time step=1e-6")
cocoa_error_test(NAME dem.input.radii
  REGEX "Entry 'DEM/Grains/Maximum radius' = '1e-4'.*must not be smaller than 'Minimum radius'"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${_tiny} --set "DEM/Grains/Maximum radius=1e-4")
cocoa_error_test(NAME dem.input.table_order
  REGEX "Floor/Table file.*bad_table.csv.*data row 3: times must increase"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${_tiny} --set "DEM/Floor/Driver=table"
          --set "DEM/Floor/Table file=${CMAKE_CURRENT_SOURCE_DIR}/prm/bad_table.csv")
# The bound is in the pattern (--print-parameters shows it).
cocoa_error_test(NAME dem.input.restitution
  REGEX "--set 'DEM/Contact/Restitution coefficient=0\\.1'.*does not match.*Double 0\\.14\\.\\.\\.1 "
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${_tiny} --set "DEM/Contact/Restitution coefficient=0.1")
cocoa_error_test(NAME dem.input.cohesion_cutoff
  REGEX "Entry 'DEM/Contact/Cohesion/Cutoff gap' = '1e-3'.*exceeds half of 'DEM/Neighbour search/Skin' = 0\\.0001 m"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${_tiny}
          --set "DEM/Contact/Cohesion/Model=van der Waals" --set "DEM/Contact/Cohesion/Cutoff gap=1e-3")
cocoa_error_test(NAME dem.input.unknown_law
  REGEX "Law"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${_tiny} --set "DEM/Contact/Law=hooke")

# Verification 6: the LAMMPS cross-check on the 22,000-grain box of
# prm/dem/box_P1ms.prm over 2 ms (label long: it makes a packing and runs both
# codes, about 10 minutes on 2 cores). Tolerances (doc/dem.md): heights within
# 0.25 mm (about one mean grain radius), vertical velocities within 5 % of the
# floor's peak speed (0.0785 m/s), a front may arrive 25 us earlier or later.
cocoa_script_test(NAME dem.lammps_cross_check NP 2 LABELS long
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_lammps.sh ${CMAKE_SOURCE_DIR}/prm/dem/box_P1ms.prm
          2e-3 2 2.5e-4 0.0785 2.5e-5 "DEM/Packing/File=")

# Issue 8, the rubble-pile aggregate: the gravity tree against direct
# summation (and independent of order and threads); the packing's mass,
# radius and quietness, bound when left alone, momentum through the impact,
# receiver files read by the wave stage's reader, threads and restart.
cocoa_unit_test(NAME dem_gravity SOURCES test_gravity.cc LIBS cocoa_dem)
# Issue 17: the relation k_n <-> P speed (mean diameter, inverse functions).
cocoa_unit_test(NAME dem_aggregate_stiffness SOURCES test_aggregate_stiffness.cc LIBS cocoa_dem)
cocoa_script_test(NAME dem.aggregate NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_aggregate.py
          $<TARGET_FILE:read_receiver_files>)
set(_agg ${CMAKE_CURRENT_SOURCE_DIR}/prm/tiny_aggregate.prm)
# Issue 17: k_n from a target P speed reproduces that speed (probe of a
# small aggregate, two targets, within 10 %); the steps follow from k_n.
# Label long: it does NOT pass yet (measured 65.8 m/s for 100 and 44.3 m/s
# for 50, doc/cross_validation.md) and takes 2-7 min on the shared machine.
cocoa_script_test(NAME dem.aggregate_stiffness NP 2 LABELS long
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_aggregate_stiffness.py)
cocoa_error_test(NAME dem.input.aggregate_target_speed
  REGEX "Entry 'DEM/Aggregate/Target P speed' = '100'.*conflicts with 'DEM/Aggregate/Maximum overlap' = 0.01"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${CMAKE_CURRENT_SOURCE_DIR}/prm/tiny_aggregate.prm
          --set "DEM/Aggregate/Target P speed=100")
cocoa_error_test(NAME dem.input.aggregate_step
  REGEX "Entry 'DEM/Aggregate/Time/Impact phase time step' = '1'.*impact-phase step 1 s exceeds its stability limit"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${_agg} --set "DEM/Aggregate/Time/Impact phase time step=1")
cocoa_error_test(NAME dem.input.aggregate_cohesion
  REGEX "Entry 'DEM/Contact/Cohesion/Model' = 'van der Waals'.*the aggregate has no cohesion"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${_agg} --set "DEM/Contact/Cohesion/Model=van der Waals")
cocoa_error_test(NAME dem.input.aggregate_grains
  REGEX "Entry 'DEM/Grains/Maximum radius' = '20'.*at most a fifth"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa-dem --validate ${_agg} --set "DEM/Grains/Maximum radius=20")

# Issue 19: launches recorded without flying give the full flight's launch
# statistics (lofted fraction, launch-speed quantiles) within 2 %, ending
# earlier; bit-identical for 1 and 2 threads; a box whose table ends with the
# floor moving (held) ends soon after its table (the end criterion in the
# floor's frame).
cocoa_script_test(NAME dem.launch_removal NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_launch_removal.py)

# Issue 19, item 2: the resolution study of the DEM box (label long: box
# width, grain size, Young's modulus, packing seeds, for the weak, middle and
# strong floor pulses of the nominal; prm/studies/dem_resolution.json).
cocoa_script_test(NAME dem.resolution_study NP 2 LABELS long
  COMMAND ${COCOA_PYTHON} ${CMAKE_SOURCE_DIR}/tools/study.py
          ${CMAKE_SOURCE_DIR}/prm/studies/dem_resolution.json --bin ${CMAKE_BINARY_DIR}/bin
          --out ${CMAKE_CURRENT_BINARY_DIR}/dem_resolution)

# Issue 15, item 3: the struct defaults of the box and aggregate settings are
# the declared defaults of their entries.
cocoa_unit_test(NAME dem_declared_defaults SOURCES test_declared_defaults.cc LIBS cocoa_dem)

# Issue 20, item 2: the aggregate at SIGTERM (after its first periodic
# checkpoint) writes a checkpoint, exits 143 naming it, leaves no temporary;
# the same command completes bit for bit like an uninterrupted run (about
# 15 s).
cocoa_script_test(NAME dem.aggregate_signal
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_aggregate_signal.py)
