cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's VTK config (used by the GUI) asks for MPI::MPI_C.
project(triaxlab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRIAXLAB_BUILD_TESTS "Build the test suite" ON)
option(TRIAXLAB_BUILD_RENDER "Build the VTK scene and headless PNG snapshots (VTK 9 + OSMesa)" OFF)
option(TRIAXLAB_BUILD_GUI "Build the Qt/VTK desktop lab (ui/); implies TRIAXLAB_BUILD_RENDER" OFF)
if(TRIAXLAB_BUILD_GUI)
  set(TRIAXLAB_BUILD_RENDER ON)
endif()
option(TRIAXLAB_BUILD_PYTHON "Build the Python module triaxlab (pybind11)" ON)
option(TRIAXLAB_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(TRIAXLAB_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
option(TRIAXLAB_FUZZ "Build the readers' libFuzzer targets (clang; scripts/fuzz.sh)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.71 REQUIRED)   # header-only: Boost.Random's Sobol sequence for sweeps

# MPI is optional: with it `triaxlab-cli sweep` spreads cases over ranks under mpirun.
option(TRIAXLAB_WITH_MPI "Use MPI for sweeps when it is found" ON)
set(TRIAXLAB_MPI_FOUND OFF)
if(TRIAXLAB_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(TRIAXLAB_MPI_FOUND ON)
  endif()
endif()
message(STATUS "triaxlab: MPI sweeps ${TRIAXLAB_MPI_FOUND}")

add_library(triaxlab_warnings INTERFACE)
target_compile_options(triaxlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unknown-pragmas)
if(TRIAXLAB_SANITIZE)
  target_compile_options(triaxlab_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer)
  target_link_options(triaxlab_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(TRIAXLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRIAXLAB_FUZZ needs clang (CC=clang CXX=clang++); scripts/fuzz.sh sets it up")
  endif()
  # Every library is instrumented for coverage, with address and undefined-behaviour checks
  # that stop at the first report.
  target_compile_options(triaxlab_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  target_link_options(triaxlab_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(TRIAXLAB_NATIVE)
  target_compile_options(triaxlab_warnings INTERFACE -march=native)
endif()

if(TRIAXLAB_BUILD_RENDER)
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore FiltersGeneral RenderingCore
               RenderingOpenGL2 RenderingAnnotation RenderingFreeType InteractionStyle IOXML IOImage)
  find_library(OSMESA_LIBRARY OSMesa REQUIRED)
endif()

include(GNUInstallDirs)
add_subdirectory(engine)
if(TRIAXLAB_BUILD_RENDER)
  add_subdirectory(ui/render)
endif()
if(TRIAXLAB_BUILD_GUI)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Charts Svg Test)
  find_package(VTK 9.1 REQUIRED COMPONENTS GUISupportQt)
  add_subdirectory(ui/plots)
  add_subdirectory(ui/gui)
endif()
add_subdirectory(app)
if(TRIAXLAB_BUILD_PYTHON)
  # Debian's Python (with python3-numpy and pybind11-dev), not one earlier on PATH (pyenv).
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  # The module is a shared object: the libraries it links are built position-independent.
  set_target_properties(triaxlab_engine triaxlab_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(app/python)
endif()
# `cmake --install build --prefix PREFIX`: the programs in PREFIX/bin, the presets, sweeps and
# data in PREFIX/share/triaxlab (where the installed programs look for them), the README,
# licence and docs in PREFIX/share/doc/triaxlab.
install(DIRECTORY resources/ DESTINATION ${CMAKE_INSTALL_DATADIR}/triaxlab)
install(FILES README.md LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(TRIAXLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
