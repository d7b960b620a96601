# triaxlab_plots: QtCharts figures shared by the desktop lab and the CLI (PNG export with the
# offscreen Qt platform, no display). Qt Widgets + Charts only, no VTK.
add_library(triaxlab_plots sweep_plots.cpp compare_plots.cpp fingerprint_plots.cpp run_plots.cpp chart_style.cpp field_labels.cpp)
target_include_directories(triaxlab_plots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triaxlab_plots PUBLIC triaxlab_io Qt5::Widgets Qt5::Charts PRIVATE triaxlab_warnings)
