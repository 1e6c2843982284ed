/*
 * test_import.c - skc_import_file (tools/skelconv/skc_import.c) on
 *   - a tiny text .x written here into a temporary directory (no
 *     AnimTicksPerSecond, textures behind backslashes, a Windows path,
 *     wrong letter case, a duplicate frame name, a bone without a node);
 *   - bad inputs: a missing file, a directory, garbage, an empty file, a
 *     NaN key;
 *   - the project's own sample character in assets/sample (when present);
 *   - the course's seed characters in $SKELCONV_SEED_DIR (when present).
 * Every imported model also goes through skc_process and skc_resample.
 * Exit 77 only when nothing at all could run (never: the tiny file always
 * runs).
 */
#define _XOPEN_SOURCE 700

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stb/stb_image_write.h>

#include "skc_pipeline.h"
#include "skelpack.h"
#include "skr_math.h"
#define TEST_CHECK_VERBOSE
#include "test_check.h"
#include "test_log_capture.h"

static int write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (!f) {
        return -1;
    }
    size_t n = strlen(text);
    int ok = fwrite(text, 1, n, f) == n;
    return fclose(f) == 0 && ok ? 0 : -1;
}

static int write_png(const char *path, int w, int h, unsigned char shade)
{
    unsigned char *px = malloc((size_t)w * h * 3);
    if (!px) {
        return -1;
    }
    for (int i = 0; i < w * h * 3; ++i) {
        px[i] = (unsigned char)(shade + i);
    }
    int ok = stbi_write_png(path, w, h, 3, px, w * 3);
    free(px);
    return ok ? 0 : -1;
}

static int join(char *out, size_t size, const char *a, const char *b)
{
    int n = snprintf(out, size, "%s/%s", a, b);
    return n > 0 && (size_t)n < size ? 0 : -1;
}

static const skc_material *find_material(const skc_model *m, const char *name)
{
    for (size_t i = 0; i < m->material_count; ++i) {
        if (strcmp(m->materials[i].name, name) == 0) {
            return &m->materials[i];
        }
    }
    return NULL;
}

static const skc_clip *find_clip(const skc_model *m, const char *name)
{
    for (size_t i = 0; i < m->clip_count; ++i) {
        if (strcmp(m->clips[i].name, name) == 0) {
            return &m->clips[i];
        }
    }
    return NULL;
}

static int parents_first(const skc_model *m)
{
    for (size_t i = 0; i < m->joint_count; ++i) {
        if (m->joints[i].parent >= (int32_t)i || m->joints[i].parent < -1) {
            return 0;
        }
    }
    return 1;
}

/* Global bind transform times inverse bind, worst distance from identity,
 * over joints that a bone gave an inverse bind. */
static double bind_error(const skc_model *m)
{
    float *g = malloc((m->joint_count + 1) * 16 * sizeof(float));
    double worst = 0.0;
    for (size_t i = 0; g && i < m->joint_count; ++i) {
        float local[16], prod[16];
        const skc_joint *j = &m->joints[i];
        skr_mat4_from_trs(local, j->translation, j->rotation, j->scale);
        if (j->parent >= 0) {
            skr_mat4_mul(&g[i * 16], &g[j->parent * 16], local);
        } else {
            memcpy(&g[i * 16], local, sizeof(local));
        }
        if (!j->has_inverse_bind) {
            continue;
        }
        skr_mat4_mul(prod, &g[i * 16], j->inverse_bind);
        for (int k = 0; k < 16; ++k) {
            double e = fabs(prod[k] - ((k % 5) == 0 ? 1.0 : 0.0));
            worst = e > worst ? e : worst;
        }
    }
    free(g);
    return worst;
}

static int weights_ok(const skc_model *m)
{
    for (size_t i = 0; i < m->mesh_count; ++i) {
        const skc_mesh *s = &m->meshes[i];
        if (!s->joints || !s->weights) {
            return 0;
        }
        for (uint32_t v = 0; v < s->vertex_count; ++v) {
            float sum = 0.0f;
            for (int k = 0; k < 4; ++k) {
                sum += s->weights[v * 4 + k];
                if (s->joints[v * 4 + k] >= m->joint_count || s->weights[v * 4 + k] < 0.0f) {
                    return 0;
                }
            }
            if (fabsf(sum - 1.0f) > 1e-5f) {
                return 0;
            }
        }
    }
    return 1;
}

/* Import, process, resample; 0 on success. */
static int convert(const char *path, const skc_import_desc *desc, skc_model *m, capture *cap)
{
    skc_logger log = {capture_fn, cap};
    memset(m, 0, sizeof(*m));
    if (skc_import_file(path, desc, m, &log) != 0) {
        return -1;
    }
    if (skc_process(m, NULL, path, &log) != 0 || skc_resample(m, NULL, path, &log) != 0) {
        skc_model_free(m);
        return -1;
    }
    return 0;
}

/* ---- the tiny .x ---------------------------------------------------------- */

static const char tiny_x[] =
    "xof 0303txt 0032\n"
    "Frame Root {\n"
    "  FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, "
    "0.0,0.0,0.0,1.0;; }\n"
    "  Frame Hip {\n"
    "    FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, "
    "0.0,1.0,0.0,1.0;; }\n"
    "    Frame Dup {\n"
    "      FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, "
    "0.0,1.0,0.0,1.0;; }\n"
    "    }\n"
    "  }\n"
    "  Frame Dup {\n"
    "    FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, "
    "2.0,0.0,0.0,1.0;; }\n"
    "    Frame Prop {\n"
    "      FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, "
    "5.0,0.0,0.0,1.0;; }\n"
    "      Mesh Stick {\n"
    "        3; 0.0;0.0;0.0;, 1.0;0.0;0.0;, 0.0;1.0;0.0;;\n"
    "        1; 3;0,1,2;;\n"
    "        MeshMaterialList { 1; 1; 0;;\n"
    "          Material Wood { 0.5;0.25;0.0;1.0;; 1.0; 0.0;0.0;0.0;; 0.0;0.0;0.0;;\n"
    "            TextureFilename { \"TEXTURES/Skin.png\"; } }\n"
    "        }\n"
    "      }\n"
    "    }\n"
    "  }\n"
    "  Frame Body {\n"
    "    FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, "
    "0.0,0.0,0.0,1.0;; }\n"
    "    Mesh Quad {\n"
    "      6; 0.0;0.0;0.0;, 1.0;0.0;0.0;, 1.0;2.0;0.0;, 0.0;2.0;0.0;, 0.0;1.0;1.0;, "
    "1.0;1.0;1.0;;\n"
    "      5; 3;0,1,2;, 3;0,2,3;, 3;0,1,4;, 3;1,5,4;, 3;2,3,4;;\n"
    "      MeshTextureCoords { 6; 0.0;0.0;, 1.0;0.0;, 1.0;1.0;, 0.0;1.0;, 0.0;0.5;, "
    "1.0;0.5;; }\n"
    "      MeshMaterialList { 5; 5; 0,1,2,3,4;;\n"
    "        Material Skin { 1.0;0.5;0.25;1.0;; 10.0; 0.0;0.0;0.0;; 0.0;0.0;0.0;;\n"
    "          TextureFilename { \"textures\\\\SKIN.PNG\"; } }\n"
    "        Material Face { 0.5;0.5;0.5;0.5;; 10.0; 0.0;0.0;0.0;; 0.0;0.0;0.0;;\n"
    "          TextureFilename { \"C:\\\\Users\\\\artist\\\\Desktop\\\\FACE.png\"; } }\n"
    "        Material Lost { 0.2;0.4;0.6;1.0;; 10.0; 0.0;0.0;0.0;; 0.0;0.0;0.0;;\n"
    "          TextureFilename { \"nowhere/missing.png\"; } }\n"
    "        Material SkinAgain { 1.0;1.0;1.0;1.0;; 10.0; 0.0;0.0;0.0;; 0.0;0.0;0.0;;\n"
    "          TextureFilename { \"./Textures/skin.png\"; } }\n"
    "        Material Broken { 1.0;1.0;1.0;1.0;; 10.0; 0.0;0.0;0.0;; 0.0;0.0;0.0;;\n"
    "          TextureFilename { \"broken.png\"; } }\n"
    "      }\n"
    "      XSkinMeshHeader { 2; 4; 3; }\n"
    "      SkinWeights { \"Hip\"; 4; 0,1,4,5; 1.0,0.6,0.5,0.5;\n"
    "        1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,-1.0,0.0,1.0;; }\n"
    "      SkinWeights { \"Dup\"; 3; 1,2,3; 0.4,1.0,1.0;\n"
    "        1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,-2.0,0.0,1.0;; }\n"
    "      SkinWeights { \"Ghost\"; 2; 4,5; 0.5,0.5;\n"
    "        1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0;; }\n"
    "    }\n"
    "  }\n"
    "}\n"
    "AnimationSet Wave {\n"
    "  Animation { { Hip }\n"
    "    AnimationKey { 0; 3; 0;4;1.0,0.0,0.0,0.0;;, 10;4;0.7071068,0.0,0.7071068,0.0;;, "
    "40;4;1.0,0.0,0.0,0.0;;; }\n"
    "    AnimationKey { 2; 4; 0;3;0.0,1.0,0.0;;, 30;3;0.0,1.5,0.0;;, 20;3;0.0,1.2,0.0;;, "
    "40;3;0.0,1.0,0.0;;; }\n"
    "  }\n"
    "  Animation { { Dup }\n"
    "    AnimationKey { 0; 2; 0;4;1.0,0.0,0.0,0.0;;, 40;4;0.0,0.0,1.0,0.0;;; }\n"
    "  }\n"
    "}\n"
    "AnimationSet Wave {\n"
    "  Animation { { Root }\n"
    "    AnimationKey { 2; 2; 0;3;0.0,0.0,0.0;;, 5;3;0.0,0.0,1.0;;; }\n"
    "  }\n"
    "}\n";

static int test_tiny(void)
{
    char tmpl[] = "/tmp/skc_test_import_XXXXXX";
    char *dir = mkdtemp(tmpl);
    if (!dir) {
        printf("FAIL: cannot make a temporary directory\n");
        ++tc_failures;
        return 0;
    }
    char p[512], texdir[512], model[512], skin[512], face[512], broken[512];
    join(texdir, sizeof(texdir), dir, "Textures");
    join(model, sizeof(model), dir, "tiny.x");
    join(skin, sizeof(skin), texdir, "skin.png");
    join(face, sizeof(face), dir, "face.PNG");
    join(broken, sizeof(broken), dir, "broken.png");
    int ok = mkdir(texdir, 0700) == 0 && write_text(model, tiny_x) == 0 &&
             write_png(skin, 4, 2, 10) == 0 && write_png(face, 3, 3, 99) == 0 &&
             write_text(broken, "\x89PNG\r\n\x1a\n not really a png") == 0;
    CHECK(ok, "tiny: wrote %s with Textures/skin.png, face.PNG and a broken.png", model);

    capture cap = {{0}};
    skc_model m;
    int rc = convert(model, NULL, &m, &cap);
    CHECK(rc == 0, "tiny: imports, processes and resamples (rc %d)", rc);
    if (rc == 0) {
        CHECK(skc_model_find_joint(&m, "Dup") >= 0 && skc_model_find_joint(&m, "Dup.1") >= 0 &&
                  cap.count[SKC_MSG_DUPLICATE_NODE] == 1,
              "tiny: the second frame 'Dup' is renamed 'Dup.1' with SKC_MSG_DUPLICATE_NODE");
        const int32_t dup = skc_model_find_joint(&m, "Dup");
        const int32_t hip = skc_model_find_joint(&m, "Hip");
        CHECK(dup >= 0 && hip >= 0 && m.joints[dup].parent == hip,
              "tiny: 'Dup' (bone and channel target) is the first one, under Hip");
        CHECK(parents_first(&m), "tiny: joints are in topological order");
        CHECK(skc_model_find_joint(&m, "Ghost") < 0 && cap.count[SKC_MSG_BONE_WITHOUT_NODE] >= 1,
              "tiny: bone 'Ghost' names no node: SKC_MSG_BONE_WITHOUT_NODE, no crash");
        CHECK(cap.count[SKC_MSG_NO_TICKS_PER_SECOND] == 2,
              "tiny: both animations lack ticks per second: SKC_MSG_NO_TICKS_PER_SECOND x2");
        CHECK(m.anim_count == 2 && strcmp(m.anims[0].name, "Wave") == 0 &&
                  strcmp(m.anims[1].name, "Wave.1") == 0 && cap.count[SKC_MSG_DUPLICATE_CLIP] == 1,
              "tiny: the second 'Wave' animation becomes 'Wave.1'");
        CHECK(m.anim_count == 2 &&
                  fabs(m.anims[0].duration - 40.0 / SKC_DEFAULT_TICKS_PER_SECOND) < 1e-9 &&
                  m.anims[0].ticks_per_second == SKC_DEFAULT_TICKS_PER_SECOND &&
                  m.anims[0].source_ticks_per_second == 0.0,
              "tiny: 40 ticks at the default %g ticks/s last %g s", SKC_DEFAULT_TICKS_PER_SECOND,
              40.0 / SKC_DEFAULT_TICKS_PER_SECOND);
        CHECK(cap.count[SKC_MSG_KEYS_UNSORTED] == 1,
              "tiny: out-of-order translation keys are sorted with SKC_MSG_KEYS_UNSORTED");
        int sorted = 1;
        for (size_t a = 0; a < m.anim_count; ++a) {
            for (size_t c = 0; c < m.anims[a].channel_count; ++c) {
                const skc_channel *ch = &m.anims[a].channels[c];
                for (size_t k = 1; k < ch->translation_count; ++k) {
                    sorted &= ch->translation[k].time > ch->translation[k - 1].time;
                }
            }
        }
        CHECK(sorted, "tiny: all key times strictly ascend after import");

        CHECK(m.texture_count == 2, "tiny: 2 distinct texture files embedded (%zu)",
              m.texture_count);
        const skc_material *sk = find_material(&m, "Skin");
        const skc_material *sa = find_material(&m, "SkinAgain");
        const skc_material *fc = find_material(&m, "Face");
        const skc_material *lo = find_material(&m, "Lost");
        const skc_material *br = find_material(&m, "Broken");
        const skc_material *wd = find_material(&m, "Wood");
        CHECK(sk && sa && wd && sk->texture != SKP_NONE && sk->texture == sa->texture &&
                  sk->texture == wd->texture,
              "tiny: 'textures\\\\SKIN.PNG', './Textures/skin.png' and 'TEXTURES/Skin.png' "
              "resolve to one texture");
        if (sk && sk->texture < m.texture_count) {
            const skc_texture *t = &m.textures[sk->texture];
            CHECK((strcmp(t->name, "textures\\SKIN.PNG") == 0 ||
                   strcmp(t->name, "TEXTURES/Skin.png") == 0) &&
                      t->format == SKP_IMAGE_PNG && t->width == 4 && t->height == 2 &&
                      t->channels == 3 && t->resolved_path && strstr(t->resolved_path, "skin.png"),
                  "tiny: the texture is named by the first path written ('%s'), PNG 4x2x3, "
                  "found at %s",
                  t->name, t->resolved_path ? t->resolved_path : "(none)");
        }
        CHECK(fc && fc->texture != SKP_NONE && fc->texture < m.texture_count &&
                  m.textures[fc->texture].width == 3,
              "tiny: the Windows path C:\\Users\\...\\FACE.png is found as face.PNG next to "
              "the model");
        CHECK(lo && lo->texture == SKP_NONE && fabsf(lo->diffuse[2] - 0.6f) < 1e-6f &&
                  cap.count[SKC_MSG_TEXTURE_MISSING] == 1,
              "tiny: the missing texture is one SKC_MSG_TEXTURE_MISSING; the material keeps "
              "its colour");
        CHECK(br && br->texture == SKP_NONE && cap.count[SKC_MSG_TEXTURE_UNDECODABLE] == 1,
              "tiny: a file that does not decode is SKC_MSG_TEXTURE_UNDECODABLE");
        CHECK(fc && fabsf(fc->diffuse[3] - 0.5f) < 1e-6f && sk &&
                  fabsf(sk->diffuse[1] - 0.5f) < 1e-6f,
              "tiny: diffuse colours and alpha come from the materials");

        size_t tris = 0;
        int uvs = 1;
        for (size_t i = 0; i < m.mesh_count; ++i) {
            tris += m.meshes[i].index_count / 3;
            uvs &= m.meshes[i].uvs != NULL || strcmp(m.meshes[i].name, "Prop") == 0;
        }
        CHECK(tris == 6, "tiny: 6 triangles over %zu meshes (one per material)", m.mesh_count);
        CHECK(uvs, "tiny: meshes with texture coordinates keep them");
        CHECK(cap.count[SKC_MSG_RIGID_MESH] == 1, "tiny: the bone-less mesh on 'Prop' is bound "
                                                  "rigidly (SKC_MSG_RIGID_MESH)");
        const int32_t prop = skc_model_find_joint(&m, "Prop");
        int stick_ok = 0;
        for (size_t i = 0; i < m.mesh_count; ++i) {
            const skc_mesh *s = &m.meshes[i];
            if (strcmp(s->name, "Prop") == 0) {
                /* Prop sits at Dup.1 (2,0,0) + (5,0,0): vertex 1 (1,0,0) -> (8,0,0). */
                stick_ok = prop >= 0 && s->node_joint == prop && s->joints[4] == prop &&
                           s->weights[4] == 1.0f && fabsf(s->positions[3] - 8.0f) < 1e-5f &&
                           fabsf(s->positions[4]) < 1e-5f;
            }
        }
        CHECK(stick_ok, "tiny: the rigid mesh is moved to model space and bound to its "
                        "node 'Prop' (under 'Dup.1')");
        CHECK(weights_ok(&m), "tiny: every vertex has 4 weights summing to 1");
        CHECK(bind_error(&m) < 1e-5,
              "tiny: bind pose times inverse bind is the identity "
              "(%g)",
              bind_error(&m));
        const skc_clip *w = find_clip(&m, "Wave");
        CHECK(w && w->frame_count == 61 && fabsf(w->sample_rate - 30.0f) < 1e-4f,
              "tiny: 'Wave' (2 s, keys 10+ ticks apart) resamples at 30 Hz, 61 frames");
        CHECK(w && w->root_joint == (uint32_t)hip,
              "tiny: root joint of 'Wave' is Hip, the topmost moving translation");
        skc_model_free(&m);
    }

    /* --ticks-per-second replaces the default, without the warning. */
    memset(&cap, 0, sizeof(cap));
    skc_import_desc desc = {0};
    desc.ticks_per_second = 10.0;
    cap.quiet = 1;
    rc = convert(model, &desc, &m, &cap);
    CHECK(rc == 0 && m.anim_count == 2 && fabs(m.anims[0].duration - 4.0) < 1e-9 &&
              cap.count[SKC_MSG_NO_TICKS_PER_SECOND] == 0,
          "tiny: ticks_per_second 10 makes 'Wave' last 4 s, no SKC_MSG_NO_TICKS_PER_SECOND");
    if (rc == 0) {
        skc_model_free(&m);
    }

    /* Bad inputs. */
    skc_logger log = {capture_fn, &cap};
    memset(&cap, 0, sizeof(cap));
    join(p, sizeof(p), dir, "absent.x");
    rc = skc_import_file(p, NULL, &m, &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_FILE_NOT_FOUND] == 1,
          "bad: a missing file is SKC_MSG_FILE_NOT_FOUND (%s)", cap.last_error);
    memset(&cap, 0, sizeof(cap));
    rc = skc_import_file(dir, NULL, &m, &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_IS_DIRECTORY] == 1,
          "bad: a directory is SKC_MSG_IS_DIRECTORY (%s)", cap.last_error);
    memset(&cap, 0, sizeof(cap));
    join(p, sizeof(p), dir, "garbage.x");
    write_text(p, "this is not a model at all\n");
    rc = skc_import_file(p, NULL, &m, &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_FILE_UNSUPPORTED] == 1 &&
              strncmp(cap.last_error, "cannot import: ", 15) == 0 && strlen(cap.last_error) > 16,
          "bad: garbage is SKC_MSG_FILE_UNSUPPORTED with assimp's reason (%s)", cap.last_error);
    memset(&cap, 0, sizeof(cap));
    join(p, sizeof(p), dir, "empty.fbx");
    write_text(p, "");
    rc = skc_import_file(p, NULL, &m, &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_FILE_UNSUPPORTED] == 1,
          "bad: an empty file is SKC_MSG_FILE_UNSUPPORTED (%s)", cap.last_error);
    memset(&cap, 0, sizeof(cap));
    join(p, sizeof(p), dir, "nan.x");
    {
        char *text = skc_strdup(tiny_x);
        char *at = strstr(text, "10;4;0.7071068");
        memcpy(at + 5, "nan      ", 9);
        write_text(p, text);
        free(text);
    }
    cap.quiet = 1;
    rc = skc_import_file(p, NULL, &m, &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_BAD_NUMBER] == 1 && strstr(cap.last_error, "Hip") &&
              strstr(cap.last_error, "key 1"),
          "bad: a NaN rotation key is SKC_MSG_BAD_NUMBER naming node and key (%s)", cap.last_error);
    memset(&cap, 0, sizeof(cap));
    desc.ticks_per_second = -3.0;
    rc = skc_import_file(model, &desc, &m, &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_BAD_RATE] == 1,
          "bad: negative ticks_per_second is SKC_MSG_BAD_RATE");

    /* Clean up the temporary directory. */
    const char *files[] = {"tiny.x", "face.PNG", "broken.png", "garbage.x", "empty.fbx", "nan.x"};
    for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); ++i) {
        join(p, sizeof(p), dir, files[i]);
        remove(p);
    }
    remove(skin);
    rmdir(texdir);
    rmdir(dir);
    return 1;
}

/* ---- the project's sample character ----------------------------------------- */

static int ends_with_ci(const char *s, const char *suffix)
{
    size_t a = strlen(s), b = strlen(suffix);
    if (a < b) {
        return 0;
    }
    for (size_t i = 0; i < b; ++i) {
        char x = s[a - b + i], y = suffix[i];
        if (x >= 'A' && x <= 'Z') {
            x = (char)(x - 'A' + 'a');
        }
        if (x != y) {
            return 0;
        }
    }
    return 1;
}

static int test_sample(void)
{
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    char dir[512];
    if (!src || join(dir, sizeof(dir), src, "assets/sample") != 0) {
        printf("SKIP: SKELCONV_SOURCE_DIR not set; assets/sample not tried\n");
        return 0;
    }
    DIR *d = opendir(dir);
    if (!d) {
        printf("SKIP: %s does not exist yet\n", dir);
        return 0;
    }
    /* readdir order is arbitrary; collect and sort the names. */
    char names[32][256];
    int n = 0;
    const struct dirent *e;
    while ((e = readdir(d)) != NULL && n < 32) {
        if (ends_with_ci(e->d_name, ".x") || ends_with_ci(e->d_name, ".bvh") ||
            ends_with_ci(e->d_name, ".fbx")) {
            snprintf(names[n++], sizeof(names[0]), "%s", e->d_name);
        }
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof(names[0]), (int (*)(const void *, const void *))strcmp);
    if (n == 0) {
        printf("SKIP: no .x, .bvh or .fbx in %s yet\n", dir);
        return 0;
    }
    for (int i = 0; i < n; ++i) {
        char path[800];
        if (join(path, sizeof(path), dir, names[i]) != 0) {
            continue;
        }
        capture cap = {{0}};
        cap.quiet = 1;
        skc_model m;
        int rc = convert(path, NULL, &m, &cap);
        CHECK(rc == 0, "sample: %s converts (rc %d)", names[i], rc);
        if (rc != 0) {
            continue;
        }
        const int bvh = ends_with_ci(names[i], ".bvh");
        CHECK(m.joint_count > 0 && parents_first(&m),
              "sample: %s has %zu joints in topological order", names[i], m.joint_count);
        CHECK(cap.count[SKC_MSG_TEXTURE_MISSING] == 0 &&
                  cap.count[SKC_MSG_TEXTURE_UNDECODABLE] == 0,
              "sample: %s finds and decodes all %zu textures", names[i], m.texture_count);
        if (bvh) {
            CHECK(m.mesh_count == 0 && m.clip_count >= 1, "sample: %s is motion only (%zu clips)",
                  names[i], m.clip_count);
        } else {
            CHECK(m.mesh_count >= 1 && weights_ok(&m),
                  "sample: %s has %zu meshes with valid weights", names[i], m.mesh_count);
            CHECK(bind_error(&m) < 1e-3, "sample: %s bind pose matches inverse binds (%g)",
                  names[i], bind_error(&m));
        }
        skc_model_free(&m);
    }
    return 1;
}

/* ---- the course's seed characters ----------------------------------------------- */

static int seed_path(char *out, size_t size, const char *rel)
{
    const char *dir = getenv("SKELCONV_SEED_DIR");
    struct stat st;
    if (!dir || !dir[0] || join(out, size, dir, rel) != 0 || stat(out, &st) != 0) {
        printf("SKIP: %s not found (SKELCONV_SEED_DIR=%s)\n", rel, dir ? dir : "(unset)");
        return 0;
    }
    return 1;
}

static int test_armypilot(void)
{
    char path[600];
    if (!seed_path(path, sizeof(path), "armypilot/ArmyPilot.x")) {
        return 0;
    }
    capture cap = {{0}};
    cap.quiet = 1;
    skc_model m;
    int rc = convert(path, NULL, &m, &cap);
    CHECK(rc == 0, "ArmyPilot.x converts (rc %d)", rc);
    if (rc != 0) {
        return 1;
    }
    CHECK(m.anim_count == 20 && m.clip_count == 20, "ArmyPilot.x: 20 animations (%zu)",
          m.anim_count);
    CHECK(m.texture_count == 3 && cap.count[SKC_MSG_TEXTURE_MISSING] == 0,
          "ArmyPilot.x: 3 textures found from C:/Users/.../soldier/*.png (%zu)", m.texture_count);
    CHECK(cap.count[SKC_MSG_MESH_PLACED_BY_BONES] == 3,
          "ArmyPilot.x: its 3 meshes are placed by their bones' offsets, not by 'Pelvis', one "
          "SKC_MSG_MESH_PLACED_BY_BONES note each (%d)",
          cap.count[SKC_MSG_MESH_PLACED_BY_BONES]);
    int named = 1;
    for (size_t i = 0; i < m.texture_count; ++i) {
        named &= strncmp(m.textures[i].name, "C:/Users/", 9) == 0 &&
                 m.textures[i].format == SKP_IMAGE_PNG;
    }
    CHECK(named, "ArmyPilot.x: textures keep their Windows paths as names, PNG format");
    const int32_t r0 = skc_model_find_joint(&m, "RootFrame");
    const int32_t r1 = skc_model_find_joint(&m, "RootFrame.1");
    CHECK(r0 == 0 && r1 == 1 && m.joints[1].parent == 0 && cap.count[SKC_MSG_DUPLICATE_NODE] == 1,
          "ArmyPilot.x: the inner 'RootFrame' becomes 'RootFrame.1' (child of the first)");
    CHECK(m.joint_count == 66 && parents_first(&m),
          "ArmyPilot.x: 66 joints, parents first "
          "(%zu)",
          m.joint_count);
    CHECK(m.mesh_count == 3 && weights_ok(&m), "ArmyPilot.x: 3 meshes, valid weights");
    CHECK(bind_error(&m) < 1e-3, "ArmyPilot.x: bind pose times inverse bind = identity (%g)",
          bind_error(&m));
    float top = -1e30f;
    for (uint32_t v = 0; v < m.meshes[0].vertex_count; ++v) {
        top = fmaxf(top, m.meshes[0].positions[v * 3 + 1]);
    }
    CHECK(top > 150.0f, "ArmyPilot.x: the head mesh stands upright in model space (top y %g)", top);
    const skc_clip *run = find_clip(&m, "Run_Forwards");
    CHECK(run && run->frame_count == 69 && fabsf(run->sample_rate - 30.0f) < 1e-4f &&
              fabsf(run->duration - 68.0f / 30.0f) < 1e-5f,
          "ArmyPilot.x: Run_Forwards is 68 ticks at 30/s: 69 frames at 30 Hz");
    const int32_t pelvis = skc_model_find_joint(&m, "Pelvis");
    CHECK(run && pelvis >= 0 && run->root_joint == (uint32_t)pelvis,
          "ArmyPilot.x: root motion joint is Pelvis");
    skc_model_free(&m);
    return 1;
}

static int test_dwarf(void)
{
    char path[600];
    if (!seed_path(path, sizeof(path), "dwarf/dwarf.x")) {
        return 0;
    }
    capture cap = {{0}};
    cap.quiet = 1;
    skc_model m;
    int rc = convert(path, NULL, &m, &cap);
    CHECK(rc == 0, "dwarf.x converts (rc %d)", rc);
    if (rc != 0) {
        return 1;
    }
    CHECK(m.texture_count == 2 && cap.count[SKC_MSG_TEXTURE_MISSING] == 0,
          "dwarf.x: 2 textures (axe.jpg, dwarf.jpg); unused Material2's dwarf2.jpg not "
          "looked for");
    int jpeg = 1;
    for (size_t i = 0; i < m.texture_count; ++i) {
        jpeg &= m.textures[i].format == SKP_IMAGE_JPEG && m.textures[i].width == 512;
    }
    CHECK(jpeg, "dwarf.x: both textures are 512-pixel JPEGs");
    CHECK(m.anim_count == 1 && cap.count[SKC_MSG_NO_TICKS_PER_SECOND] == 1 &&
              m.anims[0].source_ticks_per_second == 0.0,
          "dwarf.x: 1 animation without ticks per second: SKC_MSG_NO_TICKS_PER_SECOND");
    CHECK(m.anim_count == 1 &&
              fabs(m.anims[0].duration - 55.0 / SKC_DEFAULT_TICKS_PER_SECOND) < 1e-9,
          "dwarf.x: 55 ticks at %g/s last %g s", SKC_DEFAULT_TICKS_PER_SECOND,
          55.0 / SKC_DEFAULT_TICKS_PER_SECOND);
    CHECK(m.joint_count == 46 && m.mesh_count == 2 && weights_ok(&m),
          "dwarf.x: 46 joints, 2 meshes, valid weights");
    CHECK(bind_error(&m) < 1e-3, "dwarf.x: bind pose times inverse bind = identity (%g)",
          bind_error(&m));
    skc_model_free(&m);
    return 1;
}

static int test_mannequin(void)
{
    char path[600];
    if (!seed_path(path, sizeof(path), "mannequin/mannequin.fbx")) {
        return 0;
    }
    capture cap = {{0}};
    cap.quiet = 1;
    skc_model m;
    int rc = convert(path, NULL, &m, &cap);
    CHECK(rc == 0, "mannequin.fbx converts (rc %d)", rc);
    if (rc != 0) {
        return 1;
    }
    CHECK(m.mesh_count == 25 && m.anim_count == 0, "mannequin.fbx: 25 meshes, no animation");
    CHECK(m.material_count == 1 && fabsf(m.materials[0].diffuse[0] - 0.4f) < 1e-3f &&
              m.materials[0].texture == SKP_NONE,
          "mannequin.fbx: one grey (0.4) material without texture");
    CHECK(weights_ok(&m), "mannequin.fbx: every vertex bound (bones or rigidly), weights "
                          "sum to 1");
    int node_joints = 1;
    for (size_t i = 0; i < m.mesh_count; ++i) {
        node_joints &= m.meshes[i].node_joint >= 0 && m.meshes[i].uvs == NULL;
    }
    CHECK(node_joints, "mannequin.fbx: each mesh has its node joint for rigid binding");
    CHECK(skc_model_find_joint(&m, "hips") >= 0 && bind_error(&m) < 0.05,
          "mannequin.fbx: skeleton from the node tree, bind matches inverse binds (%g)",
          bind_error(&m));
    skc_model_free(&m);
    return 1;
}

static int test_run(void)
{
    char path[600];
    if (!seed_path(path, sizeof(path), "mannequin/run.fbx")) {
        return 0;
    }
    capture cap = {{0}};
    cap.quiet = 1;
    skc_model m;
    int rc = convert(path, NULL, &m, &cap);
    CHECK(rc == 0, "run.fbx converts (rc %d)", rc);
    if (rc != 0) {
        return 1;
    }
    CHECK(m.mesh_count == 0 && m.anim_count == 1 && m.joint_count > 0,
          "run.fbx: motion only, 1 animation, %zu joints", m.joint_count);
    const skc_clip *c = m.clip_count ? &m.clips[0] : NULL;
    CHECK(c && c->frame_count == 23 && fabsf(c->sample_rate - 30.0f) < 1e-4f,
          "run.fbx: 22 ticks at 30/s; sub-tick keys do not raise the rate: 23 frames at 30 Hz");
    const int32_t root = skc_model_find_joint(&m, "free3dmodel_skeleton");
    CHECK(c && c->root_joint == (uint32_t)root, "run.fbx: root motion on "
                                                "free3dmodel_skeleton");
    skc_model_free(&m);
    return 1;
}

static int test_bvh(void)
{
    char path[600];
    if (!seed_path(path, sizeof(path), "dwarf/avatar_walk.bvh")) {
        return 0;
    }
    capture cap = {{0}};
    cap.quiet = 1;
    skc_model m;
    int rc = convert(path, NULL, &m, &cap);
    CHECK(rc == 0, "avatar_walk.bvh converts (rc %d)", rc);
    if (rc != 0) {
        return 1;
    }
    CHECK(m.mesh_count == 0 && m.material_count == 0 &&
              cap.count[SKC_MSG_SKELETON_MESH_DROPPED] == 1,
          "avatar_walk.bvh: assimp's stick-figure mesh and SkeletonMaterial are dropped, with "
          "one SKC_MSG_SKELETON_MESH_DROPPED note");
    int endsite = 0;
    for (size_t i = 0; i < m.joint_count; ++i) {
        endsite |= strncmp(m.joints[i].name, "EndSite", 7) == 0;
    }
    CHECK(!endsite && m.joint_count == 21, "avatar_walk.bvh: 21 joints, no EndSite_* (%zu)",
          m.joint_count);
    const skc_clip *c = m.clip_count ? &m.clips[0] : NULL;
    CHECK(m.anim_count == 1 && m.anims[0].ticks_per_second == 15.0 && c && c->frame_count == 27 &&
              fabsf(c->sample_rate - 30.0f) < 1e-3f,
          "avatar_walk.bvh: 15 fps (14.9999 snapped), 13 frames -> 27 samples at 30 Hz");
    CHECK(c && c->root_joint == 0 && strcmp(m.joints[0].name, "hip") == 0,
          "avatar_walk.bvh: root motion on 'hip'");
    skc_model_free(&m);
    return 1;
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    int ran = 0;
    ran += test_tiny();
    ran += test_sample();
    ran += test_armypilot();
    ran += test_dwarf();
    ran += test_mannequin();
    ran += test_run();
    ran += test_bvh();
    const int status = tc_summary("test_import");
    if (ran == 0) {
        return 77;
    }
    return status;
}
