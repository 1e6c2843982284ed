/* skv_shaders.c - shader sources and their compilation; see skv_shaders.h. */
#include "skv_shaders.h"

#include <stdio.h>

static GLuint skv_compile(const skv_gl *gl, GLenum kind, const char *src, char *err,
                          size_t err_size)
{
    const GLuint s = gl->CreateShader(kind);
    GLint ok = 0;
    gl->ShaderSource(s, 1, &src, NULL);
    gl->CompileShader(s);
    gl->GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024] = {0};
        gl->GetShaderInfoLog(s, sizeof(log), NULL, log);
        snprintf(err, err_size, "shader does not compile: %s", log);
        gl->DeleteShader(s);
        return 0;
    }
    return s;
}

GLuint skv_program_build(const skv_gl *gl, const char *vs_src, const char *fs_src, char *err,
                         size_t err_size)
{
    const GLuint vs = skv_compile(gl, GL_VERTEX_SHADER, vs_src, err, err_size);
    if (!vs)
        return 0;
    const GLuint fs = skv_compile(gl, GL_FRAGMENT_SHADER, fs_src, err, err_size);
    if (!fs) {
        gl->DeleteShader(vs);
        return 0;
    }
    const GLuint p = gl->CreateProgram();
    GLint ok = 0;
    gl->AttachShader(p, vs);
    gl->AttachShader(p, fs);
    gl->LinkProgram(p);
    gl->DeleteShader(vs);
    gl->DeleteShader(fs);
    gl->GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[1024] = {0};
        gl->GetProgramInfoLog(p, sizeof(log), NULL, log);
        snprintf(err, err_size, "shader program does not link: %s", log);
        gl->DeleteProgram(p);
        return 0;
    }
    return p;
}

/* Everything that reads the vertex attributes is skv_vertex_inputs(): the
 * one place that knows how a stream is stored (the pack's quantized
 * streams, or floats for CPU skinning, with offset 0 and scale 1), so a
 * change of vertex format changes it and skv_render.c's attribute setup
 * only. */
const char *const skv_mesh_vs =
    "#version 330 core\n"
    "layout(location = 0) in vec3 a_position;\n"
    "layout(location = 1) in vec3 a_normal;\n"
    "layout(location = 2) in vec2 a_uv;\n"
    "layout(location = 3) in uvec4 a_joints;\n"
    "layout(location = 4) in vec4 a_weights;\n"
    "uniform mat4 u_view_proj;\n"
    "uniform mat4 u_world;\n"
    "uniform mat4 u_world_normal;\n"
    "uniform int u_skinning;\n" /* 0 none, 1 linear, 2 dual quaternion */
    "uniform samplerBuffer u_palette;\n"
    "uniform samplerBuffer u_dq_palette;\n"
    /* Stored streams as the pack has them (skr_stream): positions and uvs
     * are offset + scale * value; octahedral normals come as plain
     * integers (GL 3.3 maps signed normalized ones as (2c + 1) / 255, not
     * the format's c / 127), scaled by u_normal_oct. */
    "uniform vec3 u_pos_offset;\n"
    "uniform vec3 u_pos_scale;\n"
    "uniform vec2 u_uv_offset;\n"
    "uniform vec2 u_uv_scale;\n"
    "uniform float u_normal_oct;\n"
    "out vec3 v_normal;\n"
    "out vec2 v_uv;\n"
    "vec3 oct_decode(vec2 e) {\n"
    "    e = max(e, vec2(-1.0));\n"
    "    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));\n"
    "    if (n.z < 0.0)\n"
    "        n.xy = (1.0 - abs(e.yx)) * vec2(e.x >= 0.0 ? 1.0 : -1.0, e.y >= 0.0 ? 1.0 : -1.0);\n"
    "    return normalize(n);\n"
    "}\n"
    "void skv_vertex_inputs(out vec3 p, out vec3 n, out vec2 uv, out uvec4 j, out vec4 w) {\n"
    "    p = u_pos_offset + u_pos_scale * a_position;\n"
    "    n = u_normal_oct > 0.0 ? oct_decode(a_normal.xy * u_normal_oct) : a_normal;\n"
    "    uv = u_uv_offset + u_uv_scale * a_uv;\n"
    "    j = a_joints;\n"
    "    w = a_weights;\n"
    "}\n"
    "mat4 joint_matrix(uint j) {\n"
    "    int b = int(j) * 4;\n"
    "    return mat4(texelFetch(u_palette, b), texelFetch(u_palette, b + 1),\n"
    "                texelFetch(u_palette, b + 2), texelFetch(u_palette, b + 3));\n"
    "}\n"
    /* skr_dq_palette_job's records: real, dual, then the K columns */
    "void dq_add(uint j, float w, vec4 r0, inout vec4 br, inout vec4 bd, inout mat3 k) {\n"
    "    int b = int(j) * 5;\n"
    "    vec4 r = texelFetch(u_dq_palette, b);\n"
    "    float s = dot(r, r0) < 0.0 ? -w : w;\n"
    "    br += s * r;\n"
    "    bd += s * texelFetch(u_dq_palette, b + 1);\n"
    "    k += w * mat3(texelFetch(u_dq_palette, b + 2).xyz, texelFetch(u_dq_palette, b + 3).xyz,\n"
    "                  texelFetch(u_dq_palette, b + 4).xyz);\n"
    "}\n"
    "vec3 dq_rotate(vec4 r, vec3 v) {\n"
    "    vec3 c = 2.0 * cross(r.xyz, v);\n"
    "    return v + r.w * c + cross(r.xyz, c);\n"
    "}\n"
    "void dq_skin(uvec4 j, vec4 w, inout vec3 p, inout vec3 n) {\n"
    "    vec4 r0 = texelFetch(u_dq_palette, int(j.x) * 5);\n"
    "    vec4 br = vec4(0.0), bd = vec4(0.0);\n"
    "    mat3 k = mat3(0.0);\n"
    "    dq_add(j.x, w.x, r0, br, bd, k);\n"
    "    dq_add(j.y, w.y, r0, br, bd, k);\n"
    "    dq_add(j.z, w.z, r0, br, bd, k);\n"
    "    dq_add(j.w, w.w, r0, br, bd, k);\n"
    "    float len = length(br);\n"
    "    float inv = len > 0.0 ? 1.0 / len : 0.0;\n"
    "    vec4 r = br * inv, d = bd * inv;\n"
    "    vec3 t = 2.0 * (r.w * d.xyz - d.w * r.xyz + cross(r.xyz, d.xyz));\n"
    "    p = dq_rotate(r, k * p) + t;\n"
    "    mat3 cof = mat3(cross(k[1], k[2]), cross(k[2], k[0]), cross(k[0], k[1]));\n"
    "    float det = dot(k[0], cof[0]);\n"
    "    n = dq_rotate(r, cof * n) * (det < 0.0 ? -1.0 : 1.0);\n"
    "}\n"
    "void main() {\n"
    "    vec3 position, n;\n"
    "    vec2 uv;\n"
    "    uvec4 j;\n"
    "    vec4 w;\n"
    "    skv_vertex_inputs(position, n, uv, j, w);\n"
    "    vec4 p = vec4(position, 1.0);\n"
    "    if (u_skinning == 1) {\n"
    "        mat4 m = w.x * joint_matrix(j.x) + w.y * joint_matrix(j.y)\n"
    "               + w.z * joint_matrix(j.z) + w.w * joint_matrix(j.w);\n"
    "        p = m * p;\n"
    "        n = mat3(m) * n;\n"
    "    } else if (u_skinning == 2) {\n"
    "        dq_skin(j, w, position, n);\n"
    "        p = vec4(position, 1.0);\n"
    "    }\n"
    "    v_normal = mat3(u_world_normal) * n;\n"
    "    v_uv = uv;\n"
    "    gl_Position = u_view_proj * (u_world * p);\n"
    "}\n";

/* Half-Lambert (Valve): wraps the light around the unlit side so that a
 * single directional light still shows the shape everywhere. Normals are
 * flipped on back faces because packs do not promise closed, consistently
 * wound meshes. */
const char *const skv_mesh_fs =
    "#version 330 core\n"
    "in vec3 v_normal;\n"
    "in vec2 v_uv;\n"
    "uniform vec4 u_color;\n"
    "uniform int u_textured;\n"
    "uniform int u_lit;\n"
    "uniform sampler2D u_texture;\n"
    "uniform vec3 u_light_dir;\n"
    "uniform float u_ambient;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    if (u_lit == 0) { frag_color = u_color; return; }\n"
    "    vec3 albedo = u_textured != 0 ? texture(u_texture, v_uv).rgb : u_color.rgb;\n"
    "    vec3 n = normalize(v_normal);\n"
    "    if (!gl_FrontFacing) n = -n;\n"
    "    float h = dot(n, u_light_dir) * 0.5 + 0.5;\n"
    "    float light = u_ambient + (1.0 - u_ambient) * h * h;\n"
    "    frag_color = vec4(albedo * light, 1.0);\n"
    "}\n";

const char *const skv_floor_vs = "#version 330 core\n"
                                 "layout(location = 0) in vec3 a_position;\n"
                                 "uniform mat4 u_view_proj;\n"
                                 "out vec3 v_world;\n"
                                 "void main() {\n"
                                 "    v_world = a_position;\n"
                                 "    gl_Position = u_view_proj * vec4(a_position, 1.0);\n"
                                 "}\n";

const char *const skv_floor_fs =
    "#version 330 core\n"
    "in vec3 v_world;\n"
    "uniform float u_tile;\n"
    "uniform vec3 u_color_a;\n"
    "uniform vec3 u_color_b;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    ivec2 c = ivec2(floor(v_world.xz / u_tile));\n"
    "    frag_color = vec4(((c.x + c.y) & 1) != 0 ? u_color_a : u_color_b, 1.0);\n"
    "}\n";

const char *const skv_line_vs =
    "#version 330 core\n"
    "layout(location = 0) in vec3 a_position;\n"
    "uniform mat4 u_view_proj;\n"
    "uniform mat4 u_world;\n"
    "uniform float u_point_size;\n"
    "void main() {\n"
    "    gl_Position = u_view_proj * (u_world * vec4(a_position, 1.0));\n"
    "    gl_PointSize = u_point_size;\n"
    "}\n";

const char *const skv_line_fs = "#version 330 core\n"
                                "uniform vec4 u_color;\n"
                                "out vec4 frag_color;\n"
                                "void main() { frag_color = u_color; }\n";

/* Pixel coordinates (origin top left) to clip space; one flat colour. */
const char *const skv_text_vs = "#version 330 core\n"
                                "layout(location = 0) in vec2 a_position;\n"
                                "uniform vec2 u_viewport;\n"
                                "void main() {\n"
                                "    vec2 p = a_position / u_viewport * 2.0 - 1.0;\n"
                                "    gl_Position = vec4(p.x, -p.y, 0.0, 1.0);\n"
                                "}\n";

const char *const skv_text_fs = "#version 330 core\n"
                                "uniform vec4 u_color;\n"
                                "out vec4 frag_color;\n"
                                "void main() { frag_color = u_color; }\n";
