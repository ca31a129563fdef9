# app: the executables. main()s, flags and wiring; no algorithm lives here.
add_executable(latentwalk
  main.cpp
  allocator_tuning.cpp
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

# The studio (issue 7). Its frame, session and capture code is GL-agnostic (plain GL
# prototypes) and links into two executables: `latentwalk` (headless, OSMesa) and
# `latentwalk-studio` (GLFW + libGL). Dear ImGui's OpenGL3 backend is compiled here from the
# Debian sources with the custom loader (RENDERING_NOTES.md) as an object library, so its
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
add_library(latentwalk_studio_script STATIC studio_script.cpp)
target_include_directories(latentwalk_studio_script PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/planner)
target_link_libraries(latentwalk_studio_script PRIVATE Eigen3::Eigen latentwalk_warnings)
add_library(latentwalk_studio_core STATIC studio_capture.cpp studio_frame.cpp studio_headless.cpp studio_options.cpp studio_session.cpp)
target_link_libraries(latentwalk_studio_core PUBLIC latentwalk_widgets latentwalk_render latentwalk_planner CLI11::CLI11
  PRIVATE latentwalk_studio_script latentwalk_warnings)
target_sources(latentwalk PRIVATE cmd_studio.cpp $<TARGET_OBJECTS:latentwalk_imgui_gl3>)
target_link_libraries(latentwalk PRIVATE latentwalk_studio_core latentwalk_widgets)

pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
add_executable(latentwalk-studio studio_main.cpp allocator_tuning.cpp model_setup.cpp robot_setup.cpp $<TARGET_OBJECTS:latentwalk_imgui_gl3>)
target_link_libraries(latentwalk-studio PRIVATE latentwalk_studio_core latentwalk_widgets latentwalk_render latentwalk_planner
  latentwalk_warnings CLI11::CLI11 PkgConfig::GLFW OpenGL::GL)
set_target_properties(latentwalk-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
