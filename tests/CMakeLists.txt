# Test suite. Labels: `quick` (the default suite, README's test command) and
# `long` (studies and reference resolutions, run by hand).
find_package(GTest REQUIRED)

set(COCOA_TEST_TOOLS ${CMAKE_CURRENT_SOURCE_DIR}/tools)
set(COCOA_TEST_ENV
  "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1" "OMPI_MCA_btl_vader_single_copy_mechanism=none"
  "COCOA_PYTHON=${COCOA_PYTHON}" "COCOA_MPIEXEC=${COCOA_MPIEXEC}"
  "COCOA_NUMDIFF=${COCOA_NUMDIFF}" "COCOA_BIN=${CMAKE_BINARY_DIR}/bin"
  "COCOA_SOURCE=${CMAKE_SOURCE_DIR}")

# Unit tests of pure functions (GoogleTest).
function(cocoa_unit_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(test_${T_NAME} ${T_SOURCES} ${COCOA_TEST_TOOLS}/gtest_main_mpi.cc)
  target_link_libraries(test_${T_NAME} ${T_LIBS} GTest::gtest)
  cocoa_setup_target(test_${T_NAME})
  if(NOT T_LABELS)
    set(T_LABELS quick)
  endif()
  add_test(NAME unit.${T_NAME} COMMAND test_${T_NAME})
  set_tests_properties(unit.${T_NAME} PROPERTIES LABELS "${T_LABELS};unit"
                       ENVIRONMENT "${COCOA_TEST_ENV}")
endfunction()

# An application test: run EXE on PRM (with NP MPI ranks) and compare the
# listed OUTPUTS with the files in tests/<dir>/<NAME>.expected/ by numdiff at
# the stated TOLERANCE (numdiff options, e.g. "-r 1e-8 -a 1e-12"). It also
# has the label `reference`: tools/update-references rewrites the expected
# files of these tests from a fresh run.
function(cocoa_prm_test)
  cmake_parse_arguments(T "" "NAME;EXE;PRM;NP;TOLERANCE" "OUTPUTS;LABELS;SET" ${ARGN})
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS quick)
  endif()
  get_filename_component(_dir ${T_PRM} DIRECTORY)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/output/${T_NAME})
  add_test(NAME ${T_NAME}
    COMMAND ${COCOA_TEST_TOOLS}/run_prm_test.sh
            ${CMAKE_BINARY_DIR}/bin/${T_EXE} ${T_NP} ${T_PRM} ${_out}
            ${_dir}/${T_NAME}.expected "${T_TOLERANCE}" "${T_SET}" ${T_OUTPUTS})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS};reference"
                       PROCESSORS ${T_NP} ENVIRONMENT "${COCOA_TEST_ENV}")
endfunction()

# A bad-input test: COMMAND must fail (non-zero exit) and print a message
# matching REGEX (extended regular expression).
function(cocoa_error_test)
  cmake_parse_arguments(T "" "NAME;REGEX" "COMMAND;LABELS" ${ARGN})
  if(NOT T_LABELS)
    set(T_LABELS quick)
  endif()
  add_test(NAME ${T_NAME}
    COMMAND ${COCOA_TEST_TOOLS}/expect_error.sh "${T_REGEX}" ${T_COMMAND}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS};input"
                       ENVIRONMENT "${COCOA_TEST_ENV}")
endfunction()

# A test that is a script (shell or Python) given a command line.
function(cocoa_script_test)
  cmake_parse_arguments(T "" "NAME;NP" "COMMAND;LABELS" ${ARGN})
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS quick)
  endif()
  add_test(NAME ${T_NAME} COMMAND ${T_COMMAND}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}"
                       PROCESSORS ${T_NP} ENVIRONMENT "${COCOA_TEST_ENV}")
endfunction()

foreach(_dir common wave dem dispersion photometry coupling compare install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()

# The C++ files listed in tests/tools/format_files.txt stay formatted as
# .clang-format says (tools/check-format; issue 15, item 4).
find_program(COCOA_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(COCOA_CLANG_FORMAT)
  cocoa_script_test(NAME tools.format
    COMMAND env CLANG_FORMAT=${COCOA_CLANG_FORMAT} ${CMAKE_SOURCE_DIR}/tools/check-format)
else()
  message(WARNING "cocoa: clang-format not found; the test tools.format is not registered")
endif()

# Every app's declared defaults pinned, entry by entry (issue 15, item 3: a
# struct default bound to its entry that moves fails here; run hashes hang on
# these texts). Regenerate with tools/update-references BUILD -R tools.print_parameters.
cocoa_script_test(NAME tools.print_parameters LABELS quick reference
  COMMAND ${COCOA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_print_parameters.py
          ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_SOURCE_DIR}/tools/print_parameters.expected)
