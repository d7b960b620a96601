add_executable(triaxlab-cli cli/main.cpp cli/run_command.cpp cli/bench_command.cpp cli/progress.cpp)
target_link_libraries(triaxlab-cli PRIVATE triaxlab_io CLI11::CLI11 triaxlab_warnings)
