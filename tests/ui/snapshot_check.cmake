# A headless snapshot (DISPLAY unset, no Xvfb) against the stored reference image.
set(ENV{DISPLAY} "")
unset(ENV{DISPLAY})
execute_process(COMMAND ${CLI} snapshot ${PRESET} --out ${OUT} --color-by radius --view iso --size 480x360
                --set grain_size.upscaling=12 --set specimen.seed=3
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "snapshot failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${COMPARE} ${OUT} ${REFERENCE} 6 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "snapshot differs from ${REFERENCE}: ${out} ${err} (new image: ${OUT})")
endif()
