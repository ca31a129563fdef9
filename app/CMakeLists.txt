# app: the executables. main()s, flags and wiring; no algorithm lives here.
#   cli/     the command-line tool `latentwalk` and its subcommands
#   studio/  the studio (its frame, session and capture code, and the window's main)
#   common/  what both executables share: robot and model lookup, allocator tuning
#   python/  the Python module `latentwalk` (pybind11), built into build/python/
add_library(latentwalk_app_common STATIC common/process_setup.cpp common/asset_paths.cpp common/model_setup.cpp common/robot_setup.cpp
  common/simulation_setup.cpp common/walk_setup.cpp common/command_model.cpp common/push_report.cpp common/disturbance_report.cpp)
target_include_directories(latentwalk_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(latentwalk_app_common PUBLIC latentwalk_planner nlohmann_json::nlohmann_json PRIVATE latentwalk_warnings latentwalk_mujoco)
# Only the app knows where the source tree's assets/ and ../shared/ are (asset_paths.h).
target_compile_definitions(latentwalk_app_common PRIVATE LATENTWALK_SOURCE_DIR="${LATENTWALK_SOURCE_DIR}")
# Position-independent: the Python module links it (see planner/CMakeLists.txt).
set_target_properties(latentwalk_app_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_executable(latentwalk
  cli/main.cpp
  cli/cmd_bench.cpp
  cli/cmd_evaluate.cpp
  cli/cmd_generate.cpp
  cli/cmd_push.cpp
  cli/cmd_render.cpp
  cli/cmd_reproduce.cpp
  cli/cmd_simulate.cpp
  cli/cmd_train.cpp
  cli/cmd_walk.cpp
  cli/disturbance_figures.cpp
  cli/interrupt.cpp
  cli/progress_bar.cpp
  cli/push_figures.cpp
)
target_include_directories(latentwalk PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli ${CMAKE_CURRENT_SOURCE_DIR}/studio)
target_link_libraries(latentwalk PRIVATE latentwalk_app_common latentwalk_render_offscreen latentwalk_render latentwalk_planner latentwalk_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(latentwalk PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The studio (issue 7). Its frame, session and capture code is GL-agnostic (plain GL
# prototypes) and links into two executables: `latentwalk` (headless, OSMesa) and
# `latentwalk-studio` (GLFW + libGL). Dear ImGui's OpenGL3 backend is compiled here from the
# Debian sources with the custom loader (docs/method.md, "Rendering") as an object library, so its
# objects come before libimgui.a on every link line and the archive's libGL loader is unused.
set(LATENTWALK_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
if(NOT EXISTS ${LATENTWALK_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "${LATENTWALK_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp is missing: install libimgui-dev "
                      "(and keep /usr/share/doc, which some minimal images exclude in /etc/dpkg/dpkg.cfg.d)")
endif()
add_library(latentwalk_imgui_gl3 OBJECT ${LATENTWALK_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_compile_definitions(latentwalk_imgui_gl3 PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM GL_GLEXT_PROTOTYPES)
target_compile_options(latentwalk_imgui_gl3 PRIVATE -w -include ${CMAKE_SOURCE_DIR}/render/gl.h)
target_include_directories(latentwalk_imgui_gl3 PRIVATE /usr/include/imgui /usr/include/imgui/backends)
# The replay-script parser alone: no GL, no ImGui, no planner library (only the header-only
# stance count), so the fuzz target and the unit tests link just this.
add_library(latentwalk_studio_script STATIC studio/studio_script.cpp)
target_include_directories(latentwalk_studio_script PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/studio PRIVATE ${PROJECT_SOURCE_DIR}/planner/robot)
target_link_libraries(latentwalk_studio_script PRIVATE Eigen3::Eigen latentwalk_warnings)
add_library(latentwalk_studio_core STATIC studio/studio_capture.cpp studio/studio_frame.cpp studio/studio_headless.cpp
  studio/studio_options.cpp studio/studio_session.cpp studio/studio_physics.cpp)
target_include_directories(latentwalk_studio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/studio)
# The headless studio (OSMesa) stays an object of its own, so that the window, which links GL
# and never OSMesa, does not pull it from the archive in a unity build.
set_source_files_properties(studio/studio_headless.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(latentwalk_studio_core PUBLIC latentwalk_app_common latentwalk_widgets latentwalk_render latentwalk_planner CLI11::CLI11
  PRIVATE latentwalk_studio_script latentwalk_warnings)
target_sources(latentwalk PRIVATE cli/cmd_studio.cpp $<TARGET_OBJECTS:latentwalk_imgui_gl3>)
target_link_libraries(latentwalk PRIVATE latentwalk_studio_core latentwalk_widgets)

pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
add_executable(latentwalk-studio studio/studio_main.cpp $<TARGET_OBJECTS:latentwalk_imgui_gl3>)
target_link_libraries(latentwalk-studio PRIVATE latentwalk_app_common latentwalk_studio_core latentwalk_widgets latentwalk_render latentwalk_planner
  latentwalk_warnings CLI11::CLI11 PkgConfig::GLFW OpenGL::GL)
set_target_properties(latentwalk-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Python module (issue "Python"): off in the sanitizer and fuzz builds, whose runtime a plain
# python3 cannot load.
if(LATENTWALK_PYTHON AND NOT LATENTWALK_SANITIZE AND NOT LATENTWALK_FUZZ)
  add_subdirectory(python)
endif()
