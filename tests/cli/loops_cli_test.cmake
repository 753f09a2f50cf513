# strata vocab train + strata loops on the real image data: small vocabularies (SIFT with k-means, ORB with
# k-majority) trained on the OpenCV samples and the dlib video, then with each the DBoW2 demo's revisit
# (image3 -> image1), the TUM desk revisit (10 -> 1) and nothing on the dlib video (a continuous sweep, no loop);
# bad inputs end with a message and status 1.
if(DEFINED ENV{STRATA_DATA_DIR})
  set(DATA $ENV{STRATA_DATA_DIR})
endif()
set(VISION ${DATA}/vision)
if(NOT EXISTS ${VISION}/loop_closure/dbow2_demo_bicocca/image0.png)
  if("$ENV{CI}" STREQUAL "true")
    message(FATAL_ERROR "missing data ${VISION} (CI=true)")
  endif()
  message("SKIP: ${VISION} not found; set STRATA_DATA_DIR")
  return()
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${STRATA} vocab train ${VISION}/images/opencv_samples ${VISION}/sequences/dlib_video_frames
                        -o ${WORK}/vocab.bin --words 1000 --iterations 3
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR NOT EXISTS ${WORK}/vocab.bin)
  message(FATAL_ERROR "vocab train failed: ${out}\n${err}")
endif()

execute_process(COMMAND ${STRATA} vocab train ${VISION}/images/opencv_samples ${VISION}/sequences/dlib_video_frames
                        -o ${WORK}/orb.bin --words 1000 --iterations 3 --descriptor orb --max-features 500
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR NOT out MATCHES "orb descriptors")
  message(FATAL_ERROR "vocab train --descriptor orb failed: ${out}\n${err}")
endif()

function(expect_loops folder expected)
  foreach(vocabulary vocab.bin orb.bin)
    expect_loops_with(${folder} "${expected}" ${vocabulary})
  endforeach()
endfunction()

function(expect_loops_with folder expected vocabulary)
  execute_process(COMMAND ${STRATA} loops ${VISION}/${folder} --vocab ${WORK}/${vocabulary} --json
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "loops ${folder} failed: ${err}")
  endif()
  string(REGEX MATCHALL "[^\n]+" lines "${out}")
  set(found "")
  foreach(line IN LISTS lines)
    string(JSON q GET "${line}" query)
    string(JSON m GET "${line}" match)
    list(APPEND found "${q}>${m}")
  endforeach()
  if(NOT "${found}" STREQUAL "${expected}")
    message(FATAL_ERROR "loops ${folder} with ${vocabulary}: expected [${expected}], got [${found}]")
  endif()
endfunction()
expect_loops(loop_closure/dbow2_demo_bicocca "image3.png>image1.png")
expect_loops(loop_closure/slambook_tum_fr2_desk "10.png>1.png")
expect_loops(sequences/dlib_video_frames "")

execute_process(COMMAND ${STRATA} loops ${VISION}/loop_closure/dbow2_demo_bicocca --vocab ${WORK}/missing.bin
                RESULT_VARIABLE status ERROR_VARIABLE err)
if(NOT status EQUAL 1 OR NOT err MATCHES "cannot open")
  message(FATAL_ERROR "a missing vocabulary should fail clearly: ${status} ${err}")
endif()
file(WRITE ${WORK}/broken.bin "STRATAVB")
execute_process(COMMAND ${STRATA} loops ${VISION}/loop_closure/dbow2_demo_bicocca --vocab ${WORK}/broken.bin
                RESULT_VARIABLE status ERROR_VARIABLE err)
if(NOT status EQUAL 1 OR NOT err MATCHES "truncated")
  message(FATAL_ERROR "a truncated vocabulary should fail clearly: ${status} ${err}")
endif()
