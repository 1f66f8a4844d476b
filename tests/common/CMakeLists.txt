# The common layer's unit tests, test_NAME.cc each (parameter_binding:
# issue 15, item 3, entries declared once and bound to their fields).
foreach(_t system parameters parameter_binding io provenance integrity progress xdmf kernels_shared
        time_loop)
  cocoa_unit_test(NAME ${_t} SOURCES test_${_t}.cc LIBS cocoa_common)
endforeach()

# tools/cocoapy, the readers of every tools/ script.
cocoa_script_test(NAME tools.cocoapy COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_cocoapy.py)

# Every JSON and HDF5 file of the tiny pipeline run (the report's
# residuals.json, written by tools/, included) carries its provenance and is
# strict JSON.
cocoa_script_test(NAME provenance.files
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_provenance_files.py
          ${CMAKE_BINARY_DIR}/tests/coupling/output/tiny_pipeline 20)
set_tests_properties(provenance.files PROPERTIES FIXTURES_REQUIRED tiny_pipeline)

# ParaView opens the XDMF files beside the tiny pipeline's HDF5 time series
# (the wave's surface history, the dust states) and those of a tiny DEM
# aggregate's receivers, and shows the HDF5 data (python3-paraview).
cocoa_script_test(NAME xdmf.paraview
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_xdmf_aggregate.sh ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_SOURCE_DIR}/tests/dem/prm/tiny_aggregate.prm
          ${CMAKE_BINARY_DIR}/tests/coupling/output/tiny_pipeline)
set_tests_properties(xdmf.paraview PROPERTIES FIXTURES_REQUIRED tiny_pipeline)

# doc/results.ipynb, executed on the tiny pipeline's results (jupyter
# nbconvert; label long): it loads them through tools/cocoapy, draws the main
# figures and checks its recomputed numbers against report/summary.json.
cocoa_script_test(NAME doc.notebook LABELS long
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_notebook.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/tests/coupling/output/tiny_pipeline)
set_tests_properties(doc.notebook PROPERTIES FIXTURES_REQUIRED tiny_pipeline)

# Bad input stops the run before any work, with a message that names the
# entry, the value and the file.
set(_prm ${CMAKE_CURRENT_SOURCE_DIR}/prm)
cocoa_error_test(NAME input.unknown_entry
  REGEX "unknown_entry.prm.*Line <4>|Line <4>.*unknown_entry.prm.*Radiuss"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa --validate ${_prm}/unknown_entry.prm)
cocoa_error_test(NAME input.ill_typed
  REGEX "ill_typed.prm.*heavy.*Mass|heavy[^$]*Mass"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa --validate ${_prm}/ill_typed.prm)
cocoa_error_test(NAME input.negative_mass
  REGEX "Entry 'System/Dimorphos/Mass' = '-4.83e9' \\(file '.*negative_mass.prm', line 4\\): a mass must be positive"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa --validate ${_prm}/negative_mass.prm)
cocoa_error_test(NAME input.negative_density
  REGEX "Entry 'System/Projectile/Density' = '-1'.*density must be positive"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa --validate ${_prm}/negative_mass.prm
          --set "System/Dimorphos/Mass=4.83e9" --set "System/Projectile/Density=-1")
cocoa_error_test(NAME input.zero_radius
  REGEX "Entry 'System/Dimorphos/Radius' = '0' \\(--set override.*radius must be positive"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa --validate ${CMAKE_SOURCE_DIR}/prm/dimorphos.prm
          --set "System/Dimorphos/Radius=0")
cocoa_error_test(NAME input.missing_file
  REGEX "Cannot open the parameter file 'no_such.prm'"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa no_such.prm)
cocoa_error_test(NAME input.bad_override
  REGEX "--set 'System/Dimorphos' has no '='|has no '='"
  COMMAND ${CMAKE_BINARY_DIR}/bin/cocoa ${CMAKE_SOURCE_DIR}/prm/dimorphos.prm --set "System/Dimorphos")
cocoa_script_test(NAME input.keeps_earlier_results
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/keeps_earlier_results.sh)
cocoa_script_test(NAME summary.system_json
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py)

# The readers of the receiver files (wave and DEM write the same files): a
# small executable that the DEM aggregate test runs on both stages' results.
add_executable(read_receiver_files read_receiver_files.cc)
target_link_libraries(read_receiver_files cocoa_common)
cocoa_setup_target(read_receiver_files)

# Every executable answers --version with its version and git revision.
foreach(_exe cocoa cocoa-wave cocoa-dem cocoa-dispersion cocoa-photometry cocoa-compare)
  cocoa_script_test(NAME version.${_exe}
    COMMAND ${COCOA_TEST_TOOLS}/check_version.sh ${CMAKE_BINARY_DIR}/bin/${_exe} ${PROJECT_VERSION})
endforeach()

# A CPU lacking an instruction set the build uses stops every executable at
# once with a message naming it (as if this CPU lacked AVX2, which both the
# native and the portable x86-64-v3 builds use), before MPI starts.
foreach(_exe cocoa cocoa-wave cocoa-dem)
  cocoa_error_test(NAME cpu.refused.${_exe}
    REGEX "this CPU lacks instructions this build of cocoa uses: avx2\\..*-DCOCOA_NATIVE=OFF"
    COMMAND env COCOA_CPU_CHECK_AS_IF_MISSING=avx2 ${CMAKE_BINARY_DIR}/bin/${_exe} --version)
endforeach()

# The signal poll every rank agrees on, blocking and pipelined (2 ranks).
add_executable(test_interrupt test_interrupt.cc ${COCOA_TEST_TOOLS}/gtest_main_mpi.cc)
target_link_libraries(test_interrupt cocoa_common GTest::gtest)
cocoa_setup_target(test_interrupt)
add_test(NAME unit.interrupt COMMAND ${COCOA_MPIEXEC} -np 2 $<TARGET_FILE:test_interrupt>)
set_tests_properties(unit.interrupt PROPERTIES LABELS "quick;unit" ENVIRONMENT "${COCOA_TEST_ENV}")
