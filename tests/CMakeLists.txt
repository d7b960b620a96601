find_package(GTest REQUIRED)
add_executable(triaxlab_tests
  engine/analysis_test.cpp
  engine/config_test.cpp
  engine/contact_laws_test.cpp
  engine/control_test.cpp
  engine/determinism_test.cpp
  engine/generator_test.cpp
  engine/local_strain_test.cpp
  engine/walls_test.cpp
  engine/triaxial_trends_test.cpp
)
target_link_libraries(triaxlab_tests PRIVATE triaxlab_io GTest::gtest GTest::gtest_main triaxlab_warnings)
include(GoogleTest)
gtest_discover_tests(triaxlab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# The CLI end to end: a short run writes the files other tools script against.
add_test(NAME cli_run_writes_summary_csv_and_vtk
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_run -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_check.cmake)
add_test(NAME cli_bad_config_exits_2
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_config_check.cmake)
add_test(NAME cli_presets_load
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESETS=${PROJECT_SOURCE_DIR}/resources/presets
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/presets_check.cmake)
