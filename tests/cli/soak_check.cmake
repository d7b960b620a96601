# A short soak (docs/robustness.md, "Soak"): the energy balance of a drained shear closes to
# within the bound, the files open as CSV and JSON, and a bound the run cannot meet fails it
# (exit 1), with its rows kept.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CLI} soak ${PRESET} --spheres 1500 --steps 20000 --out ${OUT} --quiet --cores 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "soak failed (${rc}): ${out} ${err}")
endif()
file(READ ${OUT}/soak.json s)
string(JSON passed GET "${s}" passed)
string(JSON work GET "${s}" boundary_work_J)
string(JSON residual GET "${s}" residual_over_work_final)
string(JSON slip GET "${s}" losses_J friction_slip)
string(JSON steps GET "${s}" shearing_steps)
if(NOT passed OR NOT work GREATER 0 OR NOT residual LESS 0.01 OR steps LESS 19990 OR steps GREATER 20010)
  message(FATAL_ERROR "soak.json: passed ${passed}, work ${work} J, residual ${residual} of it, ${steps} steps")
endif()
# Friction takes most of a dense sand's work in shear.
string(JSON share GET "${s}" friction_slip_share)
if(NOT share GREATER 0.5 OR NOT share LESS 1)
  message(FATAL_ERROR "soak.json: friction slip ${slip} J, ${share} of the work")
endif()
file(STRINGS ${OUT}/soak.csv rows)
list(LENGTH rows n)
list(GET rows 0 header)
if(n LESS 150 OR NOT header MATCHES "^step,axial_strain,boundary_work_J,.*,residual_J,residual_over_work,")
  message(FATAL_ERROR "soak.csv: ${n} rows, header ${header}")
endif()
# A bound no run meets: exit 1, the rows still written.
execute_process(COMMAND ${CLI} soak ${PRESET} --spheres 600 --steps 2000 --out ${OUT}_tight --force --quiet --max-residual 1e-12
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "above the bound" OR NOT EXISTS ${OUT}_tight/soak.csv)
  message(FATAL_ERROR "a soak over its bound gave exit ${rc}: ${err}")
endif()
# Effects the ledger does not cover are refused before any work (exit 2).
execute_process(COMMAND ${CLI} soak ${PRESET} --set contact.water_content=0.05 --out ${OUT}_wet --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "liquid bridges")
  message(FATAL_ERROR "a wet soak gave exit ${rc}: ${err}")
endif()
