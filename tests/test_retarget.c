/*
 * test_retarget.c - applying retarget maps (tools/skelconv/skc_retarget*.c,
 * skc_travel.c).
 *
 * Synthetic skeletons are built here, so every expected value is known:
 * identity on identical skeletons, a T-pose arm driving an A-pose arm,
 * each translation mode, a base clip on its own duration, root motion and
 * speed, cm against m, a Z-up source, and motion by name. Then, if the
 * project's sample character exists, assets/maps/sample.json is run through
 * the importer.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_log.h"
#include "skc_map.h"
#include "skc_model.h"
#include "skc_pipeline.h"
#include "skc_retarget.h"
#include "skelpack.h"
#include "skr_math.h"
#define TEST_CHECK_VERBOSE
#include "test_check.h"
#include "test_model_build.h"

#define PI 3.14159265358979323846

/* ---- logging ------------------------------------------------------------- */

typedef struct capture {
    skc_msg ids[256];
    int levels[256];
    int count;
    int quiet;
} capture;

static capture cap;
static skc_logger logger;

static void capture_fn(void *user, skc_level level, skc_msg id, const char *file,
                       const char *message)
{
    capture *c = user;
    if (c->count < 256) {
        c->ids[c->count] = id;
        c->levels[c->count] = (int)level;
        c->count++;
    }
    if (!c->quiet) {
        printf("      [%d %s] %s: %s\n", (int)id,
               level == SKC_LEVEL_ERROR     ? "error"
               : level == SKC_LEVEL_WARNING ? "warning"
                                            : "info",
               file, message);
    }
}

static void reset_log(void)
{
    memset(&cap, 0, sizeof(cap));
    memset(&logger, 0, sizeof(logger));
    logger.fn = capture_fn;
    logger.user = &cap;
}

static int count_id(skc_msg id)
{
    int n = 0;
    for (int i = 0; i < cap.count; ++i) {
        n += cap.ids[i] == id;
    }
    return n;
}

/* ---- building models -------------------------------------------------- */

static int add_joint_r(skc_model *m, const char *name, int parent, float x, float y, float z,
                       const float r[4])
{
    m->joints = realloc(m->joints, (m->joint_count + 1) * sizeof(*m->joints));
    skc_joint *j = &m->joints[m->joint_count];
    memset(j, 0, sizeof(*j));
    j->name = skc_strdup(name);
    j->parent = parent;
    j->translation[0] = x;
    j->translation[1] = y;
    j->translation[2] = z;
    if (r) {
        memcpy(j->rotation, r, sizeof(j->rotation));
    } else {
        j->rotation[3] = 1.0f;
    }
    j->scale[0] = j->scale[1] = j->scale[2] = 1.0f;
    return (int)m->joint_count++;
}

static int add_joint(skc_model *m, const char *name, int parent, float x, float y, float z)
{
    return add_joint_r(m, name, parent, x, y, z, NULL);
}

static skc_anim *add_anim(skc_model *m, const char *name, double duration)
{
    m->anims = realloc(m->anims, (m->anim_count + 1) * sizeof(*m->anims));
    skc_anim *a = &m->anims[m->anim_count++];
    memset(a, 0, sizeof(*a));
    a->name = skc_strdup(name);
    a->duration = duration;
    a->ticks_per_second = 30.0;
    a->source_ticks_per_second = 30.0;
    return a;
}

/* n rotation keys at times[i]: a turn of degrees[i] about axis. */
static void add_rot_keys(skc_anim *a, int joint, size_t n, const double *times, float ax, float ay,
                         float az, const double *degrees)
{
    skc_channel *ch = channel_for(a, joint);
    ch->rotation = malloc(n * sizeof(*ch->rotation));
    ch->rotation_count = n;
    for (size_t i = 0; i < n; ++i) {
        ch->rotation[i].time = times[i];
        quat_axis(ch->rotation[i].value, ax, ay, az, degrees[i]);
    }
}

static void add_pos_keys(skc_anim *a, int joint, size_t n, const double *times,
                         const float (*values)[3])
{
    skc_channel *ch = channel_for(a, joint);
    ch->translation = malloc(n * sizeof(*ch->translation));
    ch->translation_count = n;
    for (size_t i = 0; i < n; ++i) {
        ch->translation[i].time = times[i];
        memcpy(ch->translation[i].value, values[i], sizeof(float) * 3);
    }
}

/* ---- evaluating poses ------------------------------------------------------ */

/* Local transform of joint j of m at time t under anim a (or bind). */
static void local_at(const skc_model *m, const skc_anim *a, size_t j, double t, float tr[3],
                     float r[4], float s[3])
{
    const skc_joint *jt = &m->joints[j];
    memcpy(tr, jt->translation, sizeof(float) * 3);
    memcpy(r, jt->rotation, sizeof(float) * 4);
    memcpy(s, jt->scale, sizeof(float) * 3);
    for (size_t c = 0; a && c < a->channel_count; ++c) {
        const skc_channel *ch = &a->channels[c];
        if (ch->joint != j) {
            continue;
        }
        if (ch->translation_count) {
            skc_sample_key3(ch->translation, ch->translation_count, t, tr);
        }
        if (ch->rotation_count) {
            skc_sample_key4(ch->rotation, ch->rotation_count, t, r);
        }
        if (ch->scale_count) {
            skc_sample_key3(ch->scale, ch->scale_count, t, s);
        }
    }
}

/* Model-space matrices of every joint. */
static void globals_at(const skc_model *m, const skc_anim *a, double t, float (*g)[16])
{
    for (size_t j = 0; j < m->joint_count; ++j) {
        float tr[3], r[4], s[3], local[16];
        local_at(m, a, j, t, tr, r, s);
        skr_quat_normalize(r, r);
        skr_mat4_from_trs(local, tr, r, s);
        if (m->joints[j].parent >= 0) {
            skr_mat4_mul(g[j], g[m->joints[j].parent], local);
        } else {
            memcpy(g[j], local, sizeof(float) * 16);
        }
    }
}

static void origin(float out[3], const float m[16])
{
    out[0] = m[12];
    out[1] = m[13];
    out[2] = m[14];
}

/* Angle in degrees between the segments a->b of two poses. */
static double segment_angle(const float (*g1)[16], int a1, int b1, const float (*g2)[16], int a2,
                            int b2, const float rot2[4])
{
    float pa[3], pb[3], qa[3], qb[3], d1[3], d2r[3], d2[3];
    origin(pa, g1[a1]);
    origin(pb, g1[b1]);
    origin(qa, g2[a2]);
    origin(qb, g2[b2]);
    for (int k = 0; k < 3; ++k) {
        d1[k] = pb[k] - pa[k];
        d2r[k] = qb[k] - qa[k];
    }
    if (rot2) {
        skr_quat_rotate(d2, rot2, d2r);
    } else {
        memcpy(d2, d2r, sizeof(d2));
    }
    double l1 = sqrt(d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2]);
    double l2 = sqrt(d2[0] * d2[0] + d2[1] * d2[1] + d2[2] * d2[2]);
    double c = (d1[0] * d2[0] + d1[1] * d2[1] + d1[2] * d2[2]) / (l1 * l2);
    if (c > 1.0)
        c = 1.0;
    if (c < -1.0)
        c = -1.0;
    return acos(c) * 180.0 / PI;
}

static const skc_anim *find_anim(const skc_model *m, const char *name)
{
    for (size_t i = 0; i < m->anim_count; ++i) {
        if (strcmp(m->anims[i].name, name) == 0) {
            return &m->anims[i];
        }
    }
    return NULL;
}

static const skc_channel *find_channel(const skc_anim *a, int joint)
{
    for (size_t i = 0; a && i < a->channel_count; ++i) {
        if (a->channels[i].joint == (uint32_t)joint) {
            return &a->channels[i];
        }
    }
    return NULL;
}

static skc_map *map_from(const char *json, skc_model *target, const skc_model *source)
{
    skc_map *map = skc_map_parse(json, strlen(json), "test-map.json", &logger);
    if (!map) {
        return NULL;
    }
    if (skc_map_validate(map, target, source, &logger) != 0) {
        skc_map_free(map);
        return NULL;
    }
    return map;
}

/* Parse, validate and apply; returns the produced anim (by name) or NULL. */
static const skc_anim *run_map(const char *json, skc_model *target, const skc_model *source,
                               const char *clip, skc_retarget_result *result)
{
    skc_map *map = map_from(json, target, source);
    if (!map) {
        return NULL;
    }
    int rc = skc_retarget(target, source, map, "source.bvh", result, &logger);
    skc_map_free(map);
    return rc == 0 ? find_anim(target, clip) : NULL;
}

/* ---- skeletons --------------------------------------------------------------- */

/* A small biped, T-pose, Y up, metres, joint names in `style`. */
static void make_biped(skc_model *m, float unit)
{
    memset(m, 0, sizeof(*m));
    int hips = add_joint(m, "Hips", -1, 0, 1.0f * unit, 0);
    int spine = add_joint(m, "Spine", hips, 0, 0.3f * unit, 0);
    add_joint(m, "Neck", spine, 0, 0.25f * unit, 0);
    int arm = add_joint(m, "LeftArm", spine, 0.2f * unit, 0.2f * unit, 0);
    int fore = add_joint(m, "LeftForeArm", arm, 0.3f * unit, 0, 0);
    int hand = add_joint(m, "LeftHand", fore, 0.25f * unit, 0, 0);
    add_joint(m, "LeftFinger", hand, 0.1f * unit, 0, 0);
    int leg = add_joint(m, "LeftUpLeg", hips, 0.1f * unit, 0, 0);
    int shin = add_joint(m, "LeftLeg", leg, 0, -0.5f * unit, 0);
    add_joint(m, "LeftFoot", shin, 0, -0.5f * unit, 0);
}

/* A motion on make_biped: body turns, arm lowers 80 degrees, elbow bends,
 * knee bends, hips travel forward; keys every 0.25 s over 1 s. */
static void add_biped_motion(skc_model *m, const char *name, float unit)
{
    skc_anim *a = add_anim(m, name, 1.0);
    const double t[5] = {0, 0.25, 0.5, 0.75, 1.0};
    const double turn[5] = {0, 5, 10, 15, 20};
    const double lower[5] = {0, -20, -40, -60, -80};
    const double bend[5] = {0, 10, 20, 30, 40};
    const double knee[5] = {0, 15, 30, 15, 0};
    add_rot_keys(a, 0, 5, t, 0, 1, 0, turn);
    add_rot_keys(a, 3, 5, t, 0, 0, 1, lower);
    add_rot_keys(a, 4, 5, t, 0, 1, 0, bend);
    add_rot_keys(a, 8, 5, t, 1, 0, 0, knee);
    float pos[5][3];
    for (int i = 0; i < 5; ++i) {
        pos[i][0] = 0.0f;
        pos[i][1] = (1.0f - 0.02f * (float)(i % 2)) * unit;
        pos[i][2] = 0.5f * (float)t[i] * unit;
    }
    add_pos_keys(a, 0, 5, t, (const float(*)[3])pos);
}

/* The same body as a differently built rig: bones point along their local
 * +y (as Blender's do), the arm hangs 45 degrees down (A-pose), different
 * names and lengths, an unmapped armature joint at the top. */
static void make_apose(skc_model *m)
{
    memset(m, 0, sizeof(*m));
    float r[4];
    int root = add_joint(m, "Armature", -1, 0, 0, 0);
    int pelvis = add_joint(m, "pelvis", root, 0, 0.9f, 0);
    int chest = add_joint(m, "chest", pelvis, 0, 0.25f, 0);
    add_joint(m, "neck", chest, 0, 0.22f, 0);
    quat_axis(r, 0, 0, 1, -135.0); /* local +y -> (0.707, -0.707, 0) */
    int ua = add_joint_r(m, "upperarm_l", chest, 0.15f, 0.2f, 0, r);
    int la = add_joint(m, "lowerarm_l", ua, 0, 0.28f, 0);
    add_joint(m, "hand_l", la, 0, 0.22f, 0);
    quat_axis(r, 0, 0, 1, 180.0); /* local +y -> down */
    int th = add_joint_r(m, "thigh_l", pelvis, 0.09f, 0, 0, r);
    int calf = add_joint(m, "calf_l", th, 0, 0.45f, 0);
    add_joint(m, "foot_l", calf, 0, 0.45f, 0);
}

static const char *apose_bones =
    "\"bones\": {\"pelvis\": \"Hips\", \"chest\": \"Spine\", \"neck\": \"Neck\","
    " \"upperarm_l\": \"LeftArm\", \"lowerarm_l\": \"LeftForeArm\", \"hand_l\": \"LeftHand\","
    " \"thigh_l\": \"LeftUpLeg\", \"calf_l\": \"LeftLeg\", \"foot_l\": \"LeftFoot\"}";

/* ---- tests ------------------------------------------------------------------- */

static void test_identity(void)
{
    printf("-- identity map on identical skeletons reproduces the source\n");
    const char *modes[] = {"align", "delta", "copy"};
    for (int m = 0; m < 3; ++m) {
        skc_model src, tgt;
        make_biped(&src, 1.0f);
        add_biped_motion(&src, "take", 1.0f);
        make_biped(&tgt, 1.0f);
        reset_log();
        char json[256];
        snprintf(json, sizeof(json),
                 "{\"auto_match\": true, \"rest\": \"%s\", \"translation\": \"all\","
                 " \"bones\": {\"Hips\": {\"source\": \"Hips\", \"translation\": \"all\"}},"
                 " \"clips\": [{\"name\": \"copy\"}]}",
                 modes[m]);
        const skc_anim *out = run_map(json, &tgt, &src, "copy", NULL);
        CHECK(out != NULL, "rest %s: retarget ran", modes[m]);
        if (!out) {
            skc_model_free(&src);
            skc_model_free(&tgt);
            continue;
        }
        double worst_r = 0.0, worst_t = 0.0;
        for (double t = 0.0; t <= 1.0001; t += 0.25) {
            for (size_t j = 0; j < src.joint_count; ++j) {
                float st[3], sr[4], ss[3], tt[3], tr[4], ts[3];
                local_at(&src, &src.anims[0], j, t, st, sr, ss);
                local_at(&tgt, out, j, t, tt, tr, ts);
                double ang = skr_quat_angle(sr, tr) * 180.0 / PI;
                double dt = fabs(st[0] - tt[0]) + fabs(st[1] - tt[1]) + fabs(st[2] - tt[2]);
                if (ang > worst_r)
                    worst_r = ang;
                if (dt > worst_t)
                    worst_t = dt;
            }
        }
        CHECK(worst_r < 0.01 && worst_t < 1e-5,
              "rest %s: every local rotation within 0.01 deg (worst %.5f), translation "
              "within 1e-5 (worst %.2g)",
              modes[m], worst_r, worst_t);
        CHECK(out->channel_count == 10 && fabs(out->duration - 1.0) < 1e-9 &&
                  find_channel(out, 0)->rotation_count == 5,
              "rest %s: 10 channels, duration 1 s, keys at the source's 5 times", modes[m]);
        skc_model_free(&src);
        skc_model_free(&tgt);
    }
}

static void test_tpose_to_apose(void)
{
    printf("-- a T-pose source drives an A-pose target: same model-space directions\n");
    skc_model src, tgt;
    make_biped(&src, 1.0f);
    add_biped_motion(&src, "take", 1.0f);
    make_apose(&tgt);
    reset_log();
    char json[1024];
    snprintf(json, sizeof(json), "{%s, \"clips\": [{\"name\": \"walk\"}]}", apose_bones);
    const skc_anim *out = run_map(json, &tgt, &src, "walk", NULL);
    CHECK(out != NULL, "retarget ran");
    if (out) {
        float gs[10][16], gt[10][16];
        double worst_arm = 0, worst_fore = 0, worst_leg = 0, worst_shin = 0, worst_spine = 0;
        double lowered = 0;
        for (double t = 0.0; t <= 1.0001; t += 0.25) {
            globals_at(&src, &src.anims[0], t, gs);
            globals_at(&tgt, out, t, gt);
            double a;
            a = segment_angle((const float(*)[16])gs, 3, 4, (const float(*)[16])gt, 4, 5, NULL);
            if (a > worst_arm)
                worst_arm = a;
            a = segment_angle((const float(*)[16])gs, 4, 5, (const float(*)[16])gt, 5, 6, NULL);
            if (a > worst_fore)
                worst_fore = a;
            a = segment_angle((const float(*)[16])gs, 7, 8, (const float(*)[16])gt, 7, 8, NULL);
            if (a > worst_leg)
                worst_leg = a;
            a = segment_angle((const float(*)[16])gs, 8, 9, (const float(*)[16])gt, 8, 9, NULL);
            if (a > worst_shin)
                worst_shin = a;
            a = segment_angle((const float(*)[16])gs, 1, 2, (const float(*)[16])gt, 2, 3, NULL);
            if (a > worst_spine)
                worst_spine = a;
        }
        /* At t = 1 the source arm is 80 degrees below horizontal. */
        globals_at(&tgt, out, 1.0, gt);
        float p0[3], p1[3];
        origin(p0, gt[4]);
        origin(p1, gt[5]);
        lowered = atan2(-(p1[1] - p0[1]), sqrt((p1[0] - p0[0]) * (p1[0] - p0[0]) +
                                               (p1[2] - p0[2]) * (p1[2] - p0[2]))) *
                  180.0 / PI;
        CHECK(worst_arm < 1.0, "upper arm follows the source arm: worst angle %.4f deg", worst_arm);
        CHECK(worst_fore < 1.0, "forearm (elbow bend) follows: worst angle %.4f deg", worst_fore);
        CHECK(worst_leg < 1.0 && worst_shin < 1.0,
              "thigh and shin (knee bend, bones along -y in the target) follow: %.4f, %.4f deg",
              worst_leg, worst_shin);
        CHECK(worst_spine < 1.0, "spine (unmapped Armature above) follows: %.4f deg", worst_spine);
        CHECK(fabs(lowered - 80.0) < 1.0, "at t=1 the target arm is lowered 80 deg (%.3f)",
              lowered);
        /* The hand keeps its rest pose on the forearm: the source hand does. */
        float tr[3], r[4], s[3];
        local_at(&tgt, out, 6, 0.5, tr, r, s);
        const float ident[4] = {0, 0, 0, 1};
        CHECK(skr_quat_angle(r, ident) * 180.0 / PI < 0.01,
              "the hand (a leaf) keeps its rest local rotation (%.5f deg)",
              skr_quat_angle(r, ident) * 180.0 / PI);
        /* The unmapped armature joint gets no channel. */
        CHECK(find_channel(out, 0) == NULL, "unmapped Armature has no channel");
    }

    /* Without rest alignment the A-pose arm hangs 45 degrees off: the check
     * above is not vacuous. */
    skc_model tgt2;
    make_apose(&tgt2);
    snprintf(json, sizeof(json), "{\"rest\": \"delta\", %s, \"clips\": [{\"name\": \"walk\"}]}",
             apose_bones);
    out = run_map(json, &tgt2, &src, "walk", NULL);
    if (out) {
        float gs[10][16], gt[10][16];
        globals_at(&src, &src.anims[0], 0.5, gs);
        globals_at(&tgt2, out, 0.5, gt);
        double a = segment_angle((const float(*)[16])gs, 3, 4, (const float(*)[16])gt, 4, 5, NULL);
        CHECK(fabs(a - 45.0) < 1.0, "rest \"delta\" keeps the A-pose offset: arm off by %.2f deg",
              a);
    } else {
        CHECK(0, "rest delta retarget ran");
    }

    /* An explicit offset turns the bone in its own frame. */
    skc_model tgt3;
    make_apose(&tgt3);
    snprintf(json, sizeof(json),
             "{\"bones\": {\"pelvis\": \"Hips\", \"chest\": \"Spine\", \"neck\": \"Neck\","
             " \"upperarm_l\": {\"source\": \"LeftArm\", \"offset\": [0, 0, 10]},"
             " \"lowerarm_l\": \"LeftForeArm\"}, \"clips\": [{\"name\": \"walk\"}]}");
    out = run_map(json, &tgt3, &src, "walk", NULL);
    const skc_anim *plain = find_anim(&tgt, "walk");
    if (out && plain) {
        float t1[3], r1[4], s1[3], t2[3], r2[4], s2[3], d[4], inv[4];
        local_at(&tgt3, out, 4, 0.5, t1, r1, s1);
        local_at(&tgt, plain, 4, 0.5, t2, r2, s2);
        skr_quat_conjugate(inv, r2);
        skr_quat_mul(d, inv, r1);
        double ang = skr_quat_angle(r1, r2) * 180.0 / PI;
        CHECK(fabs(ang - 10.0) < 0.01 && fabs(fabs(d[2]) - sin(5.0 * PI / 180.0)) < 1e-4,
              "offset [0,0,10] adds 10 deg about the bone's own z (%.4f deg)", ang);
    } else {
        CHECK(0, "offset retarget ran");
    }
    skc_model_free(&src);
    skc_model_free(&tgt);
    skc_model_free(&tgt2);
    skc_model_free(&tgt3);
}

static void test_translation_modes(void)
{
    printf("-- translation modes none / first / all / scaled (source cm, target m)\n");
    skc_model src, tgt;
    make_biped(&src, 100.0f); /* centimetres: hips 100 above the origin */
    add_biped_motion(&src, "take", 100.0f);
    reset_log();

    /* none */
    make_biped(&tgt, 1.0f);
    const skc_anim *out = run_map(
        "{\"auto_match\": true, \"bones\": {\"Hips\": {\"source\": \"Hips\", \"translation\": "
        "\"none\"}}, \"clips\": [{\"name\": \"n\"}]}",
        &tgt, &src, "n", NULL);
    CHECK(out && !find_channel(out, 0)->translation_count,
          "none: no translation keys on the root; it keeps its bind translation");
    CHECK(out && !find_channel(out, 3)->translation_count,
          "none is the default for bones other than the root");
    skc_model_free(&tgt);

    /* all, with unit_scale */
    make_biped(&tgt, 1.0f);
    out = run_map("{\"auto_match\": true, \"unit_scale\": 0.01, \"translation\": \"all\","
                  " \"bones\": {\"Hips\": {\"source\": \"Hips\", \"translation\": \"all\"}},"
                  " \"clips\": [{\"name\": \"a\"}]}",
                  &tgt, &src, "a", NULL);
    if (out) {
        double worst = 0;
        for (double t = 0; t <= 1.0001; t += 0.25) {
            for (size_t j = 0; j < src.joint_count; ++j) {
                float st[3], sr[4], ss[3], tt[3], tr[4], ts[3];
                local_at(&src, &src.anims[0], j, t, st, sr, ss);
                local_at(&tgt, out, j, t, tt, tr, ts);
                for (int k = 0; k < 3; ++k) {
                    double d = fabs(st[k] * 0.01 - tt[k]);
                    if (d > worst)
                        worst = d;
                }
            }
        }
        CHECK(worst < 1e-5,
              "all + unit_scale 0.01: every local translation is the source's / "
              "100 (worst %.2g m)",
              worst);
    } else {
        CHECK(0, "all ran");
    }
    skc_model_free(&tgt);

    /* first */
    make_biped(&tgt, 1.0f);
    out = run_map("{\"auto_match\": true, \"unit_scale\": 0.01,"
                  " \"bones\": {\"Hips\": {\"source\": \"Hips\", \"translation\": \"first\"}},"
                  " \"clips\": [{\"name\": \"f\", \"start\": 0.25}]}",
                  &tgt, &src, "f", NULL);
    if (out) {
        const skc_channel *ch = find_channel(out, 0);
        int held = ch->translation_count == 4;
        for (size_t i = 0; held && i < ch->translation_count; ++i) {
            held = fabsf(ch->translation[i].value[1] - 0.98f) < 1e-5f &&
                   fabsf(ch->translation[i].value[2] - 0.125f) < 1e-5f;
        }
        CHECK(held, "first (clip starting at 0.25 s): the source's position there, "
                    "(0, 0.98, 0.125) m, held on all 4 keys");
        CHECK(fabs(out->duration - 0.75) < 1e-9 && ch->rotation[0].time == 0.0,
              "start 0.25: duration 0.75 s, keys start at 0");
    } else {
        CHECK(0, "first ran");
    }
    skc_model_free(&tgt);

    /* scaled (the root's default), auto ratio: a target of half the height */
    make_biped(&tgt, 0.5f);
    skc_retarget_result res = {0};
    out = run_map("{\"auto_match\": true, \"clips\": [{\"name\": \"s\"}]}", &tgt, &src, "s", &res);
    if (out) {
        float g[10][16], p[3];
        globals_at(&tgt, out, 1.0, g);
        origin(p, g[0]);
        /* k = 0.5 m / 100 cm; travel 50 cm -> 0.25 m; the feet's lowest
         * point over the clip is 2 cm under rest, so the hips stand at
         * k * (98 - (-2))... at t = 1 the source hips are at 100. */
        float g0[10][16], q[3];
        globals_at(&src, &src.anims[0], 1.0, g0);
        origin(q, g0[0]);
        double ground_s = 1e9;
        for (double t = 0; t <= 1.0001; t += 0.25) {
            globals_at(&src, &src.anims[0], t, g0);
            for (int j = 0; j < 10; ++j) {
                if (g0[j][13] < ground_s)
                    ground_s = g0[j][13];
            }
        }
        double expect_y = 0.0 + 0.005 * (100.0 - ground_s);
        CHECK(fabs(p[2] - 0.25) < 1e-4 && fabs(p[0]) < 1e-5 && fabs(p[1] - expect_y) < 1e-4,
              "scaled: root at t=1 is (0, %.4f, 0.25) m: travel 50 cm * 0.005, height above "
              "the clip's lowest joint * 0.005 (got %.4f %.4f %.4f)",
              expect_y, p[0], p[1], p[2]);
        CHECK(res.clip_count == 1 && res.clips[0].root_joint == 0 && res.clips[0].loop == 1 &&
                  !res.clips[0].has_speed,
              "result: clip s, root joint 0 (Hips), loops");
    } else {
        CHECK(0, "scaled ran");
    }
    skc_retarget_result_free(&res);
    skc_model_free(&tgt);

    /* scaled, explicit ratio; and a non-root bone scaled */
    make_biped(&tgt, 0.5f);
    out =
        run_map("{\"auto_match\": true, \"height_ratio\": 0.01,"
                " \"bones\": {\"LeftArm\": {\"source\": \"LeftArm\", \"translation\": \"scaled\"}},"
                " \"clips\": [{\"name\": \"s2\"}]}",
                &tgt, &src, "s2", NULL);
    if (out) {
        float g[10][16], p[3], tr[3], r[4], s[3];
        globals_at(&tgt, out, 1.0, g);
        origin(p, g[0]);
        local_at(&tgt, out, 3, 0.5, tr, r, s);
        CHECK(fabs(p[2] - 0.5) < 1e-4, "height_ratio 0.01: travel 50 cm -> 0.5 m (%.4f)", p[2]);
        CHECK(fabsf(tr[0] - 0.2f) < 1e-5f && fabsf(tr[1] - 0.2f) < 1e-5f,
              "a non-root bone scaled: (20, 20) cm * 0.01 = (0.2, 0.2) (%.4f %.4f)", tr[0], tr[1]);
    } else {
        CHECK(0, "explicit ratio ran");
    }
    skc_model_free(&tgt);
    skc_model_free(&src);
}

static void test_base_clip(void)
{
    printf("-- base clip for unmapped bones, on its own duration\n");
    skc_model src, tgt;
    make_biped(&src, 1.0f);
    /* A 2.5 s source with keys every 0.125 s: arm sweeps. */
    skc_anim *a = add_anim(&src, "long", 2.5);
    double t[21], lower[21];
    for (int i = 0; i < 21; ++i) {
        t[i] = 0.125 * i;
        lower[i] = -4.0 * i;
    }
    add_rot_keys(a, 3, 21, t, 0, 0, 1, lower);

    make_biped(&tgt, 1.0f);
    /* The target's own 1 s idle: Spine (unmapped) rocks about z, Neck nods. */
    skc_anim *idle = add_anim(&tgt, "idle", 1.0);
    const double it[3] = {0, 0.5, 1.0};
    const double rock[3] = {0, 30, 0};
    add_rot_keys(idle, 1, 3, it, 0, 0, 1, rock);
    add_rot_keys(idle, 2, 3, it, 1, 0, 0, rock);
    reset_log();
    const skc_anim *out =
        run_map("{\"bones\": {\"Hips\": \"Hips\", \"LeftArm\": \"LeftArm\", \"LeftForeArm\": "
                "\"LeftForeArm\"},"
                " \"clips\": [{\"name\": \"wave\", \"anim\": \"long\", \"base\": \"idle\"}]}",
                &tgt, &src, "wave", NULL);
    CHECK(out != NULL, "retarget with base ran");
    if (!out) {
        skc_model_free(&src);
        skc_model_free(&tgt);
        return;
    }
    idle = &tgt.anims[0]; /* appending may have moved the array */
    CHECK(fabs(out->duration - 2.5) < 1e-9, "the clip has the source's duration (2.5 s)");
    const skc_channel *neck = find_channel(out, 2);
    double worst = 0;
    int checked = 0;
    for (size_t i = 0; neck && i < neck->rotation_count; ++i) {
        double tt = neck->rotation[i].time;
        float expect[4];
        skc_sample_key4(idle->channels[1].rotation, 3, fmod(tt, 1.0), expect);
        double d = skr_quat_angle(expect, neck->rotation[i].value) * 180.0 / PI;
        if (d > worst)
            worst = d;
        checked++;
    }
    CHECK(neck && checked == 21 && worst < 0.01,
          "unmapped Neck = idle at t mod 1 s, at all %d keys (worst %.5f deg)", checked, worst);
    CHECK(find_channel(out, 1) && find_channel(out, 1)->rotation_count == 21,
          "unmapped Spine carries the base clip's rocking");
    CHECK(find_channel(out, 7) == NULL, "unmapped LeftUpLeg, not in the base clip: no channel");
    /* The arm hangs from the rocking spine yet points where the source arm does. */
    float gs[10][16], gt[10][16];
    double worst_arm = 0;
    for (int i = 0; i < 21; ++i) {
        globals_at(&src, a, t[i], gs);
        globals_at(&tgt, out, t[i], gt);
        double d = segment_angle((const float(*)[16])gs, 3, 4, (const float(*)[16])gt, 3, 4, NULL);
        if (d > worst_arm)
            worst_arm = d;
    }
    CHECK(worst_arm < 1.0,
          "the mapped arm under the base-driven spine keeps the source's "
          "model-space direction (worst %.4f deg)",
          worst_arm);
    skc_model_free(&src);
    skc_model_free(&tgt);
}

static void test_root_motion_and_speed(void)
{
    printf("-- root motion and speed\n");
    skc_model src, tgt;
    make_biped(&src, 1.0f);
    skc_anim *a = add_anim(&src, "inplace", 1.0);
    const double t[3] = {0, 0.5, 1.0};
    const float pos[3][3] = {{0, 1, 0}, {0.05f, 0.97f, 0}, {0, 1, 0}};
    add_pos_keys(a, 0, 3, t, pos);
    const double lower[3] = {0, -40, 0};
    add_rot_keys(a, 3, 3, t, 0, 0, 1, lower);
    make_biped(&tgt, 1.0f);
    reset_log();
    skc_retarget_result res = {0};
    const skc_anim *out = run_map(
        "{\"auto_match\": true, \"bones\": {\"Hips\": {\"source\": \"Hips\", \"translation\": "
        "\"all\"}}, \"clips\": [{\"name\": \"walk\", \"speed\": 1.3,"
        " \"direction\": [0, 0, 1], \"loop\": true}]}",
        &tgt, &src, "walk", &res);
    CHECK(out != NULL, "retarget with speed ran");
    if (out) {
        const skc_channel *hips = find_channel(out, 0);
        CHECK(hips && hips->translation_count == 3 &&
                  fabsf(hips->translation[2].value[2] - 1.3f) < 1e-5f &&
                  fabsf(hips->translation[1].value[2] - 0.65f) < 1e-5f &&
                  fabsf(hips->translation[1].value[0] - 0.05f) < 1e-5f &&
                  fabsf(hips->translation[1].value[1] - 0.97f) < 1e-5f,
              "the root travels 1.3 m/s along +z on top of its in-place sway and bob");
        int found_speed = 0, found_dir = 0;
        for (size_t i = 0; i < tgt.meta_count; ++i) {
            if (strcmp(tgt.meta[i].key, "clip.walk.speed") == 0 &&
                strcmp(tgt.meta[i].value, "1.29999995") == 0) {
                found_speed = 1;
            }
            if (strcmp(tgt.meta[i].key, "clip.walk.direction") == 0 &&
                strcmp(tgt.meta[i].value, "0 0 1") == 0) {
                found_dir = 1;
            }
        }
        CHECK(found_speed && found_dir,
              "META clip.walk.speed=1.29999995 and clip.walk.direction=\"0 0 1\"");
        CHECK(res.clip_count == 1 && res.clips[0].has_speed && res.clips[0].root_joint == 0 &&
                  res.clips[0].loop == 1,
              "result: speed, root joint Hips, loop");

        /* skc_retarget_apply sets what the resampler cannot know. */
        skc_model clips;
        memset(&clips, 0, sizeof(clips));
        clips.clips = calloc(2, sizeof(*clips.clips));
        clips.clip_count = 2;
        clips.clips[0].name = skc_strdup("other");
        clips.clips[0].root_joint = 5;
        clips.clips[1].name = skc_strdup("walk");
        clips.clips[1].root_joint = 7;
        clips.clips[1].flags = 0;
        reset_log();
        int rc = skc_retarget_apply(&clips, &res, "out.skp", &logger);
        CHECK(rc == 0 && clips.clips[1].root_joint == 0 && (clips.clips[1].flags & SKP_CLIP_LOOP) &&
                  clips.clips[0].root_joint == 5,
              "apply: walk gets root joint 0 and the loop flag; other clips untouched");
        free(res.clips[0].name);
        res.clips[0].name = skc_strdup("gone");
        res.clips[0].loop = 0;
        cap.quiet = 1;
        rc = skc_retarget_apply(&clips, &res, "out.skp", &logger);
        CHECK(rc == -1 && count_id(SKC_MSG_CLIP_NOT_FOUND) == 1,
              "apply: a clip that was not resampled is error %d", (int)SKC_MSG_CLIP_NOT_FOUND);
        skc_model_free(&clips);
    }
    skc_retarget_result_free(&res);

    /* No loop, and translation none on the root: nothing travels. */
    reset_log();
    out = run_map(
        "{\"auto_match\": true, \"bones\": {\"Hips\": {\"source\": \"Hips\","
        " \"translation\": \"none\"}}, \"clips\": [{\"name\": \"still\", \"loop\": false}]}",
        &tgt, &src, "still", &res);
    CHECK(out && res.clip_count == 1 && res.clips[0].root_joint == SKP_NONE &&
              res.clips[0].loop == 0,
          "root translation none: no root joint; loop false is passed on");
    skc_retarget_result_free(&res);
    skc_model_free(&src);
    skc_model_free(&tgt);
}

static void test_zup_source(void)
{
    printf("-- a Z-up source through source_rotation\n");
    skc_model src, tgt;
    make_biped(&src, 1.0f);
    add_biped_motion(&src, "take", 1.0f);
    /* Rotate the whole source so its up is +z: a new top joint turns it. */
    skc_model zsrc;
    memset(&zsrc, 0, sizeof(zsrc));
    float r[4];
    quat_axis(r, 1, 0, 0, 90.0); /* y -> z */
    add_joint_r(&zsrc, "ZUp", -1, 0, 0, 0, r);
    for (size_t j = 0; j < src.joint_count; ++j) {
        const skc_joint *s = &src.joints[j];
        add_joint_r(&zsrc, s->name, s->parent + 1, s->translation[0], s->translation[1],
                    s->translation[2], s->rotation);
    }
    skc_anim *za = add_anim(&zsrc, "take", 1.0);
    const skc_anim *sa = &src.anims[0];
    za->channels = calloc(sa->channel_count, sizeof(*za->channels));
    za->channel_count = sa->channel_count;
    for (size_t c = 0; c < sa->channel_count; ++c) {
        const skc_channel *from = &sa->channels[c];
        skc_channel *to = &za->channels[c];
        to->joint = from->joint + 1;
        to->rotation_count = from->rotation_count;
        to->rotation = malloc((from->rotation_count + 1) * sizeof(*to->rotation));
        if (from->rotation_count) {
            memcpy(to->rotation, from->rotation, from->rotation_count * sizeof(*to->rotation));
        }
        to->translation_count = from->translation_count;
        to->translation = malloc((from->translation_count + 1) * sizeof(*to->translation));
        if (from->translation_count) {
            memcpy(to->translation, from->translation,
                   from->translation_count * sizeof(*to->translation));
        }
    }
    make_apose(&tgt);
    reset_log();
    char json[1024];
    snprintf(json, sizeof(json),
             "{\"source_rotation\": [-90, 0, 0], %s, \"clips\": [{\"name\": \"walk\"}]}",
             apose_bones);
    const skc_anim *out = run_map(json, &tgt, &zsrc, "walk", NULL);
    CHECK(out != NULL, "retarget ran");
    if (out) {
        float gs[11][16], gt[10][16], c[4];
        const float deg[3] = {-90, 0, 0};
        skc_map_euler_to_quat(c, deg);
        double worst = 0;
        for (double t = 0; t <= 1.0001; t += 0.25) {
            globals_at(&zsrc, za, t, gs);
            globals_at(&tgt, out, t, gt);
            double d = segment_angle((const float(*)[16])gt, 4, 5, (const float(*)[16])gs, 4, 5, c);
            if (d > worst)
                worst = d;
            d = segment_angle((const float(*)[16])gt, 8, 9, (const float(*)[16])gs, 9, 10, c);
            if (d > worst)
                worst = d;
        }
        CHECK(worst < 1.0, "arm and shin directions match after the axis change (worst %.4f deg)",
              worst);
        globals_at(&tgt, out, 1.0, gt);
        CHECK(fabsf(gt[1][14] - 0.45f) < 1e-3f && fabsf(gt[1][13] - 0.9f) < 0.05f,
              "the source's travel (along its -y) arrives as +z travel scaled by the height "
              "ratio 0.9, hips upright (z %.4f, y %.4f)",
              gt[1][14], gt[1][13]);
    }
    skc_model_free(&src);
    skc_model_free(&zsrc);
    skc_model_free(&tgt);
}

static void test_by_name(void)
{
    printf("-- without a map: by node name\n");
    skc_model src, tgt;
    memset(&src, 0, sizeof(src));
    memset(&tgt, 0, sizeof(tgt));
    add_joint(&tgt, "root", -1, 0, 0, 0);
    add_joint(&tgt, "pelvis", 0, 0, 1, 0);
    add_joint(&tgt, "spine_01", 1, 0, 0.2f, 0);
    add_anim(&tgt, "Take 001", 1.0);
    add_joint(&src, "Armature", -1, 0, 0, 0);
    add_joint(&src, "pelvis", 0, 0, 1, 0);
    add_joint(&src, "spine_01", 1, 0, 0.2f, 0);
    skc_anim *a = add_anim(&src, "Take 001", 0.5);
    const double t[2] = {0, 0.5};
    const double d[2] = {0, 30};
    const float pos[2][3] = {{0, 1, 0}, {0, 1, 0.4f}};
    add_rot_keys(a, 0, 2, t, 0, 1, 0, d);
    add_rot_keys(a, 2, 2, t, 1, 0, 0, d);
    add_pos_keys(a, 1, 2, t, pos);
    add_pos_keys(a, 0, 2, t, pos);
    reset_log();
    cap.quiet = 1;
    skc_retarget_result res = {0};
    int rc = skc_retarget_by_name(&tgt, &src, "/x/run.fbx", &res, &logger);
    const skc_anim *out = find_anim(&tgt, "run");
    CHECK(rc == 0 && out && tgt.anim_count == 2,
          "clip named after the file (\"run\") because \"Take 001\" is taken");
    CHECK(count_id(SKC_MSG_ANIM_UNMATCHED_CHANNEL) == 1 && logger.warning_count == 1,
          "the unmatched Armature channel is one warning %d", (int)SKC_MSG_ANIM_UNMATCHED_CHANNEL);
    if (out) {
        const skc_channel *sp = find_channel(out, 2);
        CHECK(out->channel_count == 2 && sp && sp->rotation_count == 2 &&
                  memcmp(sp->rotation, src.anims[0].channels[1].rotation,
                         2 * sizeof(*sp->rotation)) == 0 &&
                  find_channel(out, 1)->translation_count == 2,
              "matched channels copied key for key");
        CHECK(res.clip_count == 1 && res.clips[0].root_joint == 1 && res.clips[0].loop == -1,
              "root joint: the topmost matched joint with translation keys (pelvis)");
    }
    skc_retarget_result_free(&res);
    rc = skc_retarget_by_name(&tgt, &src, "/x/run.fbx", NULL, &logger);
    CHECK(rc == 0 && find_anim(&tgt, "run_2"), "a second run is named run_2");

    skc_model other;
    memset(&other, 0, sizeof(other));
    add_joint(&other, "nothing", -1, 0, 0, 0);
    reset_log();
    cap.quiet = 1;
    rc = skc_retarget_by_name(&other, &src, "run.fbx", NULL, &logger);
    CHECK(rc == -1 && count_id(SKC_MSG_MAP_NO_MATCH) == 1 && other.anim_count == 0,
          "no name matches: error %d, nothing added", (int)SKC_MSG_MAP_NO_MATCH);
    skc_model_free(&other);
    skc_model_free(&src);
    skc_model_free(&tgt);
}

static void test_misuse(void)
{
    printf("-- a map not validated against these models is refused\n");
    skc_model src, tgt;
    make_biped(&src, 1.0f);
    add_biped_motion(&src, "take", 1.0f);
    make_biped(&tgt, 1.0f);
    reset_log();
    cap.quiet = 1;
    const char *json = "{\"bones\": {\"Hips\": \"Hips\"}}";
    skc_map *map = skc_map_parse(json, strlen(json), "m.json", &logger);
    int rc = skc_retarget(&tgt, &src, map, "s.bvh", NULL, &logger);
    CHECK(rc == -1 && tgt.anim_count == 0 && count_id(SKC_MSG_USAGE) == 1,
          "skc_retarget before skc_map_validate: error, target unchanged");
    skc_map_free(map);
    skc_model_free(&src);
    skc_model_free(&tgt);
}

static const char *env_dir(const char *name)
{
    const char *v = getenv(name);
    return v && v[0] ? v : NULL;
}

static int file_exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f) {
        fclose(f);
        return 1;
    }
    return 0;
}

/* Bone direction check over a real pair: every mapped target bone with
 * exactly one mapped child, against the source's mapped pair. */
static void test_sample_assets(void)
{
    printf("-- assets/maps/sample.json: sample_walk.bvh onto sample.x, through the importer\n");
    const char *root = env_dir("SKELCONV_SOURCE_DIR");
    char model_path[1024], anim_path[1024], map_path[1024];
    snprintf(model_path, sizeof(model_path), "%s/assets/sample/sample.x", root ? root : ".");
    snprintf(anim_path, sizeof(anim_path), "%s/assets/sample/sample_walk.bvh", root ? root : ".");
    snprintf(map_path, sizeof(map_path), "%s/assets/maps/sample.json", root ? root : ".");
    if (!file_exists(model_path) || !file_exists(anim_path) || !file_exists(map_path)) {
        printf("SKIP: (this part only) %s, %s or %s is missing\n", model_path, anim_path, map_path);
        return;
    }
    skc_model tgt, src;
    memset(&tgt, 0, sizeof(tgt));
    memset(&src, 0, sizeof(src));
    reset_log();
    int rc = skc_import_file(model_path, NULL, &tgt, &logger);
    rc |= skc_import_file(anim_path, NULL, &src, &logger);
    CHECK(rc == 0, "both files import");
    skc_map *map = rc == 0 ? skc_map_load(map_path, &logger) : NULL;
    CHECK(map != NULL, "the map loads");
    if (map && skc_map_validate(map, &tgt, &src, &logger) == 0) {
        CHECK(count_id(SKC_MSG_MAP_UNUSED_BONE) == 0, "validates with no unused bone");
        size_t before = tgt.anim_count;
        skc_retarget_result res = {0};
        rc = skc_retarget(&tgt, &src, map, anim_path, &res, &logger);
        CHECK(rc == 0 && tgt.anim_count == before + map->clip_count, "retarget ran");
        if (rc == 0) {
            const skc_anim *out = &tgt.anims[before];
            const skc_anim *sa = &src.anims[map->clips[0].source_anim];
            float(*gs)[16] = malloc(src.joint_count * sizeof(*gs));
            float(*gt)[16] = malloc(tgt.joint_count * sizeof(*gt));
            double worst = 0;
            int pairs = 0;
            double start = map->clips[0].has_start ? map->clips[0].start : 0.0;
            for (double t = 0; t <= out->duration + 1e-9; t += out->duration / 8.0) {
                globals_at(&src, sa, start + t, gs);
                globals_at(&tgt, out, t, gt);
                for (size_t b = 0; b < map->bone_count; ++b) {
                    int tj = map->bones[b].target_joint, child = -1, n = 0;
                    for (size_t c = 0; c < map->bone_count; ++c) {
                        int k = map->bones[c].target_joint;
                        int p = tgt.joints[k].parent;
                        while (p >= 0) {
                            int mapped = 0;
                            for (size_t e = 0; e < map->bone_count; ++e) {
                                mapped |= map->bones[e].target_joint == p;
                            }
                            if (mapped)
                                break;
                            p = tgt.joints[p].parent;
                        }
                        if (p == tj) {
                            child = (int)c;
                            n++;
                        }
                    }
                    int has_offset = map->bones[b].has_offset;
                    skc_map_rest rest = map->bones[b].rest ? map->bones[b].rest : map->rest;
                    if (n != 1 || has_offset || (rest && rest != SKC_MAP_REST_ALIGN)) {
                        continue;
                    }
                    double d =
                        segment_angle((const float(*)[16])gt, tj, map->bones[child].target_joint,
                                      (const float(*)[16])gs, map->bones[b].source_joint,
                                      map->bones[child].source_joint, map->source_rotation);
                    if (d > worst)
                        worst = d;
                    pairs++;
                }
            }
            CHECK(pairs > 0 && worst < 1.0,
                  "every aimed bone points where the BVH's does (%d checks, worst %.4f deg)", pairs,
                  worst);
            /* The walk's root motion, scaled by hip height (90 cm of leg in
             * the BVH, 0.90 m in sample.x), and feet that reach the floor. */
            int pelvis = skc_model_find_joint(&tgt, "pelvis");
            int foot_l = skc_model_find_joint(&tgt, "foot_l");
            int foot_r = skc_model_find_joint(&tgt, "foot_r");
            double zmin = 1e9, zmax = -1e9, ymin = 1e9, ymax = -1e9, fmin = 1e9;
            if (pelvis >= 0 && foot_l >= 0 && foot_r >= 0) {
                for (int i = 0; i <= 64; ++i) {
                    globals_at(&tgt, out, out->duration * i / 64.0, gt);
                    if (gt[pelvis][14] < zmin)
                        zmin = gt[pelvis][14];
                    if (gt[pelvis][14] > zmax)
                        zmax = gt[pelvis][14];
                    if (gt[pelvis][13] < ymin)
                        ymin = gt[pelvis][13];
                    if (gt[pelvis][13] > ymax)
                        ymax = gt[pelvis][13];
                    if (gt[foot_l][13] < fmin)
                        fmin = gt[foot_l][13];
                    if (gt[foot_r][13] < fmin)
                        fmin = gt[foot_r][13];
                }
            }
            double speed = (zmax - zmin) / out->duration;
            CHECK(fabs(speed - 1.30 * 0.90 / 0.92) < 0.05,
                  "pelvis travels along +z at %.3f m/s (130 cm/s scaled by 0.90 m / 92 cm)", speed);
            CHECK(ymin > 0.85 && ymax < 1.0 && fmin > 0.07 && fmin < 0.09,
                  "pelvis height %.3f .. %.3f m (knees bent, standing 0.98); the ankles come "
                  "down to %.3f m, their rest height 0.08",
                  ymin, ymax, fmin);
            CHECK(res.clip_count == 1 && res.clips[0].root_joint == (uint32_t)pelvis &&
                      res.clips[0].loop == 1,
                  "clip walk: root joint pelvis, loops");
            free(gs);
            free(gt);
        }
        skc_retarget_result_free(&res);
    } else {
        CHECK(0, "the map validates against the sample files");
    }
    skc_map_free(map);
    skc_model_free(&tgt);
    skc_model_free(&src);
}

/* The seed dwarf (never committed) walks with avatar_walk.bvh's legs while
 * its own AnimationSet0 keeps driving head and arms; the BVH walks in place,
 * so the clip gets a speed. The BVH's lThigh is on +x, which on the dwarf
 * is rhip's side: sides are mapped by where they are, not by their names. */
static const char *dwarf_map =
    "{\"root\": \"middle\", \"bones\": {\"middle\": \"hip\","
    " \"spine2\": {\"source\": \"abdomen\", \"rest\": \"delta\"},"
    " \"Joint75\": {\"source\": \"chest\", \"rest\": \"delta\"},"
    " \"rhip\": \"lThigh\", \"rknee\": \"lShin\", \"rankle\": \"lFoot\","
    " \"lhip\": \"rThigh\", \"lknee\": \"rShin\", \"lankle\": \"rFoot\"},"
    " \"clips\": [{\"name\": \"walk\", \"base\": \"AnimationSet0\", \"speed\": 20}]}";

static void test_seed_dwarf(void)
{
    printf("-- seed assets: avatar_walk.bvh onto dwarf.x with AnimationSet0 as base\n");
    const char *seed = env_dir("SKELCONV_SEED_DIR");
    char model_path[1024], anim_path[1024];
    snprintf(model_path, sizeof(model_path), "%s/dwarf/dwarf.x", seed ? seed : "");
    snprintf(anim_path, sizeof(anim_path), "%s/dwarf/avatar_walk.bvh", seed ? seed : "");
    if (!seed || !file_exists(model_path) || !file_exists(anim_path)) {
        printf("SKIP: (this part only) SKELCONV_SEED_DIR has no dwarf/\n");
        return;
    }
    skc_model tgt, src;
    memset(&tgt, 0, sizeof(tgt));
    memset(&src, 0, sizeof(src));
    reset_log();
    cap.quiet = 1;
    int rc = skc_import_file(model_path, NULL, &tgt, &logger);
    rc |= skc_import_file(anim_path, NULL, &src, &logger);
    CHECK(rc == 0 && tgt.anim_count == 1 && src.anim_count == 1, "both seed files import");
    if (rc != 0) {
        skc_model_free(&tgt);
        skc_model_free(&src);
        return;
    }
    cap.quiet = 0;
    skc_retarget_result res = {0};
    const skc_anim *out = run_map(dwarf_map, &tgt, &src, "walk", &res);
    CHECK(out != NULL, "the map validates and applies");
    if (out) {
        const skc_anim *sa = &src.anims[0];
        const skc_anim *base = &tgt.anims[0];
        int hipL = skc_model_find_joint(&tgt, "lhip"), kneeL = skc_model_find_joint(&tgt, "lknee");
        int ankL = skc_model_find_joint(&tgt, "lankle"), hipR = skc_model_find_joint(&tgt, "rhip");
        int kneeR = skc_model_find_joint(&tgt, "rknee"),
            ankR = skc_model_find_joint(&tgt, "rankle");
        int sThL = skc_model_find_joint(&src, "lThigh"), sShL = skc_model_find_joint(&src, "lShin");
        int sFtL = skc_model_find_joint(&src, "lFoot"), sThR = skc_model_find_joint(&src, "rThigh");
        int sShR = skc_model_find_joint(&src, "rShin"), sFtR = skc_model_find_joint(&src, "rFoot");
        int head = skc_model_find_joint(&tgt, "head");
        int middle = skc_model_find_joint(&tgt, "middle");
        float(*gs)[16] = malloc(src.joint_count * sizeof(*gs));
        float(*gt)[16] = malloc(tgt.joint_count * sizeof(*gt));
        double worst = 0, worst_head = 0;
        for (int i = 0; i <= 8; ++i) {
            double t = out->duration * i / 8.0;
            globals_at(&src, sa, t, gs);
            globals_at(&tgt, out, t, gt);
            const int pairs[4][4] = {{hipR, kneeR, sThL, sShL},
                                     {kneeR, ankR, sShL, sFtL},
                                     {hipL, kneeL, sThR, sShR},
                                     {kneeL, ankL, sShR, sFtR}};
            for (int k = 0; k < 4; ++k) {
                double d = segment_angle((const float(*)[16])gt, pairs[k][0], pairs[k][1],
                                         (const float(*)[16])gs, pairs[k][2], pairs[k][3], NULL);
                if (d > worst)
                    worst = d;
            }
            float t1[3], r1[4], s1[3], t2[3], r2[4], s2[3];
            local_at(&tgt, out, (size_t)head, t, t1, r1, s1);
            local_at(&tgt, base, (size_t)head, fmod(t, base->duration), t2, r2, s2);
            double d = skr_quat_angle(r1, r2) * 180.0 / PI;
            if (d > worst_head)
                worst_head = d;
        }
        CHECK(worst < 1.0, "both thighs and shins point where the BVH's do (worst %.4f deg)",
              worst);
        /* Exactly at the output's keys (the source's times); between them
         * the base clip was sampled at the source's rate. */
        double worst_key = 0;
        const skc_channel *hc = find_channel(out, head);
        for (size_t i = 0; hc && i < hc->rotation_count; ++i) {
            float r2[4], t2[3], s2[3];
            double t = hc->rotation[i].time;
            local_at(&tgt, base, (size_t)head, fmod(t, base->duration), t2, r2, s2);
            double d = skr_quat_angle(hc->rotation[i].value, r2) * 180.0 / PI;
            if (d > worst_key)
                worst_key = d;
        }
        CHECK(hc && worst_key < 0.01 && worst_head < 1.0,
              "the head keeps AnimationSet0's motion: %.5f deg at the %zu keys, %.3f between",
              worst_key, hc ? hc->rotation_count : 0, worst_head);
        globals_at(&tgt, out, 0.0, gt);
        float z0 = gt[middle][14];
        globals_at(&tgt, out, out->duration, gt);
        float z1 = gt[middle][14], y1 = gt[middle][13];
        CHECK(fabs((z1 - z0) - 20.0 * out->duration) < 0.5 && y1 > 20.0f && y1 < 40.0f,
              "the in-place walk travels 20 units/s along +z (%.2f over %.3f s), hips at "
              "a dwarf's height (%.2f)",
              z1 - z0, out->duration, y1);
        free(gs);
        free(gt);

        /* Through the resampler: the clip gets its loop flag and root joint. */
        cap.quiet = 1;
        rc = skc_resample(&tgt, NULL, model_path, &logger);
        rc |= skc_retarget_apply(&tgt, &res, model_path, &logger);
        const skc_clip *walk = NULL;
        for (size_t c = 0; c < tgt.clip_count; ++c) {
            if (strcmp(tgt.clips[c].name, "walk") == 0) {
                walk = &tgt.clips[c];
            }
        }
        CHECK(rc == 0 && walk && walk->root_joint == (uint32_t)middle &&
                  (walk->flags & SKP_CLIP_LOOP) && tgt.clip_count == 2,
              "resampled: clip walk loops, root joint middle, next to AnimationSet0");
    }
    skc_retarget_result_free(&res);
    skc_model_free(&tgt);
    skc_model_free(&src);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    test_identity();
    test_tpose_to_apose();
    test_translation_modes();
    test_base_clip();
    test_root_motion_and_speed();
    test_zup_source();
    test_by_name();
    test_misuse();
    test_sample_assets();
    test_seed_dwarf();
    return tc_summary("test_retarget");
}
