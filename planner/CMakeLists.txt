# planner: everything without graphics, one library in rooms by concept. Dependencies point
# one way (tests/planner_layering.sh checks it): util <- robot <- stability <- data <- learning <-
# control and walk; physics uses robot, stability and data; closed_loop (controllers in the loop
# around the physics) uses all of them. Headers are included by name
# ("walk_planner.h"), every room being on the include path.
add_library(latentwalk_planner STATIC
  util/atomic_file.cpp
  util/worker_pool.cpp
  robot/inverse_kinematics.cpp
  robot/kinematics.cpp
  robot/rigid_fit.cpp
  robot/robot_config.cpp
  robot/robot_model.cpp
  robot/robot_path.cpp
  robot/self_collision.cpp
  robot/snapshot.cpp
  robot/stance.cpp
  stability/stability_lp.cpp
  stability/statics.cpp
  stability/support_polygon.cpp
  data/csv_table.cpp
  data/dataset.cpp
  data/sampling.cpp
  data/trajectory_io.cpp
  learning/kernel_pca.cpp
  learning/model_file.cpp
  learning/stability_predictor.cpp
  learning/training.cpp
  control/activation_maximisation.cpp
  control/am_evaluation.cpp
  control/am_session.cpp
  control/am_terms.cpp
  control/base_drag.cpp
  control/commanded_placement.cpp
  control/disturbance_rejection.cpp
  control/geometric_input_am.cpp
  control/rate_limited_motion.cpp
  control/static_features.cpp
  walk/walk_evaluation.cpp
  walk/walk_goal.cpp
  walk/walk_planner.cpp
  walk/walk_terms.cpp
  walk/walk_window.cpp
  physics/bullet_engine.cpp
  physics/mujoco_engine.cpp
  physics/physics_engine.cpp
  physics/physics_simulation.cpp
  physics/simulation_io.cpp
  physics/tracking_controller.cpp
  physics/tracking_schedule.cpp
  physics/wrench_distribution.cpp
  physics/model_mismatch.cpp
  closed_loop/closed_loop_session.cpp
  closed_loop/feedback_controllers.cpp
  closed_loop/observation.cpp
  closed_loop/posture_tracker.cpp
  closed_loop/push_recovery.cpp
)
# Position-independent so that the Python module (app/python/, a shared object) can link it;
# no semantic interposition, so calls inside the library inline as they would in an executable.
set_target_properties(latentwalk_planner PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Never in unity batches in the reference build: with functions of other files inlined, GCC
# contracts other products and sums into FMAs, the rounding moves and the Release digests of
# whole outputs (the default walk's trajectory.csv) with it. The sanitizer build checks no digest.
if(NOT LATENTWALK_SANITIZE)
  set_target_properties(latentwalk_planner PROPERTIES UNITY_BUILD OFF)
elseif(CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo")
  # .ci/run builds the sanitizer build at -O1 for compile time; the planner, where the tests
  # spend their time, stays at -O2 (Eigen's expressions are slow without inlining). A Debug
  # sanitizer build stays unoptimised throughout.
  target_compile_options(latentwalk_planner PRIVATE -O2)
endif()
target_compile_options(latentwalk_planner PRIVATE -fno-semantic-interposition)
set(LATENTWALK_PLANNER_ROOMS util robot stability data learning control walk physics closed_loop)
foreach(room ${LATENTWALK_PLANNER_ROOMS})
  target_include_directories(latentwalk_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${room})
endforeach()
target_link_libraries(latentwalk_planner
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE latentwalk_warnings nlohmann_json::nlohmann_json PkgConfig::URDFDOM PkgConfig::CLP PkgConfig::BULLET latentwalk_mujoco)
