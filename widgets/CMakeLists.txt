# widgets: Dear ImGui widgets of the studio (latent map, stance picker, plots, timeline,
# status bar, help overlay). Immediate mode: functions of the state they are given that
# return what the user did. Dear ImGui 1.86 comes from Debian's libimgui-dev (libimgui.a).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
add_library(latentwalk_widgets STATIC
  src/help_overlay.cpp
  src/latent_map.cpp
  src/live_plots.cpp
  src/stance_picker.cpp
  src/status_bar.cpp
  src/timeline.cpp
  src/widget_style.cpp
)
target_include_directories(latentwalk_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(latentwalk_widgets PUBLIC latentwalk_render PkgConfig::IMGUI PRIVATE latentwalk_warnings)
