# app: the executables. main()s, flags and wiring; no algorithm lives here.
add_executable(latentwalk
  main.cpp
  cmd_bench.cpp
  cmd_evaluate.cpp
  cmd_generate.cpp
  cmd_render.cpp
  cmd_simulate.cpp
  cmd_train.cpp
  cmd_walk.cpp
  disturbance_figures.cpp
  interrupt.cpp
  model_setup.cpp
  progress_bar.cpp
  robot_setup.cpp
)
target_link_libraries(latentwalk PRIVATE latentwalk_render_offscreen latentwalk_render latentwalk_planner latentwalk_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(latentwalk PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
