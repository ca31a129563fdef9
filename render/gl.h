// OpenGL 3.3 core prototypes for the renderer. The renderer is compiled against plain
// prototypes and never links a GL library itself: each executable links exactly one
// provider (libOSMesa off-screen, or libGL with GLFW), see docs/architecture.md's GL pitfall.
#pragma once
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
