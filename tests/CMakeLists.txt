find_package(GTest REQUIRED)
# A sanitized build runs several times slower: every test's time limit is stretched that much
# (the GoogleTest limits here, the others by triaxlab_scale_test_timeouts() in each directory).
set(TRIAXLAB_TEST_TIMEOUT_SCALE 1)
if(TRIAXLAB_SANITIZE)
  set(TRIAXLAB_TEST_TIMEOUT_SCALE 4)
endif()
math(EXPR gtest_timeout "900 * ${TRIAXLAB_TEST_TIMEOUT_SCALE}")
math(EXPR render_gtest_timeout "600 * ${TRIAXLAB_TEST_TIMEOUT_SCALE}")
# Multiplies the time limit of every test add_test made in the calling directory.
function(triaxlab_scale_test_timeouts)
  if(TRIAXLAB_TEST_TIMEOUT_SCALE EQUAL 1)
    return()
  endif()
  get_property(listed DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS listed)
    get_test_property(${t} TIMEOUT limit)
    if(limit)
      math(EXPR limit "${limit} * ${TRIAXLAB_TEST_TIMEOUT_SCALE}")
      set_tests_properties(${t} PROPERTIES TIMEOUT ${limit})
    endif()
  endforeach()
endfunction()
add_executable(triaxlab_tests
  engine/analysis_test.cpp
  engine/batch_kernel_test.cpp
  engine/config_test.cpp
  engine/contact_laws_test.cpp
  engine/contact_effects_test.cpp
  engine/control_test.cpp
  engine/determinism_test.cpp
  engine/generator_test.cpp
  engine/local_strain_test.cpp
  engine/shear_band_test.cpp
  engine/measurements_test.cpp
  engine/sweep_test.cpp
  engine/diagnose_test.cpp
  engine/walls_test.cpp
  engine/integrator_test.cpp
  engine/specimen_state_test.cpp
  engine/common_packing_test.cpp
  engine/membrane_test.cpp
  engine/band_formation_test.cpp
  engine/triaxial_trends_test.cpp
  engine/effects_trends_test.cpp
  engine/rough_contact_test.cpp
  engine/files_test.cpp
  engine/specimen_test.cpp
  engine/energy_test.cpp
)
target_link_libraries(triaxlab_tests PRIVATE triaxlab_io GTest::gtest GTest::gtest_main triaxlab_warnings)
target_compile_definitions(triaxlab_tests PRIVATE TRIAXLAB_DATA="${PROJECT_SOURCE_DIR}/resources/data"
  TRIAXLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(triaxlab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${gtest_timeout})
# The batch kernel's portable version too (the AVX2 one runs above where the CPU has it).
add_test(NAME batch_kernel_portable COMMAND triaxlab_tests --gtest_filter=BatchKernel.*:Determinism.TheSimd*)
set_tests_properties(batch_kernel_portable PROPERTIES ENVIRONMENT "TRIAXLAB_SIMD=off" TIMEOUT 600)

# The diagnosis's acceptance tests (issue 4): synth, diagnose and calibrate --add for each effect
# of the catalogue, 10-20 minutes each on one core.
add_executable(triaxlab_hidden_effect_tests engine/hidden_effect_test.cpp)
target_link_libraries(triaxlab_hidden_effect_tests PRIVATE triaxlab_io GTest::gtest GTest::gtest_main triaxlab_warnings)
target_compile_definitions(triaxlab_hidden_effect_tests PRIVATE TRIAXLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(triaxlab_hidden_effect_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 2700 COST 10000)

# The CLI end to end: a short run writes the files other tools script against.
add_test(NAME cli_run_writes_summary_csv_and_vtk
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_run -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_check.cmake)
# `run --seeds`: packings in parallel, their scatter in summary.json, the mean with a band in the plots.
if(TRIAXLAB_BUILD_GUI)
  set(TRIAXLAB_SEED_PLOTS ON)
else()
  set(TRIAXLAB_SEED_PLOTS OFF)
endif()
add_test(NAME cli_run_seeds_reports_their_scatter
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DPLOTS=${TRIAXLAB_SEED_PLOTS} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_seeds -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/seeds_check.cmake)
set_tests_properties(cli_run_seeds_reports_their_scatter PROPERTIES TIMEOUT 600)
# `soak`, short: the energy balance of a drained shear closes (the long one: scripts/soak.sh).
add_test(NAME cli_soak_balances_the_energy
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_soak -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/soak_check.cmake)
set_tests_properties(cli_soak_balances_the_energy PROPERTIES TIMEOUT 300 PROCESSORS 2)
add_test(NAME cli_bad_config_exits_2
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_config_check.cmake)
add_test(NAME cli_version_and_exit_codes
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/version_and_exit_codes_check.cmake)
if(TRIAXLAB_BUILD_GUI)
  set(install_gui ON)
else()
  set(install_gui OFF)
endif()
add_test(NAME cli_run_writes_a_vtk_series
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_vtk_series -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/vtk_series_check.cmake)
add_test(NAME cli_run_saves_and_shears_specimens
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_specimens -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/specimen_check.cmake)
if(TRIAXLAB_BUILD_PYTHON)
  add_test(NAME python_module_runs_reads_and_compares
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py ${CMAKE_CURRENT_BINARY_DIR}/python
            ${PROJECT_SOURCE_DIR}/resources/data ${PROJECT_SOURCE_DIR}/docs/examples/series.py)
  set_tests_properties(python_module_runs_reads_and_compares PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:triaxlab_python>")
endif()
add_test(NAME install_tree_finds_its_resources
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test -DGUI=${install_gui}
          -DPYTHON=$<$<BOOL:${TRIAXLAB_BUILD_PYTHON}>:${Python_EXECUTABLE}> -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_check.cmake)
# The acceptance study's scoring (scripts/acceptance_study.py) on made-up diagnoses.
find_program(TRIAXLAB_PYTHON3 NAMES python3)
if(TRIAXLAB_PYTHON3)
  add_test(NAME acceptance_study_scores_hits_and_false_alarms
    COMMAND ${TRIAXLAB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli/acceptance_table_check.py ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/acceptance_table)
endif()
# Files, folders and readers: the cases of tests/cli/hostile that run in seconds.
add_test(NAME cli_hostile_inputs_fast
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile/hostile_check.sh $<TARGET_FILE:triaxlab-cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/hostile fast)
set_tests_properties(cli_hostile_inputs_fast PROPERTIES TIMEOUT 600)
if(TRIAXLAB_SANITIZE)
  # An ASan binary cannot start under the corpus's ulimit -v (scripts/sanitize.sh caps the
  # memory through ASAN_OPTIONS instead), and it runs several times slower.
  set_tests_properties(cli_hostile_inputs_fast PROPERTIES
    ENVIRONMENT "HOSTILE_MEM_KB=unlimited;HOSTILE_TIME_SCALE=${TRIAXLAB_TEST_TIMEOUT_SCALE}")
endif()
add_test(NAME cli_presets_load
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESETS=${PROJECT_SOURCE_DIR}/resources/presets
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/presets_check.cmake)

if(TRIAXLAB_BUILD_RENDER)
  add_executable(triaxlab_render_tests ui/render_adapter_test.cpp)
  target_link_libraries(triaxlab_render_tests PRIVATE triaxlab_render triaxlab_io GTest::gtest GTest::gtest_main triaxlab_warnings)
  gtest_discover_tests(triaxlab_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${render_gtest_timeout})
  add_executable(image_compare ui/image_compare.cpp)
  target_link_libraries(image_compare PRIVATE VTK::IOImage VTK::CommonCore)
  add_test(NAME headless_snapshot_matches_reference
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DCOMPARE=$<TARGET_FILE:image_compare>
            -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
            -DREFERENCE=${CMAKE_CURRENT_SOURCE_DIR}/ui/reference/snapshot_small.png
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/snapshot_small.png -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/snapshot_check.cmake)
  # Hand-made states with a planted band, in a membrane and not (issue 5).
  add_executable(make_band_state ui/make_band_state.cpp)
  target_link_libraries(make_band_state PRIVATE triaxlab_io triaxlab_warnings)
  add_test(NAME headless_snapshot_draws_membrane_and_band_plane
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DCOMPARE=$<TARGET_FILE:image_compare>
            -DMAKE_STATE=$<TARGET_FILE:make_band_state> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/membrane_snapshot
            -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/membrane_snapshot_check.cmake)
  add_test(NAME cli_animate_encodes_frames
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/animate_check.sh $<TARGET_FILE:triaxlab-cli> $<TARGET_FILE:make_band_state>
            ${CMAKE_CURRENT_BINARY_DIR}/animate)
  set_tests_properties(cli_animate_encodes_frames PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

if(TRIAXLAB_BUILD_GUI)
  set(CMAKE_AUTOMOC ON)
  add_executable(triaxlab_gui_tests ui/gui_test.cpp)
  target_compile_definitions(triaxlab_gui_tests PRIVATE
    TRIAXLAB_PRESET="${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json"
    TRIAXLAB_SCREENSHOT="${CMAKE_CURRENT_BINARY_DIR}/gui_window.png")
  target_link_libraries(triaxlab_gui_tests PRIVATE triaxlab_gui Qt5::Test)
  # Needs an X server: scripts/test.sh runs CTest under xvfb-run.
  add_test(NAME gui_runs_a_small_specimen COMMAND triaxlab_gui_tests)
  set_tests_properties(gui_runs_a_small_specimen PROPERTIES TIMEOUT 600)
  add_executable(triaxlab_specimen_gui_tests ui/specimen_gui_test.cpp)
  target_compile_definitions(triaxlab_specimen_gui_tests PRIVATE
    TRIAXLAB_PRESET="${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json")
  target_link_libraries(triaxlab_specimen_gui_tests PRIVATE triaxlab_gui Qt5::Test)
  add_test(NAME gui_opens_shears_and_saves_a_specimen COMMAND triaxlab_specimen_gui_tests)
  set_tests_properties(gui_opens_shears_and_saves_a_specimen PROPERTIES TIMEOUT 600)
  add_test(NAME gui_prints_its_version COMMAND triaxlab --version)
  set_tests_properties(gui_prints_its_version PROPERTIES TIMEOUT 60
    PASS_REGULAR_EXPRESSION "triaxlab ${PROJECT_VERSION} \\(commit ([0-9a-f]+(-modified)?|unknown)\\)")
  # The windows at their default sizes: no chart text cut, model and lab apart, round ticks,
  # the set-up form in names and units and exact, a flat colour field that says so (issue 16).
  add_executable(triaxlab_layout_gui_tests ui/layout_gui_test.cpp)
  target_compile_definitions(triaxlab_layout_gui_tests PRIVATE
    TRIAXLAB_PRESET="${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json" TRIAXLAB_OUT="${CMAKE_CURRENT_BINARY_DIR}")
  target_link_libraries(triaxlab_layout_gui_tests PRIVATE triaxlab_gui Qt5::Test triaxlab_warnings)
  add_test(NAME gui_layout_shows_whole_texts COMMAND triaxlab_layout_gui_tests)
  set_tests_properties(gui_layout_shows_whole_texts PROPERTIES TIMEOUT 300)
endif()
if(TRIAXLAB_BUILD_RENDER)
  add_test(NAME run_snapshot_every_writes_frames
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/frames_run -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/frames_check.cmake)
endif()
add_test(NAME cli_synth_writes_a_readable_measurement_set
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/synth -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/synth_check.cmake)
if(TRIAXLAB_BUILD_GUI)
  set(TRIAXLAB_SWEEP_PLOTS ON)
else()
  set(TRIAXLAB_SWEEP_PLOTS OFF)
endif()
if(TRIAXLAB_BUILD_GUI)
  # `plot` on a small run: PNG size, not blank, no band plot without band data, bad folders exit 2.
  add_test(NAME cli_plot_writes_run_pngs
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_plot -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/plot_check.cmake)
  set_tests_properties(cli_plot_writes_run_pngs PROPERTIES TIMEOUT 300)
endif()
add_test(NAME cli_sweep_serial_resume_and_mpi_agree
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_check.sh $<TARGET_FILE:triaxlab-cli>
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/data/sweep_small.json ${CMAKE_CURRENT_BINARY_DIR}/sweep
          ${TRIAXLAB_MPI_FOUND} ${TRIAXLAB_SWEEP_PLOTS})
set_tests_properties(cli_sweep_serial_resume_and_mpi_agree PROPERTIES TIMEOUT 900 FIXTURES_SETUP sweep_results)
if(TRIAXLAB_SANITIZE)
  # The MPI ranks' transport modules leak and are unloaded before LeakSanitizer reports, so
  # it can neither name nor suppress them: no leak check here (AddressSanitizer still checks).
  set_tests_properties(cli_sweep_serial_resume_and_mpi_agree PROPERTIES ENVIRONMENT "LSAN_OPTIONS=detect_leaks=0")
endif()
if(TRIAXLAB_BUILD_GUI)
  add_test(NAME gui_opens_sweep_results
    COMMAND ${CMAKE_COMMAND} -DGUI=$<TARGET_FILE:triaxlab> -DSWEEP=${CMAKE_CURRENT_BINARY_DIR}/sweep/serial
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/sweep_window.png -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/sweep_window_check.cmake)
  set_tests_properties(gui_opens_sweep_results PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED sweep_results)
  add_test(NAME gui_compare_workspace_matches_the_cli
    COMMAND ${CMAKE_COMMAND} -DGUI=$<TARGET_FILE:triaxlab> -DCLI=$<TARGET_FILE:triaxlab-cli>
            -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/ui/data/compare_small.json -DOUT=${CMAKE_CURRENT_BINARY_DIR}/compare_window
            -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/compare_window_check.cmake)
  set_tests_properties(gui_compare_workspace_matches_the_cli PROPERTIES TIMEOUT 600)

  # Fingerprint plots, Add and calibrate, and the measured overlay on the live plots, against a
  # set the CLI synthesises with a hidden platen friction (1 % noise); one CTest test per function.
  add_executable(triaxlab_compare_gui_tests ui/compare_gui_test.cpp)
  target_compile_definitions(triaxlab_compare_gui_tests PRIVATE
    TRIAXLAB_COMPARE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/ui/data/compare_small.json")
  target_link_libraries(triaxlab_compare_gui_tests PRIVATE triaxlab_gui Qt5::Test triaxlab_warnings)
  set(compare_gui ${CMAKE_CURRENT_BINARY_DIR}/compare_gui)
  add_test(NAME gui_compare_synth_hidden_platen_friction
    COMMAND $<TARGET_FILE:triaxlab-cli> synth ${CMAKE_CURRENT_SOURCE_DIR}/ui/data/compare_small.json --noise 1
            --out ${compare_gui}/set --force --set boundary.platen_friction=0.5)
  set_tests_properties(gui_compare_synth_hidden_platen_friction PROPERTIES TIMEOUT 300 FIXTURES_SETUP compare_gui_set)
  foreach(check measuredOverlayOnLivePlots addAndCalibrateRecordsTheErrorHistory fingerprintPlotHasASeriesPerProbe)
    add_test(NAME gui_compare_${check} COMMAND triaxlab_compare_gui_tests ${check})
    set_tests_properties(gui_compare_${check} PROPERTIES TIMEOUT 1200 FIXTURES_REQUIRED compare_gui_set
      ENVIRONMENT "TRIAXLAB_COMPARE_SET=${compare_gui}/set;TRIAXLAB_COMPARE_OUT=${compare_gui}")
  endforeach()
endif()
add_test(NAME cli_diagnose_and_calibrate_write_their_json
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/diagnose -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/diagnose_check.cmake)
set_tests_properties(cli_diagnose_and_calibrate_write_their_json PROPERTIES TIMEOUT 1200)
add_test(NAME cli_compare_finds_the_error_it_should
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:triaxlab-cli> -DPRESET=${PROJECT_SOURCE_DIR}/resources/presets/hai-duong-paper.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/compare -DPLOTS=${TRIAXLAB_SWEEP_PLOTS} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_check.cmake)

# The readers' fuzz targets: their corpora replayed (ordinary build) or fuzzed (TRIAXLAB_FUZZ).
add_subdirectory(fuzz)

triaxlab_scale_test_timeouts()
