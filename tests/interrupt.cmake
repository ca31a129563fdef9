# Ctrl-C: an interrupted `generate` exits non-zero, says what it did not finish, and leaves the
# previous output intact (no partial or temporary file).
# Usage: cmake -DLATENTWALK=<exe> -DOUT=<dir> -P interrupt.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(WRITE ${OUT}/dataset.lwds "previous output")
execute_process(COMMAND timeout --preserve-status -s INT 1 ${LATENTWALK} generate --samples 5000000 --out ${OUT}/dataset.lwds
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "an interrupted generate exited 0")
endif()
if(NOT err MATCHES "interrupted")
  message(FATAL_ERROR "no message about the interruption: ${err}")
endif()
file(READ ${OUT}/dataset.lwds content)
if(NOT content STREQUAL "previous output")
  message(FATAL_ERROR "the previous output was changed")
endif()
file(GLOB leftovers ${OUT}/*.tmp.*)
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}")
endif()
