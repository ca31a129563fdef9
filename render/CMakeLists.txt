# render: the OpenGL 3.3 core renderer (assimp meshes, scene, camera, overlays) with a window
# (GLFW) and an off-screen (OSMesa) backend, and frame/video export with OpenCV.
# Its sources arrive with the "Rendering" issue; the target exists so the structure is fixed.
add_library(latentwalk_render INTERFACE)
target_link_libraries(latentwalk_render INTERFACE latentwalk_planner)
