# The engine: Eigen and OpenMP only (no Qt, no VTK, no JSON).
add_library(triaxlab_engine
  src/analysis.cpp
  src/config.cpp
  src/contact_laws.cpp
  src/grain_size.cpp
  src/local_strain.cpp
  src/membrane.cpp
  src/shear_band.cpp
  src/generator.cpp
  src/neighbour_list.cpp
  src/walls.cpp
  src/world.cpp
  src/energy.cpp
  src/hertz_batch.cpp
  src/packed_integrate.cpp
  src/specimen_state.cpp
  src/triaxial_protocol.cpp
  src/version.cpp
)
target_include_directories(triaxlab_engine PUBLIC include PRIVATE src ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The version and git commit (version.cpp), refreshed at every build.
add_custom_target(triaxlab_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/triaxlab_version_generated.h -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/triaxlab_version_generated.h
  COMMENT "triaxlab version and commit")
add_dependencies(triaxlab_engine triaxlab_version_header)
target_link_libraries(triaxlab_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX Threads::Threads PRIVATE triaxlab_warnings)
target_compile_options(triaxlab_engine PRIVATE $<$<CONFIG:Release>:-O3>)
# The batch kernel runs square roots and divisions in SIMD lanes for every pair and selects the
# results, which errno and trapping floating-point exceptions (neither used here) would forbid.
set_source_files_properties(src/hertz_batch.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# The batch kernel's integration (packed_integrate.cpp) repeats World::integrate's arithmetic
# bit for bit: neither may fuse a multiply and an add on its own, even with -march=native (nor
# energy.cpp, which compiles the walls' inline band geometry of walls.h as world.cpp does).
set_source_files_properties(src/packed_integrate.cpp src/world.cpp src/energy.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

# Input/output around the engine: JSON configs, CSV/VTK/summary writers, the series runner.
add_library(triaxlab_io
  io/src/config_json.cpp
  io/src/files.cpp
  io/src/output_folder.cpp
  io/src/resources.cpp
  io/src/model_steps.cpp
  io/src/csv_writer.cpp
  io/src/vtk_writer.cpp
  io/src/vtp_reader.cpp
  io/src/compare.cpp
  io/src/measurements.cpp
  io/src/series_runner.cpp
  io/src/specimen_file.cpp
  io/src/sweep.cpp
  io/src/diagnose.cpp
)
target_include_directories(triaxlab_io PUBLIC io/include)
# The source tree's resources, for programs run from the build tree (resources.cpp); an
# installed program finds <prefix>/share/triaxlab instead.
set_source_files_properties(io/src/resources.cpp PROPERTIES COMPILE_DEFINITIONS TRIAXLAB_SOURCE_RESOURCES="${PROJECT_SOURCE_DIR}/resources")
target_link_libraries(triaxlab_io PUBLIC triaxlab_engine nlohmann_json::nlohmann_json PRIVATE Boost::headers triaxlab_warnings)
