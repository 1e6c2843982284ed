/*
 * test_bake.c - skc_bake (tools/skelconv/skc_bake.c) and its depfile
 * (skc_depfile.c), in this process and through the skelconv binary:
 *   - the sample with its walk and map, copied into a directory whose name
 *     has a space, a '#' and a '$': counts, clips, and every file read;
 *   - the depfile: escaped for Make and Ninja, every file read, the
 *     texture candidates that were looked for and not found, an empty
 *     rule for each;
 *   - the same pack bytes whatever the working directory, relative or
 *     absolute paths, with or without a depfile, and with the machine's
 *     SIMD features (AVX, AVX2, AVX-512, FMA) hidden from glibc's libm;
 *   - refusals before anything is read: no input, the depfile as the pack,
 *     a depfile that is a directory; a failed bake keeps the old depfile.
 * Usage: test_bake SKELCONV   (SKELCONV_SOURCE_DIR names the tree)
 */
#define _XOPEN_SOURCE 700

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "skc_bake.h"
#include "skc_depfile.h"
#include "skr.h"
#include "test_check.h"
#include "test_log_capture.h"
#include "test_spawn.h"

static char g_root[] = "/tmp/skc-test-bake-XXXXXX";
static char g_dir[512]; /* the model's directory: "model dir #1 $x" */
static const char *g_skelconv;

static const char *at(const char *dir, const char *name)
{
    static char paths[16][1200];
    static int next;
    char *p = paths[next++ % 16];
    snprintf(p, sizeof(paths[0]), "%.590s/%.590s", dir, name);
    return p;
}

static int copy(const char *from, const char *to)
{
    size_t size = 0;
    char *data = spawn_slurp(from, &size);
    const int rc = data ? spawn_write_file(to, data, size) : -1;
    free(data);
    CHECK(rc == 0, "copied %s", from);
    return rc;
}

static int contains(char *const *list, size_t count, const char *path)
{
    char *real = realpath(path, NULL);
    int found = 0;
    for (size_t i = 0; real && i < count; ++i) {
        found |= strcmp(list[i], real) == 0;
    }
    free(real);
    return found;
}

static int same_bytes(const char *a, const char *b)
{
    size_t na = 0, nb = 0;
    char *x = spawn_slurp(a, &na), *y = spawn_slurp(b, &nb);
    const int same = x && y && na == nb && memcmp(x, y, na) == 0;
    free(x);
    free(y);
    return same;
}

/* The sample, its walk through its map (no motion file when walk is
 * NULL), into out; depfile may be NULL. */
static int bake_sample_threads(const char *model, const char *walk, const char *map,
                               const char *out, const char *depfile, int threads,
                               skc_bake_result *result, capture *cap)
{
    skc_logger log = {capture_fn, cap};
    const skc_bake_anim anims[1] = {{walk, map}};
    skc_bake_desc desc;
    memset(&desc, 0, sizeof(desc));
    desc.input = model;
    desc.output = out;
    desc.anims = walk ? anims : NULL;
    desc.anim_count = walk ? 1 : 0;
    desc.depfile = depfile;
    desc.threads = threads;
    desc.result = result;
    return skc_bake(&desc, &log);
}

static int bake_sample(const char *model, const char *walk, const char *map, const char *out,
                       const char *depfile, skc_bake_result *result, capture *cap)
{
    return bake_sample_threads(model, walk, map, out, depfile, 0, result, cap);
}

/* model alone (no motion) into out, with a depfile when dep is set; the
 * notes captured quietly into a fresh cap, the files into a fresh result. */
static int bake_model(const char *model, const char *out, const char *dep, skc_bake_result *result,
                      capture *cap)
{
    memset(result, 0, sizeof(*result));
    memset(cap, 0, sizeof(*cap));
    cap->quiet = 1;
    return bake_sample_threads(model, NULL, NULL, out, dep, 0, result, cap);
}

/* ---- the depfile's own rules -------------------------------------------------- */

static void test_escape(void)
{
    int bad = 0;
    char *e = skc_depfile_escape("/a b/c#d/$e.png", &bad);
    CHECK(e && !bad && strcmp(e, "/a\\ b/c\\#d/$$e.png") == 0, "escaped: %s", e ? e : "(null)");
    free(e);
    e = skc_depfile_escape("/plain/path.x", &bad);
    CHECK(e && strcmp(e, "/plain/path.x") == 0, "a plain path stays as it is");
    free(e);
    e = skc_depfile_escape("/a\nb", &bad);
    CHECK(!e && bad, "a newline cannot be written");
}

/* ---- the sample, baked in process --------------------------------------------- */

static void test_sample(void)
{
    const char *model = at(g_dir, "sample.x");
    const char *walk = at(g_dir, "sample_walk.bvh");
    const char *map = at(g_dir, "sample.json");
    const char *out = at(g_root, "sample.pack");
    const char *dep = at(g_root, "sample.pack.d");
    skc_bake_result result;
    memset(&result, 0, sizeof(result));
    capture cap = {{0}};
    cap.quiet = 1;
    int rc = bake_sample(model, walk, map, out, dep, &result, &cap);
    CHECK(rc == 0, "the sample bakes in process (%s)", cap.last_error);
    CHECK(result.joint_count == 21 && result.mesh_count == 1 && result.texture_count == 1 &&
              result.clip_count == 2 && result.bytes > 0,
          "counts: %zu joints, %zu meshes, %zu textures, %zu clips, %llu bytes", result.joint_count,
          result.mesh_count, result.texture_count, result.clip_count,
          (unsigned long long)result.bytes);
    CHECK(result.motion_count == 1 && result.motions[0].clip_count == 1 &&
              strcmp(result.clip_names[result.motions[0].first_clip], "walk") == 0 &&
              result.motions[0].map == map,
          "the walk's clip through its map");
    CHECK(result.clip_name_count == 2 && strcmp(result.clip_names[0], "wave") == 0,
          "the model's own clip first: %s", result.clip_name_count ? result.clip_names[0] : "");
    const skc_file_list *f = &result.files;
    CHECK(contains(f->read, f->read_count, model) && contains(f->read, f->read_count, walk) &&
              contains(f->read, f->read_count, map) &&
              contains(f->read, f->read_count, at(g_dir, "sample_skin.png")),
          "read: the model, its texture, the walk and the map (%zu files)", f->read_count);
    CHECK(f->read_count == 4 && f->missing_count == 0 && !f->failed,
          "nothing else read, nothing looked for in vain (%zu, %zu)", f->read_count,
          f->missing_count);

    /* The depfile: the pack, then each file read, escaped; a rule each. */
    size_t size = 0;
    char *text = spawn_slurp(dep, &size);
    CHECK(text != NULL, "the depfile was written");
    if (text) {
        int bad = 0;
        char *target = skc_depfile_escape(out, &bad);
        char *model_real = realpath(model, NULL);
        char *model_esc = model_real ? skc_depfile_escape(model_real, &bad) : NULL;
        char rule[PATH_MAX * 2];
        snprintf(rule, sizeof(rule), "\n%s:\n", model_esc ? model_esc : "?");
        CHECK(target && strncmp(text, target, strlen(target)) == 0 && text[strlen(target)] == ':',
              "the depfile starts with the pack: %.80s", text);
        CHECK(strstr(text, "model\\ dir\\ \\#1\\ $$x/sample.x") != NULL,
              "the model's directory is escaped: %s", text);
        CHECK(strstr(text, rule) != NULL, "the model has an empty rule of its own");
        CHECK(strstr(text, "sample_skin.png") && strstr(text, "sample_walk.bvh") &&
                  strstr(text, "sample.json"),
              "the depfile names the texture, the walk and the map");
        free(target);
        free(model_real);
        free(model_esc);
        printf("depfile:\n%s", text);
    }
    free(text);
    skc_bake_result_free(&result);
}

/* A texture that is not there: the paths looked for are in the depfile, so
 * a build system re-bakes when one appears. */
static void test_missing_texture(void)
{
    const char *model = at(g_dir, "lost.x");
    static const char lost_x[] = "xof 0303txt 0032\n"
                                 "Frame Root {\n"
                                 "  Mesh { 3; 0.0;0.0;0.0;, 1.0;0.0;0.0;, 0.0;1.0;0.0;;\n"
                                 "    1; 3;0,1,2;;\n"
                                 "    MeshMaterialList { 1; 1; 0;;\n"
                                 "      Material Lost { 1.0;1.0;1.0;1.0;; 1.0; 0.0;0.0;0.0;; "
                                 "0.0;0.0;0.0;;\n"
                                 "        TextureFilename { \"maps/not here.png\"; } }\n"
                                 "    }\n"
                                 "  }\n"
                                 "}\n";
    spawn_write_file(model, lost_x, strlen(lost_x));
    const char *out = at(g_root, "lost.pack");
    const char *dep = at(g_root, "lost.d");
    skc_bake_result result;
    capture cap;
    CHECK(bake_model(model, out, dep, &result, &cap) == 0 &&
              cap.count[SKC_MSG_TEXTURE_MISSING] == 1,
          "lost.x bakes with a TEXTURE_MISSING warning");
    char want[2][PATH_MAX];
    char *dir_real = realpath(g_dir, NULL);
    snprintf(want[0], PATH_MAX, "%s/maps/not here.png", dir_real ? dir_real : "");
    snprintf(want[1], PATH_MAX, "%s/not here.png", dir_real ? dir_real : "");
    free(dir_real);
    const skc_file_list *f = &result.files;
    CHECK(f->missing_count == 2 && strcmp(f->missing[0], want[0]) == 0 &&
              strcmp(f->missing[1], want[1]) == 0,
          "missing: the path as written, then its base name next to the model (%zu: %s)",
          f->missing_count, f->missing_count ? f->missing[0] : "");
    char *text = spawn_slurp(dep, NULL);
    CHECK(text && strstr(text, "/maps/not\\ here.png:\n") && strstr(text, " $$x/not\\ here.png:\n"),
          "the depfile lists them, escaped, each with an empty rule: %s", text ? text : "");
    free(text);
    skc_bake_result_free(&result);

    /* Once the texture is there, it is read and no longer missing. */
    mkdir(at(g_dir, "maps"), 0755);
    copy(at(g_dir, "sample_skin.png"), at(g_dir, "maps/not here.png"));
    CHECK(bake_model(model, out, dep, &result, &cap) == 0 &&
              cap.count[SKC_MSG_TEXTURE_MISSING] == 0,
          "lost.x finds its texture once it exists");
    CHECK(result.files.missing_count == 0 &&
              contains(result.files.read, result.files.read_count, at(g_dir, "maps/not here.png")),
          "the texture is read, nothing is missing");
    skc_bake_result_free(&result);
}

/* A texture whose header reads but whose pixels do not (a PNG cut short)
 * is found out while the pack is laid out: the pack is laid out again
 * without it, its material keeps its colour, the other texture stays, and
 * the notes of the first layout are not said twice. */
static void test_undecodable_texture(void)
{
    const char *model = at(g_dir, "cut.x");
    static const char cut_x[] = "xof 0303txt 0032\n"
                                "Frame Root {\n"
                                "  Mesh { 4; 0.0;0.0;0.0;, 1.0;0.0;0.0;, 0.0;1.0;0.0;, "
                                "1.0;1.0;0.0;;\n"
                                "    2; 3;0,1,2;, 3;1,3,2;;\n"
                                "    MeshMaterialList { 2; 2; 0, 1;;\n"
                                "      Material Whole { 1.0;1.0;1.0;1.0;; 1.0; 0.0;0.0;0.0;; "
                                "0.0;0.0;0.0;;\n"
                                "        TextureFilename { \"sample_skin.png\"; } }\n"
                                "      Material Cut { 0.5;0.25;1.0;1.0;; 1.0; 0.0;0.0;0.0;; "
                                "0.0;0.0;0.0;;\n"
                                "        TextureFilename { \"cut.png\"; } }\n"
                                "    }\n"
                                "  }\n"
                                "}\n";
    spawn_write_file(model, cut_x, strlen(cut_x));
    size_t png_size = 0;
    char *png = spawn_slurp(at(g_dir, "sample_skin.png"), &png_size);
    CHECK(png && png_size > 1000, "sample_skin.png is there to cut");
    if (!png) {
        return;
    }
    spawn_write_file(at(g_dir, "cut.png"), png, png_size / 2);
    free(png);
    const char *out = at(g_root, "cut.pack");
    skc_bake_result result;
    capture cap;
    CHECK(bake_model(model, out, NULL, &result, &cap) == 0 &&
              cap.count[SKC_MSG_TEXTURE_UNDECODABLE] == 1 &&
              strstr(cap.last_warning, "material 'Cut'") && result.texture_count == 1,
          "cut.x bakes with one TEXTURE_UNDECODABLE warning and one texture (%zu): %s",
          result.texture_count, cap.last_warning);
    CHECK(cap.count[SKC_MSG_MESH_ENCODED] == 2,
          "each of the two meshes' notes is said once: %d notes", cap.count[SKC_MSG_MESH_ENCODED]);
    skr_pack *pack = NULL;
    CHECK(skr_pack_load_file(out, NULL, &pack) == SKR_OK && pack, "cut.pack loads");
    if (pack) {
        int whole = -1, cut = -1;
        for (uint32_t i = 0; i < pack->material_count; ++i) {
            const char *name = pack->materials[i].name;
            if (name && strcmp(name, "Whole") == 0) {
                whole = (int)i;
            } else if (name && strcmp(name, "Cut") == 0) {
                cut = (int)i;
            }
        }
        CHECK(pack->texture_count == 1 && whole >= 0 && cut >= 0 &&
                  pack->materials[whole].texture == 0 && pack->materials[cut].texture == SKP_NONE &&
                  pack->materials[cut].diffuse[1] == 0.25f,
              "the pack holds the whole texture only; 'Cut' keeps its colour");
        skr_pack_free(pack);
    }
    skc_bake_result_free(&result);
}

/* ---- the same bytes ----------------------------------------------------------- */

static void test_deterministic(void)
{
    const char *reference = at(g_root, "sample.pack");
    char cwd[PATH_MAX];
    if (!getcwd(cwd, sizeof(cwd))) {
        CHECK(0, "getcwd");
        return;
    }
    capture cap = {{0}};
    cap.quiet = 1;

    /* Relative paths from the model's directory, no depfile. */
    CHECK(chdir(g_dir) == 0, "cd %s", g_dir);
    int rc = bake_sample("sample.x", "sample_walk.bvh", "sample.json", "../relative.pack", NULL,
                         NULL, &cap);
    CHECK(rc == 0 && same_bytes("../relative.pack", reference),
          "relative paths from the model's directory, no depfile: the same bytes");
    /* Relative paths from another directory, through "..". */
    CHECK(chdir(g_root) == 0 && mkdir("elsewhere", 0755) == 0 && chdir("elsewhere") == 0,
          "cd elsewhere");
    rc = bake_sample("../model dir #1 $x/sample.x", "../model dir #1 $x/./sample_walk.bvh",
                     "../model dir #1 $x/sample.json", "../elsewhere.pack", "../elsewhere.d", NULL,
                     &cap);
    CHECK(rc == 0 && same_bytes("../elsewhere.pack", reference),
          "relative paths from another directory: the same bytes");
    CHECK(chdir(cwd) == 0, "cd back");
    /* The clip codec on one thread and on four (the sample has two clips,
     * the own and the retargeted walk). */
    for (int threads = 1; threads <= 4; threads += 3) {
        char name[64];
        snprintf(name, sizeof(name), "threads-%d.pack", threads);
        const char *path = at(g_root, name);
        rc = bake_sample_threads(at(g_dir, "sample.x"), at(g_dir, "sample_walk.bvh"),
                                 at(g_dir, "sample.json"), path, NULL, threads, NULL, &cap);
        CHECK(rc == 0 && same_bytes(path, reference), "%d thread%s: the same bytes", threads,
              threads == 1 ? "" : "s");
    }
    /* Absolute paths (the reference was baked with them). The binary, with
     * glibc told the CPU has no AVX, AVX2, AVX-512 or FMA: libm's functions
     * then run their SSE2 versions. */
    const char *out = at(g_root, "binary.pack");
    const char *simd_out = at(g_root, "no-simd.pack");
    char *const plain[] = {(char *)(uintptr_t)g_skelconv,
                           (char *)(uintptr_t)at(g_dir, "sample.x"),
                           "--anim",
                           (char *)(uintptr_t)at(g_dir, "sample_walk.bvh"),
                           "--map",
                           (char *)(uintptr_t)at(g_dir, "sample.json"),
                           "-q",
                           "-o",
                           (char *)(uintptr_t)out,
                           NULL};
    spawn_result r = spawn_run(plain);
    CHECK(r.status == 0 && same_bytes(out, reference),
          "skelconv, the binary: the same bytes as skc_bake (exit %d): %s", r.status, r.err);
    spawn_result_free(&r);
    setenv("GLIBC_TUNABLES", "glibc.cpu.hwcaps=-AVX,-AVX2,-AVX512F,-AVX512VL,-FMA,-FMA4", 1);
    char *const no_simd[] = {plain[0], plain[1], plain[2],
                             plain[3], plain[4], plain[5],
                             plain[6], plain[7], (char *)(uintptr_t)simd_out,
                             NULL};
    r = spawn_run(no_simd);
    unsetenv("GLIBC_TUNABLES");
    CHECK(r.status == 0 && same_bytes(simd_out, reference),
          "skelconv without AVX, AVX2, AVX-512 and FMA: the same bytes (exit %d): %s", r.status,
          r.err);
    spawn_result_free(&r);
}

/* ---- refusals ----------------------------------------------------------------- */

static void test_refusals(void)
{
    capture cap = {{0}};
    skc_logger log = {capture_fn, &cap};
    skc_bake_desc desc;
    memset(&desc, 0, sizeof(desc));
    CHECK(skc_bake(&desc, &log) != 0 && cap.count[SKC_MSG_USAGE] == 1, "no input: USAGE");
    CHECK(skc_bake(NULL, &log) != 0, "no desc: refused");
    CHECK(skc_bake(NULL, NULL) != 0, "no desc and no logger: refused, no crash");
    /* A logger that has seen errors before does not fail the next bake. */
    desc.input = at(g_dir, "sample.x");
    desc.output = at(g_root, "after-errors.pack");
    CHECK(log.error_count > 0 && skc_bake(&desc, &log) == 0 && spawn_exists(desc.output),
          "a bake after earlier errors on the same logger succeeds");
    memset(&desc, 0, sizeof(desc));

    const char *dep = at(g_root, "keep.d");
    spawn_write_file(dep, "old\n", 4);
    desc.input = at(g_dir, "no such model.x");
    desc.output = at(g_root, "never.pack");
    desc.depfile = dep;
    memset(&cap, 0, sizeof(cap));
    CHECK(skc_bake(&desc, &log) != 0 && cap.count[SKC_MSG_FILE_NOT_FOUND] == 1,
          "a missing model is refused");
    char *text = spawn_slurp(dep, NULL);
    CHECK(text && strcmp(text, "old\n") == 0 && !spawn_exists(desc.output),
          "a failed bake leaves the old depfile and writes no pack");
    free(text);

    desc.input = at(g_dir, "sample.x");
    desc.depfile = desc.output;
    memset(&cap, 0, sizeof(cap));
    CHECK(skc_bake(&desc, &log) != 0 && strstr(cap.last_error, "depfile needs a file"),
          "the depfile may not be the pack: %s", cap.last_error);
    desc.depfile = g_root;
    memset(&cap, 0, sizeof(cap));
    CHECK(skc_bake(&desc, &log) != 0 && cap.count[SKC_MSG_IS_DIRECTORY] == 1 &&
              strstr(cap.last_error, "--depfile"),
          "a directory as the depfile is refused: %s", cap.last_error);
    desc.depfile = desc.input;
    memset(&cap, 0, sizeof(cap));
    CHECK(skc_bake(&desc, &log) != 0 && strstr(cap.last_error, "is the input file"),
          "the depfile may not be the model: %s", cap.last_error);
    CHECK(spawn_count_entries(g_root, ".tmp-") == 0, "no temporary file left");
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    if (argc < 2 || !src) {
        printf("usage: SKELCONV_SOURCE_DIR=TREE test_bake SKELCONV\n");
        return 1;
    }
    g_skelconv = argv[1];
    if (!mkdtemp(g_root)) {
        perror("mkdtemp");
        return 1;
    }
    snprintf(g_dir, sizeof(g_dir), "%s/model dir #1 $x", g_root);
    mkdir(g_dir, 0755);
    char from[PATH_MAX];
    static const char *const files[] = {"sample.x", "sample_skin.png", "sample_walk.bvh"};
    for (size_t i = 0; i < 3; ++i) {
        snprintf(from, sizeof(from), "%s/assets/sample/%s", src, files[i]);
        copy(from, at(g_dir, files[i]));
    }
    snprintf(from, sizeof(from), "%s/assets/maps/sample.json", src);
    copy(from, at(g_dir, "sample.json"));

    test_escape();
    test_sample();
    test_missing_texture();
    test_undecodable_texture();
    test_deterministic();
    test_refusals();
    spawn_remove_tree(g_root);
    return tc_summary("test_bake");
}
