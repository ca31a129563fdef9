# widgets: Dear ImGui widgets of the studio (latent map, stance picker, plots, timeline).
# Its sources arrive with "The studio" issue; the target exists so the structure is fixed.
add_library(latentwalk_widgets INTERFACE)
target_link_libraries(latentwalk_widgets INTERFACE latentwalk_render)
