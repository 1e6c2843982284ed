/*
 * skv_render.h - draws a skv_scene with OpenGL 3.3 core: the floor, the
 * character's meshes (GPU- or CPU-skinned) or, for motion-only packs, its
 * bones as boxes, planar shadows, and the skeleton overlay.
 *
 * The renderer owns every GL object it creates; a current context with the
 * functions of gl must exist from skv_renderer_init to skv_renderer_free.
 * It draws into whatever framebuffer is bound.
 */
#ifndef SKV_RENDER_H
#define SKV_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "skv_camera.h"
#include "skv_gl.h"
#include "skv_scene.h"

/* The sky: what the renderer clears to, and what a contact sheet's cells
 * past the last frame are filled with. */
#define SKV_SKY_R 0.62f
#define SKV_SKY_G 0.70f
#define SKV_SKY_B 0.80f

typedef struct skv_draw_options {
    int cpu_skinning;      /* skin with skr_skin_job and upload, instead of in the shader */
    skr_skinning skinning; /* linear (0) or dual quaternion, on either side */
    int shadow;            /* planar shadows on the floor */
    int skeleton;          /* bone lines drawn over everything */
    int wireframe;         /* character as lines */
    int hide_model;        /* floor only (for reference images) */
} skv_draw_options;

typedef struct skv_render_mesh {
    GLuint vao;        /* bind-pose streams as the pack stores them, skinned in the shader */
    GLuint cpu_vao;    /* CPU-skinned float positions and normals; 0 until used */
    GLuint buffers[5]; /* positions, normals, uvs, joints, weights */
    GLuint cpu_buffers[2];
    GLuint index_buffer;
    GLenum index_type;   /* GL_UNSIGNED_SHORT or GL_UNSIGNED_INT */
    float pos_offset[3]; /* of the stored positions (skr_stream) */
    float pos_scale[3];
    float uv_offset[2];
    float uv_scale[2];
    float normal_oct; /* 1 / 127 or 1 / 32767 for octahedral normals, 0 for floats */
} skv_render_mesh;

typedef struct skv_renderer {
    const skv_gl *gl;
    const skr_pack *pack;
    GLuint mesh_program, floor_program, line_program;
    struct {
        GLint view_proj, world, world_normal, skinning, palette, dq_palette, color, textured, lit,
            texture, light_dir, ambient, pos_offset, pos_scale, uv_offset, uv_scale, normal_oct;
    } mesh_u;
    struct {
        GLint view_proj, tile, color_a, color_b;
    } floor_u;
    struct {
        GLint view_proj, world, point_size, color;
    } line_u;
    skv_render_mesh *meshes;
    GLuint *textures; /* per pack texture; 0 where decoding failed */
    uint32_t textures_decoded;
    GLuint palette_buffer, palette_texture;
    GLuint dq_buffer, dq_texture; /* dual-quaternion palette */
    GLuint floor_vao, floor_buffer;
    GLuint bone_vao, bone_buffer;
    GLuint line_vao, line_buffer;
    float *scratch; /* CPU skinning and bone geometry */
    size_t scratch_floats;
    float light_dir[3]; /* world, towards the light, unit */
} skv_renderer;

/* Compile the programs and upload the pack's meshes and textures. Textures
 * that stb_image cannot decode are reported on stderr (prefixed by label)
 * and drawn with the material's diffuse colour. Returns 0, or -1 with a
 * message in err. */
int skv_renderer_init(skv_renderer *r, const skv_gl *gl, const skr_pack *pack,
                      const skv_scene *scene, const char *label, char *err, size_t err_size);
void skv_renderer_free(skv_renderer *r);

/* Draw one frame of scene seen by camera into a width x height viewport.
 * Returns SKR_OK, or a runtime job's error (CPU skinning). */
skr_result skv_renderer_draw(skv_renderer *r, const skv_scene *scene, const skv_camera *camera,
                             int width, int height, const skv_draw_options *options);

#endif /* SKV_RENDER_H */
