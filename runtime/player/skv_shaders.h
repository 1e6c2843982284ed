/*
 * skv_shaders.h - GLSL 3.30 core sources of the player's programs.
 *
 *   mesh:  lit, optionally textured surfaces. GPU skinning reads the joint
 *          palette (model-space joint matrix * inverse bind, 4 RGBA32F
 *          texels per joint) from a texture buffer, so any joint count up to
 *          SKP_MAX_JOINTS fits without uniform-array limits. The same program
 *          draws CPU-skinned meshes and bone boxes (u_skinning 0), and the
 *          planar shadows (u_lit 0, u_world holding the projection).
 *   floor: a checkerboard computed per pixel from world x/z.
 *   line:  flat-coloured lines and points for the skeleton overlay.
 */
#ifndef SKV_SHADERS_H
#define SKV_SHADERS_H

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

#endif /* SKV_SHADERS_H */
