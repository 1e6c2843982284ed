/* test_anim_encode.c - skc_compress (skc_anim_encode.c) on clips a test
 * builds: a 9-joint chain with a travelling root, smooth, noisy,
 * piecewise-linear, spinning, constant and bind-pose motion. Each clip is
 * compressed, written, loaded back through the runtime and measured with
 * the metric of skc_anim_error.h against the clip before compression: the
 * error never exceeds the tolerance, at whole samples and between them.
 * Also: bind-pose tracks go, constants stay constants, a spin through more
 * than half a turn uses four components, a looser tolerance gives fewer
 * bytes, the output does not depend on the number of threads, a moving
 * child codes its rotation under its parents' lossy ones (compensation),
 * and --lossless leaves the floats alone. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_anim_error.h"
#include "skc_pipeline.h"
#include "skr_math.h"
#include "test_check.h"

enum { JOINTS = 9, FRAMES = 121 };

static const float k_rate = 60.0f;

static uint32_t g_rng = 12345u;

static float noise(void)
{
    g_rng ^= g_rng << 13;
    g_rng ^= g_rng >> 17;
    g_rng ^= g_rng << 5;
    return (float)(g_rng >> 8) / 8388608.0f - 1.0f;
}

static void axis_angle(float q[4], float x, float y, float z, float radians)
{
    const float n = sqrtf(x * x + y * y + z * z), s = sinf(radians * 0.5f) / n;
    q[0] = x * s;
    q[1] = y * s;
    q[2] = z * s;
    q[3] = cosf(radians * 0.5f);
}

/* The motion of joint j at frame f, kind by kind; returns 0 for "no track". */
static int motion(int j, uint8_t kind, int f, float out[4])
{
    const float t = (float)f / k_rate;
    switch (kind) {
    case SKP_TRACK_TRANSLATION:
        if (j == 0) { /* the root walks 1.2 units a second and bobs */
            out[0] = 0.02f * sinf(6.0f * t);
            out[1] = 0.9f + 0.03f * fabsf(sinf(6.0f * t));
            out[2] = 1.2f * t;
            return 1;
        }
        if (j == 3) { /* constant, off the bind pose */
            out[0] = 0.05f;
            out[1] = 0.31f;
            out[2] = 0.0f;
            return 1;
        }
        if (j == 4) { /* the bind pose itself */
            out[0] = 0.0f;
            out[1] = 0.3f;
            out[2] = 0.0f;
            return 1;
        }
        return 0;
    case SKP_TRACK_ROTATION:
        switch (j) {
        case 0: /* spins through more than a whole turn */
            axis_angle(out, 0, 1, 0, 4.0f * t);
            return 1;
        case 1: /* smooth */
            axis_angle(out, 1, 0, 0.3f, 0.6f * sinf(5.0f * t));
            return 1;
        case 2: /* noisy, about 0.2 degrees */
            axis_angle(out, 0.2f, 1, 0, 0.4f * sinf(3.0f * t) + 0.0035f * noise());
            return 1;
        case 5: { /* piecewise linear, a kink every 7 frames */
            const int k = f / 7;
            const float a = (float)(k % 2 ? 7 - f % 7 : f % 7) / 7.0f;
            axis_angle(out, 0, 0, 1, 0.5f * a);
            return 1;
        }
        case 6: /* constant, off the bind pose */
            axis_angle(out, 1, 1, 0, 0.3f);
            return 1;
        case 7: /* fast */
            axis_angle(out, 0, 1, 1, 1.2f * sinf(14.0f * t));
            return 1;
        default:
            return 0;
        }
    case SKP_TRACK_SCALE:
        if (j == 8) {
            out[0] = out[1] = out[2] = 1.0f + 0.1f * sinf(4.0f * t);
            return 1;
        }
        return 0;
    default:
        return 0;
    }
}

/* m as a chain of count joints named prefix0, prefix1, ..., each offset_y[j]
 * above its parent in a bind pose of no turn and unit scale, with one clip
 * (clip_name, FRAMES frames at k_rate) and room for track_cap tracks. */
static skc_clip *chain_model(skc_model *m, int count, const char *prefix, const float *offset_y,
                             const char *clip_name, size_t track_cap)
{
    memset(m, 0, sizeof(*m));
    m->joint_count = (uint32_t)count;
    m->joints = calloc((size_t)count, sizeof(skc_joint));
    for (int j = 0; j < count; ++j) {
        char name[16];
        snprintf(name, sizeof(name), "%s%d", prefix, j);
        m->joints[j].name = skc_strdup(name);
        m->joints[j].parent = j - 1;
        m->joints[j].translation[1] = offset_y[j];
        m->joints[j].rotation[3] = 1.0f;
        m->joints[j].scale[0] = m->joints[j].scale[1] = m->joints[j].scale[2] = 1.0f;
        skr_mat4_identity(m->joints[j].inverse_bind);
    }
    m->clip_count = 1;
    m->clips = calloc(1, sizeof(skc_clip));
    skc_clip *c = &m->clips[0];
    c->name = skc_strdup(clip_name);
    c->sample_rate = k_rate;
    c->frame_count = FRAMES;
    c->duration = (float)(FRAMES - 1) / k_rate;
    c->tracks = calloc(track_cap, sizeof(skc_track));
    return c;
}

static void build(skc_model *m)
{
    g_rng = 12345u; /* the same noise every time */
    float offset[JOINTS];
    for (int j = 0; j < JOINTS; ++j)
        offset[j] = j == 0 ? 0.9f : 0.3f;
    skc_clip *c = chain_model(m, JOINTS, "j", offset, "motion", 3 * JOINTS);
    c->root_joint = 0;
    c->flags = SKP_CLIP_LOOP;
    for (int j = 0; j < JOINTS; ++j) {
        for (uint8_t kind = 1; kind <= 3; ++kind) {
            float v[4];
            if (!motion(j, kind, 0, v))
                continue;
            skc_track *t = &c->tracks[c->track_count++];
            const int n = kind == SKP_TRACK_ROTATION ? 4 : 3;
            t->joint = (uint16_t)j;
            t->kind = kind;
            t->encoding = SKP_TRACK_UNIFORM;
            t->values = malloc(sizeof(float) * n * FRAMES);
            for (int f = 0; f < FRAMES; ++f) {
                motion(j, kind, f, v);
                memcpy(t->values + n * f, v, sizeof(float) * n);
            }
        }
    }
}

static skr_pack *bake(skc_model *m, const skc_compress_desc *desc, uint8_t **bytes, size_t *size);
static double measure(const skr_pack *pack, const skr_pack *ref, double shell);

/* A cycle: three joints that turn through one period of a sine over the
 * clip, so that the last frame is the first, under a root that travels in
 * a line. With the closing key (format 2.2) the rotations' last keys cost
 * a few bits: the clip is stored with clip flag bit 2, and it samples
 * within the tolerance. */
static void build_cycle(skc_model *m, int close_loop)
{
    static const float k_offset[3] = {0.0f, 0.4f, 0.4f};
    skc_clip *c = chain_model(m, 3, "cycle", k_offset, "cycle", 4);
    c->flags = SKP_CLIP_LOOP;
    /* Tracks by joint, then kind: the root's travel first. */
    for (int k = 0; k < 4; ++k) {
        const int j = k == 0 ? 3 : k - 1;
        skc_track *t = &c->tracks[c->track_count++];
        const int n = j == 3 ? 3 : 4;
        t->joint = (uint16_t)(j == 3 ? 0 : j);
        t->kind = j == 3 ? SKP_TRACK_TRANSLATION : SKP_TRACK_ROTATION;
        t->encoding = SKP_TRACK_UNIFORM;
        t->values = malloc(sizeof(float) * (size_t)n * FRAMES);
        for (int f = 0; f < FRAMES; ++f) {
            /* One period over frames 0 .. FRAMES - 1, or a period that
             * ends a third of a turn later. */
            const double phase =
                2.0 * 3.14159265358979 * f / (FRAMES - 1) * (close_loop ? 1 : 1.33);
            float *v = t->values + n * f;
            if (j == 3) {
                v[0] = 0.0f;
                v[1] = 0.0f;
                v[2] = 0.02f * (float)f;
            } else {
                const double a = 0.6 * sin(phase + j);
                v[0] = (float)sin(a / 2);
                v[1] = 0.0f;
                v[2] = 0.0f;
                v[3] = (float)cos(a / 2);
            }
        }
    }
}

static void test_closing_key(void)
{
    skc_compress_desc lossless = {0}, desc = {0};
    lossless.lossless = 1;
    for (int close_loop = 1; close_loop >= 0; --close_loop) {
        skc_model m, r;
        uint8_t *bytes = NULL, *ref_bytes = NULL;
        size_t size = 0, ref_size = 0;
        build_cycle(&m, close_loop);
        build_cycle(&r, close_loop);
        const double height = skc_model_height(&r);
        skr_pack *ref = bake(&r, &lossless, &ref_bytes, &ref_size);
        skr_pack *pack = bake(&m, &desc, &bytes, &size);
        if (pack && ref) {
            const skr_clip *c = &pack->clips[0];
            const double eps = SKC_DEFAULT_MAX_ERROR * height;
            const double err = measure(pack, ref, SKC_DEFAULT_SHELL * height);
            printf("cycle %s: %u stream bytes, closing key %s, error %.3f of the tolerance\n",
                   close_loop ? "that ends where it began" : "that ends elsewhere", c->stream_size,
                   (c->flags & SKP_CLIP_CLOSING_KEY) ? "yes" : "no", err / eps);
            CHECK(err <= eps * 1.0001, "cycle: error %g above the tolerance %g", err, eps);
            if (close_loop)
                CHECK(c->flags & SKP_CLIP_CLOSING_KEY, "a closed cycle has no closing key");
        }
        skr_pack_free(pack);
        skr_pack_free(ref);
        free(bytes);
        free(ref_bytes);
        skc_model_free(&m);
        skc_model_free(&r);
    }
}

static skr_pack *bake(skc_model *m, const skc_compress_desc *desc, uint8_t **bytes, size_t *size)
{
    skc_logger log;
    memset(&log, 0, sizeof(log));
    CHECK(skc_compress(m, desc, "test", &log) == 0 && log.error_count == 0, "compress failed");
    CHECK(skc_write_pack_memory(m, bytes, size, &log) == 0, "write failed");
    skr_pack *pack = NULL;
    CHECK(skr_pack_load_memory(*bytes, *size, NULL, &pack) == SKR_OK, "pack does not load");
    return pack;
}

/* The metric's largest error of pack's clip against the reference clip of
 * ref (float tracks), at whole samples and at thirds between them. */
static double measure(const skr_pack *pack, const skr_pack *ref, double shell)
{
    return skc_clip_error(pack, &pack->clips[0], ref, &ref->clips[0], shell, 2);
}

static const skr_track *find(const skr_clip *c, uint16_t joint, uint8_t kind)
{
    for (uint32_t i = 0; i < c->track_count; ++i) {
        if (c->tracks[i].joint == joint && c->tracks[i].kind == kind)
            return &c->tracks[i];
    }
    return NULL;
}

/* Compensation, on a lever: a root that turns (with noise about 0.2
 * degrees), a short bone to a joint that turns smoothly, and a long bone
 * from there to a joint with no track. The root's rotation error reaches
 * the tip only through the short bone, so its lattice is coarse; the
 * joint's, which turns the long bone, is fine. The joint codes the local
 * rotation that turns it as the reference does under the root's lossy
 * rotation, so what it stores lies closer to that than to its own
 * reference local (which it would quantize without, and the root's error
 * would then turn the long bone). */
static void lever_rotation(int j, int f, float q[4])
{
    const float t = (float)f / k_rate;
    if (j == 0)
        axis_angle(q, 0, 0, 1, 0.3f * sinf(2.0f * t) + 0.0035f * noise());
    else
        axis_angle(q, 1, 0, 0, 0.5f * sinf(3.0f * t));
}

/* The lever model; the root's bind scale is mirror_x along x (-1: a
 * mirrored rig, as exporters write the other side of a body). */
static void build_lever(skc_model *m, float mirror_x, float ref[2][FRAMES][4])
{
    static const float k_offset[3] = {0.0f, 0.05f, 1.0f};
    g_rng = 777u;
    skc_clip *c = chain_model(m, 3, "lever", k_offset, "lever", 2);
    m->joints[0].scale[0] = mirror_x;
    for (int j = 0; j < 2; ++j) {
        skc_track *t = &c->tracks[c->track_count++];
        t->joint = (uint16_t)j;
        t->kind = SKP_TRACK_ROTATION;
        t->encoding = SKP_TRACK_UNIFORM;
        t->values = malloc(sizeof(float) * 4 * FRAMES);
        for (int f = 0; f < FRAMES; ++f) {
            lever_rotation(j, f, ref[j][f]);
            memcpy(t->values + 4 * f, ref[j][f], sizeof(float) * 4);
        }
    }
}

static void test_compensation(void)
{
    static float ref[2][FRAMES][4];
    skc_model m;
    build_lever(&m, 1.0f, ref);
    uint8_t *bytes = NULL;
    size_t size = 0;
    skc_compress_desc desc = {0};
    skr_pack *pack = bake(&m, &desc, &bytes, &size);
    double to_target = 0.0, to_local = 0.0;
    for (int f = 0; pack && f < FRAMES; ++f) {
        skr_transform out[3];
        skr_sample_job job = {pack, &pack->clips[0], (float)f / k_rate, SKR_WRAP_CLAMP, out, 3};
        CHECK(skr_sample_job_run(&job) == SKR_OK, "lever sample %d", f);
        float inv[4], t[4], target[4];
        skr_quat_conjugate(inv, out[0].rotation);
        skr_quat_mul(t, inv, ref[0][f]);
        skr_quat_mul(target, t, ref[1][f]);
        const double a = skr_quat_angle(out[1].rotation, target);
        const double b = skr_quat_angle(out[1].rotation, ref[1][f]);
        to_target += a * a;
        to_local += b * b;
    }
    to_target = sqrt(to_target / FRAMES);
    to_local = sqrt(to_local / FRAMES);
    printf("lever: the joint's rotation is %.3g rad rms from the compensated target, %.3g from "
           "its own local\n",
           to_target, to_local);
    CHECK(to_target < 0.5 * to_local,
          "the joint should code its rotation under the root's lossy one: rms %g from that, %g "
          "from its own local",
          to_target, to_local);
    const uint32_t plain = pack ? pack->clips[0].stream_size : 0;
    skr_pack_free(pack);
    free(bytes);
    skc_model_free(&m);

    /* Mirrored: the compensation works on the parents' whole transforms,
     * so the same motion costs about the same and stays inside the
     * tolerance (composing rotations alone would double the root's error
     * at the joint instead of taking it out). */
    skc_compress_desc lossless = {0};
    lossless.lossless = 1;
    uint8_t *ref_bytes = NULL;
    size_t ref_size = 0;
    build_lever(&m, -1.0f, ref);
    const double height = skc_model_height(&m);
    skr_pack *lossless_pack = bake(&m, &lossless, &ref_bytes, &ref_size);
    skc_model_free(&m);
    build_lever(&m, -1.0f, ref);
    pack = bake(&m, &desc, &bytes, &size);
    if (pack && lossless_pack) {
        const double eps = SKC_DEFAULT_MAX_ERROR * height;
        const double err = measure(pack, lossless_pack, SKC_DEFAULT_SHELL * height);
        const uint32_t mirrored = pack->clips[0].stream_size;
        printf("lever: %u stream bytes, mirrored %u (error %.3f of the tolerance)\n", plain,
               mirrored, err / eps);
        CHECK(err <= eps * 1.0001, "mirrored: error %g above the tolerance %g", err, eps);
        CHECK(mirrored <= plain + plain / 8,
              "mirrored, the same motion should cost about the same: %u bytes against %u", mirrored,
              plain);
    }
    skr_pack_free(pack);
    skr_pack_free(lossless_pack);
    free(bytes);
    free(ref_bytes);
    skc_model_free(&m);
}

int main(void)
{
    skc_model ref_model, m;
    uint8_t *ref_bytes = NULL, *bytes = NULL;
    size_t ref_size = 0, size = 0;
    skc_compress_desc lossless = {0};
    lossless.lossless = 1;

    build(&ref_model);
    skr_pack *ref = bake(&ref_model, &lossless, &ref_bytes, &ref_size);
    const double height = skc_model_height(&ref_model);
    const double shell = SKC_DEFAULT_SHELL * height;
    CHECK(ref && ref->clips[0].stream == NULL && ref->clips[0].track_count == 10,
          "--lossless keeps every float track");

    size_t previous = 0;
    static const double tolerances[] = {5.6e-4, 1e-4, 5.6e-5, 2e-5};
    for (size_t k = 0; k < sizeof tolerances / sizeof tolerances[0]; ++k) {
        skc_compress_desc desc = {0};
        desc.max_error = tolerances[k];
        build(&m);
        skr_pack *pack = bake(&m, &desc, &bytes, &size);
        if (!pack || !ref)
            break;
        const skr_clip *c = &pack->clips[0];
        const double eps = tolerances[k] * height;
        const double err = measure(pack, ref, shell);
        printf("max error %.1e of the height: %u stream bytes, error %.3f of it (stored %.3f)\n",
               tolerances[k], c->stream_size, err / eps, c->max_error / eps);
        CHECK(err <= eps * 1.0001, "error %g above the tolerance %g", err, eps);
        CHECK(fabs(c->max_error - err) <= 0.05 * eps, "stored error %g, measured %g",
              (double)c->max_error, err);
        CHECK(previous == 0 || c->stream_size > previous,
              "a tighter tolerance should cost bytes: %u after %zu", c->stream_size, previous);
        previous = c->stream_size;
        CHECK(find(c, 4, SKP_TRACK_TRANSLATION) == NULL, "the bind-pose track should go");
        const skr_track *cst = find(c, 3, SKP_TRACK_TRANSLATION);
        CHECK(cst && cst->encoding == SKP_TRACK_CONSTANT, "the constant translation stays one");
        const skr_track *cr = find(c, 6, SKP_TRACK_ROTATION);
        CHECK(cr && cr->encoding == SKP_TRACK_CONSTANT, "the constant rotation stays one");
        /* Constants keep few significant bits (zstd stores zeros cheaply):
         * x, y and z of both with their low 8 mantissa bits clear, which a
         * float midpoint of the range has by chance once in 256. */
        for (int which = 0; which < 2 && cst && cr; ++which) {
            const skr_track *t = which ? cr : cst;
            const uint32_t index = (uint32_t)(t - c->tracks);
            size_t need = 0;
            float *all = NULL, v[4] = {0.0f, 0.0f, 0.0f, 0.0f};
            CHECK(skr_track_unpack(pack, c, index, NULL, 0, &need) == SKR_OK && need >= 3 &&
                      (all = malloc(need * sizeof(float))) != NULL &&
                      skr_track_unpack(pack, c, index, all, need, NULL) == SKR_OK,
                  "constant unpacks");
            if (all)
                memcpy(v, all, 3 * sizeof(float));
            free(all);
            for (int i = 0; i < 3; ++i) {
                uint32_t u;
                memcpy(&u, &v[i], sizeof u);
                CHECK((u & 0xFFu) == 0, "constant %s component %d (%.9g) keeps its full mantissa",
                      which ? "rotation" : "translation", i, (double)v[i]);
            }
        }
        const skr_track *spin = find(c, 0, SKP_TRACK_ROTATION);
        skr_track_lattice lat;
        CHECK(spin && spin->encoding == SKP_TRACK_QUANTIZED &&
                  skr_track_quantization(c, (uint32_t)(spin - c->tracks), &lat) == SKR_OK &&
                  lat.components == 4,
              "the spin through more than half a turn is quantized with four components");
        /* 121 frames at 60 Hz, in segments of 16: the last segment has 8
         * intervals and ends at the last frame (format 2.1). */
        CHECK(c->flags & SKP_CLIP_SHORT_END, "the clip's last segment ends at its last frame");
        /* The root's walk along z is a line, which its levels predict all
         * but exactly, and its bob along y has a kink at every step: z's
         * residuals take fewer bits than y's (a width shift, format 2.1). */
        const skr_track *walk = find(c, 0, SKP_TRACK_TRANSLATION);
        CHECK(walk && walk->encoding == SKP_TRACK_QUANTIZED &&
                  skr_track_quantization(c, (uint32_t)(walk - c->tracks), &lat) == SKR_OK &&
                  lat.width_shift[2] > lat.width_shift[1] && lat.width_shift[3] == 0,
              "the root's translation shifts z's residual width (x %u, y %u, z %u)",
              walk ? lat.width_shift[0] : 0u, walk ? lat.width_shift[1] : 0u,
              walk ? lat.width_shift[2] : 0u);
        /* And its keys: the walk spans 2.4 units, the sway 0.04. */
        CHECK(walk && lat.key_bits_of[2] == lat.key_bits && lat.key_bits_of[0] < lat.key_bits,
              "the root's keys: %u bits, x %u, z %u", lat.key_bits, lat.key_bits_of[0],
              lat.key_bits_of[2]);
        if (walk)
            printf("  root translation: width shifts x %u, y %u, z %u; key bits %u, x %u, y %u, "
                   "z %u\n",
                   lat.width_shift[0], lat.width_shift[1], lat.width_shift[2], lat.key_bits,
                   lat.key_bits_of[0], lat.key_bits_of[1], lat.key_bits_of[2]);
        skr_pack_free(pack);
        if (k == 2) {
            /* The default tolerance with one thread and with four: the
             * same bytes. */
            skc_model m1;
            uint8_t *b1 = NULL;
            size_t s1 = 0;
            skc_compress_desc one = {0}, four = {0};
            one.threads = 1;
            four.threads = 4;
            build(&m1);
            skr_pack *p1 = bake(&m1, &one, &b1, &s1);
            skr_pack_free(p1);
            skc_model_free(&m1);
            uint8_t *b4 = NULL;
            size_t s4 = 0;
            build(&m1);
            p1 = bake(&m1, &four, &b4, &s4);
            skr_pack_free(p1);
            skc_model_free(&m1);
            CHECK(s1 == s4 && memcmp(b1, b4, s1) == 0 && s1 == size && memcmp(b1, bytes, s1) == 0,
                  "the output depends on the number of threads");
            free(b1);
            free(b4);
        }
        free(bytes);
        skc_model_free(&m);
    }

    /* The spin turns by 4 rad/s for 2 s: past half a turn, so it keeps
     * four components. */
    {
        skc_compress_desc desc = {0};
        build(&m);
        skr_pack *pack = bake(&m, &desc, &bytes, &size);
        const skr_clip *c = &pack->clips[0];
        const skr_track *spin = find(c, 0, SKP_TRACK_ROTATION);
        const skr_track *smooth = find(c, 1, SKP_TRACK_ROTATION);
        uint64_t spin_bits = 0, smooth_bits = 0;
        skr_track_stored_bits(c, (uint32_t)(spin - c->tracks), &spin_bits);
        skr_track_stored_bits(c, (uint32_t)(smooth - c->tracks), &smooth_bits);
        printf("spin: %llu bits, smooth rotation %llu bits over %d frames\n",
               (unsigned long long)spin_bits, (unsigned long long)smooth_bits, FRAMES);
        CHECK(spin_bits > 0 && smooth_bits > 0);

        skr_pack_free(pack);
        free(bytes);
        skc_model_free(&m);
    }
    skr_pack_free(ref);
    free(ref_bytes);
    skc_model_free(&ref_model);
    test_compensation();
    test_closing_key();
    return tc_summary("test_anim_encode");
}
