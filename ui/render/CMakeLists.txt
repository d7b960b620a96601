# triaxlab_render: engine snapshot -> VTK scene (no Qt). Used by the GUI and the headless
# snapshot of triaxlab-cli.
add_library(triaxlab_render src/snapshot_adapter.cpp src/band_plane.cpp src/scene.cpp src/state_io.cpp)
target_include_directories(triaxlab_render PUBLIC include)
target_link_libraries(triaxlab_render PUBLIC triaxlab_engine
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersGeneral VTK::RenderingCore
  VTK::RenderingOpenGL2 VTK::RenderingAnnotation VTK::RenderingFreeType VTK::InteractionStyle VTK::IOXML
  PRIVATE triaxlab_io triaxlab_warnings)
vtk_module_autoinit(TARGETS triaxlab_render MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
