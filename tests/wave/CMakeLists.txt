cocoa_unit_test(NAME wave_units SOURCES test_wave_units.cc test_wave_declared_defaults.cc
  LIBS cocoa_wave cocoa_common)

# Verification of the explicit solver (issue 3, tests 1-6).
function(cocoa_wave_test _name _source _np)
  add_executable(test_${_name} ${_source} ${COCOA_TEST_TOOLS}/gtest_main_mpi.cc)
  target_link_libraries(test_${_name} cocoa_wave cocoa_common GTest::gtest)
  cocoa_setup_target(test_${_name})
  if(${_np} GREATER 1)
    add_test(NAME wave.${_name} COMMAND ${COCOA_MPIEXEC} -np ${_np} $<TARGET_FILE:test_${_name}>)
  else()
    add_test(NAME wave.${_name} COMMAND test_${_name})
  endif()
  set_tests_properties(wave.${_name} PROPERTIES LABELS "quick;wave;verification"
    PROCESSORS ${_np} ENVIRONMENT "${COCOA_TEST_ENV}")
endfunction()
cocoa_wave_test(mms test_mms.cc 1)
cocoa_wave_test(energy test_energy.cc 1)
cocoa_wave_test(lamb test_lamb.cc 2)
cocoa_wave_test(impulse test_impulse.cc 2)
# Issue 17 item 3: the Hertz traction as a force table reproduces the
# analytic-source run to twice its interpolation error; the momentum is the
# table's integral.
cocoa_wave_test(source_table test_source_table.cc 1)

# 5. Receivers from 1 and 2 MPI ranks agree to 1e-10 relative.
cocoa_script_test(NAME wave.ranks NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_ranks.py)

# The checkpoint: SIGTERM and kill -9 of a 2-rank elastoplastic run, resumed
# bit for bit; a damaged checkpoint named; another rank count said.
cocoa_script_test(NAME wave.checkpoint NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_checkpoint.py)
set_tests_properties(wave.checkpoint PROPERTIES TIMEOUT 300)
# The same for the implicit (Newmark) scheme: its acceleration checkpointed too.
cocoa_script_test(NAME wave.checkpoint_implicit NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_checkpoint.py --implicit)
set_tests_properties(wave.checkpoint_implicit PROPERTIES TIMEOUT 300)
# A standalone run's identity is its physics: killed, rerun with another
# checkpoint interval, it resumes and equals the uninterrupted run; with a
# changed physical entry it is another run (common/run_identity.h).
cocoa_script_test(NAME wave.identity NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_identity.py)
set_tests_properties(wave.identity PROPERTIES TIMEOUT 300)

# Issue 16, item 5: mesh refinement of the elastoplastic nominal (h = 8.5, 6,
# 4.25 m, first 2 s; label long, about 25 min): energy balance, the source
# converged to 1 %, the far field's peak v_r to 10 % (not met on 2026-12-22:
# -30 %, doc/wave.md "Refinement study of the elastoplastic nominal").
cocoa_script_test(NAME wave.refinement_plastic NP 2 LABELS long
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_refinement_plastic.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/refinement_plastic)
set_tests_properties(wave.refinement_plastic PROPERTIES TIMEOUT 7200)
# The same with the Duvaut-Lions regularisation, tau = 0.2 s
# (prm/studies/refinement_viscoplastic.json; about 50 min here): the far field
# converges (-0.6 to -2.7 % from 6 to 4.25 m); the source work to 2 % (measured
# 1.12 %, 2.3 % from 8.5 to 6 m), doc/wave.md "Viscoplastic regularisation".
cocoa_script_test(NAME wave.refinement_viscoplastic NP 2 LABELS long
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_refinement_plastic.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/refinement_viscoplastic
          refinement_viscoplastic 0.02)
set_tests_properties(wave.refinement_viscoplastic PROPERTIES TIMEOUT 7200)

# Issue 21: the nominal case's wave snapshots (prm/dimorphos.prm's snapshot
# interval, on a coarse mesh) open in ParaView's readers (python3-paraview)
# and show the field surface_history.h5 records.
cocoa_script_test(NAME wave.snapshots_paraview NP 2
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_snapshots_nominal.sh ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_SOURCE_DIR}/prm/dimorphos.prm)

# A .prm + expected output test (regression guard at a stated tolerance:
# the per-theta-bin metrics to 1e-7 relative).
cocoa_prm_test(NAME wave.small EXE cocoa-wave PRM ${CMAKE_CURRENT_SOURCE_DIR}/prm/small.prm
  NP 2 TOLERANCE "-r 1e-7 -a 1e-14" OUTPUTS theta_bins.csv
  SET "Wave/Output/Snapshot interval=0")

# 6. Bad input: each class stops with its message.
set(_w ${CMAKE_BINARY_DIR}/bin/cocoa-wave)
set(_p ${CMAKE_CURRENT_SOURCE_DIR}/prm)
set(_nominal ${CMAKE_SOURCE_DIR}/prm/wave/dimorphos.prm)
cocoa_error_test(NAME wave.input.missing_mesh
  REGEX "Entry 'Wave/Mesh/File' = 'no_such.msh'.*does not exist"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Mesh/Type=gmsh file" --set "Wave/Mesh/File=no_such.msh")
cocoa_error_test(NAME wave.input.garbage_mesh
  REGEX "Cannot read the mesh '.*garbage.msh'"
  COMMAND ${_w} ${_nominal} --overwrite --set "Output directory=bad_mesh" --set "Wave/Mesh/Type=gmsh file"
          --set "Wave/Mesh/File=${_p}/garbage.msh")
cocoa_error_test(NAME wave.input.tangled_cell
  REGEX "inverted or tangled cell near"
  COMMAND ${_w} ${_nominal} --overwrite --set "Output directory=tangled" --set "Wave/Mesh/Type=gmsh file"
          --set "Wave/Mesh/File=${_p}/tangled_hex.msh" --set "Wave/Discretization/Degree=1")
cocoa_error_test(NAME wave.input.missing_boundary_id
  REGEX "6 boundary faces lack the surface boundary id 1"
  COMMAND ${_w} ${_nominal} --overwrite --set "Output directory=untagged" --set "Wave/Mesh/Type=gmsh file"
          --set "Wave/Mesh/File=${_p}/untagged_hex.msh")
cocoa_error_test(NAME wave.input.poisson_ratio
  REGEX "Entry 'Wave/Material/Poisson ratio' = '0.6' \\(--set override.*Poisson ratio must lie in \\(-1, 0.5\\)"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Material/Elastic parameters=moduli"
          --set "Wave/Material/Poisson ratio=0.6")
cocoa_error_test(NAME wave.input.wave_speeds
  REGEX "Entry 'Wave/Material/S speed' = '90'.*Poisson ratio would be <= -1"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Material/S speed=90")
cocoa_error_test(NAME wave.input.negative_density
  REGEX "Entry 'Wave/Material/Density' = '-5'.*density must be positive"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Material/Density=-5")
cocoa_error_test(NAME wave.input.time_step
  REGEX "Time step' = 0.5 s exceeds the stable limit.*Set Time step to at most [0-9.e-]+ s"
  COMMAND ${_w} ${_p}/small.prm --overwrite --set "Output directory=big_step" --set "Wave/Time stepping/Time step=0.5")
cocoa_error_test(NAME wave.input.source_off_mesh
  REGEX "The point force at 30 30 30 m lies outside the mesh"
  COMMAND ${_w} ${_nominal} --overwrite --set "Output directory=off_mesh" --set "Wave/Mesh/Type=gmsh file"
          --set "Wave/Mesh/File=${_p}/one_hex.msh" --set "Wave/Source/Type=point force"
          --set "Wave/Source/Model=prescribed traction" --set "Wave/Source/Point=30, 30, 30")
cocoa_error_test(NAME wave.input.patch_too_large
  REGEX "Entry 'Wave/Source/Patch radius' = '50'.*cover a large part of the body"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Source/Patch radius=50")
cocoa_error_test(NAME wave.input.point_force_outside
  REGEX "Entry 'Wave/Source/Point' = '0, 0, 100'.*outside the body"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Source/Type=point force"
          --set "Wave/Source/Model=prescribed traction" --set "Wave/Source/Point=0, 0, 100")

# Issue 4: constant-Q viscoelasticity.
cocoa_wave_test(attenuation test_attenuation.cc 2)
# Issue 4: implicit Newmark on PETSc and Trilinos.
cocoa_script_test(NAME wave.implicit NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_implicit.py)
# Issue 4: ellipsoid, shape model and layered material.
cocoa_wave_test(shapes test_shapes.cc 2)
# Issue 4: the refinement/parameter study driver.
cocoa_script_test(NAME wave.study NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_study.py)

# Issue 16: frictional plasticity, self-gravity prestress, energy budget.
cocoa_unit_test(NAME plasticity SOURCES test_plasticity.cc LIBS cocoa_wave cocoa_common)
cocoa_wave_test(plastic_waves test_plastic_waves.cc 1)
cocoa_wave_test(energy_budget test_energy_budget.cc 2)
# The energy budget every Wave/Output/Energy interval: every row closes and
# equals the row of a budget at every step; the records unchanged.
cocoa_script_test(NAME wave.energy_interval NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_energy_interval.py)
# The explicit record's last sample at the end time (and a cross-section
# there), equal to a longer run's sample at that time.
cocoa_script_test(NAME wave.record_end NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_record_end.py)
cocoa_error_test(NAME wave.input.friction_angle
  REGEX "Entry 'Wave/Material/Plasticity/Friction angle' = '95' \\(--set override.*friction angle must lie in \\(0, 90\\)"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Material/Plasticity/Friction angle=95")
cocoa_error_test(NAME wave.input.negative_cohesion
  REGEX "Entry 'Wave/Material/Plasticity/Cohesion' = '-1'.*a cohesion cannot be negative"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Material/Plasticity/Cohesion=-1")
cocoa_error_test(NAME wave.input.negative_relaxation_time
  REGEX "Entry 'Wave/Material/Plasticity/Viscous relaxation time' = '-0.1'.*a relaxation time cannot be negative"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Material/Plasticity/Viscous relaxation time=-0.1")
cocoa_error_test(NAME wave.input.plastic_implicit
  REGEX "Entry 'Wave/Material/Rheology' = 'elastoplastic'.*explicit scheme only"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Material/Rheology=elastoplastic"
          --set "Wave/Time stepping/Scheme=implicit")
cocoa_error_test(NAME wave.input.contact_point_force
  REGEX "Entry 'Wave/Source/Model' = 'projectile contact'.*needs Wave/Source/Type = surface patch"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Source/Type=point force" --set "Wave/Source/Point=0, 0, 10")
# The force table (Time function = table): each problem stops the check,
# naming the entry, the file and the line. _t: the table in tests/wave/prm.
set(_table --set "Wave/Source/Model=prescribed traction" --set "Wave/Source/Time function=table")
function(cocoa_force_table_test _name _t _regex)
  cocoa_error_test(NAME wave.input.force_table_${_name}
    REGEX "Entry 'Wave/Source/${_regex}"
    COMMAND ${_w} --validate ${_nominal} ${_table} --set "Wave/Source/Force table=${_p}/${_t}" ${ARGN})
endfunction()
cocoa_force_table_test(missing no_such.csv
  "Force table' = '.*no_such.csv'.*the file '.*no_such.csv' does not exist")
cocoa_error_test(NAME wave.input.force_table_unset
  REGEX "Entry 'Wave/Source/Force table' = ''.*Time function = table needs a force table"
  COMMAND ${_w} --validate ${_nominal} ${_table})
cocoa_force_table_test(one_row force_table_one_row.csv
  "Force table'.*force_table_one_row.csv' has fewer than two rows \\(1 in 3 lines\\)")
cocoa_force_table_test(repeated_time force_table_repeated_time.csv
  "Force table'.*line 4 of the force table '.*force_table_repeated_time.csv': the time 0.100* s does not exceed the previous one")
cocoa_force_table_test(nan force_table_nan.csv
  "Force table'.*line 3 of the force table '.*force_table_nan.csv': force_N 'nan' is not a finite number")
cocoa_force_table_test(negative force_table_negative.csv
  "Force table'.*line 4 of the force table '.*force_table_negative.csv': the force -5.0* N is negative; a contact pushes")
cocoa_force_table_test(column force_table_wrong_column.csv
  "Force table'.*line 1 of the force table '.*force_table_wrong_column.csv'\\) has no column 'force_N'")
cocoa_force_table_test(momentum force_table_good.csv
  "Momentum' = '5e6'.*the force is applied as tabulated.*leave Momentum at 0"
  --set "Wave/Source/Momentum=5e6")
cocoa_error_test(NAME wave.input.force_table_contact
  REGEX "Entry 'Wave/Source/Time function' = 'table'.*drives the prescribed traction only; with Model = projectile contact"
  COMMAND ${_w} --validate ${_nominal} --set "Wave/Source/Time function=table"
          --set "Wave/Source/Force table=${_p}/force_table_good.csv")
add_test(NAME wave.input.force_table_valid
  COMMAND ${_w} --validate ${_nominal} ${_table} --set "Wave/Source/Force table=${_p}/force_table_good.csv")
set_tests_properties(wave.input.force_table_valid PROPERTIES LABELS "quick;wave;input"
  PASS_REGULAR_EXPRESSION "valid parameters for cocoa-wave" ENVIRONMENT "${COCOA_TEST_ENV}")
