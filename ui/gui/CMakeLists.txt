# triaxlab_gui: the Qt widgets of the desktop lab (the executable is app/gui).
set(CMAKE_AUTOMOC ON)
add_library(triaxlab_gui engine_controller.cpp main_window.cpp plot_panel.cpp setup_panel.cpp sweep_window.cpp compare_window.cpp
  calibration_panel.cpp)
target_include_directories(triaxlab_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triaxlab_gui PUBLIC triaxlab_render triaxlab_io triaxlab_plots Qt5::Widgets Qt5::Charts Qt5::Svg
  VTK::GUISupportQt VTK::RenderingOpenGL2 PRIVATE triaxlab_warnings)
vtk_module_autoinit(TARGETS triaxlab_gui MODULES VTK::RenderingOpenGL2 VTK::GUISupportQt)
