# Same seed, same bytes: runs generate, train and walk twice from the command line and
# compares the files byte for byte (results.json differs only in its wall-clock "seconds",
# which tests/test_disturbance_rejection.cpp checks without them).
# Usage: cmake -DLATENTWALK=<exe> -DOUT=<dir> -P determinism.cmake
file(REMOVE_RECURSE ${OUT})
foreach(run a b)
  execute_process(COMMAND ${LATENTWALK} generate --samples 3000 --seed 5 --out ${OUT}/${run}/dataset.lwds RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "generate failed (${rc})")
  endif()
  execute_process(COMMAND ${LATENTWALK} train --data ${OUT}/${run}/dataset.lwds --epochs 2 --seed 3 --out ${OUT}/${run}/model.lwmodel
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "train failed (${rc})")
  endif()
  execute_process(COMMAND ${LATENTWALK} walk --model ${OUT}/${run}/model.lwmodel --windows 1 --iterations 20 --out ${OUT}/${run}/walk
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "walk failed (${rc})")
  endif()
endforeach()
foreach(file dataset.lwds model.lwmodel walk/trajectory.csv)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/a/${file} ${OUT}/b/${file} RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "${file} differs between two runs with the same seed")
  endif()
endforeach()
message(STATUS "dataset, model and walk trajectory are byte-identical across two runs")
