/* bench_runtime.c - runtime figures: sampling cost per joint, CPU skinning
 * throughput (every implementation this CPU has) against a naive loop
 * measured in the same run, pack load time, "load to first frame" (the CPU
 * work before a player can show the pack; the player's own frame times come
 * from `player --bench-frames`, which the bench target also runs), and the
 * decode throughput of each 2.0 mesh stream (meshopt codec, dequantisation).
 *
 * Usage: bench_runtime [PACK]
 *        bench_runtime --json PACK
 *   PACK defaults to $SKELCONV_SOURCE_DIR/baked/sample.pack; when it does
 *   not exist, the load figures use a small synthetic file written to the
 *   temp directory. Sampling is also measured on synthetic packs from the
 *   test pack builder. --json prints one JSON object for PACK alone: its
 *   key sample_ns_per_joint holds forward, backward and random, the mean
 *   over the pack's clips.
 *
 * Every figure is the best of several repetitions, which is the number
 * least disturbed by other processes on a shared machine; skinning and
 * first-frame figures also give the median. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "skr_math.h"
#include "skr_pose.h"
/* internal: the mesh stream decoders, and one skinning implementation
 * (tests and this bench only) */
#include "../runtime/src/skr_mesh_decode.h"
#include "../runtime/src/skr_skin_internal.h"

#include <meshoptimizer.h>

#include "test_pack_builder.h"

static double now_s(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static uint32_t rng = 0x9E3779B9u;

static float frand(float lo, float hi)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return lo + (hi - lo) * (float)(rng >> 8) / 16777216.0f;
}

/* Keeps results alive so the compiler cannot drop the work. */
static volatile float sink;

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Median of n values; sorts them. */
static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof(double), cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ---- synthetic packs for sampling ---------------------------------------- */

#define SYN_JOINTS 80
#define SYN_RATE 30.0f
#define SYN_FRAMES 301 /* 10 s */

/* Every joint animated the way a converted clip usually is: translation and
 * rotation every frame, constant scale; as float tracks (the format 1.0
 * encoding) or quantized by the test builder at a step of 2^-14 (a lattice
 * about as fine as the converter's at its default tolerance, but with
 * random values, so no residual or key is saved: the worst case for the
 * decoder). Built with the test pack builder and loaded like any pack. */
static skr_pack *synthetic_make(int quantized)
{
    float *t = malloc(sizeof(float) * SYN_JOINTS * SYN_FRAMES * 3);
    float *r = malloc(sizeof(float) * SYN_JOINTS * SYN_FRAMES * 4);
    static const float one[3] = {1.0f, 1.0f, 1.0f};
    tpb_joint_desc *joints = calloc(SYN_JOINTS, sizeof(*joints));
    static char names[SYN_JOINTS][8];
    tpb_track_desc *tracks = calloc(3 * SYN_JOINTS, sizeof(*tracks));
    const uint8_t enc = quantized ? SKP_TRACK_QUANTIZED : SKP_TRACK_UNIFORM;
    for (uint32_t j = 0; j < SYN_JOINTS; ++j) {
        snprintf(names[j], sizeof(names[j]), "j%u", j);
        joints[j] =
            (tpb_joint_desc){names[j], (int32_t)j - 1, {0, 0.1f, 0}, {0, 0, 0, 1}, {1, 1, 1}};
        float *tj = t + (size_t)j * SYN_FRAMES * 3, *rj = r + (size_t)j * SYN_FRAMES * 4;
        for (uint32_t f = 0; f < SYN_FRAMES; ++f) {
            for (int k = 0; k < 3; ++k)
                tj[f * 3 + k] = frand(-1, 1);
            float q[4] = {frand(-0.5f, 0.5f), frand(-0.5f, 0.5f), frand(-0.5f, 0.5f), 1.0f};
            skr_quat_normalize(rj + f * 4, q);
        }
        tracks[3 * j + 0] = (tpb_track_desc){(uint16_t)j, SKP_TRACK_TRANSLATION, enc, tj, 0};
        tracks[3 * j + 1] = (tpb_track_desc){(uint16_t)j, SKP_TRACK_ROTATION, enc, rj, 0};
        tracks[3 * j + 2] =
            (tpb_track_desc){(uint16_t)j, SKP_TRACK_SCALE, SKP_TRACK_CONSTANT, one, 0};
    }
    const tpb_clip_desc clip = {"synthetic",
                                (SYN_FRAMES - 1) / SYN_RATE,
                                SYN_RATE,
                                SYN_FRAMES,
                                SKP_CLIP_LOOP,
                                0,
                                tracks,
                                3 * SYN_JOINTS,
                                1.0f / 16384.0f,
                                3,
                                0};
    skr_pack *pack = tpb_load_clips(joints, SYN_JOINTS, &clip, 1);
    free(t);
    free(r);
    free(joints);
    free(tracks);
    return pack;
}

/* ---- sampling ----------------------------------------------------------- */

enum { SAMPLE_FORWARD, SAMPLE_BACKWARD, SAMPLE_RANDOM };

static double bench_sampling(const skr_pack *pack, const skr_clip *clip, int order)
{
    enum { CALLS = 20000, REPS = 7 };
    skr_transform *pose = malloc(sizeof(skr_transform) * pack->joint_count);
    float *times = malloc(sizeof(float) * CALLS);
    float d = clip->duration > 0.0f ? clip->duration : 1.0f;
    for (int i = 0; i < CALLS; ++i) {
        float step = (float)i / 60.0f;
        times[i] = order == SAMPLE_FORWARD    ? fmodf(step, d)
                   : order == SAMPLE_BACKWARD ? d - fmodf(step, d)
                                              : frand(0.0f, d);
    }
    double best = 1e30;
    for (int rep = 0; rep < REPS; ++rep) {
        double t0 = now_s();
        for (int i = 0; i < CALLS; ++i) {
            skr_sample_job job = {pack, clip, times[i], SKR_WRAP_LOOP, pose, pack->joint_count};
            skr_sample_job_run(&job);
            sink = pose[i % pack->joint_count].rotation[0];
        }
        double t = now_s() - t0;
        if (t < best)
            best = t;
    }
    free(times);
    free(pose);
    return best * 1e9 / ((double)CALLS * pack->joint_count);
}

static void report_sampling(const char *what, const skr_pack *pack, const skr_clip *clip)
{
    uint32_t tracks = clip->track_count;
    printf("sampling %s: %u joints, %u tracks, clip \"%s\" %.2f s at %.0f Hz, %u bytes of "
           "quantized data\n"
           "  (target <= 30 ns/joint; sampling keeps no cache, so the three orders should cost "
           "the same)\n",
           what, pack->joint_count, tracks, clip->name ? clip->name : "", clip->duration,
           clip->sample_rate, clip->stream_size);
    static const char *const names[] = {"forward (1/60 s steps)", "backward", "random seek"};
    for (int o = 0; o < 3; ++o)
        printf("  %-24s %7.2f ns/joint\n", names[o], bench_sampling(pack, clip, o));
}

/* Every clip of pack, each order weighted by the clip's joints: the
 * figures of bench_runtime --json. */
static void pack_sampling(const skr_pack *pack, double out[3])
{
    for (int o = 0; o < 3; ++o) {
        double sum = 0.0;
        for (uint32_t c = 0; c < pack->clip_count; ++c)
            sum += bench_sampling(pack, &pack->clips[c], o);
        out[o] = pack->clip_count ? sum / pack->clip_count : 0.0;
    }
}

static int json_main(const char *path)
{
    skr_pack *pack = NULL;
    skr_result r = skr_pack_load_file(path, NULL, &pack);
    if (r != SKR_OK) {
        fprintf(stderr, "bench_runtime: %s: %s\n", path, skr_result_str(r));
        return 1;
    }
    double ns[3];
    pack_sampling(pack, ns);
    uint64_t stream = 0, frames = 0;
    for (uint32_t c = 0; c < pack->clip_count; ++c) {
        stream += pack->clips[c].stream_size;
        frames += pack->clips[c].frame_count;
    }
    printf("{\"pack\": \"%s\", \"joints\": %u, \"clips\": %u, \"frames\": %llu, "
           "\"stream_bytes\": %llu,\n \"sample_ns_per_joint\": {\"forward\": %.2f, "
           "\"backward\": %.2f, \"random\": %.2f}}\n",
           path, pack->joint_count, pack->clip_count, (unsigned long long)frames,
           (unsigned long long)stream, ns[0], ns[1], ns[2]);
    skr_pack_free(pack);
    return 0;
}

/* ---- skinning ----------------------------------------------------------- */

#define PALETTE_JOINTS 64

/* The straightforward loop: a 4x4 blended per vertex, its full inverse,
 * transposed, applied to the normal. This is what skr_skin_job replaces. */
static void naive_skin(uint32_t n, const float *palette, const uint16_t *joints,
                       const float *weights, const float *pos, const float *nrm, float *out_pos,
                       float *out_nrm)
{
    for (uint32_t i = 0; i < n; ++i) {
        float m[16] = {0};
        for (int k = 0; k < 4; ++k) {
            const float *p = palette + 16 * (size_t)joints[4 * i + k];
            for (int e = 0; e < 16; ++e)
                m[e] += weights[4 * i + k] * p[e];
        }
        skr_mat4_transform_point(out_pos + 3 * i, m, pos + 3 * i);
        float inv[16], it[16];
        skr_mat4_invert(inv, m);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                it[c * 4 + r] = inv[r * 4 + c];
        float v[3];
        skr_mat4_transform_vector(v, it, nrm + 3 * i);
        float l = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        float s = l > 0.0f ? 1.0f / l : 0.0f;
        out_nrm[3 * i + 0] = v[0] * s;
        out_nrm[3 * i + 1] = v[1] * s;
        out_nrm[3 * i + 2] = v[2] * s;
    }
}

typedef struct interleaved {
    float pos[3], nrm[3], uv[2];
    uint16_t joints[4];
    float weights[4];
} interleaved;

/* Vertex streams and the palette sit on 64-byte boundaries, as a renderer's
 * vertex and upload buffers do. Released with free(). */
static void *stream_alloc(size_t size)
{
    return aligned_alloc(64, (size + 63) / 64 * 64);
}

static void bench_skinning(uint32_t n, int reps)
{
    float *palette = stream_alloc(sizeof(float) * 16 * PALETTE_JOINTS);
    for (int j = 0; j < PALETTE_JOINTS; ++j) {
        float q[4] = {frand(-0.3f, 0.3f), frand(-0.3f, 0.3f), frand(-0.3f, 0.3f), 1.0f};
        float r[4], t[3] = {frand(-1, 1), frand(-1, 1), frand(-1, 1)}, s[3] = {1, 1, 1};
        skr_quat_normalize(r, q);
        skr_mat4_from_trs(palette + 16 * j, t, r, s);
    }
    float *pos = stream_alloc(sizeof(float) * 3 * n), *nrm = stream_alloc(sizeof(float) * 3 * n);
    float *w = stream_alloc(sizeof(float) * 4 * n);
    uint16_t *jt = stream_alloc(sizeof(uint16_t) * 4 * n);
    float *op = stream_alloc(sizeof(float) * 3 * n), *on = stream_alloc(sizeof(float) * 3 * n);
    float *rp = stream_alloc(sizeof(float) * 3 * n), *rn = stream_alloc(sizeof(float) * 3 * n);
    interleaved *iv = stream_alloc(sizeof(interleaved) * n);
    for (uint32_t i = 0; i < n; ++i) {
        float sum = 0;
        for (int k = 0; k < 3; ++k) {
            pos[3 * i + k] = frand(-1, 1);
            nrm[3 * i + k] = frand(-1, 1);
        }
        float nl = sqrtf(nrm[3 * i] * nrm[3 * i] + nrm[3 * i + 1] * nrm[3 * i + 1] +
                         nrm[3 * i + 2] * nrm[3 * i + 2]);
        for (int k = 0; k < 3; ++k)
            nrm[3 * i + k] /= nl;
        /* neighbouring joints, as a real mesh has */
        uint16_t base = (uint16_t)(i * PALETTE_JOINTS / n);
        for (int k = 0; k < 4; ++k) {
            jt[4 * i + k] = (uint16_t)((base + k) % PALETTE_JOINTS);
            w[4 * i + k] = frand(0.05f, 1.0f);
            sum += w[4 * i + k];
        }
        for (int k = 0; k < 4; ++k)
            w[4 * i + k] /= sum;
        memcpy(iv[i].pos, pos + 3 * i, 12);
        memcpy(iv[i].nrm, nrm + 3 * i, 12);
        iv[i].uv[0] = iv[i].uv[1] = 0.5f;
        memcpy(iv[i].joints, jt + 4 * i, 8);
        memcpy(iv[i].weights, w + 4 * i, 16);
    }

    skr_skin_job job = {0};
    job.vertex_count = n;
    job.palette = palette;
    job.palette_count = PALETTE_JOINTS;
    job.joints = jt;
    job.weights = w;
    job.in_positions = pos;
    job.in_normals = nrm;
    job.out_positions = op;
    job.out_normals = on;

    skr_skin_job ijob = job;
    ijob.joints = iv[0].joints;
    ijob.joints_stride = sizeof(interleaved);
    ijob.weights = iv[0].weights;
    ijob.weights_stride = sizeof(interleaved);
    ijob.in_positions = iv[0].pos;
    ijob.in_positions_stride = sizeof(interleaved);
    ijob.in_normals = iv[0].nrm;
    ijob.in_normals_stride = sizeof(interleaved);

    /* The same streams skinned with dual quaternions: the palette's rigid
     * motions (the K step skipped), and a scaled copy (K blended too). */
    float *dq = stream_alloc(sizeof(float) * SKR_DQ_PALETTE_FLOATS * PALETTE_JOINTS);
    float *dq_scaled = stream_alloc(sizeof(float) * SKR_DQ_PALETTE_FLOATS * PALETTE_JOINTS);
    float *scaled = stream_alloc(sizeof(float) * 16 * PALETTE_JOINTS);
    for (int j = 0; j < PALETTE_JOINTS; ++j)
        for (int e = 0; e < 16; ++e)
            scaled[16 * j + e] = palette[16 * j + e] * (e < 12 && e % 4 < 3 ? 1.1f : 1.0f);
    const skr_dq_palette_job dqj = {
        .palette = palette, .palette_count = PALETTE_JOINTS, .output = dq};
    const skr_dq_palette_job dqsj = {
        .palette = scaled, .palette_count = PALETTE_JOINTS, .output = dq_scaled};
    skr_dq_palette_job_run(&dqj);
    skr_dq_palette_job_run(&dqsj);
    skr_skin_job qjob = job;
    qjob.palette = dq;
    qjob.method = SKR_SKINNING_DUAL_QUATERNION;
    skr_skin_job qijob = ijob;
    qijob.palette = dq;
    qijob.method = SKR_SKINNING_DUAL_QUATERNION;
    skr_skin_job qsjob = qjob;
    qsjob.palette = dq_scaled;

    /* Every variant once per repetition, so all of them see the same
     * machine state; best and median over the repetitions. */
    enum {
        V_PACKED,
        V_INTERLEAVED,
        V_AVX2,
        V_PORTABLE,
        V_NAIVE,
        V_DQ_PACKED,
        V_DQ_INTERLEAVED,
        V_DQ_SCALED,
        V_DQ_AVX2,
        V_DQ_PORTABLE,
        V_DQ_PALETTE,
        V_COUNT
    };
    const skr_skin_impl best_impl = skr_skin_impl_best();
    double *t[V_COUNT];
    for (int v = 0; v < V_COUNT; ++v)
        t[v] = malloc(sizeof(double) * (size_t)reps);
    const int have_avx2 =
        skr_skin_impl_available(SKR_SKIN_IMPL_AVX2) && best_impl != SKR_SKIN_IMPL_AVX2;
    for (int rep = 0; rep < reps; ++rep) {
        double t0 = now_s();
        skr_skin_job_run(&job);
        double t1 = now_s();
        skr_skin_job_run(&ijob);
        double t2 = now_s();
        if (have_avx2)
            skr_skin_job_run_impl(&job, SKR_SKIN_IMPL_AVX2);
        double t3 = now_s();
        /* the portable path is slow; a tenth of the mesh is enough */
        skr_skin_job pjob = job;
        pjob.vertex_count = n / 10;
        skr_skin_job_run_impl(&pjob, SKR_SKIN_IMPL_PORTABLE);
        double t4 = now_s();
        naive_skin(n, palette, jt, w, pos, nrm, rp, rn);
        double t5 = now_s();
        skr_skin_job_run(&qjob);
        double t6 = now_s();
        skr_skin_job_run(&qijob);
        double t7 = now_s();
        skr_skin_job_run(&qsjob);
        double t8 = now_s();
        if (have_avx2)
            skr_skin_job_run_impl(&qjob, SKR_SKIN_IMPL_AVX2);
        double t9 = now_s();
        skr_skin_job qpjob = qjob;
        qpjob.vertex_count = n / 10;
        skr_skin_job_run_impl(&qpjob, SKR_SKIN_IMPL_PORTABLE);
        double t10 = now_s();
        skr_dq_palette_job_run(&dqj);
        double t11 = now_s();
        t[V_PACKED][rep] = t1 - t0;
        t[V_INTERLEAVED][rep] = t2 - t1;
        t[V_AVX2][rep] = t3 - t2;
        t[V_PORTABLE][rep] = (t4 - t3) * 10.0;
        t[V_NAIVE][rep] = t5 - t4;
        t[V_DQ_PACKED][rep] = t6 - t5;
        t[V_DQ_INTERLEAVED][rep] = t7 - t6;
        t[V_DQ_SCALED][rep] = t8 - t7;
        t[V_DQ_AVX2][rep] = t9 - t8;
        t[V_DQ_PORTABLE][rep] = (t10 - t9) * 10.0;
        t[V_DQ_PALETTE][rep] = t11 - t10;
    }
    /* the packed run came before the others in every repetition, so redo
     * it to compare its own output */
    skr_skin_job_run(&job);
    double err = 0;
    for (uint32_t i = 0; i < 3 * n; ++i) {
        err = fmax(err, fabs(op[i] - rp[i]));
        err = fmax(err, fabs(on[i] - rn[i]));
    }
    double best[V_COUNT], med[V_COUNT];
    for (int v = 0; v < V_COUNT; ++v) {
        best[v] = 1e30;
        for (int rep = 0; rep < reps; ++rep)
            best[v] = fmin(best[v], t[v][rep]);
        med[v] = median(t[v], reps);
        free(t[v]);
    }
    /* M vertices/s from seconds for n vertices */
#define MVPS(sec) ((double)n / (sec)*1e-6)
    const double naive = MVPS(best[V_NAIVE]);
    printf("skinning %u vertices, position + normal, 4 influences, %d joints, %d repetitions, "
           "streams 64-byte aligned, M vertices/s best (median):\n",
           n, PALETTE_JOINTS, reps);
    printf("  skr_skin_job packed streams [%-8s] %7.1f (%6.1f)  %5.1f GB/s  target >= 300: %.2fx; "
           "%.1fx naive\n",
           skr_skin_impl_name(best_impl), MVPS(best[V_PACKED]), MVPS(med[V_PACKED]),
           MVPS(best[V_PACKED]) * 72e-3, MVPS(best[V_PACKED]) / 300.0,
           MVPS(best[V_PACKED]) / naive);
    printf("  skr_skin_job interleaved    [%-8s] %7.1f (%6.1f)  %5.1f GB/s  %.1fx naive\n",
           skr_skin_impl_name(best_impl), MVPS(best[V_INTERLEAVED]), MVPS(med[V_INTERLEAVED]),
           MVPS(best[V_INTERLEAVED]) * 72e-3, MVPS(best[V_INTERLEAVED]) / naive);
    if (have_avx2)
        printf("  AVX2+FMA path, packed       [avx2    ] %7.1f (%6.1f)  %5.1f GB/s  %.1fx naive\n",
               MVPS(best[V_AVX2]), MVPS(med[V_AVX2]), MVPS(best[V_AVX2]) * 72e-3,
               MVPS(best[V_AVX2]) / naive);
    printf("  portable C path, packed     [portable] %7.1f (%6.1f)  %5.1f GB/s  %.1fx naive  (a "
           "tenth of the mesh)\n",
           MVPS(best[V_PORTABLE]), MVPS(med[V_PORTABLE]), MVPS(best[V_PORTABLE]) * 72e-3,
           MVPS(best[V_PORTABLE]) / naive);
    printf("  naive 4x4 + inverse-transpose          %7.1f (%6.1f)  baseline\n", naive,
           MVPS(med[V_NAIVE]));
    printf("  (GB/s counts the 48 bytes read and 24 written per vertex; max difference skr vs "
           "naive %.2g)\n",
           err);
    const double linear = MVPS(best[V_PACKED]);
    printf("  dual quaternion, packed     [%-8s] %7.1f (%6.1f)  %5.1f GB/s  %.2fx linear\n",
           skr_skin_impl_name(best_impl), MVPS(best[V_DQ_PACKED]), MVPS(med[V_DQ_PACKED]),
           MVPS(best[V_DQ_PACKED]) * 72e-3, MVPS(best[V_DQ_PACKED]) / linear);
    printf("  dual quaternion, interleaved[%-8s] %7.1f (%6.1f)  %5.1f GB/s  %.2fx linear\n",
           skr_skin_impl_name(best_impl), MVPS(best[V_DQ_INTERLEAVED]), MVPS(med[V_DQ_INTERLEAVED]),
           MVPS(best[V_DQ_INTERLEAVED]) * 72e-3,
           MVPS(best[V_DQ_INTERLEAVED]) / MVPS(best[V_INTERLEAVED]));
    printf("  dual quaternion with scale  [%-8s] %7.1f (%6.1f)  %5.1f GB/s  %.2fx linear  (K "
           "blended too)\n",
           skr_skin_impl_name(best_impl), MVPS(best[V_DQ_SCALED]), MVPS(med[V_DQ_SCALED]),
           MVPS(best[V_DQ_SCALED]) * 72e-3, MVPS(best[V_DQ_SCALED]) / linear);
    if (have_avx2)
        printf("  dual quaternion, AVX2+FMA   [avx2    ] %7.1f (%6.1f)  %5.1f GB/s  %.2fx linear "
               "AVX2\n",
               MVPS(best[V_DQ_AVX2]), MVPS(med[V_DQ_AVX2]), MVPS(best[V_DQ_AVX2]) * 72e-3,
               MVPS(best[V_DQ_AVX2]) / MVPS(best[V_AVX2]));
    printf("  dual quaternion, portable C [portable] %7.1f (%6.1f)  %5.1f GB/s  %.2fx linear "
           "portable  (a tenth of the mesh)\n",
           MVPS(best[V_DQ_PORTABLE]), MVPS(med[V_DQ_PORTABLE]), MVPS(best[V_DQ_PORTABLE]) * 72e-3,
           MVPS(best[V_DQ_PORTABLE]) / MVPS(best[V_PORTABLE]));
    printf("  skr_dq_palette_job, %d joints: %.2f us\n", PALETTE_JOINTS, best[V_DQ_PALETTE] * 1e6);
#undef MVPS
    free(dq);
    free(dq_scaled);
    free(scaled);

    free(palette);
    free(pos);
    free(nrm);
    free(w);
    free(jt);
    free(op);
    free(on);
    free(rp);
    free(rn);
    free(iv);
}

/* ---- loading ------------------------------------------------------------ */

static void *read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    void *data = NULL;
    if (fseek(f, 0, SEEK_END) == 0) {
        long len = ftell(f);
        if (len > 0 && fseek(f, 0, SEEK_SET) == 0) {
            data = malloc((size_t)len);
            if (data && fread(data, 1, (size_t)len, f) != (size_t)len) {
                free(data);
                data = NULL;
            }
            *size = (size_t)len;
        }
    }
    fclose(f);
    return data;
}

static void bench_load(const char *path, const char *what)
{
    size_t size = 0;
    void *data = read_file(path, &size);
    if (!data) {
        printf("load: cannot read %s\n", path);
        return;
    }
    enum { REPS = 20 };
    double best_mem = 1e30, best_file = 1e30;
    skr_result r = SKR_OK;
    for (int rep = 0; rep < REPS && r == SKR_OK; ++rep) {
        skr_pack *pack = NULL;
        double t0 = now_s();
        r = skr_pack_load_memory(data, size, NULL, &pack);
        double t1 = now_s();
        skr_pack_free(pack);
        if (r != SKR_OK)
            break;
        double t2 = now_s();
        r = skr_pack_load_file(path, NULL, &pack);
        double t3 = now_s();
        skr_pack_free(pack);
        if (t1 - t0 < best_mem)
            best_mem = t1 - t0;
        if (t3 - t2 < best_file)
            best_file = t3 - t2;
    }
    if (r != SKR_OK) {
        printf("load: %s: %s\n", path, skr_result_str(r));
    } else {
        printf("load %s (%s, %zu bytes), best of %d:\n", what, path, size, REPS);
        printf("  skr_pack_load_memory %9.1f us  (%.0f MB/s of file)\n", best_mem * 1e6,
               size / best_mem * 1e-6);
        printf("  skr_pack_load_file   %9.1f us  (includes the read; file in the page cache)\n",
               best_file * 1e6);
    }
    free(data);
}

/* The CPU work a player does before it can show a first frame: load the
 * pack file, pose the first clip at t = 0 (or the bind pose), model and
 * palette jobs, and CPU-skin every mesh into freshly allocated buffers.
 * Everything it allocates is counted. Returns 0, or -1 if a step failed. */
static int first_frame(const char *path, double *seconds)
{
    const double t0 = now_s();
    skr_pack *pack = NULL;
    skr_result r = skr_pack_load_file(path, NULL, &pack);
    if (r != SKR_OK)
        return -1;
    const uint32_t jc = pack->joint_count;
    skr_transform *local = malloc(sizeof(skr_transform) * (jc ? jc : 1));
    float *model = malloc(sizeof(float) * 16 * (jc ? jc : 1));
    float *palette = malloc(sizeof(float) * 16 * (jc ? jc : 1));
    int ok = local && model && palette;
    if (ok && jc) {
        if (pack->clip_count) {
            const skr_sample_job sample = {pack, &pack->clips[0], 0.0f, SKR_WRAP_DEFAULT, local,
                                           jc};
            ok = skr_sample_job_run(&sample) == SKR_OK;
        } else {
            ok = skr_pack_bind_pose(pack, local, jc) == SKR_OK;
        }
        const skr_model_job mj = {pack, local, jc, model, jc};
        const skr_palette_job pj = {pack, model, jc, palette, jc};
        ok = ok && skr_model_job_run(&mj) == SKR_OK && skr_palette_job_run(&pj) == SKR_OK;
    }
    for (uint32_t m = 0; ok && m < pack->mesh_count; ++m) {
        const skr_mesh *mesh = &pack->meshes[m];
        float *op = malloc(sizeof(float) * 3 * (mesh->vertex_count ? mesh->vertex_count : 1));
        float *on = malloc(sizeof(float) * 3 * (mesh->vertex_count ? mesh->vertex_count : 1));
        ok = op && on;
        if (ok && jc && mesh->vertex_count) {
            skr_skin_job job = {0};
            job.vertex_count = mesh->vertex_count;
            job.palette = palette;
            job.palette_count = jc;
            job.joints = mesh->joints;
            job.weights = mesh->weights;
            job.in_positions = mesh->positions;
            job.in_normals = mesh->normals;
            job.out_positions = op;
            job.out_normals = on;
            ok = skr_skin_job_run(&job) == SKR_OK;
            if (ok)
                sink = op[0] + on[0];
        }
        free(op);
        free(on);
    }
    free(local);
    free(model);
    free(palette);
    skr_pack_free(pack);
    *seconds = now_s() - t0;
    return ok ? 0 : -1;
}

static void bench_first_frame(const char *path)
{
    enum { REPS = 50 };
    double t[REPS];
    for (int rep = 0; rep < REPS; ++rep) {
        if (first_frame(path, &t[rep]) != 0) {
            printf("load to first frame: %s: a step failed\n", path);
            return;
        }
    }
    double best = t[0];
    for (int rep = 1; rep < REPS; ++rep)
        best = fmin(best, t[rep]);
    const double med = median(t, REPS);
    /* baseline in the same run: reading the file's bytes, which any loader must do */
    double read_best = 1e30;
    for (int rep = 0; rep < REPS; ++rep) {
        size_t size = 0;
        const double t0 = now_s();
        void *data = read_file(path, &size);
        const double t1 = now_s();
        free(data);
        read_best = fmin(read_best, t1 - t0);
    }
    printf("load to first frame (%s: skr_pack_load_file, first clip sampled at t = 0, model and\n"
           "  palette jobs, every mesh CPU-skinned into new buffers), %d repetitions:\n",
           path, REPS);
    printf("  best %.3f ms, median %.3f ms  target <= 20 ms: %.3fx of the target (%.0fx under)\n",
           best * 1e3, med * 1e3, med / 20e-3, 20e-3 / med);
    printf("  baseline: reading the file's bytes alone %.3f ms (best); load to first frame is "
           "%.1fx that\n",
           read_best * 1e3, best / read_best);
}

/* ---- mesh stream decoding ----------------------------------------------- */

/* Seconds per call of fn(arg), best of 5 runs of enough calls to take 20 ms. */
typedef void (*bench_fn)(void *arg);

static double time_per_call(bench_fn fn, void *arg)
{
    int calls = 1;
    double best = 1e30;
    for (;;) {
        const double t0 = now_s();
        for (int i = 0; i < calls; ++i)
            fn(arg);
        if (now_s() - t0 > 0.02 || calls > (1 << 20))
            break;
        calls *= 2;
    }
    for (int rep = 0; rep < 5; ++rep) {
        const double t0 = now_s();
        for (int i = 0; i < calls; ++i)
            fn(arg);
        const double t = (now_s() - t0) / calls;
        best = t < best ? t : best;
    }
    return best;
}

typedef struct decode_arg {
    const skr_mesh *mesh;
    int kind;
    const uint8_t *coded; /* meshopt encoding of the stream */
    size_t coded_size;
    void *dst;
} decode_arg;

static void run_codec(void *p)
{
    decode_arg *a = (decode_arg *)p;
    const skr_stream *s = &a->mesh->streams[a->kind];
    skr_result r =
        a->kind == SKP_STREAM_INDICES
            ? skr_mesh_decode_indices(a->dst, s->count, s->stride, a->coded, a->coded_size)
            : skr_mesh_decode_vertices(a->dst, s->count, s->stride, a->coded, a->coded_size);
    sink += (float)r;
}

static void run_unpack(void *p)
{
    decode_arg *a = (decode_arg *)p;
    const skr_mesh *m = a->mesh;
    const skr_stream *s = &m->streams[a->kind];
    switch (s->format) {
    case SKP_FORMAT_UNORM16X4:
        skr_mesh_unpack_positions((float *)a->dst, (const uint16_t *)s->data, s->count,
                                  m->bounds_min, m->bounds_max);
        break;
    case SKP_FORMAT_OCT8:
        skr_mesh_unpack_oct8((float *)a->dst, (const int8_t *)s->data, s->count);
        break;
    case SKP_FORMAT_OCT16:
        skr_mesh_unpack_oct16((float *)a->dst, (const int16_t *)s->data, s->count);
        break;
    case SKP_FORMAT_UNORM16X2: {
        const float max[2] = {s->offset[0] + s->scale[0], s->offset[1] + s->scale[1]};
        skr_mesh_unpack_uvs((float *)a->dst, (const uint16_t *)s->data, s->count, s->offset, max);
        break;
    }
    case SKP_FORMAT_U8X4:
        skr_mesh_unpack_joints((uint16_t *)a->dst, (const uint8_t *)s->data, s->count);
        break;
    case SKP_FORMAT_UNORM8X4:
        skr_mesh_unpack_weights((float *)a->dst, (const uint8_t *)s->data, s->count);
        break;
    case SKP_FORMAT_U16:
        skr_mesh_unpack_indices((uint32_t *)a->dst, (const uint16_t *)s->data, s->count);
        break;
    default: /* a 1.0 format: nothing to unpack (never timed) */
        return;
    }
    sink += (float)((const uint8_t *)a->dst)[0];
}

/* Decode throughput of each stream of the pack's largest mesh: meshopt's
 * codec (re-encoded here from the stored form, so every stream is timed
 * whatever codec the writer picked) and the dequantisation to floats, in
 * MB/s of the bytes each step writes. */
static void bench_mesh_decode(const char *path)
{
    static const char *const kinds[SKP_STREAM_COUNT] = {"positions", "normals", "uvs",
                                                        "joints",    "weights", "indices"};
    static const size_t float_size[SKP_STREAM_COUNT] = {12, 12, 8, 8, 16, 4};
    static const char *const formats[13] = {"?",    "f32x3",     "f32x2", "u16x4", "f32x4",
                                            "u32",  "unorm16x4", "oct8",  "oct16", "unorm16x2",
                                            "u8x4", "unorm8x4",  "u16"};
    skr_pack *pack = NULL;
    if (skr_pack_load_file(path, NULL, &pack) != SKR_OK || pack->mesh_count == 0) {
        printf("mesh decode: %s has no meshes to decode\n", path);
        skr_pack_free(pack);
        return;
    }
    const skr_mesh *m = &pack->meshes[0];
    for (uint32_t i = 1; i < pack->mesh_count; ++i) {
        if (pack->meshes[i].vertex_count > m->vertex_count)
            m = &pack->meshes[i];
    }
    printf("mesh decode (%s, its largest mesh: %u vertices, %u triangles), best of 5:\n", path,
           m->vertex_count, m->index_count / 3);
    printf("  %-9s  %-9s  %-9s  %12s  %13s\n", "stream", "format", "stored as", "meshopt MB/s",
           "to float MB/s");
    for (int k = 0; k < SKP_STREAM_COUNT; ++k) {
        const skr_stream *s = &m->streams[k];
        const size_t bytes = (size_t)s->count * s->stride;
        const size_t fbytes = (size_t)s->count * float_size[k];
        decode_arg a = {m, k, NULL, 0, malloc(fbytes > bytes ? fbytes : bytes)};
        size_t bound = k == SKP_STREAM_INDICES
                           ? meshopt_encodeIndexBufferBound(s->count, m->vertex_count)
                           : meshopt_encodeVertexBufferBound(s->count, s->stride);
        uint8_t *coded = malloc(bound);
        double codec_mbs = 0.0, unpack_mbs = 0.0;
        if (a.dst && coded) {
            if (k == SKP_STREAM_INDICES) {
                a.coded_size = meshopt_encodeIndexBuffer(coded, bound, m->indices, s->count);
            } else {
                a.coded_size =
                    meshopt_encodeVertexBuffer(coded, bound, s->data, s->count, s->stride);
            }
            a.coded = coded;
            if (a.coded_size > 0)
                codec_mbs = bytes / time_per_call(run_codec, &a) * 1e-6;
            if (s->format >= SKP_FORMAT_UNORM16X4)
                unpack_mbs = fbytes / time_per_call(run_unpack, &a) * 1e-6;
        }
        printf("  %-9s  %-9s  %-9s  %12.0f  ", kinds[k], formats[s->format < 13 ? s->format : 0],
               s->codec == SKP_CODEC_NONE ? "plain" : "meshopt", codec_mbs);
        if (unpack_mbs > 0.0)
            printf("%13.0f\n", unpack_mbs);
        else
            printf("%13s\n", "(1.0 format)");
        free(coded);
        free(a.dst);
    }
    skr_pack_free(pack);
}

int main(int argc, char **argv)
{
    char default_path[4096];
    if (argc == 3 && strcmp(argv[1], "--json") == 0)
        return json_main(argv[2]);
    if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
        fprintf(stderr, "usage: bench_runtime [PACK] | bench_runtime --json PACK\n");
        return 2;
    }
    const char *path = argc > 1 ? argv[1] : NULL;
    if (!path) {
        const char *src = getenv("SKELCONV_SOURCE_DIR");
        snprintf(default_path, sizeof(default_path), "%s/baked/sample.pack", src ? src : ".");
        path = default_path;
    }
    printf("skelconv runtime bench (one thread; figures are best-of-N wall time)\n\n");

    skr_pack *floats = synthetic_make(0), *quantized = synthetic_make(1);
    report_sampling("synthetic float tracks", floats, &floats->clips[0]);
    report_sampling("synthetic quantized tracks", quantized, &quantized->clips[0]);
    skr_pack_free(floats);
    skr_pack_free(quantized);

    skr_pack *pack = NULL;
    skr_result r = skr_pack_load_file(path, NULL, &pack);
    if (r == SKR_OK) {
        for (uint32_t c = 0; c < pack->clip_count && c < 2; ++c)
            report_sampling(path, pack, &pack->clips[c]);
        double ns[3];
        pack_sampling(pack, ns);
        printf("  every clip of %s: forward %.2f, backward %.2f, random %.2f ns/joint\n", path,
               ns[0], ns[1], ns[2]);
    } else {
        printf("sampling %s: not loaded (%s); synthetic figures only\n", path, skr_result_str(r));
    }
    printf("\n");

    bench_skinning(100000, 30);
    bench_skinning(1000000, 8);
    printf("\n");

    if (r == SKR_OK) {
        bench_load(path, "pack");
        printf("\n");
        bench_first_frame(path);
        printf("\n");
        /* baked/sample.pack is a 1.0 pack: its streams are floats, so the
         * decoders are timed on the 2.0 sample of the fuzz corpus. */
        if (pack->version_major >= 2 || argc > 1) {
            bench_mesh_decode(path);
        } else {
            char v2[4096];
            const char *src = getenv("SKELCONV_SOURCE_DIR");
            snprintf(v2, sizeof(v2), "%s/tests/fuzz/corpus/pack_load/skelconv_sample_2_0.pack",
                     src ? src : ".");
            bench_mesh_decode(v2);
        }
    } else {
        tpb_pack tp;
        tpb_options opt = {SKP_ENCODING_ZSTD, 0};
        tpb_make_sample(&tp, &opt);
        size_t size = 0;
        uint8_t *file = tpb_assemble(&tp, &size);
        tpb_pack_free(&tp);
        const char *tmp = getenv("TMPDIR");
        char tmp_path[4096];
        snprintf(tmp_path, sizeof(tmp_path), "%s/skelconv_bench.pack", tmp ? tmp : "/tmp");
        FILE *f = fopen(tmp_path, "wb");
        int ok = f && fwrite(file, 1, size, f) == size;
        if (f)
            ok = (fclose(f) == 0) && ok;
        free(file);
        if (ok) {
            bench_load(tmp_path, "small synthetic pack (test builder)");
            remove(tmp_path);
        } else {
            printf("load: cannot write %s\n", tmp_path);
        }
    }
    skr_pack_free(pack);
    return 0;
}
