# `cmake --install` puts the programs, presets, data and docs under a prefix, and the installed
# programs find their resources there (not in the source tree): a preset by name, the data set.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${err}")
endif()
foreach(f bin/triaxlab-cli share/triaxlab/presets/hai-duong-paper.json share/triaxlab/sweeps/paper-fig7-E50-vs-G.json
          share/triaxlab/data/karlsruhe-fine-sand/README.md share/triaxlab/data/karlsruhe-fine-sand/tests.csv
          share/doc/triaxlab/README.md share/doc/triaxlab/LICENSE share/doc/triaxlab/physics.md)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# Run from the prefix, with the source tree's resources out of reach of a relative path.
execute_process(COMMAND ${PREFIX}/bin/triaxlab-cli check hai-duong-paper WORKING_DIRECTORY ${PREFIX}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "${PREFIX}/share/triaxlab/presets/hai-duong-paper.json: valid")
  message(FATAL_ERROR "the installed triaxlab-cli did not find its preset (rc ${rc}): ${out}${err}")
endif()
execute_process(COMMAND ${PREFIX}/bin/triaxlab-cli measured ${PREFIX}/share/triaxlab/data/karlsruhe-fine-sand/TMD17.dat
                WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "TMD17 +99.6")
  message(FATAL_ERROR "the installed data set does not read (rc ${rc}): ${out}${err}")
endif()
execute_process(COMMAND ${PREFIX}/bin/triaxlab-cli check no-such-preset RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "presets: hai-duong-paper, karlsruhe-fine-sand")
  message(FATAL_ERROR "an unknown preset should be bad input naming the presets (rc ${rc}): ${err}")
endif()
if(GUI)
  execute_process(COMMAND ${PREFIX}/bin/triaxlab --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "triaxlab ")
    message(FATAL_ERROR "the installed desktop lab does not start (rc ${rc}): ${out}${err}")
  endif()
endif()
if(PYTHON)
  # The module, from the prefix's site-packages, finds the prefix's presets too.
  file(GLOB module ${PREFIX}/lib*/python3*/site-packages/triaxlab*.so)
  if(NOT module)
    message(FATAL_ERROR "the Python module is not installed under ${PREFIX}/lib/python3.X/site-packages")
  endif()
  get_filename_component(site ${module} DIRECTORY)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON} -c
                          "import triaxlab; print(triaxlab.__file__); print(triaxlab.presets())"
                  WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "${PREFIX}" OR NOT out MATCHES "hai-duong-paper, karlsruhe-fine-sand")
    message(FATAL_ERROR "the installed Python module does not load or find its presets (rc ${rc}): ${out}${err}")
  endif()
endif()
message(STATUS "installed under ${PREFIX}; the programs find their resources there")
