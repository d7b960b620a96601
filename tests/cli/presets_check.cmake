# Every preset parses and validates (a zero-step run is not needed: the config loader is the check).
file(GLOB presets ${PRESETS}/*.json)
foreach(p ${presets})
  execute_process(COMMAND ${CLI} check ${p} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${p}: ${err}")
  endif()
endforeach()
