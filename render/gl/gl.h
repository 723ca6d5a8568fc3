// The one OpenGL include of the renderer: the core-profile declarations, called directly (GLVND
// dispatches them to the current context's driver; GL_GLEXT_PROTOTYPES comes from the build).
#pragma once

#include <GL/glcorearb.h>
