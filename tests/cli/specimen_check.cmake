# run --save-specimens, then run --from-specimen: the test sheared from the saved specimen is
# the test that saved it (its CSV byte for byte, its summary's numbers), a shearing-only change
# (the strain rate) is taken and changes the curve, a change before shearing is refused with
# exit 2, and --force never removes a specimen that is being read.
file(REMOVE_RECURSE ${OUT})
set(small --set grain_size.upscaling=14 --set protocol.confining_kPa=[100,200] --set protocol.final_axial_strain_pct=1.5)
execute_process(COMMAND ${CLI} run ${PRESET} --out ${OUT}/made --quiet --save-specimens ${small}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run --save-specimens failed (${rc}): ${out}${err}")
endif()
foreach(s 100 200)
  if(NOT EXISTS ${OUT}/made/test_${s}kPa.specimen)
    message(FATAL_ERROR "no test_${s}kPa.specimen in the run folder")
  endif()
endforeach()
file(READ ${OUT}/made/test_100kPa.specimen head LIMIT 40)
if(NOT head MATCHES "^triaxlab-specimen 1\n{")
  message(FATAL_ERROR "not a specimen file: ${head}")
endif()

# Both specimens, under their own config, in the other order.
execute_process(COMMAND ${CLI} run --from-specimen ${OUT}/made/test_200kPa.specimen --from-specimen ${OUT}/made/test_100kPa.specimen
                --out ${OUT}/again --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run --from-specimen failed (${rc}): ${out}${err}")
endif()
foreach(s 100 200)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/made/test_${s}kPa.csv ${OUT}/again/test_${s}kPa.csv RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "the test sheared from test_${s}kPa.specimen is not the test that saved it (CSVs differ)")
  endif()
endforeach()
file(READ ${OUT}/again/summary.json summary)
if(NOT summary MATCHES "\"from_specimens\"")
  message(FATAL_ERROR "summary.json does not say which specimens were sheared")
endif()

# A shearing-only change is taken: twice the strain rate, from the same state.
execute_process(COMMAND ${CLI} run ${PRESET} ${small} --set protocol.strain_rate_per_s=2 --from-specimen ${OUT}/made/test_100kPa.specimen
                --out ${OUT}/faster --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "a faster test from the specimen failed (${rc}): ${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/made/test_100kPa.csv ${OUT}/faster/test_100kPa.csv RESULT_VARIABLE differ)
if(differ EQUAL 0)
  message(FATAL_ERROR "twice the strain rate gave the same curve")
endif()

# A change that acts before shearing is refused, naming the field.
execute_process(COMMAND ${CLI} run --from-specimen ${OUT}/made/test_100kPa.specimen --set material.friction=0.5
                --out ${OUT}/refused --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "material.friction")
  message(FATAL_ERROR "another friction before shearing was not refused with exit 2 (${rc}): ${out}${err}")
endif()

# Into its own folder with --force: refused before anything is removed.
execute_process(COMMAND ${CLI} run --from-specimen ${OUT}/made/test_100kPa.specimen --out ${OUT}/made --force --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT EXISTS ${OUT}/made/test_100kPa.specimen)
  message(FATAL_ERROR "--force into the specimen's own folder was not refused (${rc}): ${out}${err}")
endif()
message(STATUS "specimens saved and sheared again, byte for byte")
