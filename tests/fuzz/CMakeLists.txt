# libFuzzer targets for every loader LatentWalk writes (clang only). Build and run, e.g.:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DLATENTWALK_FUZZ=ON
#   cmake --build build-fuzz -j2 --target fuzz_dataset fuzz_model fuzz_trajectory fuzz_robot_config fuzz_replay_script
#   mkdir -p /tmp/corpus && cp -r tests/fuzz/corpus/dataset /tmp/corpus/
#   ./build-fuzz/tests/fuzz/fuzz_dataset -max_total_time=600 /tmp/corpus/dataset
# (the seed corpus in tests/fuzz/corpus/<loader>/ is committed; copy it so new inputs do not
# land in the repository). Every crash found becomes a regression test in tests/.
# fuzz_replay_script parses the headless studio's replay scripts (app/studio/studio_script.h) and
# links only that GL-free parser.
foreach(target dataset model trajectory robot_config replay_script)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  if(target STREQUAL "replay_script")
    target_link_libraries(fuzz_${target} PRIVATE latentwalk_studio_script)
  else()
    target_link_libraries(fuzz_${target} PRIVATE latentwalk_planner)
  endif()
endforeach()
