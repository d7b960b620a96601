# run --snapshot-every writes PNG frames headless (DISPLAY unset).
unset(ENV{DISPLAY})
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CLI} run ${PRESET} --out ${OUT} --force --quiet --snapshot-every 1500 --color-by shear_strain
                --set grain_size.upscaling=12 --set protocol.confining_kPa=[100] --set protocol.final_axial_strain_pct=1
                --set protocol.growth_stages=10 --set protocol.relax_steps=200
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run failed (${rc}): ${out} ${err}")
endif()
file(GLOB frames ${OUT}/frames_100kPa/frame_*.png)
list(LENGTH frames n)
if(n LESS 3)
  message(FATAL_ERROR "expected at least 3 frames, found ${n}")
endif()
message(STATUS "${n} frames")
