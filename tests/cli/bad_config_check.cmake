# A bad value must exit with code 2 and name the field; no crash, no output folder garbage.
execute_process(COMMAND ${CLI} run ${PRESET} --out /tmp/triaxlab-bad --force --set specimen.porosity=0.05
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit code 2, got ${rc}: ${err}")
endif()
if(NOT err MATCHES "specimen.porosity")
  message(FATAL_ERROR "error does not name the field: ${err}")
endif()
