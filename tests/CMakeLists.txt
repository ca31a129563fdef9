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
  test_walk.cpp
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

# Rendering tests: their own executable, because it links OSMesa (the main test executable
# links no GL at all). Screenshot references live in screenshots/; refresh them with
#   LATENTWALK_UPDATE_SCREENSHOTS=1 ctest --test-dir build -R Screenshot
add_executable(latentwalk_render_tests
  render/screenshot_compare.cpp
  render/test_render_screenshots.cpp
  render/test_robot_geometry.cpp
  render/test_video_export.cpp
  test_support.cpp)
target_include_directories(latentwalk_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/render)
target_link_libraries(latentwalk_render_tests PRIVATE latentwalk_render_offscreen latentwalk_render latentwalk_planner
  latentwalk_warnings PkgConfig::URDFDOM GTest::gtest_main)
gtest_discover_tests(latentwalk_render_tests DISCOVERY_TIMEOUT 120)
