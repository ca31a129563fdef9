# tests: GoogleTest unit and integration tests, run by ctest.
find_package(GTest REQUIRED)
set(LATENTWALK_TEST_SOURCES
  test_com.cpp
  test_dataset.cpp
  test_inverse_kinematics.cpp
  test_kinematics.cpp
  test_neural_network.cpp
  test_robot_config.cpp
  test_robot_model.cpp
  test_self_collision.cpp
  test_stability_lp.cpp
  test_stance.cpp
  test_statics.cpp
  test_support_polygon.cpp
  test_training.cpp
  test_wilson.cpp
  test_am_evaluation.cpp
  test_activation_maximisation.cpp
  test_kernel_pca.cpp
  test_disturbance_rejection.cpp
  test_trajectory_io.cpp
  test_rigid_fit.cpp
  test_stability_predictor.cpp
  test_physics_simulation.cpp
)
add_executable(latentwalk_tests ${LATENTWALK_TEST_SOURCES} test_support.cpp)
# urdfdom: test_com.cpp parses the URDF on its own to check the model's mass sum.
target_link_libraries(latentwalk_tests PRIVATE latentwalk_planner latentwalk_warnings PkgConfig::URDFDOM GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(latentwalk_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "LATENTWALK_SOURCE=${LATENTWALK_SOURCE_DIR}")
