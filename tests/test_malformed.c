/* test_malformed.c - skelconv against hostile models, motions, maps and
 * packs: every input must end in a clear "skelconv: error: FILE: ..." and
 * exit status 1 (or, where a documented warning covers it, a pack that the
 * runtime loads), never a signal or a hang (each run is killed after 20 s
 * and counted as a failure), and a failed bake must leave the existing
 * output file byte for byte as it was, with no temporary file behind.
 *
 * Inputs: the hand-written files in tests/malformed/ (see its README.md),
 * and, generated into a temporary directory at run time, an empty file, a
 * directory, random bytes under each extension, assets/sample/sample.x and
 * sample_walk.bvh cut at many lengths, a .bvh with more joints than a
 * pack may hold, and tiny OFF and PLY files whose headers claim hundreds of
 * billions of vertices (refused within the memory ceiling, in well under a
 * second). FBX truncation uses a hand-written ASCII FBX: the project has no
 * binary FBX of its own to cut. Every line skelconv prints on stderr starts
 * with "skelconv: " and, for a bake's messages, names the file.
 *
 * Usage: test_malformed SKELCONV   (SKELCONV_SOURCE_DIR names the tree) */
#define _POSIX_C_SOURCE 200809L

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "skr.h"
#include "test_pack_builder.h"
#include "test_check.h"
#include "test_spawn.h"

#define TIMEOUT_S 20.0

static const char *g_skelconv;
static char g_work[256];
static char g_out[512];
static uint8_t *g_previous; /* what -o holds before each bake */
static size_t g_previous_size;

enum expect {
    MUST_FAIL,   /* exit 1 with an error naming the file */
    MAY_SUCCEED, /* either that, or exit 0 with a pack the runtime loads */
};

static void work_path(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s", g_work, name);
}

/* argv wants char *; the strings are never written through. */
static char *unconst(const char *s)
{
    char *p;
    memcpy(&p, &s, sizeof p);
    return p;
}

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* Every line of text starts with "skelconv: "; with level_file set, every
 * "skelconv: LEVEL: " line goes on to name a file: "FILE: " (the paths here
 * have no spaces, messages' first words do). */
static void check_lines(const char *what, const char *text, const char *level_file)
{
    for (const char *p = text; *p;) {
        const char *eol = strchr(p, '\n');
        const size_t len = eol ? (size_t)(eol - p) : strlen(p);
        char line[400];
        snprintf(line, sizeof line, "%.*s", (int)(len < sizeof line ? len : sizeof line - 1), p);
        CHECK(strncmp(line, "skelconv: ", 10) == 0, "%s: a line without the prefix: %s", what,
              line);
        if (level_file && (strncmp(line, "skelconv: error: ", 17) == 0 ||
                           strncmp(line, "skelconv: warning: ", 19) == 0)) {
            const char *rest = strchr(line + 10, ':') + 2;
            const char *colon = strstr(rest, ": ");
            const char *space = strchr(rest, ' ');
            CHECK(colon && colon > rest && (!space || space > colon),
                  "%s: a message that names no file: %s", what, line);
        }
        p += len + (eol != NULL);
    }
}

/* Runs skelconv with argv (NULL-ended, skelconv itself not included) and
 * checks everything this test promises. blame is the file an error must
 * name; must_say, when set, is text the error must contain. */
static void run_case(const char *what, enum expect expect, const char *blame, const char *must_say,
                     int bakes, const char *const *args)
{
    char *argv[16];
    char how[96], line[400];
    int argc = 0, i;
    spawn_result r;

    argv[argc++] = unconst(g_skelconv);
    for (i = 0; args[i] && argc < 13; ++i)
        argv[argc++] = unconst(args[i]);
    if (bakes) {
        argv[argc++] = (char *)"-o";
        argv[argc++] = g_out;
        CHECK(spawn_write_file(g_out, g_previous, g_previous_size) == 0, "cannot write %s", g_out);
    }
    argv[argc] = NULL;

    r = spawn_run_timeout(argv, TIMEOUT_S);
    printf("  %-44s -> %s: %s\n", what, spawn_describe(&r, how, sizeof how),
           spawn_first_line(r.status == 0 ? r.out : r.err, line, sizeof line));
    check_lines(what, r.out, bakes ? NULL : "");
    check_lines(what, r.err, bakes ? "" : NULL);
    CHECK(!r.timed_out && r.signal == 0, "%s", how);
    CHECK(r.status == 0 || r.status == 1, "exit %d (1 is a failed bake, 2 bad usage)", r.status);
    if (expect == MUST_FAIL)
        CHECK(r.status == 1, "this input must be refused");
    if (r.status == 1) {
        char prefix[1024];
        snprintf(prefix, sizeof prefix, "skelconv: error: %s", blame);
        CHECK(strstr(r.err, prefix) != NULL, "stderr does not start an error with '%s': %s", prefix,
              r.err);
        if (must_say)
            CHECK(strstr(r.err, must_say) != NULL, "stderr does not say '%s'", must_say);
    }
    if (bakes && r.status != 0) {
        size_t size = 0;
        char *now = spawn_slurp(g_out, &size);
        CHECK(now && size == g_previous_size && memcmp(now, g_previous, size) == 0,
              "the existing output file was changed");
        free(now);
    }
    if (bakes && r.status == 0) {
        skr_pack *pack = NULL;
        const skr_result res = skr_pack_load_file(g_out, NULL, &pack);
        CHECK(res == SKR_OK, "the pack written does not load: %s", skr_result_str(res));
        if (pack)
            printf("    accepted: %u joints, %u meshes, %u clips%s%s\n", pack->joint_count,
                   pack->mesh_count, pack->clip_count, strstr(r.err, "warning") ? "; " : "",
                   strstr(r.err, "warning") ? spawn_first_line(strstr(r.err, "warning"), line, 200)
                                            : "");
        skr_pack_free(pack);
    }
    if (bakes)
        CHECK(spawn_count_entries(g_work, ".tmp-") == 0, "a temporary file was left in %s", g_work);
    spawn_result_free(&r);
}

/* Bake of input (which is also what the error must name). */
static void bake(const char *what, enum expect expect, const char *input, const char *must_say)
{
    const char *args[] = {input, NULL};
    run_case(what, expect, input, must_say, 1, args);
}

static int write_bytes(const char *path, const void *data, size_t size)
{
    const int rc = spawn_write_file(path, data, size);
    CHECK(rc == 0, "cannot write %s", path);
    return rc;
}

/* ---- generated inputs --------------------------------------------------- */

static void test_nothing_to_read(void)
{
    static const char *const exts[] = {"x", "fbx", "bvh", "obj"};
    char path[1024];
    uint8_t noise[4096];
    uint32_t seed = 12345u;
    size_t i, k;

    printf("empty files, a directory, random bytes\n");
    for (i = 0; i < sizeof noise; ++i) {
        seed = seed * 1664525u + 1013904223u;
        noise[i] = (uint8_t)(seed >> 24);
    }
    for (k = 0; k < sizeof exts / sizeof exts[0]; ++k) {
        char what[64];
        snprintf(path, sizeof path, "%s/empty.%s", g_work, exts[k]);
        write_bytes(path, "", 0);
        snprintf(what, sizeof what, "empty .%s", exts[k]);
        bake(what, MUST_FAIL, path, NULL);
        snprintf(path, sizeof path, "%s/random.%s", g_work, exts[k]);
        write_bytes(path, noise, sizeof noise);
        snprintf(what, sizeof what, "4096 random bytes as .%s", exts[k]);
        bake(what, MUST_FAIL, path, NULL);
    }
    work_path(path, sizeof path, "adir.x");
    mkdir(path, 0755);
    bake("a directory named .x", MUST_FAIL, path, "directory");
    work_path(path, sizeof path, "no_such_file.x");
    bake("a file that does not exist", MUST_FAIL, path, NULL);
}

/* Files whose headers claim far more than they hold: assimp would allocate
 * for the claim (16 GB and 53 s for the first one); skelconv's memory
 * ceiling makes that fail at once, and the error names the file, the
 * ceiling and the claim. AddressSanitizer cannot turn a failed allocation
 * into std::bad_alloc (it reports and stops), so a sanitized build does not
 * run these. */
static void test_claims(void)
{
#if defined(__SANITIZE_ADDRESS__)
    printf("SKIP: files claiming impossible counts: AddressSanitizer stops at a failed "
           "allocation instead of throwing std::bad_alloc\n");
#else
    char path[1024];
    char off[309];
    printf("files that claim impossible counts\n");
    /* 309 bytes: the header's claim, three vertices, one face, a comment. */
    memset(off, ' ', sizeof off);
    const char head[] = "OFF\n353535235358 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n#";
    memcpy(off, head, sizeof head - 1);
    off[sizeof off - 1] = '\n';
    work_path(path, sizeof path, "claims.off");
    write_bytes(path, off, sizeof off);
    double start = spawn_now();
    bake("a 309-byte OFF claiming 353535235358 vertices", MUST_FAIL, path,
         "its header claims 353,535,235,358 vertices");
    CHECK(spawn_now() - start < 5.0, "refused in %.2f s, not after allocating for the claim",
          spawn_now() - start);
    const char ply[] = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                       "property float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    work_path(path, sizeof path, "claims.ply");
    write_bytes(path, ply, sizeof ply - 1);
    bake("a PLY claiming 4000000000 vertices", MUST_FAIL, path, "(--max-memory)");
    /* The ceiling is the one given: 64M refuses even a modest claim. */
    const char modest[] = "OFF\n20000000 1 0\n0 0 0\n";
    work_path(path, sizeof path, "modest.off");
    write_bytes(path, modest, sizeof modest - 1);
    const char *args[] = {"--max-memory", "64M", path, NULL};
    run_case("--max-memory 64M, an OFF claiming 20000000 vertices", MUST_FAIL, path,
             "more than the 64 MiB", 1, args);
#endif
}

/* The file at src cut at many lengths; each prefix written to dst. */
static void test_truncated(const char *src, const char *ext)
{
    static const double fractions[] = {0.0001, 0.001, 0.01, 0.05, 0.1,  0.25, 0.33,
                                       0.5,    0.66,  0.75, 0.9,  0.99, 0.999};
    size_t size = 0, i;
    char *data = spawn_slurp(src, &size);
    char path[1024];
    int refused = 0, accepted = 0;

    printf("%s cut at %zu lengths\n", src, sizeof fractions / sizeof fractions[0] + 2);
    CHECK(data != NULL, "cannot read %s", src);
    if (!data)
        return;
    snprintf(path, sizeof path, "%s/truncated.%s", g_work, ext);
    for (i = 0; i < sizeof fractions / sizeof fractions[0] + 2; ++i) {
        size_t len;
        char what[96];
        if (i < sizeof fractions / sizeof fractions[0])
            len = (size_t)((double)size * fractions[i]);
        else
            len = i == sizeof fractions / sizeof fractions[0] ? 16 : size - 1;
        write_bytes(path, data, len);
        snprintf(what, sizeof what, "%s, first %zu of %zu bytes", base_name(src), len, size);
        {
            const char *args[] = {path, NULL};
            run_case(what, MAY_SUCCEED, path, NULL, 1, args);
        }
        if (spawn_exists(g_out)) {
            size_t now_size = 0;
            char *now = spawn_slurp(g_out, &now_size);
            if (now && now_size == g_previous_size && memcmp(now, g_previous, now_size) == 0)
                ++refused;
            else
                ++accepted;
            free(now);
        }
    }
    printf("  %d refused, %d accepted (a prefix that is itself a complete file)\n", refused,
           accepted);
    free(data);
}

/* A chain of joint_count joints, deeper than any pack may hold. */
static void test_too_many_joints(void)
{
    const int joint_count = (int)SKP_MAX_JOINTS + 100;
    char path[1024];
    FILE *f;
    int i, frame;

    printf("limits\n");
    work_path(path, sizeof path, "too_many_joints.bvh");
    f = fopen(path, "w");
    CHECK(f != NULL, "cannot write %s", path);
    if (!f)
        return;
    fprintf(f, "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\n"
               "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n");
    for (i = 1; i < joint_count; ++i)
        fprintf(f, "JOINT J%d\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n", i);
    fprintf(f, "End Site\n{\nOFFSET 0 1 0\n}\n");
    for (i = 0; i < joint_count; ++i)
        fputs("}\n", f);
    fprintf(f, "MOTION\nFrames: 2\nFrame Time: 0.1\n");
    for (frame = 0; frame < 2; ++frame) {
        for (i = 0; i < 6 + 3 * (joint_count - 1); ++i)
            fprintf(f, "%d ", frame);
        fputs("\n", f);
    }
    fclose(f);
    bake("a .bvh chain of 4196 joints", MUST_FAIL, path, "4096");
}

/* ---- the hand-written corpus ---------------------------------------------- */

static void test_corpus(const char *dir, const char *sample_x)
{
    static const struct {
        const char *file;
        enum expect expect;
        const char *must_say;
    } cases[] = {
        {"valid_tiny.x", MAY_SUCCEED, NULL}, /* the control: must bake (checked below) */
        {"nan_key.x", MUST_FAIL, "NaN"},
        {"inf_key.x", MUST_FAIL, "infinite"},
        {"nan_position.x", MUST_FAIL, "NaN"},
        {"zero_quat.x", MAY_SUCCEED, NULL},
        {"zero_weights.x", MAY_SUCCEED, NULL},
        {"no_faces.x", MUST_FAIL, "no mesh of the file has faces"},
        {"valid_tiny.bvh", MAY_SUCCEED, NULL},
        {"short_frame.bvh", MUST_FAIL, NULL},
        {"bad_channel_count.bvh", MUST_FAIL, NULL},
        {"nan_motion.bvh", MUST_FAIL, NULL},
        {"inf_motion.bvh", MUST_FAIL, NULL},
        {"huge_frame_count.bvh", MUST_FAIL, "'Frames: 300000000' but holds 3 frames"},
        {"truncated_ascii.fbx", MUST_FAIL, NULL},
    };
    size_t i;
    char path[1024];
    int has_map = 0;

    printf("tests/malformed/\n");
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        snprintf(path, sizeof path, "%s/%s", dir, cases[i].file);
        bake(cases[i].file, cases[i].expect, path, cases[i].must_say);
        if (strncmp(cases[i].file, "valid_tiny", 10) == 0) {
            size_t size = 0;
            char *now = spawn_slurp(g_out, &size);
            CHECK(now && (size != g_previous_size || memcmp(now, g_previous, size) != 0),
                  "the control case %s did not bake, so the cases made from it prove nothing",
                  cases[i].file);
            free(now);
        }
    }

    /* Maps: only if this skelconv has --map. */
    {
        char *argv[3] = {unconst(g_skelconv), (char *)"--help", NULL};
        spawn_result r = spawn_run_timeout(argv, TIMEOUT_S);
        has_map = strstr(r.out, "--map") != NULL;
        spawn_result_free(&r);
    }
    if (!has_map) {
        printf("  note: this skelconv has no --map option; map cases skipped\n");
        return;
    }
    {
        static const char *const maps[] = {"not_json.json", "truncated.json"};
        char anim[1024];
        snprintf(anim, sizeof anim, "%s/valid_tiny.bvh", dir);
        for (i = 0; i < sizeof maps / sizeof maps[0]; ++i) {
            char what[96];
            const char *args[] = {sample_x, "--anim", anim, "--map", path, NULL};
            snprintf(path, sizeof path, "%s/%s", dir, maps[i]);
            snprintf(what, sizeof what, "--map %s", maps[i]);
            run_case(what, MUST_FAIL, path, NULL, 1, args);
        }
        {
            const char *args[] = {sample_x, "--anim", anim, "--map", g_work, NULL};
            run_case("--map a directory", MUST_FAIL, g_work, NULL, 1, args);
        }
        {
            char empty[1024];
            const char *args[] = {sample_x, "--anim", anim, "--map", empty, NULL};
            work_path(empty, sizeof empty, "empty.json");
            write_bytes(empty, "", 0);
            run_case("--map an empty file", MUST_FAIL, empty, NULL, 1, args);
        }
    }
}

/* --suggest-map with every corpus file as the motion (on the sample) and
 * as the model (under the sample's walk): never a crash, exit 0 or 1, and
 * on failure the existing -o file untouched and no temporary left. */
static void test_suggest_map(const char *dir, const char *sample_x, const char *sample_bvh)
{
    /* The files that import reach the matcher; one of each kind of import
     * failure shows the error is still the importer's. (huge_frame_count.bvh
     * is left out: under the sanitizers assimp takes most of the timeout
     * to reach its end, and the bake cases above already run it.) */
    static const char *const files[] = {"valid_tiny.x",   "zero_quat.x",        "zero_weights.x",
                                        "valid_tiny.bvh", "nan_motion.bvh",     "short_frame.bvh",
                                        "no_faces.x",     "truncated_ascii.fbx"};
    static const char previous[] = "{\"version\": 1}\n";
    char map[512];
    work_path(map, sizeof map, "suggested.json");
    printf("--suggest-map on tests/malformed/\n");
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        for (int as_model = 0; as_model < 2; ++as_model) {
            char *argv[8] = {unconst(g_skelconv),
                             (char *)"--suggest-map",
                             unconst(as_model ? path : sample_x),
                             unconst(as_model ? sample_bvh : path),
                             (char *)"-o",
                             map,
                             NULL};
            char how[96], line[400];
            write_bytes(map, previous, sizeof previous - 1);
            spawn_result r = spawn_run_timeout(argv, TIMEOUT_S);
            printf("  %-30s as %-6s -> %s: %s\n", files[i], as_model ? "model" : "motion",
                   spawn_describe(&r, how, sizeof how),
                   spawn_first_line(r.status == 0 ? r.out : r.err, line, sizeof line));
            CHECK(!r.timed_out && r.signal == 0, "%s", how);
            CHECK(r.status == 0 || r.status == 1, "exit %d", r.status);
            size_t size = 0;
            char *now = spawn_slurp(map, &size);
            if (r.status == 1) {
                CHECK(strncmp(r.err, "skelconv: error: ", 17) == 0, "an error line: %s", r.err);
                CHECK(now && size == sizeof previous - 1 && memcmp(now, previous, size) == 0,
                      "the existing map file was changed");
            } else {
                CHECK(now && size > 2 && now[0] == '{', "a map was written");
            }
            free(now);
            CHECK(spawn_count_entries(g_work, ".tmp-") == 0, "a temporary file was left");
            spawn_result_free(&r);
        }
    }
}

/* ---- packs given to --dump ------------------------------------------------ */

static void test_dump(const char *baked)
{
    size_t size = 0;
    uint8_t *pack = (uint8_t *)spawn_slurp(baked, &size);
    char path[1024], expect_text[128];
    skp_file_header h;

    printf("packs given to --dump\n");
    CHECK(pack != NULL && size > sizeof h, "cannot read %s", baked);
    if (!pack || size <= sizeof h) {
        free(pack);
        return;
    }
    work_path(path, sizeof path, "newer_major.pack");
    memcpy(&h, pack, sizeof h);
    h.version_major = SKP_VERSION_MAJOR + 1;
    h.version_minor = 4;
    memcpy(pack, &h, sizeof h);
    tpb_fix_table_checksum(pack);
    write_bytes(path, pack, size);
    snprintf(expect_text, sizeof expect_text, "file is format %u.4, this reader is %u.%u",
             SKP_VERSION_MAJOR + 1, SKP_VERSION_MAJOR, SKP_VERSION_MINOR);
    {
        const char *args[] = {"--dump", path, NULL};
        run_case("--dump a pack of major version 2", MUST_FAIL, path, expect_text, 0, args);
    }
    {
        const char *args[] = {"--dump", path, "--json", NULL};
        run_case("--dump --json of major version 2", MUST_FAIL, path, "too new", 0, args);
    }
    free(pack);

    /* A newer minor version that uses a field this reader requires to be
     * 0 (a translation's width shift for a fourth component): refused, and
     * the message says the file is newer than the reader. */
    {
        static const tpb_joint_desc joints[1] = {{"root", -1, {0, 0, 0}, {0, 0, 0, 1}, {1, 1, 1}}};
        static float t[9][3];
        const tpb_track_desc track = {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &t[0][0], 0, 0,
                                      0};
        const tpb_clip_desc clip = {"move", 8.0f / 30.0f, 30.0f, 9, 0, 0, &track,
                                    1,      1.0f / 1024,  3,     0};
        tpb_pack q;
        size_t qsize = 0;
        for (int f = 0; f < 9; ++f)
            t[f][0] = 0.1f * (float)f;
        tpb_make_clips(&q, joints, 1, &clip, 1);
        q.version_minor = SKP_VERSION_MINOR + 1;
        *(uint8_t *)tpb_at(&q, SKP_TAG_CLIPS,
                           16 + sizeof(skp_clip) + offsetof(skp_track, shifts) + 1) = 0x10;
        uint8_t *file = tpb_assemble(&q, &qsize);
        work_path(path, sizeof path, "newer_minor.pack");
        write_bytes(path, file, qsize);
        snprintf(expect_text, sizeof expect_text,
                 "file is format %u.%u, this reader is %u.%u (a newer skelconv", SKP_VERSION_MAJOR,
                 SKP_VERSION_MINOR + 1, SKP_VERSION_MAJOR, SKP_VERSION_MINOR);
        const char *args[] = {"--dump", path, NULL};
        run_case("--dump a newer minor's pack using a new field", MUST_FAIL, path, expect_text, 0,
                 args);
        free(file);
        tpb_pack_free(&q);
    }
    pack = (uint8_t *)spawn_slurp(baked, &size);

    work_path(path, sizeof path, "half.pack");
    write_bytes(path, pack, size / 2);
    {
        const char *args[] = {"--dump", path, NULL};
        run_case("--dump half a pack", MUST_FAIL, path, "ends before", 0, args);
    }
    pack[size / 2] ^= 0x40;
    work_path(path, sizeof path, "flipped.pack");
    write_bytes(path, pack, size);
    {
        const char *args[] = {"--dump", path, "--pose", "wave@0.5", NULL};
        run_case("--dump --pose of a pack with a flipped bit", MUST_FAIL, path, "checksum", 0,
                 args);
    }
    {
        const char *args[] = {"--dump", g_work, NULL};
        run_case("--dump a directory", MUST_FAIL, g_work, "directory", 0, args);
    }
    free(pack);
}

int main(int argc, char **argv)
{
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    char baked[512], sample_x[512], sample_bvh[512], malformed[512];
    const char *tmp = getenv("TMPDIR");

    setvbuf(stdout, NULL, _IONBF, 0);
    if (argc < 2 || !src) {
        printf("usage: SKELCONV_SOURCE_DIR=TREE test_malformed SKELCONV\n");
        return 1;
    }
    g_skelconv = argv[1];
    snprintf(baked, sizeof baked, "%s/baked/sample.pack", src);
    snprintf(sample_x, sizeof sample_x, "%s/assets/sample/sample.x", src);
    snprintf(sample_bvh, sizeof sample_bvh, "%s/assets/sample/sample_walk.bvh", src);
    snprintf(malformed, sizeof malformed, "%s/tests/malformed", src);
    snprintf(g_work, sizeof g_work, "%s/skc-malformed-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(g_work)) {
        perror("mkdtemp");
        return 1;
    }
    snprintf(g_out, sizeof g_out, "%s/out.pack", g_work);
    /* The "existing output" every failed bake must leave alone: a real pack. */
    g_previous = (uint8_t *)spawn_slurp(baked, &g_previous_size);
    if (!g_previous) {
        printf("cannot read %s\n", baked);
        return 1;
    }

    test_nothing_to_read();
    test_truncated(sample_x, "x");
    test_truncated(sample_bvh, "bvh");
    {
        char fbx[1024];
        snprintf(fbx, sizeof fbx, "%s/truncated_ascii.fbx", malformed);
        test_truncated(fbx, "fbx");
    }
    test_too_many_joints();
    test_claims();
    test_corpus(malformed, sample_x);
    test_suggest_map(malformed, sample_x, sample_bvh);
    test_dump(baked);

    free(g_previous);
    spawn_remove_tree(g_work);
    return tc_summary("test_malformed");
}
