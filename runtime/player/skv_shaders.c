/* skv_shaders.c - shader sources; see skv_shaders.h. */
#include "skv_shaders.h"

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
    "uniform int u_skinning;\n"
    "uniform samplerBuffer u_palette;\n"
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
    "mat4 joint_matrix(uint j) {\n"
    "    int b = int(j) * 4;\n"
    "    return mat4(texelFetch(u_palette, b), texelFetch(u_palette, b + 1),\n"
    "                texelFetch(u_palette, b + 2), texelFetch(u_palette, b + 3));\n"
    "}\n"
    "void main() {\n"
    "    vec4 p = vec4(u_pos_offset + u_pos_scale * a_position, 1.0);\n"
    "    vec3 n = u_normal_oct > 0.0 ? oct_decode(a_normal.xy * u_normal_oct) : a_normal;\n"
    "    if (u_skinning != 0) {\n"
    "        mat4 m = a_weights.x * joint_matrix(a_joints.x)\n"
    "               + a_weights.y * joint_matrix(a_joints.y)\n"
    "               + a_weights.z * joint_matrix(a_joints.z)\n"
    "               + a_weights.w * joint_matrix(a_joints.w);\n"
    "        p = m * p;\n"
    "        n = mat3(m) * n;\n"
    "    }\n"
    "    v_normal = mat3(u_world_normal) * n;\n"
    "    v_uv = u_uv_offset + u_uv_scale * a_uv;\n"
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
