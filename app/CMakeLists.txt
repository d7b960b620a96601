add_executable(triaxlab-cli cli/main.cpp cli/run_command.cpp cli/bench_command.cpp cli/soak_command.cpp cli/progress.cpp cli/sweep_command.cpp cli/model_commands.cpp
  cli/animate_command.cpp)
target_link_libraries(triaxlab-cli PRIVATE triaxlab_io CLI11::CLI11 triaxlab_warnings)

if(TRIAXLAB_MPI_FOUND)
  # Sweeps over MPI ranks (`mpirun -n N triaxlab-cli sweep ...`); the build works without.
  target_compile_definitions(triaxlab-cli PRIVATE TRIAXLAB_HAVE_MPI)
  target_link_libraries(triaxlab-cli PRIVATE MPI::MPI_CXX)
endif()

if(TRIAXLAB_BUILD_GUI)
  # The sweep and run plots as PNG, with the same QtCharts figures as the desktop lab.
  target_sources(triaxlab-cli PRIVATE cli/sweep_plots_command.cpp cli/plot_command.cpp)
  target_compile_definitions(triaxlab-cli PRIVATE TRIAXLAB_HAVE_PLOTS)
  target_link_libraries(triaxlab-cli PRIVATE triaxlab_plots)
endif()

if(TRIAXLAB_BUILD_RENDER)
  # Headless snapshots through OSMesa: libOSMesa first in the link so that plain gl* calls
  # resolve to it, and the glX/glew overrides exported from the executable (RENDERING.md).
  target_sources(triaxlab-cli PRIVATE cli/headless/osmesa_glue.cpp cli/headless/offscreen_renderer.cpp
                                      cli/headless/snapshot_command.cpp cli/headless/band_command.cpp)
  target_compile_definitions(triaxlab-cli PRIVATE TRIAXLAB_HAVE_RENDER)
  set_target_properties(triaxlab-cli PROPERTIES ENABLE_EXPORTS ON)
  target_link_libraries(triaxlab-cli PRIVATE -Wl,--no-as-needed ${OSMESA_LIBRARY} -Wl,--as-needed
                        triaxlab_render VTK::IOXML VTK::IOImage ${CMAKE_DL_LIBS})
endif()

if(TRIAXLAB_BUILD_GUI)
  add_executable(triaxlab gui/main.cpp)
  target_link_libraries(triaxlab PRIVATE triaxlab_gui triaxlab_warnings)
endif()

install(TARGETS triaxlab-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TRIAXLAB_BUILD_GUI)
  install(TARGETS triaxlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
