# render: the OpenGL 3.3 core renderer (assimp meshes, scene, camera, overlays) with a window
# (GLFW) and an off-screen (OSMesa) backend, frame/video export with OpenCV, and the 2D
# figures of the experiments. Knows poses and geometry; nothing of VAEs or losses.
# The renderer is compiled against GL prototypes and links no GL library: an executable links
# latentwalk_render_offscreen (libOSMesa) or a window backend (libGL), never both.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
find_package(meshoptimizer REQUIRED)
add_library(latentwalk_render STATIC
  src/camera.cpp
  src/image_compare.cpp
  src/image_texture.cpp
  src/plot.cpp
  src/renderer.cpp
  src/resolution_governor.cpp
  src/robot_geometry.cpp
  src/scene.cpp
  src/video_export.cpp
)
target_include_directories(latentwalk_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(latentwalk_render
  PUBLIC latentwalk_planner opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
  PRIVATE latentwalk_warnings PkgConfig::ASSIMP meshoptimizer::meshoptimizer)

pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(latentwalk_render_offscreen STATIC src/offscreen_context.cpp)
target_link_libraries(latentwalk_render_offscreen PUBLIC latentwalk_render PkgConfig::OSMESA PRIVATE latentwalk_warnings)
