# Same seed, same bytes: runs generate, train, evaluate and walk twice from the command line,
# each run in its own directory with the same relative paths, and compares every file byte for
# byte. evaluate runs with --no-timings: each method's wall-clock "seconds" (issue "Disturbance
# rejection" asks for them) is the one figure a seed cannot fix.
# Usage: cmake -DLATENTWALK=<exe> -DOUT=<dir> -P determinism.cmake
file(REMOVE_RECURSE ${OUT})
function(run_step dir what)
  execute_process(COMMAND ${LATENTWALK} ${ARGN} WORKING_DIRECTORY ${dir} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}): ${err}")
  endif()
endfunction()
foreach(run a b)
  set(dir ${OUT}/${run})
  file(MAKE_DIRECTORY ${dir})
  run_step(${dir} generate generate --samples 3000 --seed 5 --out dataset.lwds)
  run_step(${dir} train train --data dataset.lwds --epochs 2 --seed 3 --out model.lwmodel)
  run_step(${dir} evaluate evaluate --model model.lwmodel --data dataset.lwds --episodes 20 --steps 40 --seed 2 --no-timings
           --out evaluate)
  run_step(${dir} walk walk --model model.lwmodel --windows 1 --iterations 20 --out walk)
endforeach()
foreach(file dataset.lwds model.lwmodel evaluate/results.json evaluate/table1.md evaluate/episodes.csv walk/trajectory.csv)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/a/${file} ${OUT}/b/${file} RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "${file} differs between two runs with the same seed")
  endif()
endforeach()
file(READ ${OUT}/a/evaluate/results.json results)
string(FIND "${results}" "\"seconds\"" has_seconds)
if(NOT has_seconds EQUAL -1)
  message(FATAL_ERROR "evaluate --no-timings still wrote wall-clock seconds into results.json")
endif()
message(STATUS "dataset, model, results.json, table1.md, episodes.csv and walk trajectory are byte-identical across two runs")
