/*
 * test_import_robust.c - the importer keeps what the file holds (issue 9),
 * on files this test makes in a temporary directory:
 *   - the sample character with its vertices scaled by 1000, 1, 0.01 and
 *     0.0001 keeps every triangle;
 *   - only truly degenerate triangles go (two equal corners, no area at the
 *     mesh's size), with a note saying how many from which mesh; corners
 *     closer than assimp's joining tolerance stay apart;
 *   - names that are not UTF-8 (a Latin-1 .mtl, BVH joints, .x frames and
 *     animation sets) are converted with a warning, an error with --strict;
 *   - assimp's stand-in stick figure of skeleton-only files (BVH, CSM) is
 *     left out the same way for both; a CSM file that would make assimp 5.2
 *     write past its buffers is refused;
 *   - files of points and lines only are refused saying so; points and
 *     lines beside triangles are left out with a note;
 *   - the up axis an FBX file states (UpAxis, UpAxisSign), the Y up of .x,
 *     BVH and Collada (which assimp turns Y up), nothing for an OBJ.
 * Usage: test_import_robust   (SKELCONV_SOURCE_DIR names the tree)
 */
#define _XOPEN_SOURCE 700

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "skc_pipeline.h"
#include "skelpack.h"
#define TEST_CHECK_VERBOSE
#include "test_check.h"
#include "test_log_capture.h"
#include "test_spawn.h"

static char g_dir[] = "/tmp/skc-test-import-robust-XXXXXX";

static const char *work(const char *name)
{
    static char paths[8][600];
    static int next;
    char *p = paths[next++ % 8];
    snprintf(p, sizeof(paths[0]), "%s/%s", g_dir, name);
    return p;
}

static int write_text(const char *path, const char *text)
{
    const int rc = spawn_write_file(path, text, strlen(text));
    CHECK(rc == 0, "wrote %s", path);
    return rc;
}

/* Import path; 0 on success. cap counts the messages by id. */
static int import(const char *path, skc_model *m, capture *cap, int strict)
{
    skc_logger log = {capture_fn, cap};
    log.strict = strict;
    memset(m, 0, sizeof(*m));
    return skc_import_file(path, NULL, m, &log);
}

static size_t triangle_count(const skc_model *m)
{
    size_t n = 0;
    for (size_t i = 0; i < m->mesh_count; ++i) {
        n += m->meshes[i].index_count / 3;
    }
    return n;
}

/* ---- the sample, scaled ---------------------------------------------------- */

/* sample.x with the vertex positions of every Mesh multiplied by scale:
 * after "Mesh NAME {" comes the vertex count line, then one "x;y;z;," line
 * per vertex (tools/mksample writes it so). */
static char *scale_x(const char *text, double scale)
{
    size_t cap = strlen(text) * 2 + 1024, n = 0;
    char *out = malloc(cap);
    const char *p = text;
    long vertices_left = -1; /* -1: outside a mesh's vertex list */
    while (out && *p) {
        const char *eol = strchr(p, '\n');
        size_t len = eol ? (size_t)(eol - p + 1) : strlen(p);
        char line[512];
        snprintf(line, sizeof(line), "%.*s", (int)(len < sizeof(line) ? len : sizeof(line) - 1), p);
        double x, y, z;
        char end = 0;
        if (vertices_left > 0 && sscanf(line, " %lf;%lf;%lf;%c", &x, &y, &z, &end) == 4) {
            n += (size_t)snprintf(out + n, cap - n, "%.9g;%.9g;%.9g;%c\n", x * scale, y * scale,
                                  z * scale, end);
            --vertices_left;
        } else {
            if (vertices_left == 0) {
                vertices_left = -1;
            }
            long count;
            if (vertices_left == -2 && sscanf(line, " %ld;", &count) == 1) {
                vertices_left = count;
            } else if (strstr(line, "Mesh ") && strchr(line, '{') && !strstr(line, "MeshNormals") &&
                       !strstr(line, "MeshTexture") && !strstr(line, "MeshMaterial")) {
                vertices_left = -2; /* the count comes next */
            }
            memcpy(out + n, p, len);
            n += len;
        }
        p += len;
        if (n + 1024 > cap) {
            cap *= 2;
            char *grown = realloc(out, cap);
            if (!grown) {
                free(out);
                return NULL;
            }
            out = grown;
        }
    }
    if (out) {
        out[n] = '\0';
    }
    return out;
}

static void test_scaled_sample(void)
{
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    char path[600], png[600];
    snprintf(path, sizeof(path), "%s/assets/sample/sample.x", src ? src : ".");
    snprintf(png, sizeof(png), "%s/assets/sample/sample_skin.png", src ? src : ".");
    size_t size = 0, png_size = 0;
    char *text = spawn_slurp(path, &size);
    char *skin = spawn_slurp(png, &png_size);
    CHECK(text && skin, "read %s and its texture", path);
    if (!text || !skin) {
        free(text);
        free(skin);
        return;
    }
    CHECK(spawn_write_file(work("sample_skin.png"), skin, png_size) == 0, "copied the texture");
    const double scales[] = {1000.0, 1.0, 0.01, 0.0001};
    size_t expected = 0;
    for (size_t i = 0; i < sizeof(scales) / sizeof(scales[0]); ++i) {
        char name[64];
        snprintf(name, sizeof(name), "sample-x%g.x", scales[i]);
        char *scaled = scale_x(text, scales[i]);
        CHECK(scaled != NULL && (scales[i] == 1.0 || strcmp(scaled, text) != 0),
              "%s: vertices scaled by %g", name, scales[i]);
        if (!scaled || write_text(work(name), scaled) != 0) {
            free(scaled);
            continue;
        }
        free(scaled);
        capture cap = {{0}};
        cap.quiet = 1;
        skc_model m;
        const int rc = import(work(name), &m, &cap, 0);
        CHECK(rc == 0, "%s imports", name);
        if (rc != 0) {
            continue;
        }
        const size_t tris = triangle_count(&m);
        if (expected == 0) {
            expected = tris;
        }
        CHECK(m.mesh_count == 1 && tris == expected && tris == 1416,
              "%s keeps all 1416 triangles of the sample (%zu meshes, %zu triangles)", name,
              m.mesh_count, tris);
        CHECK(cap.count[SKC_MSG_TRIANGLES_DEGENERATE] == 0 && cap.count[SKC_MSG_MESH_EMPTY] == 0,
              "%s: no triangle reported degenerate", name);
        /* The positions are the scaled ones: the mesh's height is 1.805 x scale. */
        float lo = INFINITY, hi = -INFINITY;
        for (size_t v = 0; m.mesh_count && v < m.meshes[0].vertex_count; ++v) {
            lo = fminf(lo, m.meshes[0].positions[v * 3 + 1]);
            hi = fmaxf(hi, m.meshes[0].positions[v * 3 + 1]);
        }
        CHECK(fabs((hi - lo) / scales[i] - 1.805) < 1e-3, "%s: %g tall (1.805 x %g)", name,
              (double)(hi - lo), scales[i]);
        skc_model_free(&m);
    }
    free(text);
    free(skin);
}

/* ---- degenerate triangles --------------------------------------------------- */

/* One mesh "Bits" of 7 triangles at the scale s: two with two equal
 * indices, one whose corners are collinear, one whose corners are at the
 * same place, and three real ones of which one is a thousandth of the
 * others' size. */
static void write_degenerate_x(const char *path, double s)
{
    char text[4096];
    snprintf(text, sizeof(text),
             "xof 0303txt 0032\n"
             "Frame Root {\n"
             "  FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, "
             "0.0,0.0,0.0,1.0;; }\n"
             "  Frame Bits {\n"
             "  Mesh BitsMesh {\n"
             "    12; %.9g;%.9g;0.0;, %.9g;0.0;0.0;, 0.0;%.9g;0.0;,\n"
             "        0.0;0.0;0.0;, %.9g;%.9g;0.0;, %.9g;%.9g;0.0;,\n"
             "        %.9g;0.0;0.0;, %.9g;0.0;0.0;, %.9g;0.0;0.0;,\n"
             "        %.9g;%.9g;0.0;, %.9g;%.9g;0.0;, %.9g;%.9g;0.0;;\n"
             "    7; 3;0,1,2;, 3;1,1,2;, 3;0,2,2;, 3;3,4,5;, 3;6,7,8;, 3;9,10,11;, "
             "3;2,1,9;;\n"
             "  }\n"
             "  }\n"
             "}\n",
             0.0, 0.0, s, s,                       /* 0 origin, 1 (s,0), 2 (0,s) */
             s * 0.25, s * 0.25, s * 0.5, s * 0.5, /* 3,4,5 collinear along x = y */
             s * 2.0, s * 2.0, s * 2.0,            /* 6,7,8 the same point */
             s * 3.0, s * 3.0, s * 3.001, s * 3.0, s * 3.0, s * 3.001 /* 9,10,11: tiny */);
    write_text(path, text);
}

static void test_degenerate(void)
{
    const double scales[] = {1.0, 1e-4, 1e4};
    for (size_t i = 0; i < sizeof(scales) / sizeof(scales[0]); ++i) {
        char name[64];
        snprintf(name, sizeof(name), "degenerate-x%g.x", scales[i]);
        write_degenerate_x(work(name), scales[i]);
        capture cap = {{0}};
        skc_model m;
        const int rc = import(work(name), &m, &cap, 0);
        CHECK(rc == 0, "%s imports", name);
        if (rc != 0) {
            continue;
        }
        CHECK(m.mesh_count == 1 && triangle_count(&m) == 3,
              "%s: the 3 real triangles are kept, the tiny one included (%zu)", name,
              triangle_count(&m));
        CHECK(cap.count[SKC_MSG_TRIANGLES_DEGENERATE] == 1,
              "%s: one note for the mesh's degenerate triangles", name);
        CHECK(strstr(cap.last_info, "'Bits'") && strstr(cap.last_info, "4 degenerate"),
              "%s: the note names the mesh and says 4 went: %s", name, cap.last_info);
        /* At 1e-4 the tiny triangle's corners are 1e-7 apart, closer than
         * assimp's joining tolerance: they are kept apart, with a note. */
        CHECK(cap.count[SKC_MSG_VERTICES_NOT_JOINED] == (scales[i] < 1.0),
              "%s: vertices joined unless corners are closer than 1e-5 (%d)", name,
              cap.count[SKC_MSG_VERTICES_NOT_JOINED]);
        skc_model_free(&m);
    }
    /* A mesh of nothing but degenerate triangles goes, with a warning. */
    write_text(work("all-degenerate.x"), "xof 0303txt 0032\n"
                                         "Frame Root {\n"
                                         "  Frame Line { Mesh { 3; 0.0;0.0;0.0;, 1.0;1.0;1.0;, "
                                         "2.0;2.0;2.0;; 1; 3;0,1,2;; } }\n"
                                         "  Frame Real { Mesh { 3; 0.0;0.0;0.0;, 1.0;0.0;0.0;, "
                                         "0.0;1.0;0.0;; 1; 3;0,1,2;; } }\n"
                                         "}\n");
    capture cap = {{0}};
    skc_model m;
    const int rc = import(work("all-degenerate.x"), &m, &cap, 0);
    CHECK(rc == 0 && m.mesh_count == 1 && strcmp(m.meshes[0].name, "Real") == 0,
          "all-degenerate.x: only mesh 'Real' is kept");
    CHECK(cap.count[SKC_MSG_MESH_EMPTY] == 1, "all-degenerate.x: a MESH_EMPTY warning for 'Line'");
    if (rc == 0) {
        skc_model_free(&m);
    }
}

/* ---- names that are not UTF-8 ---------------------------------------------- */

static void test_latin1_mtl(void)
{
    write_text(work("latin1.obj"), "mtllib latin1.mtl\n"
                                   "o Caf\xe9Table\n"
                                   "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                   "usemtl Caf\xe9\n"
                                   "f 1 2 3\n");
    write_text(work("latin1.mtl"), "newmtl Caf\xe9\nKd 1 0 0\n");
    for (int strict = 0; strict <= 1; ++strict) {
        capture cap = {{0}};
        skc_model m;
        const int rc = import(work("latin1.obj"), &m, &cap, strict);
        if (strict) {
            CHECK(cap.count[SKC_MSG_NAME_NOT_UTF8] >= 1 && strstr(cap.last_error, "Caf\\xE9"),
                  "latin1.obj with --strict: the Latin-1 name is an error naming it: %s",
                  cap.last_error);
            if (rc == 0) {
                skc_model_free(&m);
            }
            continue;
        }
        CHECK(rc == 0, "latin1.obj imports");
        if (rc != 0) {
            continue;
        }
        CHECK(m.material_count == 1 && strcmp(m.materials[0].name, "Caf\xc3\xa9") == 0,
              "latin1.obj: material 'Caf\\xE9' is 'Caf\xc3\xa9' (UTF-8)");
        CHECK(m.mesh_count == 1 && strcmp(m.meshes[0].name, "Caf\xc3\xa9Table") == 0,
              "latin1.obj: mesh 'Caf\\xE9Table' is 'Caf\xc3\xa9Table'");
        CHECK(cap.count[SKC_MSG_NAME_NOT_UTF8] >= 2 && strstr(cap.last_warning, "not UTF-8"),
              "latin1.obj: a warning per converted name (%d): %s", cap.count[SKC_MSG_NAME_NOT_UTF8],
              cap.last_warning);
        /* The converted model writes: the pack's strings are UTF-8. */
        skc_logger log = {capture_fn, &cap};
        uint8_t *bytes = NULL;
        size_t size = 0;
        CHECK(skc_process(&m, NULL, "latin1.obj", &log) == 0 &&
                  skc_write_pack_memory(&m, &bytes, &size, &log) == 0,
              "latin1.obj: the model makes a pack");
        free(bytes);
        skc_model_free(&m);
    }
}

static const char latin1_bvh[] = "HIERARCHY\n"
                                 "ROOT H\xfc"
                                 "fte\n"
                                 "{\n"
                                 "  OFFSET 0 0 0\n"
                                 "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
                                 "Yrotation\n"
                                 "  JOINT Kn\xc3\xa9\xe9\n"
                                 "  {\n"
                                 "    OFFSET 0 -1 0\n"
                                 "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
                                 "    End Site\n"
                                 "    {\n"
                                 "      OFFSET 0 -1 0\n"
                                 "    }\n"
                                 "  }\n"
                                 "}\n"
                                 "MOTION\n"
                                 "Frames: 2\n"
                                 "Frame Time: 0.033333\n"
                                 "0 1 0 0 0 0 0 0 0\n"
                                 "0 1 0 0 0 0 10 0 0\n";

static void test_latin1_bvh_and_x(void)
{
    write_text(work("latin1.bvh"), latin1_bvh);
    capture cap = {{0}};
    cap.quiet = 1;
    skc_model m;
    int rc = import(work("latin1.bvh"), &m, &cap, 0);
    CHECK(rc == 0, "latin1.bvh imports");
    if (rc == 0) {
        CHECK(m.joint_count == 2 && strcmp(m.joints[0].name, "H\xc3\xbc"
                                                             "fte") == 0,
              "latin1.bvh: joint 'H\\xFCfte' is 'H\xc3\xbc"
              "fte'");
        /* "Kn\xc3\xa9\xe9" holds a valid UTF-8 'é' and a stray byte: UTF-8 with damage. */
        CHECK(m.joint_count == 2 && strcmp(m.joints[1].name, "Kn\xc3\xa9\xef\xbf\xbd") == 0,
              "latin1.bvh: joint 'Kn\xc3\xa9\\xE9' keeps its 'é' and gets U+FFFD for the stray "
              "byte");
        CHECK(m.anim_count == 1 && m.anims[0].channel_count == 2,
              "latin1.bvh: both channels still bind to their joints");
        CHECK(cap.count[SKC_MSG_NAME_NOT_UTF8] == 2, "latin1.bvh: two warnings (%d)",
              cap.count[SKC_MSG_NAME_NOT_UTF8]);
        skc_model_free(&m);
    }

    write_text(work("latin1.x"),
               "xof 0303txt 0032\n"
               "Frame Wurzel\xe4 {\n"
               "  FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, "
               "0.0,0.0,0.0,1.0;; }\n"
               "  Frame Kn\xf6"
               "chel {\n"
               "    FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, "
               "0.0,1.0,0.0,1.0;; }\n"
               "  }\n"
               "  Frame K\xf6rper {\n"
               "    Mesh {\n"
               "      3; 0.0;0.0;0.0;, 1.0;0.0;0.0;, 0.0;1.0;0.0;;\n"
               "      1; 3;0,1,2;;\n"
               "      XSkinMeshHeader { 1; 1; 1; }\n"
               "      SkinWeights { \"Kn\xf6"
               "chel\"; 3; 0,1,2; 1.0,1.0,1.0;\n"
               "        1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,-1.0,0.0,1.0;; }\n"
               "    }\n"
               "  }\n"
               "}\n"
               "AnimationSet Gr\xfc\xdf"
               "e {\n"
               "  Animation { { Kn\xf6"
               "chel }\n"
               "    AnimationKey { 2; 2; 0;3;0.0,1.0,0.0;;, 10;3;0.0,2.0,0.0;;; }\n"
               "  }\n"
               "}\n");
    memset(&cap, 0, sizeof(cap));
    cap.quiet = 1;
    rc = import(work("latin1.x"), &m, &cap, 0);
    CHECK(rc == 0, "latin1.x imports");
    if (rc == 0) {
        const int32_t bone = skc_model_find_joint(&m, "Kn\xc3\xb6"
                                                      "chel");
        CHECK(bone >= 0 && skc_model_find_joint(&m, "Wurzel\xc3\xa4") >= 0,
              "latin1.x: frames 'Wurzel\\xE4' and 'Kn\\xF6chel' are joints with UTF-8 names");
        CHECK(m.mesh_count == 1 && strcmp(m.meshes[0].name, "K\xc3\xb6rper") == 0 &&
                  m.meshes[0].influence_count == 3 &&
                  m.meshes[0].influences[0].joint == (uint32_t)bone,
              "latin1.x: mesh 'K\xc3\xb6rper' is skinned to the bone named in Latin-1");
        CHECK(m.anim_count == 1 &&
                  strcmp(m.anims[0].name, "Gr\xc3\xbc\xc3\x9f"
                                          "e") == 0 &&
                  m.anims[0].channel_count == 1,
              "latin1.x: animation 'Gr\\xFC\\xDFe' is 'Gr\xc3\xbc\xc3\x9f"
              "e' with its channel");
        skc_model_free(&m);
    }
}

/* ---- skeleton-only files: assimp's stand-in -------------------------------- */

static void check_motion_only(const char *what, const char *path, size_t joints)
{
    capture cap = {{0}};
    cap.quiet = 1;
    skc_model m;
    const int rc = import(path, &m, &cap, 0);
    CHECK(rc == 0, "%s imports", what);
    if (rc != 0) {
        return;
    }
    CHECK(m.mesh_count == 0 && m.material_count == 0 && m.anim_count == 1,
          "%s: motion only, the stand-in mesh and its SkeletonMaterial left out (%zu meshes, "
          "%zu materials)",
          what, m.mesh_count, m.material_count);
    CHECK(cap.count[SKC_MSG_SKELETON_MESH_DROPPED] == 1, "%s: one SKELETON_MESH_DROPPED note",
          what);
    CHECK(m.joint_count == joints, "%s: %zu joints (%zu)", what, joints, m.joint_count);
    skc_model_free(&m);
}

static void test_skeleton_only(void)
{
    static const char bvh[] = "HIERARCHY\n"
                              "ROOT Hips\n{\n  OFFSET 0 0 0\n"
                              "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
                              "Yrotation\n"
                              "  JOINT Leg\n  {\n    OFFSET 0 -1 0\n"
                              "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
                              "    End Site\n    {\n      OFFSET 0 -1 0\n    }\n  }\n}\n"
                              "MOTION\nFrames: 2\nFrame Time: 0.05\n"
                              "0 1 0 0 0 0 0 0 0\n0 1 0 0 0 0 20 0 0\n";
    write_text(work("stick.bvh"), bvh);
    check_motion_only("stick.bvh", work("stick.bvh"), 2);

    /* Character Studio markers: assimp builds "knobs" for them, whose
     * vertices JoinIdenticalVertices would merge, weights and all. */
    char csm[4096];
    size_t n = (size_t)snprintf(csm, sizeof(csm),
                                "$Filename markers.csm\n$FirstFrame 1\n"
                                "$LastFrame 12\n$Rate 30\n$Order\nC7 LSHO RSHO\n"
                                "$Points\n");
    for (int f = 1; f <= 12; ++f) {
        n += (size_t)snprintf(csm + n, sizeof(csm) - n,
                              "%d 0.0 %d.0 0.0 -20.0 140.0 0.0 20.0 140.0 %d.0\n", f, 150 + f, f);
    }
    write_text(work("markers.csm"), csm);
    check_motion_only("markers.csm", work("markers.csm"), 4);

    /* $LastFrame one short: assimp 5.2 would write past its key arrays. */
    n = (size_t)snprintf(csm, sizeof(csm),
                         "$Filename short.csm\n$FirstFrame 1\n$LastFrame 3\n"
                         "$Order\nC7 LSHO\n$Points\n");
    for (int f = 1; f <= 3; ++f) {
        n += (size_t)snprintf(csm + n, sizeof(csm) - n, "%d 0.0 1.0 0.0 2.0 3.0 4.0\n", f);
    }
    write_text(work("short.csm"), csm);
    capture cap = {{0}};
    skc_model m;
    const int rc = import(work("short.csm"), &m, &cap, 0);
    CHECK(rc != 0 && cap.count[SKC_MSG_FILE_UNSUPPORTED] == 1 &&
              strstr(cap.last_error, "$LastFrame 4 or more"),
          "short.csm is refused before assimp reads it, saying how to fix it: %s", cap.last_error);
    if (rc == 0) {
        skc_model_free(&m);
    }
}

/* ---- points and lines --------------------------------------------------------- */

static void expect_refused(const char *name, const char *text, int id, const char *says)
{
    write_text(work(name), text);
    capture cap = {{0}};
    skc_model m;
    const int rc = import(work(name), &m, &cap, 0);
    CHECK(rc != 0 && cap.count[id] == 1 && strstr(cap.last_error, says),
          "%s is refused (id %d) saying '%s': %s", name, id, says, cap.last_error);
    if (rc == 0) {
        skc_model_free(&m);
    }
}

static void test_points_and_lines(void)
{
    expect_refused("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n", SKC_MSG_FILE_EMPTY,
                   "the file holds only points and lines (3 points); skelconv bakes triangle "
                   "meshes");
    expect_refused("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n", SKC_MSG_FILE_EMPTY,
                   "only points and lines (2 lines)");
    expect_refused("cloud.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
                   SKC_MSG_FILE_EMPTY, "only points and lines (3 points)");

    write_text(work("mixed.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 6 6\n"
                                  "o Body\nf 1 2 3\nl 3 4\np 5\n"
                                  "o Wire\nl 1 4\n");
    capture cap = {{0}};
    skc_model m;
    const int rc = import(work("mixed.obj"), &m, &cap, 0);
    CHECK(rc == 0 && m.mesh_count == 1 && triangle_count(&m) == 1,
          "mixed.obj: the triangle is baked, the points and lines are not");
    CHECK(cap.count[SKC_MSG_POINTS_LINES_DROPPED] == 1 && cap.count[SKC_MSG_MESH_EMPTY] == 1,
          "mixed.obj: a note for Body's point and line, a warning for Wire (%d, %d)",
          cap.count[SKC_MSG_POINTS_LINES_DROPPED], cap.count[SKC_MSG_MESH_EMPTY]);
    CHECK(strstr(cap.last_warning, "mesh 'Wire' holds only 1 line"),
          "mixed.obj: the warning names the mesh: %s", cap.last_warning);
    if (rc == 0) {
        skc_model_free(&m);
    }
}

/* ---- the up axis the file or its format states ------------------------------------ */

static const char fbx_head[] = "; FBX 7.4.0 project file\n"
                               "FBXHeaderExtension:  {\n"
                               "\tFBXHeaderVersion: 1003\n"
                               "\tFBXVersion: 7400\n"
                               "}\n"
                               "GlobalSettings:  {\n"
                               "\tVersion: 1000\n"
                               "\tProperties70:  {\n";
static const char fbx_tail[] = "\t}\n"
                               "}\n"
                               "Objects:  {\n"
                               "\tGeometry: 2000, \"Geometry::tri\", \"Mesh\" {\n"
                               "\t\tVertices: *9 {\n"
                               "\t\t\ta: 0,0,0,1,0,0,0,0,2\n"
                               "\t\t}\n"
                               "\t\tPolygonVertexIndex: *3 {\n"
                               "\t\t\ta: 0,1,-3\n"
                               "\t\t}\n"
                               "\t\tGeometryVersion: 124\n"
                               "\t}\n"
                               "\tModel: 1000, \"Model::tri\", \"Mesh\" {\n"
                               "\t\tVersion: 232\n"
                               "\t}\n"
                               "}\n"
                               "Connections:  {\n"
                               "\tC: \"OO\",1000,0\n"
                               "\tC: \"OO\",2000,1000\n"
                               "}\n";

static void expect_up(const char *name, skc_axis up, skc_up_source source)
{
    capture cap = {{0}};
    cap.quiet = 1;
    skc_model m;
    const int rc = import(work(name), &m, &cap, 0);
    CHECK(rc == 0 && m.up == up && m.up_source == source, "%s: up %d from %d (want %d from %d)",
          name, rc == 0 ? (int)m.up : -1, rc == 0 ? (int)m.up_source : -1, (int)up, (int)source);
    if (rc == 0) {
        skc_model_free(&m);
    }
}

static void test_up_axis(void)
{
    char text[4096];
    /* FBX: GlobalSettings' UpAxis (2: z) and UpAxisSign, as assimp reports them. */
    snprintf(text, sizeof(text), "%s%s%s", fbx_head,
             "\t\tP: \"UpAxis\", \"int\", \"Integer\", \"\",2\n"
             "\t\tP: \"UpAxisSign\", \"int\", \"Integer\", \"\",1\n",
             fbx_tail);
    write_text(work("z-up.fbx"), text);
    expect_up("z-up.fbx", SKC_AXIS_POS_Z, SKC_UP_SOURCE_FILE);
    snprintf(text, sizeof(text), "%s%s%s", fbx_head,
             "\t\tP: \"UpAxis\", \"int\", \"Integer\", \"\",1\n"
             "\t\tP: \"UpAxisSign\", \"int\", \"Integer\", \"\",-1\n",
             fbx_tail);
    write_text(work("y-down.fbx"), text);
    expect_up("y-down.fbx", SKC_AXIS_NEG_Y, SKC_UP_SOURCE_FILE);

    /* Formats that are Y up: .x, BVH (files made above), and Collada, which
     * assimp turns Y up whatever its up_axis says. */
    expect_up("latin1.x", SKC_AXIS_POS_Y, SKC_UP_SOURCE_FORMAT);
    expect_up("stick.bvh", SKC_AXIS_POS_Y, SKC_UP_SOURCE_FORMAT);
    write_text(work("z-up.dae"),
               "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
               "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
               "version=\"1.4.1\">\n"
               "  <asset><unit name=\"meter\" meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n"
               "  <library_geometries><geometry id=\"tri\" name=\"tri\"><mesh>\n"
               "    <source id=\"pos\"><float_array id=\"pa\" count=\"9\">0 0 0 1 0 0 0 0 2"
               "</float_array>\n"
               "      <technique_common><accessor source=\"#pa\" count=\"3\" stride=\"3\">"
               "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
               "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
               "    <vertices id=\"v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
               "    <triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
               "<p>0 1 2</p></triangles>\n"
               "  </mesh></geometry></library_geometries>\n"
               "  <library_visual_scenes><visual_scene id=\"s\"><node id=\"n\" name=\"n\">"
               "<instance_geometry url=\"#tri\"/></node></visual_scene></library_visual_scenes>\n"
               "  <scene><instance_visual_scene url=\"#s\"/></scene>\n"
               "</COLLADA>\n");
    expect_up("z-up.dae", SKC_AXIS_POS_Y, SKC_UP_SOURCE_FORMAT);
    capture cap = {{0}};
    cap.quiet = 1;
    skc_model m;
    if (import(work("z-up.dae"), &m, &cap, 0) == 0) {
        /* The triangle's corner at z = 2 in the file is at y = 2 in model space. */
        float top = 0.0f;
        for (uint32_t v = 0; m.mesh_count && v < m.meshes[0].vertex_count; ++v) {
            top = fmaxf(top, m.meshes[0].positions[v * 3 + 1]);
        }
        CHECK(fabsf(top - 2.0f) < 1e-5f, "z-up.dae: assimp made its z up model space's y (%g)",
              (double)top);
        skc_model_free(&m);
    }
    /* OBJ says nothing: left to the bake's guess. */
    expect_up("mixed.obj", SKC_AXIS_NONE, SKC_UP_SOURCE_NONE);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    if (!mkdtemp(g_dir)) {
        printf("FAIL: cannot make a temporary directory\n");
        return 1;
    }
    test_scaled_sample();
    test_degenerate();
    test_latin1_mtl();
    test_latin1_bvh_and_x();
    test_skeleton_only();
    test_points_and_lines();
    test_up_axis();
    spawn_remove_tree(g_dir);
    return tc_summary("test_import_robust");
}
