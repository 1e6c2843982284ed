/*
 * test_resample.c - skc_sample_key3/key4, skc_resample_default_rate and
 * skc_resample (tools/skelconv/skc_resample.c).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_pipeline.h"
#include "skelpack.h"
#include "skr_math.h"
#define TEST_CHECK_VERBOSE
#include "test_check.h"
#include "test_log_capture.h"

#define TEST_PI 3.14159265358979323846

static int near_d(double a, double b, double eps)
{
    return fabs(a - b) <= eps;
}

/* A model with a 3-joint chain (0 <- 1 <- 2) and a fourth root joint 3. */
static void model_init(skc_model *m)
{
    memset(m, 0, sizeof(*m));
    m->joint_count = 4;
    m->joints = calloc(4, sizeof(skc_joint));
    const int32_t parents[4] = {-1, 0, 1, -1};
    for (int i = 0; i < 4; ++i) {
        char name[16];
        snprintf(name, sizeof(name), "j%d", i);
        m->joints[i].name = skc_strdup(name);
        m->joints[i].parent = parents[i];
        m->joints[i].rotation[3] = 1.0f;
        m->joints[i].scale[0] = m->joints[i].scale[1] = m->joints[i].scale[2] = 1.0f;
        skr_mat4_identity(m->joints[i].inverse_bind);
    }
}

static skc_anim *model_add_anim(skc_model *m, const char *name, double duration, size_t channels)
{
    m->anims = realloc(m->anims, (m->anim_count + 1) * sizeof(skc_anim));
    skc_anim *a = &m->anims[m->anim_count++];
    memset(a, 0, sizeof(*a));
    a->name = skc_strdup(name);
    a->duration = duration;
    a->ticks_per_second = 1.0;
    a->channel_count = channels;
    a->channels = calloc(channels ? channels : 1, sizeof(skc_channel));
    return a;
}

static skc_key3 *keys3(size_t n, const double *times, const float (*values)[3])
{
    skc_key3 *k = malloc(n * sizeof(*k));
    for (size_t i = 0; i < n; ++i) {
        k[i].time = times[i];
        memcpy(k[i].value, values[i], sizeof(k[i].value));
    }
    return k;
}

/* Channel ch drives joint with n translation keys. */
static void set_translation(skc_channel *ch, uint32_t joint, size_t n, const double *times,
                            const float (*values)[3])
{
    ch->joint = joint;
    ch->translation = keys3(n, times, values);
    ch->translation_count = n;
}

static skc_key3 *uniform_keys3(size_t n, double rate)
{
    skc_key3 *k = malloc(n * sizeof(*k));
    for (size_t i = 0; i < n; ++i) {
        k[i].time = (double)i / rate;
        k[i].value[0] = (float)sin((double)i * 0.3);
        k[i].value[1] = (float)i;
        k[i].value[2] = 0.0f;
    }
    return k;
}

static void test_sample_key3(void)
{
    const double t[3] = {0.0, 0.1, 0.5};
    const float v[3][3] = {{0, 0, 0}, {1, 10, -1}, {3, 30, -3}};
    skc_key3 *k = keys3(3, t, v);
    float o[3];
    skc_sample_key3(k, 3, 0.05, o);
    CHECK(near_d(o[0], 0.5, 1e-6) && near_d(o[1], 5.0, 1e-5) && near_d(o[2], -0.5, 1e-6),
          "key3: non-uniform keys, t=0.05 lies halfway between keys 0 and 1 (%g %g %g)", o[0], o[1],
          o[2]);
    skc_sample_key3(k, 3, 0.3, o);
    CHECK(near_d(o[0], 2.0, 1e-6) && near_d(o[1], 20.0, 1e-5),
          "key3: t=0.3 lies halfway in the long 0.1..0.5 gap (%g %g)", o[0], o[1]);
    skc_sample_key3(k, 3, -1.0, o);
    CHECK(o[0] == 0.0f && o[1] == 0.0f, "key3: before the first key gives the first value");
    skc_sample_key3(k, 3, 9.0, o);
    CHECK(o[0] == 3.0f && o[1] == 30.0f, "key3: after the last key gives the last value");
    int exact = 1;
    for (int i = 0; i < 3; ++i) {
        skc_sample_key3(k, 3, t[i], o);
        exact &= memcmp(o, v[i], sizeof(o)) == 0;
    }
    CHECK(exact, "key3: sampling exactly at each key time returns the key's bits");
    skc_sample_key3(k, 1, 123.0, o);
    CHECK(memcmp(o, v[0], sizeof(o)) == 0, "key3: a single key is constant at any time");
    skc_sample_key3(k, 1, -5.0, o);
    CHECK(memcmp(o, v[0], sizeof(o)) == 0, "key3: a single key is constant before it too");
    free(k);

    /* Sub-tick keys: run.fbx has keys 0.1 tick (1/300 s at 30 ticks/s) apart. */
    const double st[3] = {0.0, 0.1 / 30.0, 1.0 / 30.0};
    const float sv[3][3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    k = keys3(3, st, sv);
    skc_sample_key3(k, 3, 0.05 / 30.0, o);
    CHECK(near_d(o[0], 0.5, 1e-5), "key3: sub-tick keys interpolate inside 0.1 tick (%g)", o[0]);
    skc_sample_key3(k, 3, 0.55 / 30.0, o);
    CHECK(near_d(o[0], 1.5, 1e-5), "key3: and across the following 0.9 tick gap (%g)", o[0]);
    free(k);
}

static void test_sample_key4(void)
{
    /* q0 = identity, q1 = -(90 degrees about +Y): the same rotation as +90,
     * written on the far hemisphere. The shortest arc passes 45 degrees. */
    const float s = (float)sin(TEST_PI / 4.0), c = (float)cos(TEST_PI / 4.0);
    skc_key4 k[2] = {{0.0, {0, 0, 0, 1}}, {1.0, {0, -s, 0, -c}}};
    float o[4];
    skc_sample_key4(k, 2, 0.5, o);
    const float q45[4] = {0, (float)sin(TEST_PI / 8.0), 0, (float)cos(TEST_PI / 8.0)};
    const float angle = skr_quat_angle(o, q45);
    CHECK(angle < 1e-3f,
          "key4: slerp takes the shortest arc when keys are q and -q "
          "(%.6f rad from 45 degrees)",
          angle);
    float len = sqrtf(o[0] * o[0] + o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
    CHECK(near_d(len, 1.0, 1e-5), "key4: the slerped quaternion is unit length (%g)", len);
    skc_sample_key4(k, 2, 1.0, o);
    CHECK(memcmp(o, k[1].value, sizeof(o)) == 0, "key4: exact at the last key time");
    skc_sample_key4(k, 2, 0.0, o);
    CHECK(memcmp(o, k[0].value, sizeof(o)) == 0, "key4: exact at the first key time");
    skc_sample_key4(k, 1, 0.7, o);
    CHECK(memcmp(o, k[0].value, sizeof(o)) == 0, "key4: a single key is constant");
}

static double rate_of(size_t n, double source_rate)
{
    skc_anim a = {0};
    skc_channel ch = {0};
    ch.translation = uniform_keys3(n, source_rate);
    ch.translation_count = n;
    a.channels = &ch;
    a.channel_count = 1;
    a.duration = (double)(n - 1) / source_rate;
    const double r = skc_resample_default_rate(&a);
    free(ch.translation);
    return r;
}

static void test_default_rate(void)
{
    double r = rate_of(121, 120.0);
    CHECK(r == 120.0, "rate: a 120 Hz source (BVH) stays 120 Hz (%g)", r);
    r = rate_of(121, 1.0 / 0.008333);
    CHECK(r == 120.0, "rate: BVH frame time 0.008333 s snaps to 120 Hz (%g)", r);
    r = rate_of(31, 30.0);
    CHECK(r == 30.0, "rate: a 30 Hz source stays 30 Hz (%g)", r);
    r = rate_of(16, 14.9999);
    CHECK(fabs(r - 30.0) < 1e-3 && ceil(15.0 / 14.9999 * r - 1e-9) == 30.0,
          "rate: 14.9999 Hz snaps to 15 and doubles to 30, 30 intervals with every key on a "
          "sample (%.6f)",
          r);
    r = rate_of(21, 20.0);
    CHECK(r == 40.0, "rate: 20 Hz keys (dwarf.x at 20 ticks/s) become 40 Hz (%g)", r);
    r = rate_of(25, 24.0);
    CHECK(r == 48.0, "rate: 24 Hz keys become 48 Hz, keeping every key on a sample (%g)", r);
    r = rate_of(11, 2.0);
    CHECK(r == 30.0, "rate: sparse hand-keyed 2 Hz keys get the 30 Hz minimum (%g)", r);
    r = rate_of(101, 1000.0);
    CHECK(r == 240.0, "rate: 1000 Hz keys are clamped to 240 Hz (%g)", r);
    r = rate_of(1, 30.0);
    CHECK(r == 30.0, "rate: a single key gives 30 Hz (%g)", r);

    /* Pooled median: one channel with 0.1-tick keys among many 1-tick ones
     * (run.fbx) keeps the clip at 30 Hz. */
    skc_anim a = {0};
    skc_channel ch[4] = {{0}};
    for (int i = 0; i < 3; ++i) {
        ch[i].joint = (uint32_t)i;
        ch[i].rotation_count = 23;
        ch[i].rotation = calloc(23, sizeof(skc_key4));
        for (int k = 0; k < 23; ++k) {
            ch[i].rotation[k].time = k / 30.0;
            ch[i].rotation[k].value[3] = 1.0f;
        }
    }
    ch[3].joint = 3;
    ch[3].translation_count = 31;
    ch[3].translation = calloc(31, sizeof(skc_key3));
    for (int k = 0; k < 31; ++k) {
        ch[3].translation[k].time = k <= 10 ? k * 0.1 / 30.0 : (k - 9) / 30.0;
    }
    a.channels = ch;
    a.channel_count = 4;
    r = skc_resample_default_rate(&a);
    CHECK(r == 30.0, "rate: a few 0.1-tick keys in one channel do not raise a 30 Hz clip (%g)", r);
    for (int i = 0; i < 4; ++i) {
        free(ch[i].rotation);
        free(ch[i].translation);
    }
}

static int cmp_gap(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

/* A 37.5 Hz glTF clip (BrainStem): 1309 keys at float32 times k / 37.5,
 * whose median gap (0.02664 s) says 37.537 Hz, which would give 1310
 * intervals over the 34.88 s and put samples up to half a frame off the
 * keys. The rate that keeps every key on a sample is taken instead. */
static void test_default_rate_grid(void)
{
    enum { KEYS = 1309 };
    skc_anim a = {0};
    skc_channel ch = {0};
    ch.rotation = calloc(KEYS, sizeof(skc_key4));
    ch.rotation_count = KEYS;
    for (int k = 0; k < KEYS; ++k) {
        ch.rotation[k].time = (double)(float)(k / 37.5);
        ch.rotation[k].value[3] = 1.0f;
    }
    a.channels = &ch;
    a.channel_count = 1;
    a.duration = ch.rotation[KEYS - 1].time;
    double r = skc_resample_default_rate(&a);
    const double intervals = ceil(a.duration * r - 1e-9);
    double worst = 0.0;
    for (int k = 0; k < KEYS; ++k) {
        const double at = ch.rotation[k].time * intervals / a.duration;
        worst = fmax(worst, fabs(at - nearbyint(at)));
    }
    CHECK(intervals == KEYS - 1 && worst < 0.01,
          "rate: float32 37.5 Hz keys get %.0f intervals at %.6f Hz (want %d), keys within %.4f "
          "samples of one",
          intervals, r, KEYS - 1, worst);
    /* Irregular keys (each up to a quarter frame off the grid) are on no
     * grid: the median gap's rate stays. */
    uint32_t seed = 99u;
    for (int k = 0; k < KEYS; ++k) {
        seed = seed * 1664525u + 1013904223u;
        const double jitter = ((double)(seed >> 8) / 16777216.0 - 0.5) * 0.5;
        ch.rotation[k].time = k == 0 ? 0.0 : (k + jitter) / 37.5;
    }
    a.duration = ch.rotation[KEYS - 1].time;
    double *gaps = malloc((KEYS - 1) * sizeof(double));
    for (int k = 1; k < KEYS; ++k) {
        gaps[k - 1] = ch.rotation[k].time - ch.rotation[k - 1].time;
    }
    qsort(gaps, KEYS - 1, sizeof(double), cmp_gap);
    const double median_rate = 1.0 / gaps[(KEYS - 2) / 2];
    free(gaps);
    r = skc_resample_default_rate(&a);
    CHECK(fabs(r - median_rate) < 1e-9 * median_rate,
          "rate: keys on no grid keep the median gap's rate (%.6f, want %.6f)", r, median_rate);
    free(ch.rotation);
}

/* The median gap is selected, not sorted for: shuffled gaps of a few sizes
 * (many equal, as real keys are), odd and even counts, against the median
 * a full sort gives. The rates are off every common rate so none snaps. */
static void test_default_rate_median(void)
{
    static const double hz[] = {33, 37, 41, 53, 67, 83, 107};
    uint32_t seed = 12345u;
    int all = 1;
    for (int trial = 0; trial < 200; ++trial) {
        const size_t n = 2 + (size_t)(trial * 37 % 500); /* gaps = keys - 1 */
        double *gaps = malloc(n * sizeof(double));
        double *sorted = malloc(n * sizeof(double));
        skc_key3 *k = calloc(n + 1, sizeof(skc_key3));
        const int kinds = 1 + trial % 7;
        double t = 0.0;
        for (size_t i = 0; i < n; ++i) {
            seed = seed * 1664525u + 1013904223u;
            gaps[i] = 1.0 / hz[(seed >> 16) % (uint32_t)kinds];
            if (trial % 5 == 0) {
                gaps[i] = 1.0 / hz[i * kinds / n]; /* sorted runs */
            }
            sorted[i] = gaps[i];
            t += gaps[i];
            k[i + 1].time = t;
        }
        qsort(sorted, n, sizeof(double), cmp_gap);
        skc_anim a = {0};
        skc_channel ch = {0};
        ch.translation = k;
        ch.translation_count = n + 1;
        a.channels = &ch;
        a.channel_count = 1;
        a.duration = t;
        const double r = skc_resample_default_rate(&a);
        /* Sums of gaps round, so a recomputed gap may differ in its last bits. */
        const double want = 1.0 / sorted[(n - 1) / 2];
        if (!near_d(r, want, want * 1e-9)) {
            CHECK(0, "rate: median of %zu shuffled gaps (trial %d): %g, a sort says %g", n, trial,
                  r, want);
            all = 0;
        }
        free(gaps);
        free(sorted);
        free(k);
    }
    CHECK(all, "rate: the median gap equals a full sort's in 200 shuffled trials");
}

static void test_resample_clip(void)
{
    skc_model m;
    model_init(&m);
    capture cap = {{0}};
    skc_logger log = {capture_fn, &cap};

    /* Clip 0: 1.01 s; joint 2 translation moves, joint 0 rotation moves,
     * joint 1 has constant scale keys, joint 3 rotation keys differ by 1e-8. */
    skc_anim *a = model_add_anim(&m, "walk", 1.01, 3);
    a->channels[0].joint = 2;
    const double tt[3] = {0.0, 0.4, 1.01};
    const float tv[3][3] = {{0, 0, 0}, {1, 2, 3}, {0, 0, 5}};
    a->channels[0].translation = keys3(3, tt, tv);
    a->channels[0].translation_count = 3;
    const float sv[2][3] = {{2, 2, 2}, {2, 2, 2}};
    const double st[2] = {0.0, 1.0};
    a->channels[0].scale = keys3(2, st, sv);
    a->channels[0].scale_count = 2;
    a->channels[1].joint = 0;
    a->channels[1].rotation = calloc(3, sizeof(skc_key4));
    a->channels[1].rotation_count = 3;
    const float s = (float)sin(TEST_PI / 4.0), c = (float)cos(TEST_PI / 4.0);
    const skc_key4 rk[3] = {{0.0, {0, 0, 0, 1}}, {0.5, {0, -s, 0, -c}}, {1.01, {0, 0, 0, -1}}};
    memcpy(a->channels[1].rotation, rk, sizeof(rk));
    a->channels[2].joint = 3;
    a->channels[2].rotation = calloc(2, sizeof(skc_key4));
    a->channels[2].rotation_count = 2;
    const skc_key4 ck[2] = {{0.0, {0, 0, 0, 1}}, {1.0, {1e-8f, 0, 0, 1}}};
    memcpy(a->channels[2].rotation, ck, sizeof(ck));

    /* Clip 1: zero duration, one translation key on joint 1. */
    skc_anim *b = model_add_anim(&m, "pose", 0.0, 1);
    b->channels[0].joint = 1;
    b->channels[0].translation = keys3(1, tt, tv);
    b->channels[0].translation_count = 1;
    a = &m.anims[0]; /* model_add_anim may have moved it */

    skc_resample_desc desc = {0};
    desc.rate = 30.0;
    int rc = skc_resample(&m, &desc, "test", &log);
    CHECK(rc == 0 && m.clip_count == 2, "resample: 2 anims give 2 clips (rc %d)", rc);
    if (rc != 0 || m.clip_count != 2) {
        skc_model_free(&m);
        return;
    }
    const skc_clip *k = &m.clips[0];
    CHECK(k->frame_count == 32, "resample: 1.01 s at 30 Hz is ceil(30.3)+1 = 32 frames (%u)",
          k->frame_count);
    CHECK(near_d(k->sample_rate, 31.0 / 1.01, 1e-4),
          "resample: effective rate (frames-1)/duration = %g", k->sample_rate);
    CHECK(near_d((k->frame_count - 1) / k->sample_rate, k->duration, 1e-6),
          "resample: the last sample lies at the duration");
    CHECK(k->flags == SKP_CLIP_LOOP, "resample: clips are flagged SKP_CLIP_LOOP");
    CHECK(k->track_count == 4, "resample: 4 tracks (j0 R, j2 T, j2 S, j3 R); j1 has none (%zu)",
          k->track_count);
    int sorted = 1;
    for (size_t i = 1; i < k->track_count; ++i) {
        const skc_track *p = &k->tracks[i - 1], *q = &k->tracks[i];
        sorted &= p->joint < q->joint || (p->joint == q->joint && p->kind < q->kind);
    }
    CHECK(sorted, "resample: tracks sorted by joint, then kind");
    if (k->track_count == 4) {
        const skc_track *r0 = &k->tracks[0], *t2 = &k->tracks[1], *s2 = &k->tracks[2],
                        *r3 = &k->tracks[3];
        CHECK(r0->joint == 0 && r0->kind == SKP_TRACK_ROTATION && r0->encoding == SKP_TRACK_UNIFORM,
              "resample: moving rotation is SKP_TRACK_UNIFORM");
        CHECK(t2->joint == 2 && t2->kind == SKP_TRACK_TRANSLATION &&
                  t2->encoding == SKP_TRACK_UNIFORM,
              "resample: moving translation is SKP_TRACK_UNIFORM");
        CHECK(s2->encoding == SKP_TRACK_CONSTANT && s2->values[0] == 2.0f,
              "resample: equal scale keys give SKP_TRACK_CONSTANT (2, 2, 2)");
        CHECK(r3->encoding == SKP_TRACK_CONSTANT,
              "resample: rotation keys 1e-8 apart are constant (within 1e-7)");
        float last[3];
        skc_sample_key3(a->channels[0].translation, 3, 1.01, last);
        CHECK(memcmp(&t2->values[31 * 3], last, sizeof(last)) == 0 && last[2] == 5.0f,
              "resample: last translation sample equals the last key (0 0 5)");
        float mid[3];
        skc_sample_key3(a->channels[0].translation, 3, 12.0 * 1.01 / 31.0, mid);
        CHECK(memcmp(&t2->values[12 * 3], mid, sizeof(mid)) == 0,
              "resample: sample 12 equals skc_sample_key3 at 12 * duration / 31");
        int hemi = 1;
        for (uint32_t f = 1; f < k->frame_count; ++f) {
            hemi &= skr_quat_dot(&r0->values[f * 4], &r0->values[(f - 1) * 4]) >= 0.0f;
        }
        CHECK(hemi, "resample: neighbouring rotation samples stay in one hemisphere");
    }
    CHECK(k->root_joint == 2,
          "resample: root joint is the topmost joint with a moving translation (%u)",
          k->root_joint);
    const skc_clip *p = &m.clips[1];
    CHECK(p->frame_count == 1 && p->duration == 0.0f && p->sample_rate > 0.0f,
          "resample: a zero-length clip has 1 frame and a positive rate");
    CHECK(p->root_joint == 1,
          "resample: a clip without the model's root-motion joint uses its topmost "
          "translated joint (%u)",
          p->root_joint);

    /* Rates out of range. */
    const double bad[4] = {-1.0, 1001.0, NAN, INFINITY};
    for (int i = 0; i < 4; ++i) {
        memset(&cap, 0, sizeof(cap));
        desc.rate = bad[i];
        rc = skc_resample(&m, &desc, "test", &log);
        CHECK(rc == -1 && cap.count[SKC_MSG_BAD_RATE] == 1,
              "resample: rate %g is rejected with SKC_MSG_BAD_RATE", bad[i]);
    }
    desc.rate = 1000.0;
    rc = skc_resample(&m, &desc, "test", &log);
    CHECK(rc == 0 && m.clips[0].frame_count == 1011,
          "resample: rate 1000 is accepted (1011 frames) and re-running replaces the clips");

    /* Too many frames. */
    m.anims[0].duration = 2000.0;
    memset(&cap, 0, sizeof(cap));
    rc = skc_resample(&m, &desc, "test", &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_TOO_MANY_FRAMES] == 1,
          "resample: 2000 s at 1000 Hz exceeds SKP_MAX_FRAMES (SKC_MSG_TOO_MANY_FRAMES)");
    m.anims[0].duration = 1.01;

    /* Default rate: the keys above are sparse, so 30 Hz. */
    desc.rate = 0.0;
    rc = skc_resample(&m, &desc, "test", &log);
    CHECK(rc == 0 && m.clips[0].frame_count == 32,
          "resample: the default rate for sparse keys is 30 Hz (32 frames)");
    skc_model_free(&m);
}

static void test_root_choice(void)
{
    /* The model's root-motion joint is the topmost one whose translation
     * moves in any clip; a clip that has it uses it even where it stays
     * still, rather than a moving arm. */
    skc_model m;
    model_init(&m);
    skc_logger log = {0};
    const double tt[2] = {0.0, 1.0};
    const float still[2][3] = {{0, 1, 0}, {0, 1, 0}};
    const float moving[2][3] = {{0, 1, 0}, {0, 1, 4}};
    skc_anim *a = model_add_anim(&m, "run", 1.0, 2);
    set_translation(&a->channels[0], 0, 2, tt, still);
    set_translation(&a->channels[1], 1, 2, tt, moving);
    skc_anim *b = model_add_anim(&m, "idle", 1.0, 2);
    set_translation(&b->channels[0], 1, 2, tt, still);
    set_translation(&b->channels[1], 2, 2, tt, moving);
    skc_anim *c = model_add_anim(&m, "none", 1.0, 0);
    (void)c;
    int rc = skc_resample(&m, NULL, "test", &log);
    CHECK(rc == 0 && m.clips[0].root_joint == 1,
          "root: in 'run' joint 1 moves and joint 0 (above it) stays still: root 1 (%u)",
          m.clips[0].root_joint);
    CHECK(rc == 0 && m.clips[1].root_joint == 1,
          "root: in 'idle' joint 1 is still but is the model's root joint: root 1, not "
          "the moving joint 2 (%u)",
          m.clips[1].root_joint);
    CHECK(rc == 0 && m.clips[2].root_joint == SKP_NONE && m.clips[2].track_count == 0,
          "root: a clip without translation has root SKP_NONE and no tracks");
    skc_model_free(&m);
}

static void test_duplicate_channel(void)
{
    /* Two channels of one anim on one joint: the first is used, with a
     * SKC_MSG_DUPLICATE_CHANNEL warning (not DUPLICATE_NODE: no node was
     * renamed). */
    skc_model m;
    model_init(&m);
    capture cap;
    memset(&cap, 0, sizeof(cap));
    skc_logger log = {capture_fn, &cap, 0, 0, 0};
    const double tt[2] = {0.0, 1.0};
    const float first[2][3] = {{0, 1, 0}, {0, 2, 0}};
    const float second[2][3] = {{5, 5, 5}, {6, 6, 6}};
    skc_anim *a = model_add_anim(&m, "twice", 1.0, 2);
    set_translation(&a->channels[0], 1, 2, tt, first);
    set_translation(&a->channels[1], 1, 2, tt, second);
    int rc = skc_resample(&m, NULL, "test", &log);
    CHECK(rc == 0 && cap.count[SKC_MSG_DUPLICATE_CHANNEL] == 1 &&
              cap.count[SKC_MSG_DUPLICATE_NODE] == 0 && log.warning_count == 1,
          "duplicate channel: one SKC_MSG_DUPLICATE_CHANNEL warning (%d)",
          cap.count[SKC_MSG_DUPLICATE_CHANNEL]);
    CHECK(rc == 0 && m.clip_count == 1 && m.clips[0].track_count == 1 &&
              m.clips[0].tracks[0].values[1] == 1.0f,
          "duplicate channel: one track, from the first channel");
    skc_model_free(&m);
}

int main(void)
{
    test_sample_key3();
    test_sample_key4();
    test_default_rate();
    test_default_rate_median();
    test_default_rate_grid();
    test_resample_clip();
    test_root_choice();
    test_duplicate_channel();
    return tc_summary("test_resample");
}
