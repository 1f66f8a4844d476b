# Issue 8: the comparison tool and the calibration.
configure_file(${CMAKE_SOURCE_DIR}/tools/cocoa-compare ${CMAKE_BINARY_DIR}/bin/cocoa-compare COPYONLY)
cocoa_script_test(NAME compare.reader
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_compare_reader.py)
cocoa_script_test(NAME compare.calibration NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.py)
# Issue 17, item 6: the side-by-side page of two chains (synthetic runs with
# known factors, controls, and the tiny chain fed by the tiny aggregate).
cocoa_script_test(NAME compare.page NP 2
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_compare_page.py)
# Issue 17, item 3: the aggregate's projectile force as a wave force table
# (tools/aggregate_force_table.py) on a synthetic record of known force.
cocoa_script_test(NAME compare.force_table
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_aggregate_force_table.py)
