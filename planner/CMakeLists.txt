# planner: everything without graphics (robot model, kinematics, statics, LP, dataset, ...).
add_library(latentwalk_planner STATIC
  src/activation_maximisation.cpp
  src/am_terms.cpp
  src/am_evaluation.cpp
  src/am_session.cpp
  src/base_drag.cpp
  src/atomic_file.cpp
  src/dataset.cpp
  src/disturbance_rejection.cpp
  src/inverse_kinematics.cpp
  src/kernel_pca.cpp
  src/kinematics.cpp
  src/model_file.cpp
  src/physics_simulation.cpp
  src/rigid_fit.cpp
  src/robot_config.cpp
  src/robot_model.cpp
  src/robot_path.cpp
  src/sampling.cpp
  src/self_collision.cpp
  src/snapshot.cpp
  src/stability_predictor.cpp
  src/stability_lp.cpp
  src/stance.cpp
  src/statics.cpp
  src/support_polygon.cpp
  src/training.cpp
  src/walk_evaluation.cpp
  src/walk_planner.cpp
  src/worker_pool.cpp
  src/trajectory_io.cpp
)
target_include_directories(latentwalk_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(latentwalk_planner PUBLIC LATENTWALK_SOURCE_DIR="${LATENTWALK_SOURCE_DIR}")
target_link_libraries(latentwalk_planner
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE latentwalk_warnings nlohmann_json::nlohmann_json PkgConfig::URDFDOM PkgConfig::CLP PkgConfig::BULLET)
