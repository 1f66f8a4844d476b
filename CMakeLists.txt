# cocoa: impact shaking, regolith lofting and dust on Dimorphos.
cmake_minimum_required(VERSION 3.16)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING
      "Build type: Release (default) or Debug (links deal.II's debug library)" FORCE)
endif()

find_package(deal.II 9.4 QUIET
  HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
if(NOT deal.II_FOUND)
  message(FATAL_ERROR
    "cocoa needs deal.II 9.4 and could not find it.\n"
    "On Debian 12 run tools/setup (it installs libdeal.ii-dev), or pass "
    "-DDEAL_II_DIR=/path/to/deal.II/cmake.")
endif()
set(_cocoa_missing "")
foreach(_feature MPI P4EST PETSC TRILINOS HDF5 GMSH)
  if(NOT DEAL_II_WITH_${_feature})
    list(APPEND _cocoa_missing ${_feature})
  endif()
endforeach()
if(_cocoa_missing)
  message(FATAL_ERROR
    "The deal.II found at ${DEAL_II_PATH} lacks: ${_cocoa_missing}.\n"
    "cocoa needs deal.II configured with MPI, p4est, PETSc, Trilinos, HDF5 "
    "and gmsh (Debian's libdeal.ii-dev has them all).")
endif()

find_package(nlohmann_json 3.9 QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR
    "cocoa needs nlohmann-json 3.9 or later (JSON result files) and could not find it.\n"
    "On Debian 12 run tools/setup (it installs nlohmann-json3-dev), or pass "
    "-Dnlohmann_json_DIR=/path/to/its/cmake folder.")
endif()

deal_ii_initialize_cached_variables()
project(cocoa VERSION 0.1.0 LANGUAGES C CXX)

# The CPU the build is for. ON (what tools/setup and the benchmarks use): this
# machine's, -march=native, the wave operator vectorized with its SIMD width
# (512 bits with AVX-512). OFF: a portable build for any x86-64-v3 CPU (AVX2,
# FMA; Intel Haswell 2013, AMD Excavator 2015 and later), 256-bit SIMD. Every
# executable checks at start that the CPU has what the build uses
# (src/common/cpu_check.cc). Use a fresh build folder when switching.
option(COCOA_NATIVE "Compile for this machine's CPU (-march=native); OFF: any x86-64-v3 CPU" ON)
if(COCOA_NATIVE)
  set(COCOA_ARCH_FLAGS -march=native)
else()
  set(COCOA_ARCH_FLAGS -march=x86-64-v3)
endif()
add_compile_options(${COCOA_ARCH_FLAGS})
message(STATUS "cocoa: compiled with ${COCOA_ARCH_FLAGS}")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(COCOA_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(COCOA_MPIEXEC NAMES mpirun mpiexec)
find_program(COCOA_NUMDIFF NAMES numdiff)

# cocoa_setup_target(target): deal.II flags, includes and libraries.
macro(cocoa_setup_target _target)
  deal_ii_setup_target(${_target})
  target_include_directories(${_target} PRIVATE ${CMAKE_SOURCE_DIR}/src
                                                ${CMAKE_SOURCE_DIR})
endmacro()

add_subdirectory(src)
add_subdirectory(coupling)

# Data the executables find relative to themselves (src/common/data_directory.h):
# PREFIX/share/cocoa once installed; in the build tree, build/share/cocoa links
# to the source's folders.
set(COCOA_DATA_FOLDERS "")
foreach(_d meshes prm tools data)
  if(IS_DIRECTORY ${CMAKE_SOURCE_DIR}/${_d})
    list(APPEND COCOA_DATA_FOLDERS ${_d})
  endif()
endforeach()
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/cocoa)
foreach(_d ${COCOA_DATA_FOLDERS})
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/cocoa/${_d})
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${_d} ${CMAKE_BINARY_DIR}/share/cocoa/${_d} SYMBOLIC)
  endif()
endforeach()

# cmake --install BUILD --prefix PREFIX: PREFIX/bin and PREFIX/share/cocoa.
include(GNUInstallDirs)
install(TARGETS cocoa RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(_stage wave dem dispersion photometry)
  if(TARGET cocoa-${_stage})
    install(TARGETS cocoa-${_stage} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(PROGRAMS tools/cocoa-compare DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${COCOA_DATA_FOLDERS} DESTINATION ${CMAKE_INSTALL_DATADIR}/cocoa
        USE_SOURCE_PERMISSIONS
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
install(FILES LICENSE README.md CITATION.cff doc/results.ipynb DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/cocoa)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
