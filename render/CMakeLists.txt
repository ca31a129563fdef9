# render: the OpenGL 3.3 core renderer (assimp meshes, scene, camera, overlays) with a window
# (GLFW) and an off-screen (OSMesa) backend, frame/video export with OpenCV, and the 2D
# figures of the experiments. Knows poses and geometry; nothing of VAEs or losses.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(latentwalk_render STATIC
  src/plot.cpp
)
target_include_directories(latentwalk_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(latentwalk_render PUBLIC latentwalk_planner PRIVATE latentwalk_warnings opencv_core opencv_imgproc opencv_imgcodecs)
