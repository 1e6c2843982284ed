/*
 * skv_shaders.h - GLSL 3.30 core sources of the player's programs.
 *
 *   mesh:  lit, optionally textured surfaces. GPU skinning reads the joint
 *          palette (model-space joint matrix * inverse bind, 4 RGBA32F
 *          texels per joint) from a texture buffer, so any joint count up to
 *          SKP_MAX_JOINTS fits without uniform-array limits; dual-quaternion
 *          skinning (u_skinning 2) reads skr_dq_palette_job's records (5
 *          texels per joint) from a second one, with the arithmetic of
 *          skr_skin_job's dual-quaternion method. The same program
 *          draws CPU-skinned meshes and bone boxes (u_skinning 0), and the
 *          planar shadows (u_lit 0, u_world holding the projection).
 *   floor: a checkerboard computed per pixel from world x/z.
 *   line:  flat-coloured lines and points for the skeleton overlay.
 *   text:  flat-coloured 2D triangles in pixel coordinates (skv_text.h).
 */
#ifndef SKV_SHADERS_H
#define SKV_SHADERS_H

#include <stddef.h>

#include "skv_gl.h"

/* Vertex attribute locations shared by all programs. */
enum skv_attrib {
    SKV_ATTRIB_POSITION = 0,
    SKV_ATTRIB_NORMAL = 1,
    SKV_ATTRIB_UV = 2,
    SKV_ATTRIB_JOINTS = 3,
    SKV_ATTRIB_WEIGHTS = 4
};

extern const char *const skv_mesh_vs;
extern const char *const skv_mesh_fs;
extern const char *const skv_floor_vs;
extern const char *const skv_floor_fs;
extern const char *const skv_line_vs;
extern const char *const skv_line_fs;
extern const char *const skv_text_vs;
extern const char *const skv_text_fs;

/* Compile and link a program from vertex and fragment sources. Returns
 * it, or 0 with the compiler's or linker's log in err. */
GLuint skv_program_build(const skv_gl *gl, const char *vs_src, const char *fs_src, char *err,
                         size_t err_size);

#endif /* SKV_SHADERS_H */
