/* skv_render.c - GL drawing of the scene; see skv_render.h. */
#include "skv_render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb/stb_image.h>

#include "skr_math.h"
#include "skv_shaders.h"

/* Floats per vertex of bone boxes: position and normal. */
#define SKV_BONE_STRIDE 6
/* Triangles of one bone (a double pyramid on a square) times 3 vertices. */
#define SKV_BONE_VERTICES 24

static GLuint skv_stream(const skv_gl *gl, const void *data, size_t size, GLenum usage)
{
    GLuint b = 0;
    gl->GenBuffers(1, &b);
    gl->BindBuffer(GL_ARRAY_BUFFER, b);
    gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)size, data, usage);
    return b;
}

static void skv_float_attrib(const skv_gl *gl, GLuint index, GLuint buffer, GLint size,
                             GLsizei stride, size_t offset)
{
    gl->BindBuffer(GL_ARRAY_BUFFER, buffer);
    gl->EnableVertexAttribArray(index);
    gl->VertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, stride,
                            (const void *)(uintptr_t)offset);
}

/* The GL type of a stored stream's scalars. */
static GLenum skv_gl_type(uint32_t scalar)
{
    switch (scalar) {
    case SKR_SCALAR_U8:
        return GL_UNSIGNED_BYTE;
    case SKR_SCALAR_S8:
        return GL_BYTE;
    case SKR_SCALAR_U16:
        return GL_UNSIGNED_SHORT;
    case SKR_SCALAR_S16:
        return GL_SHORT;
    case SKR_SCALAR_U32:
        return GL_UNSIGNED_INT;
    default:
        return GL_FLOAT;
    }
}

/* A stored stream as a vertex attribute: floats as they are, unsigned
 * normalized integers normalized, octahedral ones as plain integers (the
 * shader scales them, see skv_shaders.c), joints as integers. */
static void skv_stream_attrib(const skv_gl *gl, GLuint index, GLuint buffer, const skr_stream *s)
{
    gl->BindBuffer(GL_ARRAY_BUFFER, buffer);
    gl->EnableVertexAttribArray(index);
    if (index == SKV_ATTRIB_JOINTS)
        gl->VertexAttribIPointer(index, 4, skv_gl_type(s->scalar), (GLsizei)s->stride, NULL);
    else
        gl->VertexAttribPointer(index, (GLint)s->components, skv_gl_type(s->scalar),
                                s->normalized && !s->octahedral ? GL_TRUE : GL_FALSE,
                                (GLsizei)s->stride, NULL);
}

/* Attributes shared by the GPU and CPU vertex arrays of a mesh. */
static void skv_mesh_common_attribs(const skv_gl *gl, const skv_render_mesh *m,
                                    const skr_mesh *mesh)
{
    skv_stream_attrib(gl, SKV_ATTRIB_UV, m->buffers[2], &mesh->streams[SKP_STREAM_UVS]);
    skv_stream_attrib(gl, SKV_ATTRIB_JOINTS, m->buffers[3], &mesh->streams[SKP_STREAM_JOINTS]);
    skv_stream_attrib(gl, SKV_ATTRIB_WEIGHTS, m->buffers[4], &mesh->streams[SKP_STREAM_WEIGHTS]);
    gl->BindBuffer(GL_ELEMENT_ARRAY_BUFFER, m->index_buffer);
}

/* The mesh's streams as the pack stores them (a 2.0 pack's are quantised:
 * 24 bytes a vertex instead of 56). */
static void skv_upload_mesh(const skv_gl *gl, skv_render_mesh *m, const skr_mesh *mesh)
{
    const skr_stream *st = mesh->streams;
    gl->GenVertexArrays(1, &m->vao);
    gl->BindVertexArray(m->vao);
    for (int k = 0; k < 5; ++k)
        m->buffers[k] =
            skv_stream(gl, st[k].data, (size_t)st[k].count * st[k].stride, GL_STATIC_DRAW);
    gl->GenBuffers(1, &m->index_buffer);
    gl->BindBuffer(GL_ELEMENT_ARRAY_BUFFER, m->index_buffer);
    gl->BufferData(GL_ELEMENT_ARRAY_BUFFER,
                   (GLsizeiptr)((size_t)mesh->index_count * st[SKP_STREAM_INDICES].stride),
                   st[SKP_STREAM_INDICES].data, GL_STATIC_DRAW);
    m->index_type = skv_gl_type(st[SKP_STREAM_INDICES].scalar);
    memcpy(m->pos_offset, st[SKP_STREAM_POSITIONS].offset, sizeof(m->pos_offset));
    memcpy(m->pos_scale, st[SKP_STREAM_POSITIONS].scale, sizeof(m->pos_scale));
    memcpy(m->uv_offset, st[SKP_STREAM_UVS].offset, sizeof(m->uv_offset));
    memcpy(m->uv_scale, st[SKP_STREAM_UVS].scale, sizeof(m->uv_scale));
    m->normal_oct = !st[SKP_STREAM_NORMALS].octahedral               ? 0.0f
                    : st[SKP_STREAM_NORMALS].scalar == SKR_SCALAR_S8 ? 1.0f / 127.0f
                                                                     : 1.0f / 32767.0f;
    skv_stream_attrib(gl, SKV_ATTRIB_POSITION, m->buffers[0], &st[SKP_STREAM_POSITIONS]);
    skv_stream_attrib(gl, SKV_ATTRIB_NORMAL, m->buffers[1], &st[SKP_STREAM_NORMALS]);
    skv_mesh_common_attribs(gl, m, mesh);
    gl->BindVertexArray(0);
}

/* How the vertex shader decodes positions, normals and uvs: as stored, or
 * (mesh NULL) as plain floats (CPU-skinned meshes, bones). uvs keep the
 * mesh's own decoding either way. */
static void skv_set_decoding(const skv_renderer *r, const skv_render_mesh *m, int floats)
{
    static const float zero[3] = {0.0f, 0.0f, 0.0f}, one[3] = {1.0f, 1.0f, 1.0f};
    const skv_gl *gl = r->gl;
    gl->Uniform3fv(r->mesh_u.pos_offset, 1, floats ? zero : m->pos_offset);
    gl->Uniform3fv(r->mesh_u.pos_scale, 1, floats ? one : m->pos_scale);
    gl->Uniform1f(r->mesh_u.normal_oct, floats ? 0.0f : m->normal_oct);
    gl->Uniform2fv(r->mesh_u.uv_offset, 1, m ? m->uv_offset : zero);
    gl->Uniform2fv(r->mesh_u.uv_scale, 1, m ? m->uv_scale : one);
}

static void skv_make_cpu_vao(const skv_gl *gl, skv_render_mesh *m, const skr_mesh *mesh)
{
    gl->GenVertexArrays(1, &m->cpu_vao);
    gl->BindVertexArray(m->cpu_vao);
    m->cpu_buffers[0] = skv_stream(gl, NULL, mesh->vertex_count * 12u, GL_STREAM_DRAW);
    skv_float_attrib(gl, SKV_ATTRIB_POSITION, m->cpu_buffers[0], 3, 0, 0);
    m->cpu_buffers[1] = skv_stream(gl, NULL, mesh->vertex_count * 12u, GL_STREAM_DRAW);
    skv_float_attrib(gl, SKV_ATTRIB_NORMAL, m->cpu_buffers[1], 3, 0, 0);
    skv_mesh_common_attribs(gl, m, mesh);
    gl->BindVertexArray(0);
}

static GLuint skv_upload_texture(const skv_gl *gl, const skr_texture *tex, const char *label,
                                 uint32_t index)
{
    int w = 0, h = 0, comp = 0;
    if (tex->size > (uint32_t)0x7fffffff)
        return 0;
    stbi_uc *pixels = stbi_load_from_memory(tex->data, (int)tex->size, &w, &h, &comp, 4);
    if (!pixels) {
        fprintf(stderr,
                "player: warning: %s: texture %u (%s) does not decode (%s); "
                "using the diffuse colour\n",
                label, index, tex->name, stbi_failure_reason());
        return 0;
    }
    GLuint t = 0;
    gl->GenTextures(1, &t);
    gl->BindTexture(GL_TEXTURE_2D, t);
    gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    /* Pack UVs have v growing downwards, matching stb's top-first rows,
     * so rows go up in file order. */
    gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    gl->GenerateMipmap(GL_TEXTURE_2D);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    stbi_image_free(pixels);
    return t;
}

int skv_renderer_init(skv_renderer *r, const skv_gl *gl, const skr_pack *pack,
                      const skv_scene *scene, const char *label, char *err, size_t err_size)
{
    memset(r, 0, sizeof(*r));
    r->gl = gl;
    r->pack = pack;
    r->mesh_program = skv_program_build(gl, skv_mesh_vs, skv_mesh_fs, err, err_size);
    r->floor_program = skv_program_build(gl, skv_floor_vs, skv_floor_fs, err, err_size);
    r->line_program = skv_program_build(gl, skv_line_vs, skv_line_fs, err, err_size);
    if (!r->mesh_program || !r->floor_program || !r->line_program) {
        skv_renderer_free(r);
        return -1;
    }
#define SKV_U(prog, group, name) r->group.name = gl->GetUniformLocation(r->prog, "u_" #name)
    SKV_U(mesh_program, mesh_u, view_proj);
    SKV_U(mesh_program, mesh_u, world);
    SKV_U(mesh_program, mesh_u, world_normal);
    SKV_U(mesh_program, mesh_u, skinning);
    SKV_U(mesh_program, mesh_u, palette);
    SKV_U(mesh_program, mesh_u, dq_palette);
    SKV_U(mesh_program, mesh_u, color);
    SKV_U(mesh_program, mesh_u, textured);
    SKV_U(mesh_program, mesh_u, lit);
    SKV_U(mesh_program, mesh_u, texture);
    SKV_U(mesh_program, mesh_u, light_dir);
    SKV_U(mesh_program, mesh_u, ambient);
    SKV_U(mesh_program, mesh_u, pos_offset);
    SKV_U(mesh_program, mesh_u, pos_scale);
    SKV_U(mesh_program, mesh_u, uv_offset);
    SKV_U(mesh_program, mesh_u, uv_scale);
    SKV_U(mesh_program, mesh_u, normal_oct);
    SKV_U(floor_program, floor_u, view_proj);
    SKV_U(floor_program, floor_u, tile);
    SKV_U(floor_program, floor_u, color_a);
    SKV_U(floor_program, floor_u, color_b);
    SKV_U(line_program, line_u, view_proj);
    SKV_U(line_program, line_u, world);
    SKV_U(line_program, line_u, point_size);
    SKV_U(line_program, line_u, color);
#undef SKV_U

    size_t scratch = (size_t)SKV_BONE_VERTICES * SKV_BONE_STRIDE * (pack->joint_count + 1);
    r->meshes = calloc(pack->mesh_count + 1, sizeof(skv_render_mesh));
    r->textures = calloc(pack->texture_count + 1, sizeof(GLuint));
    if (!r->meshes || !r->textures) {
        snprintf(err, err_size, "out of memory");
        skv_renderer_free(r);
        return -1;
    }
    for (uint32_t m = 0; m < pack->mesh_count; ++m) {
        skv_upload_mesh(gl, &r->meshes[m], &pack->meshes[m]);
        if (pack->meshes[m].vertex_count * (size_t)6 > scratch)
            scratch = pack->meshes[m].vertex_count * (size_t)6;
    }
    r->scratch = malloc(scratch * sizeof(float));
    r->scratch_floats = scratch;
    if (!r->scratch) {
        snprintf(err, err_size, "out of memory");
        skv_renderer_free(r);
        return -1;
    }
    for (uint32_t t = 0; t < pack->texture_count; ++t) {
        r->textures[t] = skv_upload_texture(gl, &pack->textures[t], label, t);
        r->textures_decoded += r->textures[t] != 0;
    }

    /* The palette lives in a texture buffer: GL 3.3 promises only 1024
     * vertex uniform components (64 matrices), fewer than many rigs need,
     * while a buffer texture holds at least 65536 texels. */
    gl->GenBuffers(1, &r->palette_buffer);
    gl->BindBuffer(GL_TEXTURE_BUFFER, r->palette_buffer);
    gl->BufferData(GL_TEXTURE_BUFFER, (GLsizeiptr)((pack->joint_count + 1) * 64u), NULL,
                   GL_STREAM_DRAW);
    gl->GenTextures(1, &r->palette_texture);
    gl->BindTexture(GL_TEXTURE_BUFFER, r->palette_texture);
    gl->TexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, r->palette_buffer);
    gl->GenBuffers(1, &r->dq_buffer);
    gl->BindBuffer(GL_TEXTURE_BUFFER, r->dq_buffer);
    gl->BufferData(GL_TEXTURE_BUFFER,
                   (GLsizeiptr)((pack->joint_count + 1) * SKR_DQ_PALETTE_FLOATS * sizeof(float)),
                   NULL, GL_STREAM_DRAW);
    gl->GenTextures(1, &r->dq_texture);
    gl->BindTexture(GL_TEXTURE_BUFFER, r->dq_texture);
    gl->TexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, r->dq_buffer);
    gl->BindBuffer(GL_TEXTURE_BUFFER, 0);

    const float h = scene->floor_half;
    const float floor_quad[18] = {-h, 0, -h, h, 0, h, h, 0, -h, -h, 0, -h, -h, 0, h, h, 0, h};
    gl->GenVertexArrays(1, &r->floor_vao);
    gl->BindVertexArray(r->floor_vao);
    r->floor_buffer = skv_stream(gl, floor_quad, sizeof(floor_quad), GL_STATIC_DRAW);
    skv_float_attrib(gl, SKV_ATTRIB_POSITION, r->floor_buffer, 3, 0, 0);

    gl->GenVertexArrays(1, &r->bone_vao);
    gl->BindVertexArray(r->bone_vao);
    r->bone_buffer = skv_stream(
        gl, NULL, (size_t)SKV_BONE_VERTICES * SKV_BONE_STRIDE * 4 * (pack->joint_count + 1),
        GL_STREAM_DRAW);
    skv_float_attrib(gl, SKV_ATTRIB_POSITION, r->bone_buffer, 3, SKV_BONE_STRIDE * 4, 0);
    skv_float_attrib(gl, SKV_ATTRIB_NORMAL, r->bone_buffer, 3, SKV_BONE_STRIDE * 4, 12);

    gl->GenVertexArrays(1, &r->line_vao);
    gl->BindVertexArray(r->line_vao);
    r->line_buffer = skv_stream(gl, NULL, (size_t)9 * 4 * (pack->joint_count + 1), GL_STREAM_DRAW);
    skv_float_attrib(gl, SKV_ATTRIB_POSITION, r->line_buffer, 3, 0, 0);
    gl->BindVertexArray(0);

    /* From above, in front of the character and to its left, so the shadow
     * falls behind it where the default camera sees it. */
    const float yaw = atan2f(scene->forward[0], scene->forward[2]);
    const float lx = 0.45f, ly = 0.9f, lz = 0.6f;
    const float len = sqrtf(lx * lx + ly * ly + lz * lz);
    r->light_dir[0] = (lx * cosf(yaw) + lz * sinf(yaw)) / len;
    r->light_dir[1] = ly / len;
    r->light_dir[2] = (-lx * sinf(yaw) + lz * cosf(yaw)) / len;

    const GLenum e = gl->GetError();
    if (e != GL_NO_ERROR) {
        snprintf(err, err_size, "OpenGL error 0x%04x while uploading the pack", (unsigned)e);
        skv_renderer_free(r);
        return -1;
    }
    return 0;
}

void skv_renderer_free(skv_renderer *r)
{
    const skv_gl *gl = r->gl;
    if (!gl)
        return;
    if (r->meshes) {
        for (uint32_t m = 0; m < r->pack->mesh_count; ++m) {
            skv_render_mesh *rm = &r->meshes[m];
            gl->DeleteVertexArrays(1, &rm->vao);
            gl->DeleteBuffers(5, rm->buffers);
            gl->DeleteBuffers(1, &rm->index_buffer);
            if (rm->cpu_vao) {
                gl->DeleteVertexArrays(1, &rm->cpu_vao);
                gl->DeleteBuffers(2, rm->cpu_buffers);
            }
        }
    }
    if (r->textures)
        gl->DeleteTextures((GLsizei)r->pack->texture_count, r->textures);
    if (r->mesh_program)
        gl->DeleteProgram(r->mesh_program);
    if (r->floor_program)
        gl->DeleteProgram(r->floor_program);
    if (r->line_program)
        gl->DeleteProgram(r->line_program);
    gl->DeleteTextures(1, &r->palette_texture);
    gl->DeleteBuffers(1, &r->palette_buffer);
    gl->DeleteTextures(1, &r->dq_texture);
    gl->DeleteBuffers(1, &r->dq_buffer);
    const GLuint vaos[3] = {r->floor_vao, r->bone_vao, r->line_vao};
    const GLuint bufs[3] = {r->floor_buffer, r->bone_buffer, r->line_buffer};
    gl->DeleteVertexArrays(3, vaos);
    gl->DeleteBuffers(3, bufs);
    free(r->meshes);
    free(r->textures);
    free(r->scratch);
    memset(r, 0, sizeof(*r));
}

/* Bones as double pyramids from each joint's parent to the joint, in model
 * space; returns the vertex count written to out. */
static uint32_t skv_bone_geometry(const skv_scene *scene, float *out)
{
    const skr_pack *pack = scene->pack;
    uint32_t count = 0;
    for (uint32_t j = 0; j < scene->joint_count; ++j) {
        const int32_t parent = pack->joints[j].parent;
        if (parent < 0)
            continue;
        const float *a = scene->model + 16 * (size_t)parent + 12;
        const float *b = scene->model + 16 * (size_t)j + 12;
        float d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const float len = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (!(len > 1e-4f * scene->radius))
            continue;
        for (int i = 0; i < 3; ++i)
            d[i] /= len;
        /* Any unit vector not parallel to d, then two perpendiculars. */
        const float t[3] = {fabsf(d[0]) < 0.9f ? 1.0f : 0.0f, fabsf(d[0]) < 0.9f ? 0.0f : 1.0f,
                            0.0f};
        float u[3] = {d[1] * t[2] - d[2] * t[1], d[2] * t[0] - d[0] * t[2],
                      d[0] * t[1] - d[1] * t[0]};
        const float ul = sqrtf(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        for (int i = 0; i < 3; ++i)
            u[i] /= ul;
        const float v[3] = {d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2],
                            d[0] * u[1] - d[1] * u[0]};
        float w = 0.12f * len;
        if (w > 0.04f * scene->height)
            w = 0.04f * scene->height;
        float ring[4][3];
        for (int k = 0; k < 4; ++k) {
            const float cu = (k == 0) ? 1.0f : (k == 2) ? -1.0f : 0.0f;
            const float cv = (k == 1) ? 1.0f : (k == 3) ? -1.0f : 0.0f;
            for (int i = 0; i < 3; ++i)
                ring[k][i] = a[i] + d[i] * 0.2f * len + w * (cu * u[i] + cv * v[i]);
        }
        for (int k = 0; k < 4; ++k) {
            const float *tips[2] = {a, b};
            for (int s = 0; s < 2; ++s) {
                const float *p0 = tips[s];
                const float *p1 = ring[s ? (k + 1) % 4 : k];
                const float *p2 = ring[s ? k : (k + 1) % 4];
                const float e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
                const float e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
                float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                              e1[0] * e2[1] - e1[1] * e2[0]};
                const float nl = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                if (nl > 0.0f)
                    for (int i = 0; i < 3; ++i)
                        n[i] /= nl;
                const float *ps[3] = {p0, p1, p2};
                for (int q = 0; q < 3; ++q) {
                    float *o = out + (size_t)count * SKV_BONE_STRIDE;
                    memcpy(o, ps[q], 12);
                    memcpy(o + 3, n, 12);
                    ++count;
                }
            }
        }
    }
    return count;
}

static void skv_shadow_matrix(const float light[3], float lift, float out[16])
{
    /* Projects along the light onto the plane y = lift. */
    skr_mat4_identity(out);
    out[4] = -light[0] / light[1];
    out[5] = 0.0f;
    out[6] = -light[2] / light[1];
    out[12] = lift * light[0] / light[1];
    out[13] = lift;
    out[14] = lift * light[2] / light[1];
}

/* One pass over the character: meshes, or bones for motion-only packs.
 * lit 0 draws every surface flat in color (the shadow pass). */
static skr_result skv_draw_character(skv_renderer *r, const skv_scene *scene,
                                     const skv_draw_options *o, int lit, const float color[4],
                                     uint32_t bone_vertices)
{
    const skv_gl *gl = r->gl;
    const skr_pack *pack = r->pack;
    gl->Uniform1i(r->mesh_u.lit, lit);
    if (pack->mesh_count == 0) {
        static const float bone_color[4] = {0.85f, 0.78f, 0.62f, 1.0f};
        gl->Uniform1i(r->mesh_u.skinning, 0);
        gl->Uniform1i(r->mesh_u.textured, 0);
        gl->Uniform4fv(r->mesh_u.color, 1, lit ? bone_color : color);
        skv_set_decoding(r, NULL, 1);
        gl->BindVertexArray(r->bone_vao);
        gl->DrawArrays(GL_TRIANGLES, 0, (GLsizei)bone_vertices);
        return SKR_OK;
    }
    for (uint32_t m = 0; m < pack->mesh_count; ++m) {
        const skr_mesh *mesh = &pack->meshes[m];
        skv_render_mesh *rm = &r->meshes[m];
        const int cpu = o->cpu_skinning && scene->joint_count > 0;
        if (cpu && lit) {
            /* Skin once per frame, in the lit pass; the shadow pass reuses it. */
            float *pos = r->scratch, *nrm = r->scratch + (size_t)mesh->vertex_count * 3;
            const skr_result res = skv_scene_skin(scene, m, o->skinning, pos, nrm);
            if (res != SKR_OK)
                return res;
            if (!rm->cpu_vao)
                skv_make_cpu_vao(gl, rm, mesh);
            gl->BindBuffer(GL_ARRAY_BUFFER, rm->cpu_buffers[0]);
            gl->BufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)(mesh->vertex_count * 12u), pos);
            gl->BindBuffer(GL_ARRAY_BUFFER, rm->cpu_buffers[1]);
            gl->BufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)(mesh->vertex_count * 12u), nrm);
        }
        const int dq = o->skinning == SKR_SKINNING_DUAL_QUATERNION;
        gl->Uniform1i(r->mesh_u.skinning, !cpu && scene->joint_count > 0 ? 1 + dq : 0);
        GLuint tex = 0;
        const float *diffuse = color;
        static const float grey[4] = {0.7f, 0.7f, 0.7f, 1.0f};
        if (lit) {
            diffuse = grey;
            if (mesh->material < pack->material_count) {
                const skr_material *mat = &pack->materials[mesh->material];
                diffuse = mat->diffuse;
                if (mat->texture < pack->texture_count)
                    tex = r->textures[mat->texture];
            }
        }
        gl->Uniform4fv(r->mesh_u.color, 1, diffuse);
        gl->Uniform1i(r->mesh_u.textured, tex != 0);
        gl->ActiveTexture(GL_TEXTURE0);
        gl->BindTexture(GL_TEXTURE_2D, tex);
        skv_set_decoding(r, rm, cpu);
        gl->BindVertexArray(cpu ? rm->cpu_vao : rm->vao);
        gl->DrawElements(GL_TRIANGLES, (GLsizei)mesh->index_count, rm->index_type, NULL);
    }
    return SKR_OK;
}

skr_result skv_renderer_draw(skv_renderer *r, const skv_scene *scene, const skv_camera *camera,
                             int width, int height, const skv_draw_options *o)
{
    const skv_gl *gl = r->gl;
    const skr_pack *pack = r->pack;
    float view_proj[16];
    skv_camera_view_projection(camera, height > 0 ? (float)width / (float)height : 1.0f, view_proj);

    gl->Viewport(0, 0, width, height);
    gl->ClearColor(SKV_SKY_R, SKV_SKY_G, SKV_SKY_B, 1.0f);
    gl->ClearStencil(0);
    gl->StencilMask(0xFF);
    gl->DepthMask(GL_TRUE);
    gl->Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    gl->Enable(GL_DEPTH_TEST);
    gl->DepthFunc(GL_LEQUAL);
    gl->Disable(GL_CULL_FACE);
    gl->Disable(GL_BLEND);

    /* Floor, marking its pixels 1 in the stencil so shadows stay on it. */
    gl->Enable(GL_STENCIL_TEST);
    gl->StencilFunc(GL_ALWAYS, 1, 0xFF);
    gl->StencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    gl->UseProgram(r->floor_program);
    gl->UniformMatrix4fv(r->floor_u.view_proj, 1, GL_FALSE, view_proj);
    gl->Uniform1f(r->floor_u.tile, scene->tile);
    const float ca[3] = {0.78f, 0.78f, 0.74f}, cb[3] = {0.50f, 0.53f, 0.52f};
    gl->Uniform3fv(r->floor_u.color_a, 1, ca);
    gl->Uniform3fv(r->floor_u.color_b, 1, cb);
    gl->BindVertexArray(r->floor_vao);
    gl->DrawArrays(GL_TRIANGLES, 0, 6);
    gl->Disable(GL_STENCIL_TEST);

    if (o->hide_model) {
        gl->BindVertexArray(0);
        return SKR_OK;
    }

    if (scene->joint_count > 0) {
        gl->BindBuffer(GL_TEXTURE_BUFFER, r->palette_buffer);
        gl->BufferSubData(GL_TEXTURE_BUFFER, 0, (GLsizeiptr)(scene->joint_count * 64u),
                          scene->palette);
        if (o->skinning == SKR_SKINNING_DUAL_QUATERNION && !o->cpu_skinning) {
            gl->BindBuffer(GL_TEXTURE_BUFFER, r->dq_buffer);
            gl->BufferSubData(
                GL_TEXTURE_BUFFER, 0,
                (GLsizeiptr)(scene->joint_count * SKR_DQ_PALETTE_FLOATS * sizeof(float)),
                scene->dq_palette);
        }
        gl->BindBuffer(GL_TEXTURE_BUFFER, 0);
    }
    uint32_t bone_vertices = 0;
    if (pack->mesh_count == 0 && scene->joint_count > 0) {
        bone_vertices = skv_bone_geometry(scene, r->scratch);
        gl->BindBuffer(GL_ARRAY_BUFFER, r->bone_buffer);
        gl->BufferSubData(GL_ARRAY_BUFFER, 0,
                          (GLsizeiptr)((size_t)bone_vertices * SKV_BONE_STRIDE * 4), r->scratch);
    }

    gl->UseProgram(r->mesh_program);
    gl->UniformMatrix4fv(r->mesh_u.view_proj, 1, GL_FALSE, view_proj);
    gl->UniformMatrix4fv(r->mesh_u.world, 1, GL_FALSE, scene->world);
    gl->UniformMatrix4fv(r->mesh_u.world_normal, 1, GL_FALSE, scene->world);
    gl->Uniform3fv(r->mesh_u.light_dir, 1, r->light_dir);
    gl->Uniform1f(r->mesh_u.ambient, 0.25f);
    gl->Uniform1i(r->mesh_u.texture, 0);
    gl->Uniform1i(r->mesh_u.palette, 1);
    gl->Uniform1i(r->mesh_u.dq_palette, 2);
    gl->ActiveTexture(GL_TEXTURE1);
    gl->BindTexture(GL_TEXTURE_BUFFER, r->palette_texture);
    gl->ActiveTexture(GL_TEXTURE2);
    gl->BindTexture(GL_TEXTURE_BUFFER, r->dq_texture);

    if (o->wireframe)
        gl->PolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    const float none[4] = {0, 0, 0, 0};
    skr_result res = skv_draw_character(r, scene, o, 1, none, bone_vertices);
    gl->PolygonMode(GL_FRONT_AND_BACK, GL_FILL);

    if (res == SKR_OK && o->shadow) {
        /* Flattened onto the floor, lifted a little and offset in depth so
         * it never fights the floor; each floor pixel is darkened once (the
         * stencil goes 1 -> 2 on the first hit), so overlapping limbs do not
         * darken twice. */
        float shadow[16], world[16];
        skv_shadow_matrix(r->light_dir, 1e-3f * scene->height, shadow);
        skr_mat4_mul(world, shadow, scene->world);
        gl->UniformMatrix4fv(r->mesh_u.world, 1, GL_FALSE, world);
        gl->Enable(GL_STENCIL_TEST);
        gl->StencilFunc(GL_EQUAL, 1, 0xFF);
        gl->StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
        gl->Enable(GL_BLEND);
        gl->BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        gl->DepthMask(GL_FALSE);
        gl->Enable(GL_POLYGON_OFFSET_FILL);
        gl->PolygonOffset(-1.0f, -4.0f);
        const float shade[4] = {0.0f, 0.0f, 0.0f, 0.45f};
        res = skv_draw_character(r, scene, o, 0, shade, bone_vertices);
        gl->Disable(GL_POLYGON_OFFSET_FILL);
        gl->DepthMask(GL_TRUE);
        gl->Disable(GL_BLEND);
        gl->Disable(GL_STENCIL_TEST);
    }

    if (o->skeleton && scene->joint_count > 0) {
        float *lines = r->scratch;
        uint32_t n = 0;
        for (uint32_t j = 0; j < scene->joint_count; ++j) {
            const int32_t parent = pack->joints[j].parent;
            if (parent < 0)
                continue;
            memcpy(lines + 3 * n++, scene->model + 16 * (size_t)parent + 12, 12);
            memcpy(lines + 3 * n++, scene->model + 16 * (size_t)j + 12, 12);
        }
        /* Joints as points after the segments. */
        for (uint32_t j = 0; j < scene->joint_count; ++j)
            memcpy(lines + 3 * (n + j), scene->model + 16 * (size_t)j + 12, 12);
        gl->BindBuffer(GL_ARRAY_BUFFER, r->line_buffer);
        gl->BufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)((n + scene->joint_count) * 12u), lines);
        gl->UseProgram(r->line_program);
        gl->UniformMatrix4fv(r->line_u.view_proj, 1, GL_FALSE, view_proj);
        gl->UniformMatrix4fv(r->line_u.world, 1, GL_FALSE, scene->world);
        gl->Uniform1f(r->line_u.point_size, 5.0f);
        gl->Disable(GL_DEPTH_TEST);
        gl->Enable(GL_PROGRAM_POINT_SIZE);
        gl->BindVertexArray(r->line_vao);
        const float line_color[4] = {1.0f, 0.85f, 0.1f, 1.0f};
        const float point_color[4] = {0.9f, 0.2f, 0.1f, 1.0f};
        gl->Uniform4fv(r->line_u.color, 1, line_color);
        gl->DrawArrays(GL_LINES, 0, (GLsizei)n);
        gl->Uniform4fv(r->line_u.color, 1, point_color);
        gl->DrawArrays(GL_POINTS, (GLint)n, (GLsizei)scene->joint_count);
        gl->Disable(GL_PROGRAM_POINT_SIZE);
        gl->Enable(GL_DEPTH_TEST);
    }
    gl->BindVertexArray(0);
    return res;
}
