/*
 * test_cli.c - the skelconv command line, run as a separate process.
 *
 * usage: test_cli PATH/TO/skelconv
 *
 * Failure cases check the exit status, the "skelconv: error: FILE: ..."
 * format and that no output (and no temporary file) is left behind. The
 * success cases bake a small BVH the test writes itself, plus the project's
 * sample character from assets/sample/ when it is there, and read the
 * dumps back: text, --json (parsed with cJSON) and --pose; --suggest-map
 * on the sample (its map, report and bake).
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "skc_pipeline.h"
#include "skelpack.h"
#include "skr.h"
#include "test_check.h"
#include "test_spawn.h"

static const char *exe;
static char dir[] = "/tmp/skc-test-cli-XXXXXX";

/* Run skelconv with the NULL-terminated arguments. */
static spawn_result run(const char *first, ...)
{
    const char *list[32];
    int n = 0;
    va_list args;
    va_start(args, first);
    for (const char *a = first; a && n < 31; a = va_arg(args, const char *)) {
        list[n++] = a;
    }
    va_end(args);
    list[n] = NULL;
    return spawn_run_list(exe, list);
}

static char *path_in(const char *name)
{
    static char buf[8][512];
    static int next = 0;
    char *p = buf[next++ % 8];
    snprintf(p, 512, "%s/%s", dir, name);
    return p;
}

/* Nothing named out*.pack and no temporary file may exist in the dir. */
static void check_nothing_left(const char *what)
{
    CHECK(spawn_count_entries(dir, ".tmp-") == 0, "%s: a temporary file was left", what);
    CHECK(!spawn_exists(path_in("out.pack")), "%s: out.pack was created", what);
}

/* A failure: the exit status, and stderr's first line begins with
 * "skelconv: error: " + file + ": " (file NULL: a usage error) and holds
 * needle. */
static void expect_error(const char *what, spawn_result *r, int status, const char *file,
                         const char *needle)
{
    char prefix[1024];
    if (file) {
        snprintf(prefix, sizeof(prefix), "skelconv: error: %s: ", file);
    } else {
        snprintf(prefix, sizeof(prefix), "skelconv: error: ");
    }
    CHECK(r->status == status, "%s: exit %d, expected %d (stderr: %s)", what, r->status, status,
          r->err);
    CHECK(strncmp(r->err, prefix, strlen(prefix)) == 0, "%s: stderr '%s' should start '%s'", what,
          r->err, prefix);
    if (needle) {
        CHECK(strstr(r->err, needle) != NULL, "%s: stderr '%s' should mention '%s'", what, r->err,
              needle);
    }
    if (status == 2) {
        CHECK(strstr(r->err, "--help") != NULL, "%s: usage errors point to --help", what);
    }
    CHECK(r->out[0] == '\0', "%s: nothing on stdout, got '%s'", what, r->out);
    char *nl = strchr(r->err, '\n');
    printf("%-34s exit %d: %.*s\n", what, r->status, nl ? (int)(nl - r->err) : 200, r->err);
}

static const char tiny_bvh[] =
    "HIERARCHY\n"
    "ROOT hips\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT spine\n"
    "  {\n"
    "    OFFSET 0 10 0\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    JOINT head\n"
    "    {\n"
    "      OFFSET 0 5 0\n"
    "      CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "      End Site\n"
    "      {\n"
    "        OFFSET 0 3 0\n"
    "      }\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 5\n"
    "Frame Time: 0.1\n"
    "0 0 0 0 0 0 0 0 0 0 0 0\n"
    "0 0 1 10 0 0 5 0 0 0 0 0\n"
    "0 0 2 20 0 0 10 0 0 0 5 0\n"
    "0 0 3 30 0 0 15 0 0 0 10 0\n"
    "0 0 4 40 0 0 20 0 0 0 15 0\n";

/* ---- failures ---------------------------------------------------------------- */

static void test_usage(void)
{
    const char *in = path_in("tiny.bvh");
    const char *out = path_in("out.pack");
    spawn_result r;

    r = run(NULL);
    expect_error("no arguments", &r, 2, NULL, "no input");
    spawn_result_free(&r);

    r = run(in, "--bogus", "-o", out, NULL);
    expect_error("unknown flag", &r, 2, NULL, "'--bogus'");
    spawn_result_free(&r);
    check_nothing_left("unknown flag");

    r = run(in, "-x", "-o", out, NULL);
    expect_error("unknown short flag", &r, 2, NULL, "'-x'");
    spawn_result_free(&r);

    r = run(in, NULL);
    expect_error("missing -o", &r, 2, NULL, "-o");
    spawn_result_free(&r);
    check_nothing_left("missing -o");

    r = run(in, "-o", NULL);
    expect_error("-o without a value", &r, 2, NULL, "needs an argument");
    spawn_result_free(&r);

    r = run(in, in, "-o", out, NULL);
    expect_error("two inputs", &r, 2, NULL, "more than one input");
    spawn_result_free(&r);

    static const char *const bad_rates[] = {"abc", "0", "-30",   "nan", "inf",
                                            "30x", "",  "1e400", "5000"};
    for (size_t i = 0; i < sizeof(bad_rates) / sizeof(bad_rates[0]); ++i) {
        char what[64];
        snprintf(what, sizeof(what), "--rate '%s'", bad_rates[i]);
        r = run(in, "-o", out, "--rate", bad_rates[i], NULL);
        expect_error(what, &r, 2, NULL, "--rate");
        spawn_result_free(&r);
        check_nothing_left(what);
    }
    r = run(in, "-o", out, "--rate", NULL);
    expect_error("--rate without a value", &r, 2, NULL, "needs an argument");
    spawn_result_free(&r);
    r = run(in, "-o", out, "--ticks-per-second", "fast", NULL);
    expect_error("bad --ticks-per-second", &r, 2, NULL, "--ticks-per-second");
    spawn_result_free(&r);
    check_nothing_left("bad --ticks-per-second");
    static const char *const bad_sizes[] = {"abc", "0", "1", "15M", "4X", "-1G", "", "4 G"};
    for (size_t i = 0; i < sizeof(bad_sizes) / sizeof(bad_sizes[0]); ++i) {
        char what[64];
        snprintf(what, sizeof(what), "--max-memory '%s'", bad_sizes[i]);
        r = run(in, "-o", out, "--max-memory", bad_sizes[i], NULL);
        expect_error(what, &r, 2, NULL, "--max-memory");
        spawn_result_free(&r);
        check_nothing_left(what);
    }
    r = run(in, "-o", out, "--strict=yes", NULL);
    expect_error("--strict=yes", &r, 2, NULL, "takes no argument");
    spawn_result_free(&r);
    r = run("--json", NULL);
    expect_error("--json without --dump", &r, 2, NULL, "--dump");
    spawn_result_free(&r);
    r = run("--dump", NULL);
    expect_error("--dump without a pack", &r, 2, NULL, "needs a pack");
    spawn_result_free(&r);
    r = run("--dump", "--json", NULL);
    expect_error("--dump --json without a pack", &r, 2, NULL, "needs a pack");
    spawn_result_free(&r);
    r = run("--dump", out, out, NULL);
    expect_error("--dump of two packs", &r, 2, NULL, "takes one pack");
    spawn_result_free(&r);
    r = run("--dump", out, "--depfile", out, NULL);
    expect_error("--dump with --depfile", &r, 2, NULL, "--dump");
    spawn_result_free(&r);
    r = run("--dump", out, "-o", out, NULL);
    expect_error("--dump with -o", &r, 2, NULL, "--dump");
    spawn_result_free(&r);
}

static void test_help_version(void)
{
    spawn_result r = run("--help", NULL);
    CHECK(r.status == 0, "--help exit %d", r.status);
    static const char *const flags[] = {"-o, --output",
                                        "--rate",
                                        "--ticks-per-second",
                                        "--strict",
                                        "--quiet",
                                        "--verbose",
                                        "--dump",
                                        "--json",
                                        "--pose",
                                        "--help",
                                        "--version",
                                        "usage: skelconv",
                                        "--max-memory SIZE",
                                        "--up AXIS"};
    for (size_t i = 0; i < sizeof(flags) / sizeof(flags[0]); ++i) {
        CHECK(strstr(r.out, flags[i]) != NULL, "--help mentions %s", flags[i]);
    }
    CHECK(r.err[0] == '\0', "--help writes nothing to stderr");
    spawn_result_free(&r);

    r = run("--version", NULL);
    char want[128];
    snprintf(want, sizeof(want), "skelconv %s (pack format %d.%d)\n", SKC_VERSION,
             SKP_VERSION_MAJOR, SKP_VERSION_MINOR);
    CHECK(r.status == 0 && strcmp(r.out, want) == 0, "--version printed '%s'", r.out);
    spawn_result_free(&r);
    printf("--help and --version: exit 0, every flag listed, version '%.*s'\n",
           (int)strlen(want) - 1, want);
}

static void test_bad_inputs(void)
{
    const char *out = path_in("out.pack");
    spawn_result r;

    const char *missing = path_in("no-such-file.x");
    r = run(missing, "-o", out, NULL);
    expect_error("missing input", &r, 1, missing, NULL);
    spawn_result_free(&r);
    check_nothing_left("missing input");

    const char *sub = path_in("subdir.x");
    mkdir(sub, 0755);
    r = run(sub, "-o", out, NULL);
    expect_error("input is a directory", &r, 1, sub, "director");
    spawn_result_free(&r);
    check_nothing_left("input is a directory");

    const char *empty = path_in("empty.x");
    spawn_write_file(empty, "", 0);
    r = run(empty, "-o", out, NULL);
    expect_error("empty input", &r, 1, empty, NULL);
    spawn_result_free(&r);
    check_nothing_left("empty input");

    const char *garbage = path_in("garbage.x");
    unsigned char junk[4096];
    for (size_t i = 0; i < sizeof(junk); ++i) {
        junk[i] = (unsigned char)((i * 2654435761u) >> 13);
    }
    spawn_write_file(garbage, junk, sizeof(junk));
    r = run(garbage, "-o", out, NULL);
    expect_error("garbage .x", &r, 1, garbage, NULL);
    spawn_result_free(&r);
    check_nothing_left("garbage .x");

    /* A failed bake leaves an existing output exactly as it was. */
    const char *keep = path_in("keep.pack");
    spawn_write_file(keep, "previous pack", 13);
    r = run(garbage, "-o", keep, NULL);
    expect_error("failed bake over a file", &r, 1, garbage, NULL);
    spawn_result_free(&r);
    size_t size = 0;
    char *text = spawn_slurp(keep, &size);
    CHECK(text && size == 13 && memcmp(text, "previous pack", 13) == 0,
          "existing output untouched after a failed bake");
    free(text);
    CHECK(spawn_count_entries(dir, ".tmp-") == 0, "no temporary file after failed bake");

    /* Output into a directory that does not exist names the output path and
     * the directory. */
    const char *nodir = path_in("missing-dir/out.pack");
    r = run(path_in("tiny.bvh"), "-o", nodir, NULL);
    expect_error("output directory missing", &r, 1, nodir, "does not exist");
    spawn_result_free(&r);
    CHECK(!spawn_exists(path_in("missing-dir")), "output directory not created");

    /* Baking onto the input itself is refused and the input survives. */
    const char *in = path_in("tiny.bvh");
    r = run(in, "-o", in, NULL);
    expect_error("output is the input", &r, 1, in, "input");
    spawn_result_free(&r);
    text = spawn_slurp(in, &size);
    CHECK(text && size == strlen(tiny_bvh) && memcmp(text, tiny_bvh, size) == 0, "input untouched");
    free(text);
}

/* ---- success, and reading the pack back ------------------------------------- */

static cJSON *parse_json(const char *what, const char *text)
{
    cJSON *doc = cJSON_Parse(text);
    CHECK(doc != NULL, "%s: stdout is not JSON: %.200s", what, text);
    return doc;
}

/* The first "1 <plural>" in text ("1 meshes", "max 1 influences"), or
 * NULL: a count of one takes the singular. A plural is a word of 3 letters
 * or more ending in 's' ("1 s" is seconds). */
static const char *one_with_plural(const char *text)
{
    for (const char *p = text; (p = strstr(p, " 1 ")) != NULL; ++p) {
        const char *w = p + 3;
        size_t n = 0;
        while (w[n] >= 'a' && w[n] <= 'z') {
            ++n;
        }
        if (n >= 3 && w[n - 1] == 's') {
            return p + 1;
        }
    }
    return NULL;
}

static void check_dumps(const char *what, const char *pack_path)
{
    skr_pack *pack = NULL;
    skr_result res = skr_pack_load_file(pack_path, NULL, &pack);
    CHECK(res == SKR_OK, "%s: runtime load: %s", what, skr_result_str(res));
    if (res != SKR_OK) {
        return;
    }

    spawn_result r = run("--dump", pack_path, NULL);
    CHECK(r.status == 0, "%s: --dump exit %d: %s", what, r.status, r.err);
    char line[128];
    snprintf(line, sizeof(line), "skeleton: %u joint%s\n", pack->joint_count,
             pack->joint_count == 1 ? "" : "s");
    CHECK(strstr(r.out, line) != NULL, "%s: text dump has '%s'", what, line);
    snprintf(line, sizeof(line), "clips: %u\n", pack->clip_count);
    CHECK(strstr(r.out, line) != NULL, "%s: text dump has '%s'", what, line);
    snprintf(line, sizeof(line), "format: %d.%d", SKP_VERSION_MAJOR, SKP_VERSION_MINOR);
    CHECK(strstr(r.out, line) != NULL && strstr(r.out, "SKEL") != NULL &&
              strstr(r.out, "STRS") != NULL,
          "%s: text dump has format and sections", what);
    for (uint32_t i = 0; i < pack->joint_count; ++i) {
        snprintf(line, sizeof(line), "%s [%u]\n", pack->joints[i].name, i);
        CHECK(strstr(r.out, line) != NULL, "%s: tree lists '%s'", what, line);
    }
    CHECK(strstr(r.out, "converter = skelconv " SKC_VERSION) != NULL, "%s: meta converter", what);
    const char *plural = one_with_plural(r.out);
    CHECK(plural == NULL, "%s: text dump says '%.24s'", what, plural ? plural : "");
    spawn_result_free(&r);

    r = run("--dump", pack_path, "--json", NULL);
    CHECK(r.status == 0, "%s: --json exit %d", what, r.status);
    /* Options in any order, as compilers take them: the same document. */
    char eq[600];
    snprintf(eq, sizeof(eq), "--dump=%s", pack_path);
    const char *const orders[][4] = {{"--dump", "--json", pack_path, NULL},
                                     {"--json", "--dump", pack_path, NULL},
                                     {"--json", pack_path, "--dump", NULL},
                                     {eq, "--json", NULL, NULL}};
    for (size_t i = 0; i < sizeof(orders) / sizeof(orders[0]); ++i) {
        spawn_result o = run(orders[i][0], orders[i][1], orders[i][2], orders[i][3], NULL);
        CHECK(o.status == 0 && strcmp(o.out, r.out) == 0,
              "%s: skelconv %s %s %s gives the same JSON (exit %d): %s", what, orders[i][0],
              orders[i][1], orders[i][2] ? orders[i][2] : "", o.status, o.err);
        spawn_result_free(&o);
    }
    cJSON *doc = parse_json(what, r.out);
    if (doc) {
        cJSON *joints = cJSON_GetObjectItemCaseSensitive(doc, "joints");
        cJSON *clips = cJSON_GetObjectItemCaseSensitive(doc, "clips");
        cJSON *sections = cJSON_GetObjectItemCaseSensitive(doc, "sections");
        CHECK(cJSON_GetArraySize(joints) == (int)pack->joint_count, "%s: JSON joint count %d", what,
              cJSON_GetArraySize(joints));
        CHECK(cJSON_GetArraySize(clips) == (int)pack->clip_count, "%s: JSON clip count", what);
        CHECK(cJSON_GetArraySize(sections) == (int)pack->section_count, "%s: JSON sections", what);
        for (uint32_t i = 0; i < pack->clip_count; ++i) {
            cJSON *name =
                cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(clips, (int)i), "name");
            CHECK(cJSON_IsString(name) && strcmp(name->valuestring, pack->clips[i].name) == 0,
                  "%s: JSON clip %u name", what, i);
        }
        int found_source = 0;
        cJSON *meta = cJSON_GetObjectItemCaseSensitive(doc, "meta");
        cJSON *item;
        cJSON_ArrayForEach(item, meta)
        {
            cJSON *k = cJSON_GetObjectItemCaseSensitive(item, "key");
            found_source |= cJSON_IsString(k) && strcmp(k->valuestring, "source") == 0;
        }
        CHECK(found_source, "%s: meta has a source", what);
        cJSON_Delete(doc);
    }
    spawn_result_free(&r);

    for (uint32_t c = 0; c < pack->clip_count && c < 2; ++c) {
        char pose[512];
        double t = pack->clips[c].duration * 0.5;
        snprintf(pose, sizeof(pose), "%s@%g", pack->clips[c].name, t);
        r = run("--dump", pack_path, "--pose", pose, NULL);
        CHECK(r.status == 0, "%s: --pose %s exit %d: %s", what, pose, r.status, r.err);
        doc = parse_json(what, r.out);
        if (doc) {
            cJSON *clip = cJSON_GetObjectItemCaseSensitive(doc, "clip");
            cJSON *joints = cJSON_GetObjectItemCaseSensitive(doc, "joints");
            CHECK(cJSON_IsString(clip) && strcmp(clip->valuestring, pack->clips[c].name) == 0,
                  "%s: pose clip name", what);
            CHECK(cJSON_GetArraySize(joints) == (int)pack->joint_count, "%s: pose joint count",
                  what);
            int finite = 1, unit = 1, named = 1;
            int i = 0;
            cJSON *j;
            cJSON_ArrayForEach(j, joints)
            {
                cJSON *pos = cJSON_GetObjectItemCaseSensitive(j, "position");
                cJSON *rot = cJSON_GetObjectItemCaseSensitive(j, "rotation");
                cJSON *name = cJSON_GetObjectItemCaseSensitive(j, "name");
                named &= cJSON_IsString(name) && i < (int)pack->joint_count &&
                         strcmp(name->valuestring, pack->joints[i].name) == 0;
                finite &= cJSON_GetArraySize(pos) == 3 && cJSON_GetArraySize(rot) == 4;
                double len = 0.0;
                for (int k = 0; k < 3; ++k) {
                    finite &= isfinite(cJSON_GetNumberValue(cJSON_GetArrayItem(pos, k)));
                }
                for (int k = 0; k < 4; ++k) {
                    double q = cJSON_GetNumberValue(cJSON_GetArrayItem(rot, k));
                    finite &= isfinite(q);
                    len += q * q;
                }
                unit &= fabs(sqrt(len) - 1.0) < 1e-3;
                ++i;
            }
            CHECK(finite, "%s: pose values finite", what);
            CHECK(unit, "%s: pose rotations unit length", what);
            CHECK(named, "%s: pose joints named in pack order", what);
            cJSON_Delete(doc);
        }
        spawn_result_free(&r);
        printf("%s: --pose %s: %u joints, finite\n", what, pose, pack->joint_count);
    }

    /* Unknown clip: an error listing the clips there are. */
    r = run("--dump", pack_path, "--pose", "no-such-clip@0", NULL);
    expect_error("--pose unknown clip", &r, 1, pack_path, "no-such-clip");
    if (pack->clip_count) {
        CHECK(strstr(r.err, pack->clips[0].name) != NULL, "unknown clip lists '%s'",
              pack->clips[0].name);
    }
    spawn_result_free(&r);
    r = run("--dump", pack_path, "--pose", "walk", NULL);
    expect_error("--pose without @", &r, 2, NULL, "CLIP@SECONDS");
    spawn_result_free(&r);
    r = run("--dump", pack_path, "--pose", "walk@soon", NULL);
    expect_error("--pose bad seconds", &r, 2, NULL, "soon");
    spawn_result_free(&r);

    skr_pack_free(pack);
}

/* Damaged packs: the message names the file and the runtime's reason. */
static void check_damaged(const char *pack_path)
{
    size_t size = 0;
    char *bytes = spawn_slurp(pack_path, &size);
    CHECK(bytes && size > 64, "read back %s", pack_path);
    if (!bytes || size <= 64) {
        free(bytes);
        return;
    }
    struct {
        const char *what;
        size_t keep; /* bytes to keep */
        size_t flip; /* byte to flip, or SIZE_MAX */
    } cases[] = {
        {"truncated pack", size / 2, SIZE_MAX},
        {"header only", 32, SIZE_MAX},
        {"corrupt byte", size, size - size / 3},
        {"bad magic", size, 1},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        char *copy = malloc(size);
        memcpy(copy, bytes, size);
        if (cases[i].flip != SIZE_MAX) {
            copy[cases[i].flip] ^= 0x5A;
        }
        skr_pack *p = NULL;
        skr_result res = skr_pack_load_memory(copy, cases[i].keep, NULL, &p);
        CHECK(res != SKR_OK, "%s: the runtime refuses it", cases[i].what);
        skr_pack_free(p);
        const char *damaged = path_in("damaged.pack");
        spawn_write_file(damaged, copy, cases[i].keep);
        spawn_result r = run("--dump", damaged, NULL);
        expect_error(cases[i].what, &r, 1, damaged, skr_result_str(res));
        spawn_result_free(&r);
        r = run("--dump", damaged, "--json", NULL);
        CHECK(r.status == 1 && r.out[0] == '\0', "%s --json: exit 1, no output", cases[i].what);
        spawn_result_free(&r);
        free(copy);
    }
    free(bytes);

    spawn_result r = run("--dump", path_in("tiny.bvh"), NULL);
    expect_error("--dump of a non-pack", &r, 1, path_in("tiny.bvh"),
                 skr_result_str(SKR_ERR_BAD_MAGIC));
    spawn_result_free(&r);
    r = run("--dump", path_in("nothing.pack"), NULL);
    expect_error("--dump of a missing file", &r, 1, path_in("nothing.pack"), NULL);
    spawn_result_free(&r);
}

/* A copy of the pack at src with one more section, tag XTRA, that this
 * reader does not know: offsets move, checksums are recomputed. */
static int add_unknown_section(const char *src, const char *dst)
{
    size_t size = 0;
    uint8_t *in = (uint8_t *)spawn_slurp(src, &size);
    if (!in || size < sizeof(skp_file_header)) {
        free(in);
        return -1;
    }
    skp_file_header h;
    memcpy(&h, in, sizeof(h));
    uint32_t n = h.section_count;
    skp_section_entry entries[SKP_MAX_SECTIONS + 1];
    memcpy(entries, in + sizeof(h), n * sizeof(entries[0]));
    static const char extra[] = "future data";
    size_t table_end = sizeof(h) + (n + 1) * sizeof(entries[0]);
    size_t at = (table_end + 15) / 16 * 16;
    size_t total = at;
    for (uint32_t i = 0; i < n; ++i) {
        total += (entries[i].stored_size + 15) / 16 * 16;
    }
    total += (sizeof(extra) + 15) / 16 * 16;
    uint8_t *out = calloc(1, total);
    for (uint32_t i = 0; i < n; ++i) {
        memcpy(out + at, in + entries[i].offset, entries[i].stored_size);
        entries[i].offset = at;
        at += (entries[i].stored_size + 15) / 16 * 16;
    }
    memset(&entries[n], 0, sizeof(entries[n]));
    entries[n].tag = SKP_TAG('X', 'T', 'R', 'A');
    entries[n].encoding = SKP_ENCODING_RAW;
    entries[n].offset = at;
    entries[n].stored_size = entries[n].raw_size = sizeof(extra);
    entries[n].checksum = skr_crc32(0, extra, sizeof(extra));
    memcpy(out + at, extra, sizeof(extra));
    h.section_count = n + 1;
    h.file_size = total;
    h.table_checksum = 0;
    memcpy(out, &h, sizeof(h));
    memcpy(out + sizeof(h), entries, (n + 1) * sizeof(entries[0]));
    h.table_checksum = skr_crc32(0, out, table_end);
    memcpy(out, &h, sizeof(h));
    int rc = spawn_write_file(dst, out, total);
    free(in);
    free(out);
    return rc;
}

static void check_unknown_section(const char *pack_path)
{
    const char *extended = path_in("extended.pack");
    CHECK(add_unknown_section(pack_path, extended) == 0, "write a pack with an extra section");
    spawn_result r = run("--dump", extended, NULL);
    CHECK(r.status == 0, "unknown section: --dump exit %d: %s", r.status, r.err);
    const char *line = strstr(r.out, "XTRA");
    char *nl = line ? strchr(line, '\n') : NULL;
    CHECK(line && nl && strstr(line, "(unknown, skipped)") != NULL &&
              strstr(line, "(unknown, skipped)") < nl,
          "the XTRA line is marked unknown: %s", r.out);
    spawn_result_free(&r);
    r = run("--dump", extended, "--json", NULL);
    cJSON *doc = cJSON_Parse(r.out);
    int marked = 0;
    cJSON *sec;
    cJSON *sections = cJSON_GetObjectItemCaseSensitive(doc, "sections");
    cJSON_ArrayForEach(sec, sections)
    {
        cJSON *tag = cJSON_GetObjectItemCaseSensitive(sec, "tag");
        if (cJSON_IsString(tag) && strcmp(tag->valuestring, "XTRA") == 0) {
            marked = cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(sec, "known"));
        }
    }
    CHECK(marked, "JSON marks XTRA known: false");
    cJSON_Delete(doc);
    spawn_result_free(&r);
    unlink(extended);
    printf("unknown section XTRA: loaded, listed and marked unknown in text and JSON\n");
}

/* Counts of one in the summary and the dump: tiny.bvh cut to one frame
 * bakes to one clip of one frame, no mesh, no texture. */
static void test_singular(void)
{
    const char *motion = strstr(tiny_bvh, "MOTION\n");
    char text[sizeof(tiny_bvh) + 64];
    snprintf(text, sizeof(text), "%.*sMOTION\nFrames: 1\nFrame Time: 0.1\n%s\n",
             (int)(motion - tiny_bvh), tiny_bvh, "0 0 0 0 0 0 0 0 0 0 0 0");
    const char *in = path_in("one.bvh"), *out = path_in("one.pack");
    CHECK(spawn_write_file(in, text, strlen(text)) == 0, "cannot write %s", in);
    spawn_result r = run(in, "-o", out, NULL);
    CHECK(r.status == 0 && strstr(r.out, ": 3 joints, 0 meshes, 0 textures, 1 clip, "),
          "one frame: summary '%s' (%s)", r.out, r.err);
    spawn_result_free(&r);
    r = run("--dump", out, NULL);
    const char *plural = one_with_plural(r.out);
    /* Its one frame is the bind pose, so every track went. */
    CHECK(r.status == 0 &&
              strstr(r.out, ", 1 frame, 0 quantized, 0 float, 0 constant tracks, 0 bytes, ") &&
              plural == NULL,
          "one frame: the dump's clip line (%s)", plural ? plural : r.out);
    spawn_result_free(&r);
    unlink(in);
    unlink(out);
    printf("one frame: \"1 clip\" in the summary, \"1 frame\" in the dump\n");
}

static void test_bake(const char *what, const char *input)
{
    const char *out = path_in("baked.pack");
    unlink(out);
    spawn_result r = run(input, "-o", out, NULL);
    CHECK(r.status == 0, "%s: bake exit %d: %s", what, r.status, r.err);
    /* The summary, word for word, from the pack it describes: singular for
     * one ("1 mesh, 1 clip"), plural otherwise. */
    char summary[1024] = "";
    skr_pack *pack = NULL;
    struct stat st;
    if (skr_pack_load_file(out, NULL, &pack) == SKR_OK && stat(out, &st) == 0) {
        snprintf(summary, sizeof(summary),
                 "skelconv: wrote %s: %u joint%s, %u mesh%s, %u texture%s, %u clip%s, %lld "
                 "bytes\n",
                 out, pack->joint_count, pack->joint_count == 1 ? "" : "s", pack->mesh_count,
                 pack->mesh_count == 1 ? "" : "es", pack->texture_count,
                 pack->texture_count == 1 ? "" : "s", pack->clip_count,
                 pack->clip_count == 1 ? "" : "s", (long long)st.st_size);
    }
    skr_pack_free(pack);
    CHECK(summary[0] && strcmp(r.out, summary) == 0, "%s: one-line summary '%s', got '%s'", what,
          summary, r.out);
    CHECK(spawn_count_entries(dir, ".tmp-") == 0, "%s: no temporary file", what);
    printf("%s: %s", what, r.out);
    spawn_result_free(&r);

    /* Same input, same bytes; --quiet prints nothing; options land in meta. */
    size_t size1 = 0, size2 = 0;
    char *first = spawn_slurp(out, &size1);
    r = run(input, "-o", out, "--quiet", NULL);
    CHECK(r.status == 0 && r.out[0] == '\0', "%s: --quiet prints nothing: '%s'", what, r.out);
    spawn_result_free(&r);
    char *second = spawn_slurp(out, &size2);
    CHECK(first && second && size1 == size2 && memcmp(first, second, size1) == 0,
          "%s: baking twice gives identical packs", what);
    free(second);
    /* The memory ceiling changes what may be read, never the pack. */
    static const char *const good_sizes[] = {"4G", "512MiB", "100000000", "1.5g", "none"};
    for (size_t i = 0; i < sizeof(good_sizes) / sizeof(good_sizes[0]); ++i) {
        r = run(input, "-o", out, "-q", "--max-memory", good_sizes[i], NULL);
        second = spawn_slurp(out, &size2);
        CHECK(r.status == 0 && r.err[0] == '\0' && second && size1 == size2 &&
                  memcmp(first, second, size1) == 0,
              "%s: --max-memory %s bakes the same pack (exit %d): %s", what, good_sizes[i],
              r.status, r.err);
        free(second);
        spawn_result_free(&r);
    }
    free(first);

    check_dumps(what, out);

    const char *rated = path_in("rated.pack");
    r = run(input, "-o", rated, "--rate", "24", "-q", NULL);
    CHECK(r.status == 0, "%s: --rate 24 exit %d: %s", what, r.status, r.err);
    spawn_result_free(&r);
    skr_pack *p = NULL;
    if (skr_pack_load_file(rated, NULL, &p) == SKR_OK) {
        int has_option = 0;
        for (uint32_t i = 0; i < p->meta_count; ++i) {
            has_option |=
                strcmp(p->meta[i].key, "option") == 0 && strcmp(p->meta[i].value, "rate=24") == 0;
        }
        CHECK(has_option, "%s: meta records option rate=24", what);
        /* The resampler rounds the frame count up so the last frame lands on
         * the duration: the rate is 24 or a little above. */
        for (uint32_t i = 0; i < p->clip_count; ++i) {
            const skr_clip *c = &p->clips[i];
            double hi = c->duration > 0.0f ? 24.0 + 1.0 / c->duration : 24.0;
            CHECK(c->sample_rate >= 24.0f - 1e-3f && c->sample_rate <= hi + 1e-3,
                  "%s: clip %u at about 24 Hz (%g Hz over %g s)", what, i, c->sample_rate,
                  c->duration);
        }
        skr_pack_free(p);
    } else {
        CHECK(0, "%s: --rate pack loads", what);
    }
    unlink(rated);
}

/* --suggest-map: usage, refusals (nothing written), and on the sample: the
 * map on stdout and in a file, the -v report, and the bake with the map. */
static void test_suggest_map(const char *sample)
{
    char map[512];
    snprintf(map, sizeof(map), "%s", path_in("suggested.json"));
    spawn_result r = run("--suggest-map", path_in("tiny.bvh"), NULL);
    expect_error("--suggest-map with one file", &r, 2, NULL, "needs two files");
    spawn_result_free(&r);
    r = run("--suggest-map", path_in("tiny.bvh"), path_in("tiny.bvh"), "--anim",
            path_in("tiny.bvh"), NULL);
    expect_error("--suggest-map with --anim", &r, 2, NULL, "--suggest-map takes only");
    spawn_result_free(&r);
    r = run("--suggest-map", path_in("tiny.bvh"), path_in("tiny.bvh"), "-o", "", NULL);
    expect_error("--suggest-map -o ''", &r, 2, NULL, "empty");
    spawn_result_free(&r);
    /* tiny.bvh is a spine and a head: no legs to pair. */
    r = run("--suggest-map", path_in("tiny.bvh"), path_in("tiny.bvh"), "-o", map, NULL);
    expect_error("--suggest-map without legs", &r, 1, path_in("tiny.bvh"), "no body found");
    spawn_result_free(&r);
    CHECK(!spawn_exists(map) && spawn_count_entries(dir, ".tmp-") == 0,
          "--suggest-map without legs: nothing written");
    r = run("--suggest-map", path_in("tiny.bvh"), path_in("missing.bvh"), "-o", map, NULL);
    expect_error("--suggest-map, a missing motion", &r, 1, path_in("missing.bvh"), NULL);
    spawn_result_free(&r);
    if (!sample) {
        printf("SKIP: (--suggest-map on the sample) no sample character\n");
        return;
    }
    char motion[8192];
    snprintf(motion, sizeof(motion), "%.*s/sample_walk.bvh", (int)(strrchr(sample, '/') - sample),
             sample);
    if (!spawn_exists(motion)) {
        printf("SKIP: (--suggest-map on the sample) no %s\n", motion);
        return;
    }
    r = run("--suggest-map", sample, motion, "-o", sample, NULL);
    expect_error("--suggest-map -o MODEL", &r, 1, sample, "refusing to overwrite");
    spawn_result_free(&r);
    r = run("--suggest-map", sample, motion, "-o", "/nonexistent-dir/map.json", NULL);
    expect_error("--suggest-map -o in a missing folder", &r, 1, "/nonexistent-dir/map.json",
                 "the directory '/nonexistent-dir' does not exist");
    spawn_result_free(&r);
    /* -o DIR is refused before the imports, naming DIR and a file in it. */
    r = run("--suggest-map", sample, motion, "-o", dir, NULL);
    expect_error("--suggest-map -o DIR", &r, 1, dir, "is a directory");
    CHECK(r.err && strstr(r.err, "MAP.json"), "--suggest-map -o DIR suggests DIR/MAP.json");
    spawn_result_free(&r);

    /* To standard output: the map and nothing else. */
    r = run("--suggest-map", sample, motion, NULL);
    cJSON *doc = r.status == 0 ? cJSON_Parse(r.out) : NULL;
    const cJSON *bones = cJSON_GetObjectItemCaseSensitive(doc, "bones");
    const cJSON *root = cJSON_GetObjectItemCaseSensitive(doc, "root");
    const cJSON *clips = cJSON_GetObjectItemCaseSensitive(doc, "clips");
    const cJSON *clip0 = cJSON_IsArray(clips) ? cJSON_GetArrayItem(clips, 0) : NULL;
    const cJSON *name = cJSON_GetObjectItemCaseSensitive(clip0, "name");
    CHECK(doc && cJSON_GetArraySize(bones) == 19 && cJSON_IsString(root) &&
              strcmp(root->valuestring, "pelvis") == 0 && cJSON_IsString(name) &&
              strcmp(name->valuestring, "sample_walk") == 0,
          "--suggest-map to stdout: 19 bones, root pelvis, clip sample_walk (exit %d: %s)",
          r.status, r.err);
    const cJSON *thigh = cJSON_GetObjectItemCaseSensitive(bones, "thigh_l");
    const cJSON *source = cJSON_GetObjectItemCaseSensitive(thigh, "source");
    CHECK(cJSON_IsString(source) && strcmp(source->valuestring, "LeftHip") == 0 &&
              cJSON_IsString(cJSON_GetObjectItemCaseSensitive(thigh, "comment")),
          "--suggest-map: thigh_l <- LeftHip, with a comment");
    cJSON_Delete(doc);
    spawn_result_free(&r);

    /* To a file, with the report. */
    r = run("--suggest-map", sample, motion, "-o", map, "-v", NULL);
    CHECK(r.status == 0 && strstr(r.out, "skelconv: wrote ") && strstr(r.out, "19 bone pairs") &&
              strstr(r.out, "<- LeftHip") && strstr(r.out, "source joints not paired"),
          "--suggest-map -o -v: the report and the summary on stdout (%s)", r.err);
    spawn_result_free(&r);
    size_t size = 0;
    char *text = spawn_slurp(map, &size);
    doc = text ? cJSON_Parse(text) : NULL;
    CHECK(doc != NULL && spawn_count_entries(dir, ".tmp-") == 0,
          "--suggest-map -o: a JSON file, no temporary left");
    cJSON_Delete(doc);
    free(text);

    /* The map bakes. */
    char out[512];
    snprintf(out, sizeof(out), "%s", path_in("suggested.pack"));
    r = run(sample, "--anim", motion, "--map", map, "-o", out, "-q", NULL);
    CHECK(r.status == 0, "the suggested map bakes (exit %d: %s)", r.status, r.err);
    spawn_result_free(&r);
    skr_pack *pack = NULL;
    int walk = 0;
    if (skr_pack_load_file(out, NULL, &pack) == SKR_OK) {
        for (uint32_t i = 0; i < pack->clip_count; ++i) {
            walk |=
                strcmp(pack->clips[i].name, "sample_walk") == 0 && pack->clips[i].duration > 2.0f;
        }
    }
    CHECK(walk, "the baked pack has the clip sample_walk, 2.2 s");
    skr_pack_free(pack);
    unlink(out);
    unlink(map);
    printf("--suggest-map: the sample's map to stdout and a file, -v report, baked\n");
}

/* The first model file in assets/sample/, or NULL. */
static const char *find_sample(char *buf, size_t size)
{
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    char sample_dir[4096];
    snprintf(sample_dir, sizeof(sample_dir), "%s/assets/sample", src ? src : ".");
    static const char *const names[] = {"sample.x", "character.x"};
    for (size_t i = 0; i < sizeof(names) / sizeof(names[0]); ++i) {
        snprintf(buf, size, "%s/%s", sample_dir, names[i]);
        if (spawn_exists(buf)) {
            return buf;
        }
    }
    DIR *d = opendir(sample_dir);
    const char *found = NULL;
    if (d) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL && !found) {
            const char *dot = strrchr(e->d_name, '.');
            if (dot && strcmp(dot, ".x") == 0) {
                snprintf(buf, size, "%s/%s", sample_dir, e->d_name);
                found = buf;
            }
        }
        closedir(d);
    }
    return found;
}

/* ---- the up axis in META ------------------------------------------------------ */

/* META value of key in the pack at path, copied into out ("" if absent). */
static const char *meta_of(const char *path, const char *key, char *out, size_t size)
{
    out[0] = '\0';
    skr_pack *p = NULL;
    if (skr_pack_load_file(path, NULL, &p) != SKR_OK) {
        return out;
    }
    for (uint32_t i = 0; i < p->meta_count; ++i) {
        if (strcmp(p->meta[i].key, key) == 0) {
            snprintf(out, size, "%s", p->meta[i].value);
        }
    }
    skr_pack_free(p);
    return out;
}

static void expect_up(const char *what, const char *pack, const char *up, const char *source)
{
    char got_up[16], got_source[16];
    meta_of(pack, "up", got_up, sizeof(got_up));
    meta_of(pack, "up.source", got_source, sizeof(got_source));
    CHECK(strcmp(got_up, up) == 0 && strcmp(got_source, source) == 0,
          "%s: META up '%s' from '%s' (want '%s' from '%s')", what, got_up, got_source, up, source);
}

/* A .x character lying along +z: its feet at z = 0, its head at z = 1.7.
 * .x is Y up by convention, so the file "says" +y. */
static const char lying_x[] =
    "xof 0303txt 0032\n"
    "Frame hips {\n"
    "  FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, "
    "0.0,0.0,1.0,0.0, 0.0,0.0,1.0,1.0;; }\n"
    "  Frame head { FrameTransformMatrix { 1.0,0.0,0.0,0.0, "
    "0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.7,1.0;; } }\n"
    "  Frame foot_l { FrameTransformMatrix { 1.0,0.0,0.0,0.0, "
    "0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.1,0.0,-1.0,1.0;; } }\n"
    "  Frame foot_r { FrameTransformMatrix { 1.0,0.0,0.0,0.0, "
    "0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, -0.1,0.0,-1.0,1.0;; } }\n"
    "  Mesh { 3; 0.0;0.0;0.0;, 0.2;0.0;0.0;, 0.0;0.0;0.7;;\n"
    "    1; 3;0,1,2;; }\n"
    "}\n"
    "AnimationSet lie {\n"
    "  Animation { { head }\n"
    "    AnimationKey { 2; 2; 0;3;0.0,0.0,0.7;;, 10;3;0.0,0.1,0.7;;; }\n"
    "  }\n"
    "  Animation { { foot_l }\n"
    "    AnimationKey { 2; 2; 0;3;0.1,0.0,-1.0;;, 10;3;0.1,0.0,-1.0;;; }\n"
    "  }\n"
    "  Animation { { foot_r }\n"
    "    AnimationKey { 2; 2; 0;3;-0.1,0.0,-1.0;;, 10;3;-0.1,0.0,-1.0;;; }\n"
    "  }\n"
    "}\n";

static void test_up_meta(void)
{
    const char *in = path_in("tiny.bvh");
    const char *out = path_in("up.pack");
    spawn_result r;
    static const char *const bad[] = {"up", "w", "+", "yy", "", "+-z"};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        char what[64];
        snprintf(what, sizeof(what), "--up '%s'", bad[i]);
        r = run(in, "-o", out, "--up", bad[i], NULL);
        expect_error(what, &r, 2, NULL, "--up");
        spawn_result_free(&r);
    }
    r = run(in, "-o", out, "--up", "+z", "--up", "-z", NULL);
    expect_error("--up twice", &r, 2, NULL, "given twice");
    spawn_result_free(&r);
    r = run("--dump", path_in("baked.pack"), "--up", "+z", NULL);
    expect_error("--dump with --up", &r, 2, NULL, "--dump");
    spawn_result_free(&r);

    r = run(in, "-o", out, "-q", NULL);
    CHECK(r.status == 0, "tiny.bvh bakes");
    spawn_result_free(&r);
    expect_up("tiny.bvh", out, "+y", "format");
    r = run(in, "-o", out, "-q", "--up", "-z", NULL);
    CHECK(r.status == 0, "tiny.bvh --up -z bakes");
    spawn_result_free(&r);
    expect_up("tiny.bvh --up -z", out, "-z", "option");

    /* An OBJ says nothing: a box 2 tall along z, standing on the origin. */
    const char *obj = path_in("z-box.obj");
    static const char box[] = "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\n"
                              "v -0.5 -0.5 2\nv 0.5 -0.5 2\nv 0.5 0.5 2\nv -0.5 0.5 2\n"
                              "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
    spawn_write_file(obj, box, strlen(box));
    r = run(obj, "-o", out, "-v", NULL);
    CHECK(r.status == 0 && strstr(r.err, "is guessed") && strstr(r.err, "[205]"),
          "z-box.obj: a note says +z is guessed: %s", r.err);
    spawn_result_free(&r);
    expect_up("z-box.obj", out, "+z", "guess");

    /* The format's convention is recorded, with a warning when the
     * skeleton's names say otherwise. */
    const char *lying = path_in("lying.x");
    spawn_write_file(lying, lying_x, strlen(lying_x));
    r = run(lying, "-o", out, "--ticks-per-second", "20", NULL);
    CHECK(r.status == 0 && strstr(r.err, "warning") && strstr(r.err, "stands along -z"),
          "lying.x: a warning that its skeleton stands along -z: %s", r.err);
    spawn_result_free(&r);
    expect_up("lying.x", out, "+y", "format");
    r = run(lying, "-o", out, "--up", "-z", "--ticks-per-second", "20", NULL);
    CHECK(r.status == 0 && !strstr(r.err, "warning"), "lying.x --up -z: no warning: %s", r.err);
    spawn_result_free(&r);
    expect_up("lying.x --up -z", out, "-z", "option");
    r = run(lying, "-o", out, "--strict", "--ticks-per-second", "20", NULL);
    CHECK(r.status == 1 && strstr(r.err, "error") && strstr(r.err, "stands along -z"),
          "lying.x --strict: the disagreement is an error: %s", r.err);
    spawn_result_free(&r);
    unlink(out);
    printf("--up: recorded with up.source; OBJ guessed; .x lying down warned\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_cli PATH/TO/skelconv\n");
        return 1;
    }
    exe = argv[1];
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    spawn_write_file(path_in("tiny.bvh"), tiny_bvh, strlen(tiny_bvh));

    test_help_version();
    test_usage();
    test_bad_inputs();
    test_bake("tiny.bvh", path_in("tiny.bvh"));
    test_singular();
    test_up_meta();
    check_damaged(path_in("baked.pack"));
    check_unknown_section(path_in("baked.pack"));

    char sample[8192];
    if (find_sample(sample, sizeof(sample))) {
        test_bake("sample", sample);
        test_suggest_map(sample);
    } else {
        printf("SKIP: no sample character (.x) in assets/sample/\n");
        test_suggest_map(NULL);
    }
    check_nothing_left("end");

    spawn_remove_tree(dir);
    return tc_summary("test_cli");
}
