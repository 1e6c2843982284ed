/*
 * test_verify.c - skelconv --verify (tools/skelconv/skc_verify.h), run as a
 * separate process, plus the parts of its API that need no files.
 *
 * usage: test_verify PATH/TO/skelconv
 *
 * - the independent source evaluator returns the file's own key values at
 *   key times (a BVH the test writes), and interpolates between them;
 * - --tolerance parsing, good and bad;
 * - the sample character (assets/sample/sample.x, clip "wave") verifies
 *   within the default tolerances, after a bake and as an existing pack;
 *   baked at 5 Hz it exceeds them (exit status 1), and a loose
 *   --tolerance lets the same pack pass;
 * - the sample walk retargeted through assets/maps/sample.json verifies
 *   its mapped joints' rotations, and fails at 5 Hz;
 * - a pack checked against the wrong source, and usage errors;
 * - a map for the sample's own clip (written here) that gives "wave" a
 *   speed and a direction: the travel is modelled, so the pack verifies
 *   as strictly as without it (after the bake, and as PACK INPUT --map,
 *   also with an --anim and its map after it); verified against a map with
 *   another speed, without the map, or a pack baked without it against the
 *   map, it fails; a rename is followed;
 * - with $SKELCONV_SEED_DIR: ArmyPilot.x (20 clips) alone and with
 *   assets/maps/armypilot.json ("speed": "auto" on 12 clips), and against
 *   a copy of that map with another speed for "Walk" (fails); dwarf.x,
 *   avatar_walk.bvh, run.fbx, and run.fbx applied to mannequin.fbx by name,
 *   all within the default tolerances.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "skc_verify.h"
#include "test_check.h"
#include "test_spawn.h"

static const char *exe;
static char dir[] = "/tmp/skc-test-verify-XXXXXX";

#define RUN(...) spawn_run_list(exe, (const char *const[]){__VA_ARGS__, NULL})

static char *path_in(const char *name)
{
    static char buf[8][512];
    static int next = 0;
    char *p = buf[next++ % 8];
    snprintf(p, 512, "%s/%s", dir, name);
    return p;
}

/* ---- the report, read back from --json ------------------------------------- */

static const cJSON *clip_named(const cJSON *doc, const char *name)
{
    const cJSON *clip;
    cJSON_ArrayForEach(clip, cJSON_GetObjectItemCaseSensitive(doc, "clips"))
    {
        const cJSON *n = cJSON_GetObjectItemCaseSensitive(clip, "name");
        if (cJSON_IsString(n) && strcmp(n->valuestring, name) == 0) {
            return clip;
        }
    }
    return NULL;
}

static double stat_of(const cJSON *clip, const char *when, const char *metric, const char *what)
{
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(clip, when);
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(w, metric);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(m, what);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static int has_metric(const cJSON *clip, const char *when, const char *metric)
{
    return cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(clip, when), metric) !=
           NULL;
}

static int json_true(const cJSON *obj, const char *key)
{
    return cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(obj, key));
}

static const char *const metrics[] = {"position", "rotation", "vertex", "skin"};

/* The codec part of doc: measured (or, for a lossless pack, not), every
 * compressed clip within the tolerance META records and close to what the
 * writer measured. */
static void check_codec(const char *what, const cJSON *doc, int measured)
{
    const cJSON *codec = cJSON_GetObjectItemCaseSensitive(doc, "codec");
    CHECK(codec != NULL, "%s: no codec part in the report", what);
    if (!codec) {
        return;
    }
    CHECK(json_true(codec, "measured") == measured, "%s: codec measured %d, expected %d", what,
          json_true(codec, "measured"), measured);
    CHECK(json_true(codec, "pass"), "%s: the codec part does not pass", what);
    if (!measured) {
        return;
    }
    const double tol = cJSON_GetObjectItemCaseSensitive(codec, "tolerance")->valuedouble;
    const cJSON *clip;
    int n = 0;
    cJSON_ArrayForEach(clip, cJSON_GetObjectItemCaseSensitive(codec, "clips"))
    {
        const char *name = cJSON_GetObjectItemCaseSensitive(clip, "name")->valuestring;
        const double e = cJSON_GetObjectItemCaseSensitive(clip, "error")->valuedouble;
        const double stored = cJSON_GetObjectItemCaseSensitive(clip, "stored_error")->valuedouble;
        if (e < 0.0 && clip_named(doc, name) == NULL) {
            continue; /* not verified: no source given for it */
        }
        CHECK(json_true(clip, "pass") && e >= 0.0 && e <= tol * 1.0001,
              "%s: clip %s: codec error %g over the tolerance %g", what, name, e, tol);
        CHECK(fabs(e - stored) <= 0.05 * tol, "%s: clip %s: codec error %g, the writer measured %g",
              what, name, e, stored);
        ++n;
    }
    CHECK(n > 0, "%s: no clip in the codec part", what);
    printf("  %s: codec error within %.4g for %d clip%s\n", what, tol, n, n == 1 ? "" : "s");
}

/* Every clip of doc: measured at keys and between them, every metric within
 * its limit; full (own, by-name) clips have every metric, skin only with
 * meshes. Prints the maxima so the log shows what was measured. */
static void check_all_within(const char *what, const cJSON *doc, int with_skin)
{
    const cJSON *clip;
    int n = 0;
    cJSON_ArrayForEach(clip, cJSON_GetObjectItemCaseSensitive(doc, "clips"))
    {
        ++n;
        const char *name = cJSON_GetObjectItemCaseSensitive(clip, "name")->valuestring;
        const char *kind = cJSON_GetObjectItemCaseSensitive(clip, "kind")->valuestring;
        const int full = strcmp(kind, "mapped") != 0;
        CHECK(json_true(clip, "pass"), "%s: clip %s did not pass", what, name);
        CHECK(cJSON_GetObjectItemCaseSensitive(clip, "key_times")->valueint >= 2,
              "%s: clip %s: too few key times", what, name);
        CHECK(cJSON_GetObjectItemCaseSensitive(clip, "between_times")->valueint >= 1,
              "%s: clip %s: no midpoints", what, name);
        printf("  %s %s (%s):", what, name, kind);
        for (int m = 0; m < 4; ++m) {
            const int expected = full ? (m != 3 || with_skin) : m == 1;
            for (int b = 0; b < 2; ++b) {
                const char *when = b ? "between" : "keys";
                CHECK(has_metric(clip, when, metrics[m]) == expected,
                      "%s: clip %s: %s %s measured=%d, expected %d", what, name, when, metrics[m],
                      has_metric(clip, when, metrics[m]), expected);
                if (!expected) {
                    continue;
                }
                double max = stat_of(clip, when, metrics[m], "max");
                double p99 = stat_of(clip, when, metrics[m], "p99");
                double limit = stat_of(clip, when, metrics[m], "limit");
                CHECK(max <= limit, "%s: clip %s: %s %s max %g > limit %g", what, name, when,
                      metrics[m], max, limit);
                CHECK(p99 <= max, "%s: clip %s: %s %s p99 %g > max %g", what, name, when,
                      metrics[m], p99, max);
                if (!b) {
                    printf(" %s %.3g", metrics[m], max);
                }
            }
        }
        printf("\n");
    }
    CHECK(n > 0, "%s: no clip verified", what);
    check_codec(what, doc, 1);
}

/* Run a verify that must pass; returns its parsed --json report or NULL. */
static cJSON *verify_json(const char *what, const char *const *args, int want_status)
{
    spawn_result r = spawn_run_list(exe, args);
    CHECK(r.status == want_status, "%s: exit status %d, expected %d; stderr: %s", what, r.status,
          want_status, r.err);
    /* A bake prints its summary lines first; the report is the last JSON
     * document, starting at the last line that is just "{". */
    const char *start = r.out;
    for (const char *p = r.out; (p = strstr(p, "{\n")) != NULL; ++p) {
        if (p == r.out || p[-1] == '\n') {
            start = p;
        }
    }
    cJSON *doc = cJSON_Parse(start);
    CHECK(doc != NULL, "%s: --json output does not parse: %.300s", what, r.out);
    spawn_result_free(&r);
    return doc;
}

/* ---- API: evaluator and tolerance parsing ----------------------------------------- */

static const char bvh_text[] = "HIERARCHY\n"
                               "ROOT hips\n"
                               "{\n"
                               "  OFFSET 0 1 0\n"
                               "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
                               "Yrotation\n"
                               "  JOINT knee\n"
                               "  {\n"
                               "    OFFSET 0 -0.5 0\n"
                               "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
                               "    End Site\n"
                               "    {\n"
                               "      OFFSET 0 -0.5 0\n"
                               "    }\n"
                               "  }\n"
                               "}\n"
                               "MOTION\n"
                               "Frames: 3\n"
                               "Frame Time: 0.1\n"
                               "0 1 0 0 0 0 0 0 0\n"
                               "2 1 0 0 0 0 90 0 0\n"
                               "2 1 4 0 0 0 0 0 0\n";

static void test_source_eval(void)
{
    const char *bvh = path_in("tiny.bvh");
    CHECK(spawn_write_file(bvh, bvh_text, strlen(bvh_text)) == 0, "cannot write %s", bvh);
    skc_logger log = {0};
    skc_source *src = skc_source_open(bvh, NULL, &log);
    CHECK(src != NULL, "skc_source_open(%s) failed", bvh);
    if (!src) {
        return;
    }
    CHECK(skc_source_anim_count(src) == 1, "anims %zu", skc_source_anim_count(src));
    CHECK(fabs(skc_source_anim_duration(src, 0) - 0.2) < 1e-6, "duration %g",
          skc_source_anim_duration(src, 0));
    double *times = NULL;
    size_t n = 0;
    CHECK(skc_source_key_times(src, 0, &times, &n) == 0 && n == 3, "key times: %zu", n);
    for (size_t i = 0; i < n && n == 3; ++i) {
        CHECK(fabs(times[i] - 0.1 * (double)i) < 1e-6, "key time %zu = %g", i, times[i]);
    }
    free(times);
    int32_t hips = skc_source_find_node(src, "hips");
    int32_t knee = skc_source_find_node(src, "knee");
    CHECK(hips >= 0 && knee >= 0 && skc_source_node_parent(src, (size_t)knee) == hips,
          "nodes hips %d knee %d", hips, knee);
    CHECK((skc_source_anim_kinds(src, 0, (size_t)knee) & SKC_SOURCE_ROTATION) != 0,
          "knee is not animated");
    size_t nn = skc_source_node_count(src);
    float *g = malloc(nn * 16 * sizeof(float));
    skr_transform *l = malloc(nn * sizeof(skr_transform));
    if (g && l && hips >= 0 && knee >= 0) {
        /* At the second key: hips at x = 2, knee turned 90 degrees about z,
         * so the end of the shin swings from below the knee to beside it. */
        CHECK(skc_source_eval(src, 0, 0.1, l, g) == 0, "eval failed");
        CHECK(fabsf(g[hips * 16 + 12] - 2.0f) < 1e-5f, "hips x %g", g[hips * 16 + 12]);
        CHECK(fabsf(g[knee * 16 + 13] - 0.5f) < 1e-5f, "knee y %g", g[knee * 16 + 13]);
        const float angle = 2.0f * acosf(fminf(1.0f, fabsf(l[knee].rotation[3])));
        CHECK(fabsf(angle - 1.5707964f) < 1e-4f, "knee angle %g", angle);
        /* Halfway between the first two keys: lerped and slerped. */
        CHECK(skc_source_eval(src, 0, 0.05, l, g) == 0, "eval failed");
        CHECK(fabsf(g[hips * 16 + 12] - 1.0f) < 1e-5f, "hips x at 0.05: %g", g[hips * 16 + 12]);
        const float half = 2.0f * acosf(fminf(1.0f, fabsf(l[knee].rotation[3])));
        CHECK(fabsf(half - 0.7853982f) < 1e-4f, "knee angle at 0.05: %g", half);
        /* Past the end: the last key; the bind pose: the offsets. */
        CHECK(skc_source_eval(src, 0, 5.0, NULL, g) == 0, "eval failed");
        CHECK(fabsf(g[hips * 16 + 14] - 4.0f) < 1e-5f, "hips z after the end %g",
              g[hips * 16 + 14]);
        CHECK(skc_source_eval(src, -1, 0.0, NULL, g) == 0, "bind eval failed");
        CHECK(fabsf(g[knee * 16 + 13] - 0.5f) < 1e-5f && fabsf(g[knee * 16 + 12]) < 1e-6f,
              "bind knee at %g %g", g[knee * 16 + 12], g[knee * 16 + 13]);
        CHECK(skc_source_eval(src, 1, 0.0, NULL, g) != 0, "anim 1 of 1 accepted");
    }
    free(g);
    free(l);
    skc_source_free(src);

    skc_source *missing = skc_source_open(path_in("missing.x"), NULL, &log);
    CHECK(missing == NULL && log.error_count == 1, "a missing file opened");
    printf("ok: source evaluator on a 3-frame BVH\n");
}

static void test_parse_tolerance(void)
{
    skc_verify_limits k = {{0}}, b = {{0}};
    char err[256];
    CHECK(skc_verify_parse_tolerance("rotation=1,keys.position=0.5%,between.skin=3", &k, &b, err,
                                     sizeof(err)) == 0,
          "good list refused: %s", err);
    CHECK(k.value[SKC_VERIFY_ROTATION] == 1.0 && b.value[SKC_VERIFY_ROTATION] == 1.0,
          "rotation not set on both");
    CHECK(k.value[SKC_VERIFY_POSITION] == 0.5 && b.value[SKC_VERIFY_POSITION] == 0.0,
          "keys.position");
    CHECK(b.value[SKC_VERIFY_SKIN] == 3.0 && k.value[SKC_VERIFY_SKIN] == 0.0, "between.skin");
    const char *bad[] = {
        "",        "rotation", "rotation=",   "rotation=-1", "rotation=0", "rotation=1%",
        "speed=1", "keys.=1",  "position=1,", "position=abc"};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        skc_verify_limits k2 = k;
        CHECK(skc_verify_parse_tolerance(bad[i], &k2, &b, err, sizeof(err)) != 0, "'%s' accepted",
              bad[i]);
        CHECK(memcmp(&k2, &k, sizeof(k)) == 0, "'%s' changed the limits", bad[i]);
    }
    skc_verify_limits d = skc_verify_default_limits(0), db = skc_verify_default_limits(1);
    for (int m = 0; m < SKC_VERIFY_METRIC_COUNT; ++m) {
        CHECK(d.value[m] > 0.0 && db.value[m] >= d.value[m], "defaults of %s",
              skc_verify_metric_name((skc_verify_metric)m));
    }
    printf("ok: --tolerance parsing\n");
}

/* ---- the sample --------------------------------------------------------------- */

/* The sample character, its walk and its map under src_dir; 0 (after a
 * SKIP line naming what) when the character is missing. */
static int sample_files(const char *src_dir, const char *what, char sample[1024], char walk[1024],
                        char map[1024])
{
    snprintf(sample, 1024, "%s/assets/sample/sample.x", src_dir);
    snprintf(walk, 1024, "%s/assets/sample/sample_walk.bvh", src_dir);
    snprintf(map, 1024, "%s/assets/maps/sample.json", src_dir);
    if (!spawn_exists(sample)) {
        printf("SKIP: %s: %s not found\n", what, sample);
        return 0;
    }
    return 1;
}

static void test_sample(const char *src_dir)
{
    char sample[1024], walk[1024], map[1024];
    if (!sample_files(src_dir, "sample tests", sample, walk, map)) {
        return;
    }

    /* Bake and verify in one go. */
    const char *pack = path_in("sample.pack");
    cJSON *doc =
        verify_json("sample bake --verify",
                    (const char *const[]){sample, "-o", pack, "--verify", "--json", "-q", NULL}, 0);
    if (doc) {
        CHECK(json_true(doc, "pass"), "sample: report does not pass");
        const cJSON *wave = clip_named(doc, "wave");
        CHECK(wave != NULL, "sample: no clip wave in the report");
        CHECK(wave &&
                  strcmp(cJSON_GetObjectItemCaseSensitive(wave, "kind")->valuestring, "own") == 0,
              "sample: wave is not an own clip");
        double h = cJSON_GetObjectItemCaseSensitive(doc, "height")->valuedouble;
        double upm = cJSON_GetObjectItemCaseSensitive(doc, "units_per_metre")->valuedouble;
        CHECK(fabs(h - 1.805) < 0.01 && upm == 1.0, "sample: height %g, units per metre %g", h,
              upm);
        check_all_within("sample", doc, 1);
        cJSON_Delete(doc);
    }

    /* The same pack, verified as an existing file, in text. */
    spawn_result r = RUN("--verify", pack, sample);
    CHECK(r.status == 0, "sample --verify PACK INPUT: status %d: %s", r.status, r.err);
    CHECK(strstr(r.out, "clip 'wave' (own") && strstr(r.out, "verify: PASS"),
          "sample text report: %s", r.out);
    spawn_result_free(&r);

    /* 5 Hz cannot follow the wave: the errors grow past the tolerances. */
    const char *slow = path_in("sample5.pack");
    doc = verify_json(
        "sample at 5 Hz",
        (const char *const[]){sample, "-o", slow, "--rate", "5", "--verify", "--json", "-q", NULL},
        1);
    if (doc) {
        const cJSON *wave = clip_named(doc, "wave");
        CHECK(!json_true(doc, "pass") && wave && !json_true(wave, "pass"), "sample at 5 Hz passed");
        double rot = stat_of(wave, "keys", "rotation", "max");
        double lim = stat_of(wave, "keys", "rotation", "limit");
        double pos = stat_of(wave, "keys", "position", "max_percent");
        printf("  sample at 5 Hz: rotation max %.3g deg (limit %g), position max %.3g%%\n", rot,
               lim, pos);
        CHECK(rot > lim && pos > 0.25, "5 Hz errors too small: %g deg, %g%%", rot, pos);
        /* The codec is measured against a 5 Hz lossless bake (META's rate)
         * and is within its tolerance: the failure is the rate's. */
        check_codec("sample at 5 Hz", doc, 1);
        cJSON_Delete(doc);
    }
    r = RUN("--verify", slow, sample);
    CHECK(r.status == 1 && strstr(r.out, "FAIL") && strstr(r.err, "verification failed"),
          "5 Hz text: status %d\n%s%s", r.status, r.out, r.err);
    spawn_result_free(&r);
    /* Loose enough tolerances let it pass: the failure was the tolerance. */
    r = RUN("--verify", slow, sample, "--tolerance", "position=20,vertex=20,skin=40,rotation=90");
    CHECK(r.status == 0, "5 Hz with loose tolerances: status %d: %s", r.status, r.err);
    spawn_result_free(&r);

    /* A loose codec tolerance: the pack may be as far from the source as
     * the codec allows on top of what resampling does, so each default
     * grows by that (and a tolerance given does not). */
    const char *loose = path_in("sample-loose.pack");
    doc = verify_json("sample --max-error 5e-3",
                      (const char *const[]){sample, "-o", loose, "--max-error", "5e-3", "--verify",
                                            "--json", "-q", NULL},
                      0);
    if (doc) {
        const cJSON *wave = clip_named(doc, "wave");
        const cJSON *allow = cJSON_GetObjectItemCaseSensitive(doc, "codec_allowance");
        const cJSON *rot_allow = cJSON_GetObjectItemCaseSensitive(allow, "rotation");
        double rot = stat_of(wave, "keys", "rotation", "max");
        double lim = stat_of(wave, "keys", "rotation", "limit");
        printf("  sample --max-error 5e-3: rotation max %.3g deg (limit %g)\n", rot, lim);
        CHECK(json_true(doc, "pass") && cJSON_IsNumber(rot_allow) &&
                  fabs(lim - 2.0 - rot_allow->valuedouble) < 1e-6,
              "loose codec: pass %d, rotation limit %g", json_true(doc, "pass"), lim);
        /* The fixed default alone would have failed it. */
        CHECK(rot > 2.0, "loose codec: rotation error only %g deg", rot);
        check_codec("sample --max-error 5e-3", doc, 1);
        cJSON_Delete(doc);
    }
    /* Skin is judged per vertex: each vertex's allowance lies between the
     * origin's and the largest, which one vertex reaches. */
    {
        skr_pack *lp = NULL;
        CHECK(skr_pack_load_file(loose, NULL, &lp) == SKR_OK, "%s does not load", loose);
        if (lp) {
            const skc_verify_codec_allowance a = skc_verify_codec_allow(lp, 0.03);
            double lo = INFINITY, hi = 0.0;
            for (uint32_t m = 0; m < lp->mesh_count; ++m) {
                for (uint32_t i = 0; i < lp->meshes[m].vertex_count; ++i) {
                    const double x = skc_verify_codec_skin_allow(lp, &a, m, i);
                    lo = fmin(lo, x);
                    hi = fmax(hi, x);
                }
            }
            printf("  per-vertex skin allowance %.3g .. %.3g (origin %.3g)\n", lo, hi, a.position);
            CHECK(a.lossy && lo >= a.position && lo < hi && fabs(hi - a.skin) <= 1e-6 * a.skin,
                  "skin allowance %g .. %g, origin %g, largest %g", lo, hi, a.position, a.skin);
            skr_pack_free(lp);
        }
    }
    r = RUN("--verify", loose, sample, "--tolerance", "rotation=2");
    CHECK(r.status == 1 && strstr(r.out, "FAIL"), "loose codec, rotation=2 given: status %d",
          r.status);
    spawn_result_free(&r);

    /* Lossless: no codec error to measure. */
    const char *exact = path_in("sample-lossless.pack");
    doc = verify_json(
        "sample --lossless",
        (const char *const[]){sample, "-o", exact, "--lossless", "--verify", "--json", "-q", NULL},
        0);
    if (doc) {
        check_codec("sample --lossless", doc, 0);
        CHECK(cJSON_IsNull(cJSON_GetObjectItemCaseSensitive(doc, "codec_allowance")) &&
                  stat_of(clip_named(doc, "wave"), "keys", "rotation", "limit") == 2.0,
              "sample --lossless: the defaults grew without a codec");
        cJSON_Delete(doc);
    }
    r = RUN("--verify", pack, sample);
    CHECK(r.status == 0 && strstr(r.out, "codec: each clip against its lossless bake") &&
              strstr(r.out, "clip 'wave': error "),
          "sample text report has no codec part: %s", r.out);
    spawn_result_free(&r);

    /* Wrong source: the sample's pack against the walk. */
    r = RUN("--verify", pack, walk);
    CHECK(r.status == 1 && strstr(r.err, "has no clip 'Motion'"), "wrong source: status %d: %s",
          r.status, r.err);
    spawn_result_free(&r);

    /* Usage errors. */
    const char *const *usage[] = {
        (const char *const[]){"--verify", pack, NULL},
        (const char *const[]){"--verify", pack, sample, "--rate", "30", NULL},
        (const char *const[]){"--verify", pack, sample, "--tolerance", "speed=1", NULL},
        (const char *const[]){"--verify", pack, sample, "--units-per-metre", "-1", NULL},
        (const char *const[]){sample, "-o", pack, "--tolerance", "rotation=1", NULL},
        (const char *const[]){pack, sample, "-o", pack, "--verify", NULL},
        (const char *const[]){"--dump", pack, "--verify", NULL},
    };
    for (size_t i = 0; i < sizeof(usage) / sizeof(usage[0]); ++i) {
        r = spawn_run_list(exe, usage[i]);
        CHECK(r.status == 2 && strstr(r.err, "skelconv: error: "), "usage case %zu: status %d: %s",
              i, r.status, r.err);
        spawn_result_free(&r);
    }
    printf("ok: sample verifies, 5 Hz fails, usage errors\n");

    /* The retargeted walk: mapped joints' rotations. */
    if (!spawn_exists(walk) || !spawn_exists(map)) {
        printf("SKIP: retargeted walk: %s or %s not found\n", walk, map);
        return;
    }
    const char *rt = path_in("walk.pack");
    doc = verify_json("retargeted walk",
                      (const char *const[]){sample, "--anim", walk, "--map", map, "-o", rt,
                                            "--verify", "--json", "-q", NULL},
                      0);
    if (doc) {
        const cJSON *w = clip_named(doc, "walk");
        CHECK(w && strcmp(cJSON_GetObjectItemCaseSensitive(w, "kind")->valuestring, "mapped") == 0,
              "walk is not a mapped clip");
        CHECK(w && cJSON_GetObjectItemCaseSensitive(w, "joints")->valueint == 19,
              "walk: %d mapped joints compared, expected 19",
              w ? cJSON_GetObjectItemCaseSensitive(w, "joints")->valueint : -1);
        check_all_within("retargeted", doc, 1);
        cJSON_Delete(doc);
    }
    r = RUN("--verify", rt, sample, "--anim", walk, "--map", map);
    CHECK(r.status == 0 && strstr(r.out, "clip 'walk' (mapped"), "walk text: %d %s%s", r.status,
          r.out, r.err);
    spawn_result_free(&r);
    /* Without the --anim/--map it was baked with, walk has no source. */
    r = RUN("--verify", rt, sample);
    CHECK(r.status == 1 && strstr(r.err, "clip 'walk' comes from none of the sources") &&
              strstr(r.out, "not verified"),
          "walk without its sources: %d %s%s", r.status, r.out, r.err);
    spawn_result_free(&r);
    const char *rt5 = path_in("walk5.pack");
    doc = verify_json("retargeted walk at 5 Hz",
                      (const char *const[]){sample, "--anim", walk, "--map", map, "-o", rt5,
                                            "--rate", "5", "--verify", "--json", "-q", NULL},
                      1);
    if (doc) {
        const cJSON *w = clip_named(doc, "walk");
        double rot = stat_of(w, "keys", "rotation", "max");
        printf("  retargeted walk at 5 Hz: rotation max %.3g deg\n", rot);
        CHECK(w && !json_true(w, "pass") && rot > stat_of(w, "keys", "rotation", "limit"),
              "walk at 5 Hz passed (%g deg)", rot);
        cJSON_Delete(doc);
    }
    printf("ok: retargeted walk verifies its mapped joints, 5 Hz fails\n");
}

/* ---- a map for the model's own clips ------------------------------------------------ */

static const cJSON *travel_of(const cJSON *clip)
{
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(clip, "travel");
    return cJSON_IsObject(t) ? t : NULL;
}

static double travel_number(const cJSON *clip, const char *key, int index)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(travel_of(clip), key);
    if (index >= 0) {
        v = cJSON_GetArrayItem(v, index);
    }
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static void test_own_map(const char *src_dir)
{
    char sample[1024], walk[1024], map[1024];
    if (!sample_files(src_dir, "own-clip map tests", sample, walk, map)) {
        return;
    }
    /* "wave" stands in place; the map makes it travel 1 unit/s along
     * (1, 0, 1), i.e. 0.707 0 0.707, which at 2 s is 1.4 units: 80% of the
     * sample's height, where the tolerance is 0.25%. */
    const char *own = path_in("own.json"), *fast = path_in("own-fast.json");
    const char *renamed = path_in("own-renamed.json");
    const char own_text[] = "{\"clips\": [{\"anim\": \"wave\", \"speed\": 1.0, "
                            "\"direction\": [1, 0, 1], \"loop\": false}]}\n";
    const char fast_text[] =
        "{\"clips\": [{\"anim\": \"wave\", \"speed\": 1.1, \"direction\": [1, 0, 1]}]}\n";
    const char renamed_text[] = "{\"clips\": [{\"anim\": \"wave\", \"name\": \"hello\", "
                                "\"speed\": 1.0, \"direction\": [0, 0, -1]}]}\n";
    CHECK(spawn_write_file(own, own_text, strlen(own_text)) == 0 &&
              spawn_write_file(fast, fast_text, strlen(fast_text)) == 0 &&
              spawn_write_file(renamed, renamed_text, strlen(renamed_text)) == 0,
          "cannot write the own-clip maps in %s", dir);

    const char *pack = path_in("own.pack");
    cJSON *doc = verify_json(
        "own map: bake --verify",
        (const char *const[]){sample, "--map", own, "-o", pack, "--verify", "--json", "-q", NULL},
        0);
    if (doc) {
        const cJSON *wave = clip_named(doc, "wave");
        CHECK(wave && travel_of(wave), "own map: wave has no travel in the report");
        if (wave && travel_of(wave)) {
            const double sp = travel_number(wave, "speed", -1);
            const double dx = travel_number(wave, "direction", 0);
            const double dy = travel_number(wave, "direction", 1);
            const double dz = travel_number(wave, "direction", 2);
            const cJSON *joint = cJSON_GetObjectItemCaseSensitive(travel_of(wave), "joint");
            CHECK(fabs(sp - 1.0) < 1e-6 && fabs(dx - 0.70710678) < 1e-5 && fabs(dy) < 1e-6 &&
                      fabs(dz - 0.70710678) < 1e-5,
                  "own map: travel %g towards %g %g %g, expected 1 towards 0.707 0 0.707", sp, dx,
                  dy, dz);
            CHECK(cJSON_IsString(joint) && strcmp(joint->valuestring, "pelvis") == 0,
                  "own map: the travel should be on pelvis");
            CHECK(json_true(wave, "travel_meta_agrees"), "own map: META does not agree");
            /* The travel is modelled, not tolerated: what is left is the
             * clip compression's error, at most 5.6e-5 of the height (the
             * default --max-error), as for the sample without a map. */
            const double pos = stat_of(wave, "keys", "position", "max_percent");
            CHECK(pos < 5.6e-3, "own map: position max %g%% of the height, expected the codec's",
                  pos);
            printf("  own map: wave travels %g towards %.3f %.3f %.3f on pelvis; position max "
                   "%.2g%%\n",
                   sp, dx, dy, dz, pos);
        }
        check_all_within("own map", doc, 1);
        cJSON_Delete(doc);
    }

    /* The existing pack, with the map as PACK INPUT --map, in text. */
    spawn_result r = RUN("--verify", pack, sample, "--map", own);
    CHECK(r.status == 0 && strstr(r.out, "travel 1 units/s") && strstr(r.out, "verify: PASS"),
          "own map: --verify PACK INPUT --map: status %d\n%s%s", r.status, r.out, r.err);
    spawn_result_free(&r);
    /* --map may come before the files too. */
    r = RUN("--verify", "--map", own, pack, sample);
    CHECK(r.status == 0, "own map: --verify --map MAP PACK INPUT: status %d: %s", r.status, r.err);
    spawn_result_free(&r);

    /* Another speed: the pack's travel and META are not that map's. */
    doc = verify_json(
        "own map: verified against another speed",
        (const char *const[]){"--verify", pack, sample, "--map", fast, "--json", NULL}, 1);
    if (doc) {
        const cJSON *wave = clip_named(doc, "wave");
        const double pos = stat_of(wave, "keys", "position", "max");
        const double lim = stat_of(wave, "keys", "position", "limit");
        CHECK(wave && !json_true(wave, "pass") && !json_true(doc, "pass"),
              "own map: another speed passed");
        CHECK(wave && !json_true(wave, "travel_meta_agrees"),
              "own map: META should disagree with speed 1.1");
        /* 0.1 unit/s over 2 s. */
        CHECK(pos > 0.15 && pos > lim, "own map: another speed gives position max %g (limit %g)",
              pos, lim);
        printf("  own map: against speed 1.1: position max %.3g (limit %.3g), META disagrees\n",
               pos, lim);
        cJSON_Delete(doc);
    }
    r = RUN("--verify", pack, sample, "--map", fast);
    CHECK(r.status == 1 && strstr(r.err, "the pack's META says speed 1") &&
              strstr(r.err, "verification failed"),
          "own map: another speed, text: status %d: %s", r.status, r.err);
    spawn_result_free(&r);
    /* Without the map: the pack's travel has no source. */
    r = RUN("--verify", pack, sample);
    CHECK(r.status == 1 && strstr(r.err, "META gives it travel") && strstr(r.out, "FAIL"),
          "own map: verified without the map: status %d: %s", r.status, r.err);
    spawn_result_free(&r);
    /* A pack baked without the map, verified with it. */
    const char *plain = path_in("plain.pack");
    r = RUN(sample, "-o", plain, "-q");
    CHECK(r.status == 0, "own map: plain bake: status %d: %s", r.status, r.err);
    spawn_result_free(&r);
    r = RUN("--verify", plain, sample, "--map", own);
    CHECK(r.status == 1 && strstr(r.err, "META says speed (none)") && strstr(r.out, "FAIL"),
          "own map: a plain pack against the map: status %d: %s", r.status, r.err);
    spawn_result_free(&r);

    /* A rename: the map names the pack clip. */
    const char *hello = path_in("hello.pack");
    r = RUN(sample, "--map", renamed, "-o", hello, "-q", "--verify");
    CHECK(r.status == 0 && strstr(r.out, "clip 'hello' (own, from 'wave'"),
          "own map: renamed clip: status %d\n%s%s", r.status, r.out, r.err);
    spawn_result_free(&r);
    r = RUN("--verify", hello, sample);
    CHECK(r.status == 1 && strstr(r.err, "has no clip 'wave'") && strstr(r.err, "--map"),
          "own map: renamed clip without the map: status %d: %s", r.status, r.err);
    spawn_result_free(&r);
    printf("ok: a map for the model's own clips: travel modelled; another speed, no map, or a "
           "pack without it fail\n");

    /* With an --anim and its map after the own map. */
    if (!spawn_exists(walk) || !spawn_exists(map)) {
        printf("SKIP: own map with --anim: %s or %s not found\n", walk, map);
        return;
    }
    const char *both = path_in("both.pack");
    doc = verify_json("own map + retargeted walk",
                      (const char *const[]){sample, "--map", own, "--anim", walk, "--map", map,
                                            "-o", both, "--verify", "--json", "-q", NULL},
                      0);
    if (doc) {
        CHECK(clip_named(doc, "wave") && travel_of(clip_named(doc, "wave")) &&
                  clip_named(doc, "walk"),
              "own map + walk: clips wave (with travel) and walk expected");
        check_all_within("own map + walk", doc, 1);
        cJSON_Delete(doc);
    }
    r = RUN("--verify", both, sample, "--map", own, "--anim", walk, "--map", map);
    CHECK(r.status == 0 && strstr(r.out, "verify: PASS (2 clips checked"),
          "own map + walk as PACK INPUT: status %d\n%s%s", r.status, r.out, r.err);
    spawn_result_free(&r);
    printf("ok: own map and an --anim map together\n");
}

/* ---- seed characters ---------------------------------------------------------------- */

static void seed_case(const char *what, const char *const *args, int clips, int with_skin)
{
    cJSON *doc = verify_json(what, args, 0);
    if (!doc) {
        return;
    }
    int n = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, "clips"));
    CHECK(n == clips, "%s: %d clips verified, expected %d", what, n, clips);
    CHECK(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, "unverified")) == 0,
          "%s: unverified clips", what);
    CHECK(json_true(doc, "pass"), "%s: does not pass", what);
    check_all_within(what, doc, with_skin);
    cJSON_Delete(doc);
}

/* ArmyPilot.x with assets/maps/armypilot.json: 12 clips get travel
 * measured from their feet; verify models it. A copy of the map with
 * another speed for one clip fails that clip only. */
static void test_pilot_map(const char *army)
{
    const char *src_dir = getenv("SKELCONV_SOURCE_DIR");
    char map[1024];
    snprintf(map, sizeof(map), "%s/assets/maps/armypilot.json", src_dir ? src_dir : ".");
    size_t size = 0;
    char *text = spawn_slurp(map, &size);
    CHECK(text != NULL, "cannot read %s", map);
    if (!text) {
        return;
    }
    const char *p = path_in("pilot.pack");
    cJSON *doc = verify_json(
        "ArmyPilot --map armypilot.json",
        (const char *const[]){army, "--map", map, "-o", p, "--verify", "--json", "-q", NULL}, 0);
    if (doc) {
        int travels = 0;
        const cJSON *clip;
        cJSON_ArrayForEach(clip, cJSON_GetObjectItemCaseSensitive(doc, "clips"))
        {
            travels += travel_of(clip) != NULL;
            CHECK(json_true(clip, "travel_meta_agrees"), "ArmyPilot map: META disagrees");
        }
        CHECK(travels == 12, "ArmyPilot map: %d clips with travel, expected 12", travels);
        const cJSON *run = clip_named(doc, "Run_Forwards");
        printf("  ArmyPilot map: %d clips travel; Run_Forwards %.4g units/s\n", travels,
               travel_number(run, "speed", -1));
        CHECK(travel_number(run, "speed", -1) > 50.0, "ArmyPilot map: Run_Forwards too slow");
        cJSON_Delete(doc);
    }
    seed_case("ArmyPilot --verify PACK INPUT --map",
              (const char *const[]){"--verify", p, army, "--map", map, "--json", NULL}, 20, 1);

    /* The same map with Walk at 50 units/s instead of its measured ~110. */
    const char *needle = "{\"anim\": \"Walk\", \"speed\": \"auto\"}";
    const char *at = strstr(text, needle);
    CHECK(at != NULL, "%s has no %s", map, needle);
    if (at) {
        char *changed = malloc(size + 64);
        int n = snprintf(changed, size + 64, "%.*s{\"anim\": \"Walk\", \"speed\": 50}%s",
                         (int)(at - text), text, at + strlen(needle));
        const char *slow = path_in("armypilot-slow.json");
        CHECK(n > 0 && spawn_write_file(slow, changed, (size_t)n) == 0, "cannot write %s", slow);
        doc = verify_json("ArmyPilot against a map with another Walk speed",
                          (const char *const[]){"--verify", p, army, "--map", slow, "--json", NULL},
                          1);
        if (doc) {
            int failing = 0;
            const cJSON *clip;
            cJSON_ArrayForEach(clip, cJSON_GetObjectItemCaseSensitive(doc, "clips"))
            {
                failing += !json_true(clip, "pass");
            }
            const cJSON *w = clip_named(doc, "Walk");
            CHECK(failing == 1 && w && !json_true(w, "pass") && !json_true(w, "travel_meta_agrees"),
                  "ArmyPilot slow Walk: %d clips fail, expected Walk alone", failing);
            printf("  ArmyPilot against Walk at 50 units/s: Walk fails, position max %.3g%%\n",
                   stat_of(w, "keys", "position", "max_percent"));
            cJSON_Delete(doc);
        }
        free(changed);
    }
    free(text);
}

static int test_seeds(void)
{
    const char *seed = getenv("SKELCONV_SEED_DIR");
    char army[1024], dwarf[1024], bvh[1024], man[1024], run[1024];
    if (!seed || !*seed) {
        printf("SKIP: seed characters: SKELCONV_SEED_DIR is not set\n");
        return 0;
    }
    snprintf(army, sizeof(army), "%s/armypilot/ArmyPilot.x", seed);
    snprintf(dwarf, sizeof(dwarf), "%s/dwarf/dwarf.x", seed);
    snprintf(bvh, sizeof(bvh), "%s/dwarf/avatar_walk.bvh", seed);
    snprintf(man, sizeof(man), "%s/mannequin/mannequin.fbx", seed);
    snprintf(run, sizeof(run), "%s/mannequin/run.fbx", seed);
    if (!spawn_exists(army) || !spawn_exists(dwarf) || !spawn_exists(bvh) || !spawn_exists(man) ||
        !spawn_exists(run)) {
        printf("SKIP: seed characters: not all found in %s\n", seed);
        return 0;
    }
    const char *p = path_in("seed.pack");
    seed_case("ArmyPilot", (const char *const[]){army, "-o", p, "--verify", "--json", "-q", NULL},
              20, 1);
    test_pilot_map(army);
    seed_case("dwarf", (const char *const[]){dwarf, "-o", p, "--verify", "--json", "-q", NULL}, 1,
              1);
    seed_case("avatar_walk", (const char *const[]){bvh, "-o", p, "--verify", "--json", "-q", NULL},
              1, 0);
    seed_case("run.fbx", (const char *const[]){run, "-o", p, "--verify", "--json", "-q", NULL}, 1,
              0);
    seed_case("mannequin+run",
              (const char *const[]){man, "--anim", run, "-o", p, "--verify", "--json", "-q", NULL},
              1, 1);
    printf("ok: seed characters verify within the default tolerances\n");
    return 1;
}

/* The mesh part: the sample's quantised mesh against its source, each
 * error measured (not zero: the pack is quantised) and within the bound of
 * its format. */
static void test_sample_meshes(const char *src_dir)
{
    char sample[1024], walk[1024], map[1024];
    if (!sample_files(src_dir, "sample mesh tests", sample, walk, map)) {
        return;
    }
    const char *pack = path_in("sample_meshes.pack");
    cJSON *doc =
        verify_json("sample meshes",
                    (const char *const[]){sample, "-o", pack, "--verify", "--json", "-q", NULL}, 0);
    if (!doc) {
        return;
    }
    const cJSON *meshes = cJSON_GetObjectItemCaseSensitive(doc, "meshes");
    const cJSON *list = cJSON_GetObjectItemCaseSensitive(meshes, "list");
    CHECK(json_true(meshes, "checked") && json_true(meshes, "pass"), "sample: meshes pass");
    CHECK(cJSON_GetArraySize(list) == 1, "sample: one mesh in the report");
    const cJSON *m = cJSON_GetArrayItem(list, 0);
    if (m) {
        static const char *const keys[4] = {"position", "normal_deg", "uv", "weight"};
        static const char *const bounds[4] = {"bound_position", "bound_normal_deg", "bound_uv",
                                              "bound_weight"};
        for (int k = 0; k < 4; ++k) {
            const double e = cJSON_GetObjectItemCaseSensitive(m, keys[k])->valuedouble;
            const double b = cJSON_GetObjectItemCaseSensitive(m, bounds[k])->valuedouble;
            CHECK(e > 0.0 && e <= b, "sample mesh %s error %g within (0, %g]", keys[k], e, b);
        }
        CHECK(cJSON_GetObjectItemCaseSensitive(m, "unmatched")->valuedouble == 0.0,
              "sample: every source vertex matched");
    }
    cJSON_Delete(doc);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_verify PATH/TO/skelconv\n");
        return 1;
    }
    exe = argv[1];
    const char *src_dir = getenv("SKELCONV_SOURCE_DIR");
    if (!src_dir) {
        src_dir = ".";
    }
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_source_eval();
    test_parse_tolerance();
    test_sample(src_dir);
    test_sample_meshes(src_dir);
    test_own_map(src_dir);
    test_seeds();
    spawn_remove_tree(dir);
    return tc_summary("test_verify");
}
