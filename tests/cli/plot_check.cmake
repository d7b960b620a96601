# `plot` on a coarse, short run: the PNGs exist, have the requested size and are not blank; a
# run folder without band columns gets no localisation plot; bad folders exit 2 naming the file.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CLI} run ${PRESET} --out ${OUT}/run --force --quiet
                --set grain_size.upscaling=12 --set protocol.confining_kPa=[100,200]
                --set protocol.final_axial_strain_pct=1.5
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run failed (${rc}): ${out} ${err}")
endif()

# Width and height from the PNG's IHDR chunk (big-endian at bytes 16 and 20).
function(check_png file width height)
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "plot wrote no ${file}")
  endif()
  file(READ ${file} signature LIMIT 8 HEX)
  if(NOT signature STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${file} is not a PNG (${signature})")
  endif()
  file(READ ${file} w OFFSET 16 LIMIT 4 HEX)
  file(READ ${file} h OFFSET 20 LIMIT 4 HEX)
  math(EXPR w "0x${w}")
  math(EXPR h "0x${h}")
  if(NOT w EQUAL width OR NOT h EQUAL height)
    message(FATAL_ERROR "${file} is ${w}x${h}, not ${width}x${height}")
  endif()
  # A white image of this size compresses to ~2 kB; axes, labels and curves take far more.
  file(SIZE ${file} size)
  if(size LESS 12000)
    message(FATAL_ERROR "${file} is only ${size} bytes: blank?")
  endif()
endfunction()

execute_process(COMMAND ${CLI} plot ${OUT}/run --out ${OUT}/png --size 720x480
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot failed (${rc}): ${out} ${err}")
endif()
file(READ ${OUT}/run/test_200kPa.csv csv)
if(NOT csv MATCHES "localisation_index")
  message(FATAL_ERROR "the run wrote no band columns")
endif()
foreach(name q_eps_a eps_v_eps_a stress_path localisation)
  check_png(${OUT}/png/${name}.png 720 480)
endforeach()

# Default folder and size (RUN_DIR/plots, 1100x650).
execute_process(COMMAND ${CLI} plot ${OUT}/run RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot with the defaults failed (${rc}): ${err}")
endif()
check_png(${OUT}/run/plots/q_eps_a.png 1100 650)

# A run from before the band columns: three plots, no localisation plot.
file(MAKE_DIRECTORY ${OUT}/old)
file(WRITE ${OUT}/old/test_100kPa.csv "eps_a_pct,q_kPa,eps_v_pct,p_kPa,sigma1_kPa,sigma3_kPa,time_s,step\n"
     "0,0,0,100,100,100,0,0\n0.5,150,0.1,150,250,100,0.1,100\n1,220,0.05,173.3,320,100,0.2,200\n2,260,-0.3,186.7,360,100,0.4,400\n")
execute_process(COMMAND ${CLI} plot ${OUT}/old --size 720x480 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot of a run without band columns failed (${rc}): ${err}")
endif()
check_png(${OUT}/old/plots/q_eps_a.png 720 480)
if(EXISTS ${OUT}/old/plots/localisation.png)
  message(FATAL_ERROR "a localisation plot without band data")
endif()

# A localised band: the inclination goes on the right axis (rows at index 0 are left out).
file(MAKE_DIRECTORY ${OUT}/band)
file(WRITE ${OUT}/band/test_100kPa.csv "eps_a_pct,q_kPa,eps_v_pct,p_kPa,sigma1_kPa,sigma3_kPa,time_s,step,localisation_index,band_contrast,band_inclination_deg\n"
     "0,0,0,100,100,100,0,0,0,0,0\n1,220,0.05,173.3,320,100,0.2,200,0.2,1.2,30\n2,260,-0.3,186.7,360,100,0.4,400,0.45,1.5,55\n"
     "3,250,-0.6,183.3,350,100,0.6,600,0.6,1.6,58\n")
execute_process(COMMAND ${CLI} plot ${OUT}/band --size 720x480 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot of a localised band failed (${rc}): ${err}")
endif()
check_png(${OUT}/band/plots/localisation.png 720 480)

# Bad input: exit code 2 and a message that names the folder or the file (and line).
function(expect_bad dir pattern)
  execute_process(COMMAND ${CLI} plot ${dir} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "plot ${dir} ${ARGN}: exit code ${rc}, not 2: ${out} ${err}")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "plot ${dir} ${ARGN}: the message does not match '${pattern}': ${err}")
  endif()
endfunction()
file(MAKE_DIRECTORY ${OUT}/empty)
expect_bad(${OUT}/empty "empty: no test CSV")
expect_bad(${OUT}/missing "missing: not a folder")
file(MAKE_DIRECTORY ${OUT}/columns)
file(WRITE ${OUT}/columns/test_100kPa.csv "eps_a_pct,deviator,eps_v_pct\n0,0,0\n")
expect_bad(${OUT}/columns "test_100kPa.csv:1: no column 'q_kPa'")
file(MAKE_DIRECTORY ${OUT}/number)
file(WRITE ${OUT}/number/test_50kPa.csv "eps_a_pct,q_kPa,eps_v_pct,p_kPa,sigma1_kPa,sigma3_kPa,time_s,step\n"
     "0,0,0,50,50,50,0,0\n0.5,x,0.1,75,125,50,0.1,100\n")
expect_bad(${OUT}/number "test_50kPa.csv:3: column q_kPa")
expect_bad(${OUT}/run "--size" --size 12x)
