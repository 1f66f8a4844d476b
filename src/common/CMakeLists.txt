# The version and git revision, recorded at configure time into a generated
# source (only that file recompiles when they change). Outside a git checkout
# (a release tarball) the revision is COCOA_REVISION if given, else "unknown".
set(COCOA_REVISION "" CACHE STRING
    "Revision recorded in --version and in every output (empty: ask git)")
if(COCOA_REVISION)
  set(_revision ${COCOA_REVISION})
else()
  set(_revision "unknown")
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE _described RESULT_VARIABLE _git_status
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(_git_status EQUAL 0 AND _described)
      set(_revision ${_described})
      # Configure again when HEAD moves (a commit, a checkout).
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --absolute-git-dir
                      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                      OUTPUT_VARIABLE _git_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --symbolic-full-name HEAD
                      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                      OUTPUT_VARIABLE _git_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-common-dir
                      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                      OUTPUT_VARIABLE _git_common OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      get_filename_component(_git_common ${_git_common} ABSOLUTE BASE_DIR ${CMAKE_SOURCE_DIR})
      foreach(_f ${_git_dir}/HEAD ${_git_common}/${_git_ref})
        if(EXISTS ${_f})
          set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_f})
        endif()
      endforeach()
    endif()
  endif()
endif()
set(COCOA_REVISION_TEXT ${_revision})
configure_file(version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/version.cc @ONLY)
message(STATUS "cocoa ${PROJECT_VERSION}, revision ${_revision}")

add_library(cocoa_common STATIC
  application.cc
  cpu_check.cc
  csv.cc
  data_directory.cc
  epoch.cc
  file_integrity.cc
  hash.cc
  hdf5_file.cc
  interrupt.cc
  json.cc
  output_directory.cc
  parameter_binding.cc
  parameters.cc
  progress.cc
  provenance.cc
  receiver_metrics.cc
  run_identity.cc
  sha256.cc
  surface_receivers.cc
  system.cc
  xdmf.cc
  ${CMAKE_CURRENT_BINARY_DIR}/version.cc)
cocoa_setup_target(cocoa_common)
target_link_libraries(cocoa_common nlohmann_json::nlohmann_json)
set_source_files_properties(cpu_check.cc PROPERTIES
  COMPILE_DEFINITIONS "COCOA_ARCH_FLAGS=\"${COCOA_ARCH_FLAGS}\"")
