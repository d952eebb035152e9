#pragma once
// The camera renderer's OpenGL helpers (internal to sensors/camera*.cc): checked shader
// compilation and linking, framebuffer checks, the GLSL programs, and the matrix layout GL wants.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <array>

#include "core/geometry.h"

namespace lagr::sensors::camera_gl {

/// Throws GlError naming `what` when the bound framebuffer is incomplete or GL reports an error.
void CheckFramebuffer(const char* what);

/// The renderer's programs, compiled and linked (throws GlError naming the program).
GLuint LinkGroundProgram();
GLuint LinkObjectProgram();
GLuint LinkSkyProgram();
GLuint LinkShadowProgram();

/// Column-major 4x4 of a rotation R (row-major) and translation t.
std::array<float, 16> Mat4(const core::Mat3& R, const core::Vec3& t);

}  // namespace lagr::sensors::camera_gl
