add_library(cocoa_wave STATIC
  attenuation.cc
  cell_records.cc
  checkpoint.cc
  elastic_operator.cc
  mesh.cc
  newmark_integrator.cc
  plasticity.cc
  prestress.cc
  projectile_contact.cc
  point_evaluator.cc
  receiver_set.cc
  settings.cc
  shape.cc
  snapshot_writer.cc
  source_load.cc
  source_force_table.cc
  source_time_function.cc
  stage.cc
  tridiagonal_eigenvalue.cc
  wave_solver.cc)
target_link_libraries(cocoa_wave cocoa_common)
cocoa_setup_target(cocoa_wave)
target_compile_definitions(cocoa_wave PRIVATE COCOA_MESH_DIR="${CMAKE_SOURCE_DIR}/meshes")

# Explicit SIMD for the matrix-free operator. Debian's deal.II is configured
# without vectorization (VectorizedArray of width 1). The operator's files are
# compiled against a copy of deal.II's config.h with the vector width of this
# CPU (made here, at configure time, in the build tree) and instantiate the
# matrix-free templates themselves; see elastic_operator.cc.
option(COCOA_SIMD "Vectorize the wave operator over cells with the CPU's SIMD width" ON)
set(_simd_sources elastic_operator.cc simd_factories.cc simd_face_factories.cc)
if(COCOA_SIMD)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "${COCOA_ARCH_FLAGS}")
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no\n#endif\nint main(){}" COCOA_HAVE_AVX512)
  check_cxx_source_compiles("#ifndef __AVX__\n#error no\n#endif\nint main(){}" COCOA_HAVE_AVX)
  unset(CMAKE_REQUIRED_FLAGS)
  set(_width 0)
  if(COCOA_HAVE_AVX512)
    set(_width 512)
  elseif(COCOA_HAVE_AVX)
    set(_width 256)
  endif()
  set(_config "")
  foreach(_dir ${DEAL_II_INCLUDE_DIRS} /usr/include)
    if(NOT _config AND EXISTS ${_dir}/deal.II/base/config.h)
      set(_config ${_dir}/deal.II/base/config.h)
    endif()
  endforeach()
  if(_width GREATER 0 AND _config)
    file(READ ${_config} _text)
    string(REGEX REPLACE "#define DEAL_II_VECTORIZATION_WIDTH_IN_BITS [0-9]+"
           "#define DEAL_II_VECTORIZATION_WIDTH_IN_BITS ${_width}" _text "${_text}")
    file(WRITE ${CMAKE_BINARY_DIR}/simd_include/deal.II/base/config.h.new "${_text}")
    configure_file(${CMAKE_BINARY_DIR}/simd_include/deal.II/base/config.h.new
                   ${CMAKE_BINARY_DIR}/simd_include/deal.II/base/config.h COPYONLY)
    set_source_files_properties(${_simd_sources} PROPERTIES
      INCLUDE_DIRECTORIES ${CMAKE_BINARY_DIR}/simd_include
      COMPILE_DEFINITIONS COCOA_SIMD
      # GCC 12 warns inside its own avx512fintrin.h (_mm512_undefined_pd).
      COMPILE_OPTIONS "-Wno-maybe-uninitialized")
    target_sources(cocoa_wave PRIVATE simd_factories.cc simd_face_factories.cc)
    message(STATUS "cocoa: wave operator vectorized over cells, ${_width}-bit SIMD")
  else()
    message(STATUS "cocoa: wave operator without explicit SIMD")
  endif()
endif()
