# Runs the strata tool on good and bad input and checks exit status and messages.
file(MAKE_DIRECTORY ${WORK})

function(expect_run)
  cmake_parse_arguments(ARG "" "STATUS;STDOUT;STDERR" "ARGS" ${ARGN})
  execute_process(COMMAND ${STRATA} ${ARG_ARGS} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status STREQUAL ARG_STATUS)
    message(FATAL_ERROR "strata ${ARG_ARGS}: exit ${status}, expected ${ARG_STATUS}\n${out}\n${err}")
  endif()
  if(ARG_STDOUT AND NOT out MATCHES "${ARG_STDOUT}")
    message(FATAL_ERROR "strata ${ARG_ARGS}: stdout does not match '${ARG_STDOUT}':\n${out}")
  endif()
  if(ARG_STDERR AND NOT err MATCHES "${ARG_STDERR}")
    message(FATAL_ERROR "strata ${ARG_ARGS}: stderr does not match '${ARG_STDERR}':\n${err}")
  endif()
  set(last_stdout "${out}" PARENT_SCOPE)
endfunction()

# The generated sphere: human summary, then one JSON object as the last line, and the output file.
expect_run(STATUS 0 ARGS optimize --synthetic --rings 5 --poses-per-ring 10 --json -o ${WORK}/sphere.g2o
           STDOUT "poses 50, edges 89")
string(REGEX MATCH "[^\n]+\n?$" json_line "${last_stdout}")
foreach(field poses edges dimension objective initial_cost final_cost chi2 sesync_cost iterations
              init_seconds solve_seconds total_seconds converged)
  string(JSON value ERROR_VARIABLE json_error GET "${json_line}" ${field})
  if(json_error)
    message(FATAL_ERROR "JSON line lacks '${field}': ${json_line}")
  endif()
endforeach()
if(NOT EXISTS ${WORK}/sphere.g2o)
  message(FATAL_ERROR "no output file written")
endif()

# The written file reads back, and optimizing it again with the SE-Sync objective works from the file's poses.
expect_run(STATUS 0 ARGS optimize ${WORK}/sphere.g2o --objective sesync --init file STDOUT "objective sesync")

# Bad input: the reader's message with file and line, and a non-zero exit.
file(WRITE ${WORK}/bad.g2o "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0\n")
expect_run(STATUS 1 ARGS optimize ${WORK}/bad.g2o STDERR "bad.g2o:3: EDGE_SE2 needs 11 numbers, found 10")
expect_run(STATUS 1 ARGS optimize ${WORK}/missing.g2o STDERR "cannot open")
file(WRITE ${WORK}/disconnected.g2o "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 2 3 1 0 0 1 0 0 1 0 1\n")
expect_run(STATUS 1 ARGS optimize ${WORK}/disconnected.g2o STDERR "not connected")

# --robust gnc: a square of four poses with its true loop and one wrong loop (a pose 2 m and half a turn off): the
# wrong one is rejected, reported in the JSON and listed in the --rejected file; bad robust options are refused.
file(WRITE ${WORK}/square.g2o
  "EDGE_SE2 0 1 1 0 1.5707963 100 0 0 100 0 100\n"
  "EDGE_SE2 1 2 1 0 1.5707963 100 0 0 100 0 100\n"
  "EDGE_SE2 2 3 1 0 1.5707963 100 0 0 100 0 100\n"
  "EDGE_SE2 3 0 1 0 1.5707963 100 0 0 100 0 100\n"
  "EDGE_SE2 0 2 3 0 0 100 0 0 100 0 100\n")
expect_run(STATUS 0 ARGS optimize ${WORK}/square.g2o --robust gnc --rejected ${WORK}/rejected.txt --json
           STDOUT "robust gnc: 1 of 2 suspect edges rejected")
string(REGEX MATCH "[^\n]+\n?$" json_line "${last_stdout}")
string(JSON rejected_line GET "${json_line}" robust_report rejected 0 line)
if(NOT rejected_line EQUAL 5)
  message(FATAL_ERROR "the wrong loop (line 5) is not the one rejected: ${json_line}")
endif()
file(READ ${WORK}/rejected.txt rejected_file)
if(NOT rejected_file MATCHES "\n0 2 5\n")
  message(FATAL_ERROR "rejected.txt does not list 0 2 5:\n${rejected_file}")
endif()
# DCS down-weights the same wrong loop; an unknown method is refused.
expect_run(STATUS 0 ARGS optimize ${WORK}/square.g2o --robust dcs STDOUT "robust dcs: 1 of 2 suspect edges rejected")
expect_run(STATUS 2 ARGS optimize ${WORK}/square.g2o --robust median STDERR "robust")
expect_run(STATUS 2 ARGS optimize ${WORK}/square.g2o --robust gnc --inlier-chi2 -1 STDERR "inlier-chi2")

# --certify: the square's optimum under the sesync objective is certified; --certify needs that objective.
expect_run(STATUS 0 ARGS optimize ${WORK}/square.g2o --objective sesync --certify --json
           STDOUT "certificate: certified globally optimal")
string(REGEX MATCH "[^\n]+\n?$" json_line "${last_stdout}")
string(JSON certified GET "${json_line}" certificate certified)
if(NOT certified)
  message(FATAL_ERROR "the square's optimum is not certified in the JSON: ${json_line}")
endif()
expect_run(STATUS 1 ARGS optimize ${WORK}/square.g2o --certify STDERR "objective sesync")

# --solver: both reach the square's optimum (the same cost in the JSON); an unknown solver is refused.
foreach(solver gn lm)
  expect_run(STATUS 0 ARGS optimize ${WORK}/square.g2o --solver ${solver} --json STDOUT "termination CONVERGENCE")
  string(REGEX MATCH "[^\n]+\n?$" json_line "${last_stdout}")
  string(JSON cost_${solver} GET "${json_line}" final_cost)
endforeach()
string(SUBSTRING "${cost_gn}" 0 8 gn_head)
string(SUBSTRING "${cost_lm}" 0 8 lm_head)
if(NOT gn_head STREQUAL lm_head)
  message(FATAL_ERROR "gn and lm disagree on the square: ${cost_gn} vs ${cost_lm}")
endif()
expect_run(STATUS 2 ARGS optimize ${WORK}/square.g2o --solver dogleg STDERR "solver")
