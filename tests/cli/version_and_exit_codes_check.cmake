# --version names the version and the commit; summary.json records both; every kind of bad
# input exits 2 (CLI11's argument errors included), --help 0.
execute_process(COMMAND ${CLI} --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^triaxlab-cli ${VERSION} \\(commit ([0-9a-f]+(-modified)?|unknown)\\)")
  message(FATAL_ERROR "--version: exit ${rc}, printed '${out}' '${err}' (expected triaxlab-cli ${VERSION} (commit ...))")
endif()
execute_process(COMMAND ${CLI} --help RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "--help exits ${rc}")
endif()
# name | arguments (a list)
set(cases
  "no subcommand|"
  "unknown subcommand|frobnicate"
  "unknown option|run;${PRESET};--no-such-option"
  "missing config file|run;/no/such/config.json"
  "seeds out of range|run;${PRESET};--seeds;0"
  "option without value|run;${PRESET};--cores"
  "unknown field|check;${PRESET};--set;no.such=1"
  "bad value|check;${PRESET};--set;specimen.porosity=0.05")
foreach(case IN LISTS cases)
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(REMOVE_AT parts 0)
  execute_process(COMMAND ${CLI} ${parts} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "${name} (${parts}): expected exit code 2, got ${rc}: ${out} ${err}")
  endif()
  if(err STREQUAL "")
    message(FATAL_ERROR "${name}: exit 2 without a message on stderr")
  endif()
endforeach()
