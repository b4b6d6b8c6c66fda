# Smoke runs of the timing harness that check the shape of what it writes.
# Usage: cmake -DTIMING=<timing binary> -DOUT=<scratch folder> -DMODE=<mode>
#        [-DLIBTCOD=ON|OFF] -P check_csv.cmake
# Modes: sweep (a tiny sweep), sum (the Task 0 lab), peers (naive and libtcod),
# budget (--config-budget), usage (bad options exit 2 naming the value), plots
# (tiny study CSVs through tools/plot_study.py; needs -DPYTHON= and -DTOOLS=).
# Expected values are counted by hand from the options each mode passes.
cmake_minimum_required(VERSION 3.22)

function(fail message)
  message(FATAL_ERROR "timing smoke (${MODE}): ${message}")
endfunction()

# Reads a CSV written by timing: checks the eight context lines, returns the header
# and the data rows (as lists of ;-separated fields; the harness writes no ;).
function(read_csv file out_header out_rows)
  if(NOT EXISTS ${file})
    fail("${file} was not written")
  endif()
  file(STRINGS ${file} lines)
  set(keys cpu cores compiler build_type commit date command load)
  set(i 0)
  foreach(key ${keys})
    list(GET lines ${i} line)
    if(NOT line MATCHES "^# ${key}: .+")
      fail("line ${i} of ${file} should be '# ${key}: ...', got '${line}'")
    endif()
    math(EXPR i "${i} + 1")
  endforeach()
  list(GET lines ${i} header)
  list(LENGTH lines n)
  set(rows "")
  math(EXPR last "${n} - 1")
  math(EXPR first "${i} + 1")
  if(first LESS_EQUAL last)
    foreach(k RANGE ${first} ${last})
      list(GET lines ${k} line)
      string(REPLACE "," "|" line "${line}")
      list(APPEND rows "${line}")
    endforeach()
  endif()
  set(${out_header} "${header}" PARENT_SCOPE)
  set(${out_rows} "${rows}" PARENT_SCOPE)
endfunction()

set(sweep_header "sweep,scene,renderer,engine,width,height,lights,layout,density,obstacle_fraction,strength,threads,column_chunk,rep,seconds,pixels_per_second,differing_fraction,threads_started,pairs_considered,obstacle_pixels,culled_by_radius,saturated,adjacent,clear_boxes,lit,walks,steps,shadowed,sweep_steps,sweep_windows,sweep_runs,sweep_cells,sweep_clear_quadrants,coverage_full,coverage_empty,coverage_partial,prepare_seconds,light_seconds,shade_seconds,seed")
set(number "^[0-9]+(\\.[0-9]+)?(e[-+][0-9]+)?$")

# Field `index` of a |-separated row.
function(field row index out)
  string(REPLACE "|" ";" fields "${row}")
  list(LENGTH fields n)
  if(NOT n EQUAL 40)
    fail("a row of ${n} fields, expected 40: ${row}")
  endif()
  list(GET fields ${index} value)
  set(${out} "${value}" PARENT_SCOPE)
endfunction()

file(MAKE_DIRECTORY ${OUT})

if(MODE STREQUAL "sweep")
  set(csv ${OUT}/sweep.csv)
  execute_process(COMMAND ${TIMING} --sizes 16x16 --lights 1,2 --threads 1,2 --reps 1 --warmup 0 --no-progress
                          --csv ${csv} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    fail("exit ${rc}: ${err}")
  endif()
  read_csv(${csv} header rows)
  if(NOT header STREQUAL sweep_header)
    fail("header is\n${header}\nexpected\n${sweep_header}")
  endif()
  # Per light count: sequential once + lights at 1, 2 + columns at 1, 2 = 5 rows;
  # two light counts, one rep: 10 rows.
  list(LENGTH rows n)
  if(NOT n EQUAL 10)
    fail("${n} rows, expected 10")
  endif()
  set(seen "")
  foreach(row ${rows})
    field("${row}" 0 sweep)
    field("${row}" 2 renderer)
    field("${row}" 3 engine)
    field("${row}" 4 width)
    field("${row}" 5 height)
    field("${row}" 6 lights)
    field("${row}" 11 threads)
    field("${row}" 14 seconds)
    field("${row}" 16 differing)
    if(NOT sweep STREQUAL "custom" OR NOT renderer STREQUAL "course" OR NOT width EQUAL 16 OR NOT height EQUAL 16)
      fail("unexpected row ${row}")
    endif()
    if(NOT seconds MATCHES "${number}" OR NOT differing STREQUAL "0")
      fail("seconds '${seconds}' not a number or differing_fraction '${differing}' not 0 in ${row}")
    endif()
    list(APPEND seen "${engine}-${threads}-${lights}")
  endforeach()
  list(SORT seen)
  set(expected columns-1-1 columns-1-2 columns-2-1 columns-2-2 lights-1-1 lights-1-2 lights-2-1 lights-2-2
               sequential-1-1 sequential-1-2)
  if(NOT seen STREQUAL expected)
    fail("engine-threads-lights combinations ${seen}, expected ${expected}")
  endif()

elseif(MODE STREQUAL "sum")
  set(csv ${OUT}/sum.csv)
  execute_process(COMMAND ${TIMING} --sum --sum-elements 100000 --sum-threads 1,3,1000 --reps 2 --warmup 0
                          --no-progress --csv ${csv} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    fail("exit ${rc}: ${err}")
  endif()
  read_csv(${csv} header rows)
  if(NOT header STREQUAL "mode,threads,elements,rep,seconds,sum,expected,correct")
    fail("header is ${header}")
  endif()
  # (sequential + 3 thread counts) x 2 reps = 8 rows; 100000 elements of i % 1000
  # are 100 cycles of 0..999: 100 * 499500 = 49950000.
  list(LENGTH rows n)
  if(NOT n EQUAL 8)
    fail("${n} rows, expected 8")
  endif()
  foreach(row ${rows})
    if(NOT row MATCHES "^(sequential\\|1|parallel\\|(1|3|1000))\\|100000\\|[01]\\|[0-9.e+-]+\\|49950000\\|49950000\\|true$")
      fail("unexpected row ${row}")
    endif()
  endforeach()

elseif(MODE STREQUAL "peers")
  set(csv ${OUT}/peers.csv)
  execute_process(COMMAND ${TIMING} --sizes 24x24 --lights 2 --engines sequential --peer naive,libtcod --reps 2
                          --naive-reps 1 --warmup 0 --no-progress --csv ${csv} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT LIBTCOD)
    if(NOT rc EQUAL 2 OR NOT err MATCHES "libtcod peer was not built")
      fail("without libtcod: exit ${rc} (expected 2), stderr: ${err}")
    endif()
    return()
  endif()
  if(NOT rc EQUAL 0)
    fail("exit ${rc}: ${err}")
  endif()
  read_csv(${csv} header rows)
  # Rep 0 of course, naive, libtcod; rep 1 of course and libtcod (--naive-reps 1).
  list(LENGTH rows n)
  if(NOT n EQUAL 5)
    fail("${n} rows, expected 5 (course, naive, libtcod, course, libtcod)")
  endif()
  set(renderers "")
  foreach(row ${rows})
    field("${row}" 2 renderer)
    field("${row}" 16 differing)
    field("${row}" 25 walks_or_empty)
    list(APPEND renderers ${renderer})
    if(renderer STREQUAL "libtcod")
      if(NOT differing MATCHES "${number}" OR NOT walks_or_empty STREQUAL "")
        fail("libtcod row: differing '${differing}', counters should be empty: ${row}")
      endif()
    elseif(NOT differing STREQUAL "0")
      fail("${renderer} differs from the course-exact image: ${row}")
    endif()
  endforeach()
  if(NOT renderers STREQUAL "course;naive;libtcod;course;libtcod")
    fail("renderers ${renderers}")
  endif()

elseif(MODE STREQUAL "budget")
  # Any render takes more than a microsecond, so after the first round of
  # repetitions the budget is spent: one row per run (sequential, columns at 2).
  set(csv ${OUT}/budget.csv)
  execute_process(COMMAND ${TIMING} --sizes 32x32 --lights 2 --engines sequential,columns --threads 2 --reps 50
                          --warmup 0 --config-budget 0.000001 --no-progress --csv ${csv}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err MATCHES "stopped after 1 repetition")
    fail("exit ${rc}, stderr: ${err}")
  endif()
  read_csv(${csv} header rows)
  list(LENGTH rows n)
  if(NOT n EQUAL 2)
    fail("${n} rows, expected 2")
  endif()

elseif(MODE STREQUAL "usage")
  # CLI11's form: the option, our text, CLI11's hint; exit 2, nothing on stdout.
  execute_process(COMMAND ${TIMING} --sizes 12y4 RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 2 OR NOT out STREQUAL ""
     OR NOT err STREQUAL "--sizes: '12y4' is not WIDTHxHEIGHT with both in 1..65536\nRun with --help for more information.\n")
    fail("--sizes 12y4: exit ${rc} (expected 2), stdout: ${out}, stderr: ${err}")
  endif()
  execute_process(COMMAND ${TIMING} --scene ${OUT}/no_such_scene.png --lights 1 --no-progress
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "no_such_scene.png")
    fail("missing scene: exit ${rc} (expected 2), stderr: ${err}")
  endif()
  execute_process(COMMAND ${TIMING} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "^timing: measures" OR NOT out MATCHES "Usage: timing \\[OPTIONS\\]"
     OR NOT out MATCHES "--densities D,...:in \\[0, 1\\)")
    fail("--help: exit ${rc}, output ${out}")
  endif()

elseif(MODE STREQUAL "plots")
  set(dir ${OUT}/plots)
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
  set(common --reps 2 --warmup 0 --no-progress)
  set(runs
      "threads|--sizes|24x24|--lights|2|--threads|1,2"
      "size|--sizes|16x16,24x24|--lights|2|--threads|2"
      "lights|--sizes|16x16|--lights|1,2|--threads|2"
      "density|--sizes|16x16|--densities|0,0.2|--lights|2|--threads|2"
      "cluster|--sizes|64x64|--lights|4|--layouts|assignment,cluster|--threads|2|--column-chunks|0,8")
  foreach(run ${runs})
    string(REPLACE "|" ";" args "${run}")
    list(POP_FRONT args name)
    execute_process(COMMAND ${TIMING} ${args} ${common} --label ${name} --csv ${dir}/${name}.csv
                    RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      fail("${name}: exit ${rc}: ${err}")
    endif()
  endforeach()
  execute_process(COMMAND ${TIMING} --sum --sum-elements 10000 --sum-threads 1,2 ${common} --csv ${dir}/sum.csv
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    fail("sum: exit ${rc}: ${err}")
  endif()
  execute_process(COMMAND ${PYTHON} ${TOOLS}/plot_study.py --csv-dir ${dir} --out ${dir}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    fail("plot_study.py: exit ${rc}: ${err}")
  endif()
  foreach(f time_vs_threads.png time_vs_size.png time_vs_lights.png time_vs_density.png speedup.png
            cluster.png sum_lab.png summary.md raycast_writeup.pdf)
    if(NOT EXISTS ${dir}/${f})
      fail("plot_study.py did not write ${f}")
    endif()
  endforeach()
  # The write-up: three pages, the four sections.
  # (file(STRINGS) reads the binary PDF's text runs; a page object says /Type /Page.)
  function(expect_three_pages what)
    file(STRINGS ${dir}/raycast_writeup.pdf pages REGEX "/Type /Page([^s]|$)")
    list(LENGTH pages n)
    if(NOT n EQUAL 3)
      fail("raycast_writeup.pdf${what} has ${n} pages, expected 3")
    endif()
  endfunction()
  expect_three_pages("")
  # With the accuracy study: its plot, and still three pages.
  execute_process(COMMAND ${TIMING} --accuracy --reps 1 --csv ${dir}/accuracy.csv
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    fail("timing --accuracy: exit ${rc}: ${err}")
  else()
    execute_process(COMMAND ${PYTHON} ${TOOLS}/plot_study.py --csv-dir ${dir} --out ${dir}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      fail("plot_study.py with accuracy.csv: exit ${rc}: ${err}")
    endif()
    if(NOT EXISTS ${dir}/accuracy.png)
      fail("plot_study.py did not write accuracy.png")
    endif()
    expect_three_pages(" with the accuracy study")
  endif()

else()
  fail("unknown MODE '${MODE}'")
endif()
