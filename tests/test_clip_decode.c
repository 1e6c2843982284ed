/* test_clip_decode.c - quantized tracks (formats/pack.md, "Quantized
 * tracks") read through the runtime: packs from the test pack builder,
 * which codes streams on its own from the spec, in both segment modes, every
 * segment length, short and one-frame clips, relative and four-component
 * rotations. Every whole sample must be the builder's lattice point exactly;
 * between samples the blend of the two; any order of times the same. Then
 * the reader's rules for records and streams, and every byte of a quantized
 * CLIP payload changed in turn with its checksum recomputed: each copy is
 * refused or, if it loads, samples to finite values inside the ranges its
 * records declare (AddressSanitizer watches the reads). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skr_math.h"
#include "skr_pose.h"
#include "test_check.h"
#include "test_clip_damage.h"
#include "test_pack_builder.h"

static const float k_pi = 3.14159265358979f;

enum { JOINTS = 3, MAX_FRAMES = 80 };

static const tpb_joint_desc k_joints[JOINTS] = {
    {"root", -1, {0, 1, 0}, {0, 0, 0, 1}, {1, 1, 1}},
    {"arm", 0, {0.3f, 0.2f, 0}, {0, 0, 0.38268343f, 0.92387953f}, {1, 1, 1}},
    {"hand", 1, {0.25f, 0, 0}, {0.2f, 0.1f, 0, 0.97467943f}, {1, 1, 1}},
};

/* Motion data: a root that travels and bobs, an arm that turns by more than
 * half a turn (so the four-component form is exercised), a hand with a
 * scale that pulses. */
static float g_t[MAX_FRAMES][3], g_r[MAX_FRAMES][4], g_r2[MAX_FRAMES][4], g_s[MAX_FRAMES][3];

static void make_motion(uint32_t frames, int big_turn)
{
    uint32_t f;
    for (f = 0; f < frames; ++f) {
        const float t = (float)f / 32.0f;
        const float angle = big_turn ? 4.0f * k_pi * t : 0.8f * sinf(3.0f * t);
        float axis_angle[4];
        g_t[f][0] = 0.7f * t;
        g_t[f][1] = 1.0f + 0.05f * sinf(9.0f * t);
        g_t[f][2] = -0.2f * t * t;
        axis_angle[0] = 0.3f * sinf(angle * 0.5f);
        axis_angle[1] = 0.2f * sinf(angle * 0.5f);
        axis_angle[2] = 0.93273791f * sinf(angle * 0.5f);
        axis_angle[3] = cosf(angle * 0.5f);
        skr_quat_normalize(g_r[f], axis_angle);
        {
            const float q[4] = {0.1f * sinf(5 * t), 0.05f * cosf(3 * t), 0.2f * sinf(2 * t), 1.0f};
            skr_quat_normalize(g_r2[f], q);
        }
        g_s[f][0] = g_s[f][1] = g_s[f][2] = 1.0f + 0.1f * sinf(4.0f * t);
    }
}

/* Residual width shifts (2.1) for the four tracks below: a different one
 * per component, none on some. */
static const uint32_t k_shifts[4] = {0x520u, 0x7301u, 0x206u, 0x044u};

static skr_pack *build(uint32_t frames, uint32_t g, int keys_mode, int relative, int four,
                       int shifted, int short_end, int closing, float step)
{
    const tpb_track_desc tracks[4] = {
        {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0,
         shifted ? k_shifts[0] : 0u, shifted},
        {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r[0][0], relative, four,
         shifted ? (four ? k_shifts[1] : k_shifts[1] & 0xFFFu) : 0u, shifted},
        {2, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r2[0][0], relative, 0,
         shifted ? k_shifts[2] : 0u, shifted},
        {2, SKP_TRACK_SCALE, SKP_TRACK_QUANTIZED, &g_s[0][0], 0, 0, shifted ? k_shifts[3] : 0u,
         shifted},
    };
    const tpb_clip_desc clip = {"clip",        (float)(frames - 1) / 32.0f,
                                32.0f,         frames,
                                SKP_CLIP_LOOP, 0,
                                tracks,        4,
                                step,          g,
                                keys_mode,     short_end,
                                closing};
    return tpb_load_clips(k_joints, JOINTS, &clip, 1);
}

static int same_floats(const float *a, const float *b, int n)
{
    return memcmp(a, b, (size_t)n * sizeof(float)) == 0;
}

/* Every whole sample is the lattice point; between samples the blend;
 * unpacking agrees; times in any order give the same pose. */
static void check_clip(const skr_pack *pack, const char *what, int *bad)
{
    const skr_clip *clip = &pack->clips[0];
    uint32_t f, t;
    skr_transform pose[JOINTS], again[JOINTS];
    float *unpacked = (float *)malloc(sizeof(float) * 4 * MAX_FRAMES);
    for (t = 0; t < clip->track_count && !*bad; ++t) {
        size_t need = 0;
        const int comps = clip->tracks[t].kind == SKP_TRACK_ROTATION ? 4 : 3;
        CHECK(skr_track_unpack(pack, clip, t, NULL, 0, &need) == SKR_OK &&
              need == (size_t)comps * clip->frame_count);
        CHECK(skr_track_unpack(pack, clip, t, unpacked, 4 * MAX_FRAMES, NULL) == SKR_OK);
        for (f = 0; f < clip->frame_count; ++f) {
            skr_sample_job job = {pack,           clip, (float)f / clip->sample_rate,
                                  SKR_WRAP_CLAMP, pose, JOINTS};
            const skr_track *tr = &clip->tracks[t];
            const float *got = tr->kind == SKP_TRACK_TRANSLATION ? pose[tr->joint].translation
                               : tr->kind == SKP_TRACK_ROTATION  ? pose[tr->joint].rotation
                                                                 : pose[tr->joint].scale;
            skr_sample_job_run(&job);
            if (!same_floats(got, unpacked + comps * f, comps)) {
                printf("  %s: track %u frame %u: sample and unpack differ\n", what, t, f);
                *bad = 1;
                break;
            }
        }
    }
    /* Random order: the same pose as in order. */
    for (f = 0; f < 2 * clip->frame_count && !*bad; ++f) {
        const float time = (float)((f * 7919u) % (2u * clip->frame_count)) / 60.0f;
        skr_sample_job a = {pack, clip, time, SKR_WRAP_CLAMP, pose, JOINTS};
        skr_sample_job b = {pack, clip, 0.37f, SKR_WRAP_CLAMP, again, JOINTS};
        skr_sample_job c = {pack, clip, time, SKR_WRAP_CLAMP, again, JOINTS};
        skr_sample_job_run(&a);
        skr_sample_job_run(&b);
        skr_sample_job_run(&c);
        if (memcmp(pose, again, sizeof pose) != 0) {
            printf("  %s: time %g depends on the time sampled before\n", what, time);
            *bad = 1;
        }
    }
    free(unpacked);
}

/* The exact lattice points at whole samples, against the builder's own
 * arithmetic, and the blend between them. */
static void check_lattice(const skr_pack *pack, uint32_t frames, int relative, int four, float step,
                          const char *what, int *bad)
{
    const tpb_track_desc tracks[4] = {
        {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0},
        {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r[0][0], relative, four},
        {2, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r2[0][0], relative, 0},
        {2, SKP_TRACK_SCALE, SKP_TRACK_QUANTIZED, &g_s[0][0], 0, 0},
    };
    const skr_clip *clip = &pack->clips[0];
    uint32_t f, t;
    for (f = 0; f < frames && !*bad; ++f) {
        skr_transform pose[JOINTS], next[JOINTS], mid[JOINTS];
        skr_sample_job job = {pack, clip, (float)f / 32.0f, SKR_WRAP_CLAMP, pose, JOINTS};
        skr_sample_job_run(&job);
        job.output = next;
        job.time = (float)(f + 1 < frames ? f + 1 : f) / 32.0f;
        skr_sample_job_run(&job);
        job.output = mid;
        job.time = ((float)f + 0.25f) / 32.0f;
        skr_sample_job_run(&job);
        for (t = 0; t < 4; ++t) {
            const tpb_track_desc *td = &tracks[t];
            const uint16_t j = td->joint;
            float expect[4], blend[4];
            const float *got = td->kind == SKP_TRACK_TRANSLATION ? pose[j].translation
                               : td->kind == SKP_TRACK_ROTATION  ? pose[j].rotation
                                                                 : pose[j].scale;
            const float *got_next = td->kind == SKP_TRACK_TRANSLATION ? next[j].translation
                                    : td->kind == SKP_TRACK_ROTATION  ? next[j].rotation
                                                                      : next[j].scale;
            const float *got_mid = td->kind == SKP_TRACK_TRANSLATION ? mid[j].translation
                                   : td->kind == SKP_TRACK_ROTATION  ? mid[j].rotation
                                                                     : mid[j].scale;
            const int n = td->kind == SKP_TRACK_ROTATION ? 4 : 3;
            tpb_lattice_value(td, f, step, k_joints[j].r, expect);
            if (!vec_near(got, expect, n, 2e-7f)) {
                printf("  %s: track %u frame %u: (%.9g %.9g %.9g) is not the lattice point (%.9g "
                       "%.9g %.9g)\n",
                       what, t, f, got[0], got[1], got[2], expect[0], expect[1], expect[2]);
                *bad = 1;
                break;
            }
            if (n == 4)
                skr_quat_nlerp(blend, got, got_next, 0.25f);
            else
                for (int k = 0; k < 3; ++k)
                    blend[k] = got[k] + (got_next[k] - got[k]) * 0.25f;
            if (!vec_near(got_mid, blend, n, 2e-6f)) {
                printf("  %s: track %u between frames %u and %u: not the blend\n", what, t, f,
                       f + 1);
                *bad = 1;
                break;
            }
        }
    }
}

static void test_sampling(void)
{
    static const uint32_t frame_counts[] = {1, 2, 3, 5, 9, 16, 17, 33, 40, 71};
    const float step = 1.0f / 4096.0f;
    int cases = 0, bad = 0;
    printf("quantized tracks read back: every segment length, both modes, short clips\n");
    for (uint32_t g = 1; g <= SKP_MAX_SEGMENT_LOG2; ++g) {
        for (size_t fc = 0; fc < sizeof frame_counts / sizeof frame_counts[0]; ++fc) {
            for (int keys = 0; keys <= 1; ++keys) {
                for (int variant = 0; variant < 24; ++variant) {
                    const uint32_t frames = frame_counts[fc];
                    const int relative = variant % 3 >= 1, four = variant % 3 == 2;
                    const int shifted = variant % 6 >= 3, short_end = variant % 12 >= 6;
                    const int closing = variant >= 12;
                    char what[160];
                    skr_pack *pack;
                    make_motion(frames, four);
                    pack =
                        build(frames, g, keys, relative, four, shifted, short_end, closing, step);
                    snprintf(what, sizeof what, "g %u, %u frames, %s, %s%s%s%s%s", g, frames,
                             keys ? "keys" : "levels", relative ? "relative" : "absolute",
                             four ? ", four components" : "", shifted ? ", width shifts" : "",
                             short_end ? ", short end" : "", closing ? ", closing key" : "");
                    bad = 0;
                    check_lattice(pack, frames, relative, four, step, what, &bad);
                    check_clip(pack, what, &bad);
                    CHECK(!bad, "%s", what);
                    ++cases;
                    skr_pack_free(pack);
                }
            }
        }
    }
    printf("  %d clips: whole samples exact, blends between, unpack agrees, order-free\n", cases);
}

/* Shifts that suit the motion: the root's travel along x is a line and
 * along z a parabola, whose residuals are far smaller than those of its bob
 * along y, so shifting x and z by 3 bits keeps every residual and takes
 * fewer bits; and each component's keys take the bits its range needs (key
 * shifts). The samples are the same. */
static void test_shifts_smaller(void)
{
    const float step = 1.0f / 4096.0f;
    const tpb_track_desc plain_track = {
        0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0, 0};
    tpb_track_desc shifted_track = plain_track;
    printf("width shifts that suit the motion: same samples, fewer bits\n");
    shifted_track.shifts = 0x303u;
    shifted_track.tight_keys = 1;
    make_motion(71, 0);
    for (int keys = 0; keys <= 1; ++keys) {
        const tpb_clip_desc plain_clip = {"clip", 70.0f / 32.0f, 32.0f, 71,  0, 0, &plain_track,
                                          1,      step,          4,     keys};
        tpb_clip_desc shifted_clip = plain_clip;
        skr_pack *plain, *shifted;
        uint64_t bits_plain = 0, bits_shifted = 0;
        uint32_t f;
        int same = 1;
        shifted_clip.tracks = &shifted_track;
        plain = tpb_load_clips(k_joints, JOINTS, &plain_clip, 1);
        shifted = tpb_load_clips(k_joints, JOINTS, &shifted_clip, 1);
        CHECK(skr_track_stored_bits(&plain->clips[0], 0, &bits_plain) == SKR_OK, "stored bits");
        CHECK(skr_track_stored_bits(&shifted->clips[0], 0, &bits_shifted) == SKR_OK, "stored bits");
        for (f = 0; f < 71 && same; ++f) {
            skr_transform a[JOINTS], c[JOINTS];
            skr_sample_job job = {
                plain, &plain->clips[0], ((float)f + 0.5f) / 32.0f, SKR_WRAP_CLAMP, a, JOINTS};
            skr_sample_job_run(&job);
            job.pack = shifted;
            job.clip = &shifted->clips[0];
            job.output = c;
            skr_sample_job_run(&job);
            same = memcmp(a, c, sizeof a) == 0;
        }
        CHECK(same, "%s: shifted and plain tracks sample alike", keys ? "keys" : "levels");
        {
            /* The bob along y spans far fewer lattice points than the
             * travel along x: its keys take fewer bits (a key shift). */
            skr_track_lattice lat;
            CHECK(skr_track_quantization(&shifted->clips[0], 0, &lat) == SKR_OK &&
                      lat.key_bits_of[0] == lat.key_bits && lat.key_bits_of[1] < lat.key_bits &&
                      lat.key_bits_of[3] == 0,
                  "key bits %u: x %u, y %u, z %u", lat.key_bits, lat.key_bits_of[0],
                  lat.key_bits_of[1], lat.key_bits_of[2]);
        }
        CHECK(bits_shifted < bits_plain, "%s: shifted track takes %llu bits, plain %llu",
              keys ? "keys" : "levels", (unsigned long long)bits_shifted,
              (unsigned long long)bits_plain);
        printf("  %s: %llu bits plain, %llu with shifts, samples identical\n",
               keys ? "keys" : "levels", (unsigned long long)bits_plain,
               (unsigned long long)bits_shifted);
        skr_pack_free(plain);
        skr_pack_free(shifted);
    }
}

/* ---- the reader's rules ---------------------------------------------------- */

#define CLIP_AT(i, field) (16 + (i) * sizeof(skp_clip) + offsetof(skp_clip, field))
#define TRACK_AT(clips, i, field)                                                                  \
    (16 + (clips) * sizeof(skp_clip) + (i) * sizeof(skp_track) + offsetof(skp_track, field))

static uint32_t rd32(tpb_pack *p, size_t at)
{
    uint32_t v;
    memcpy(&v, tpb_at(p, SKP_TAG_CLIPS, at), 4);
    return v;
}

static void wr32(tpb_pack *p, size_t at, uint32_t v)
{
    memcpy(tpb_at(p, SKP_TAG_CLIPS, at), &v, 4);
}

static void wr8(tpb_pack *p, size_t at, uint8_t v)
{
    *(uint8_t *)tpb_at(p, SKP_TAG_CLIPS, at) = v;
}

static void wrf(tpb_pack *p, size_t at, float v)
{
    memcpy(tpb_at(p, SKP_TAG_CLIPS, at), &v, 4);
}

/* The stream's byte at offset at (from its start). */
static uint8_t *stream_byte(tpb_pack *p, size_t at)
{
    return (uint8_t *)tpb_at(p, SKP_TAG_CLIPS, rd32(p, CLIP_AT(0, stream)) + at);
}

static void expect(const char *what, const tpb_pack *p, skr_result want)
{
    skr_pack *pack = NULL;
    const skr_result r = tcd_load(p, &pack);
    CHECK(r == want, "%s: %s, expected %s", what, skr_result_str(r), skr_result_str(want));
    printf("  %-52s -> %s\n", what, skr_result_str(r));
    skr_pack_free(pack);
}

static void test_rules(void)
{
    const float step = 1.0f / 4096.0f;
    tpb_pack base, q;
    printf("reader rules for quantized tracks and streams\n");
    make_motion(20, 0);
    {
        const tpb_track_desc tracks[4] = {
            {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0, 0},
            {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r[0][0], 1, 0, 0},
            {2, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r2[0][0], 0, 0, 0},
            {2, SKP_TRACK_SCALE, SKP_TRACK_QUANTIZED, &g_s[0][0], 0, 0, 0},
        };
        const tpb_track_desc shifted[4] = {
            {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0, k_shifts[0], 1},
            {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r[0][0], 1, 0, k_shifts[1] & 0xFFFu, 1},
            {2, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r2[0][0], 0, 0, k_shifts[2], 1},
            {2, SKP_TRACK_SCALE, SKP_TRACK_QUANTIZED, &g_s[0][0], 0, 0, k_shifts[3], 1},
        };
        const tpb_clip_desc clips[2] = {
            {"a", 19.0f / 30.0f, 30.0f, 20, SKP_CLIP_LOOP, 0, tracks, 4, step, 3, 0},
            {"b", 19.0f / 30.0f, 30.0f, 20, 0, 0, shifted, 4, step, 3, 1, 1},
        };
        tpb_make_clips(&base, k_joints, JOINTS, clips, 2);
    }
    expect("unchanged", &base, SKR_OK);
#define CASE(what, code, edit)                                                                     \
    do {                                                                                           \
        tpb_pack_copy(&q, &base);                                                                  \
        edit;                                                                                      \
        expect(what, &q, code);                                                                    \
        tpb_pack_free(&q);                                                                         \
    } while (0)
    CASE("quantized track in a version 1 file", SKR_ERR_CORRUPT_SECTION, q.version_major = 1);
    CASE("step 0", SKR_ERR_CORRUPT_SECTION, wrf(&q, TRACK_AT(2, 0, step), 0.0f));
    CASE("step negative", SKR_ERR_CORRUPT_SECTION, wrf(&q, TRACK_AT(2, 0, step), -0.5f));
    CASE("step NaN", SKR_ERR_CORRUPT_SECTION, wrf(&q, TRACK_AT(2, 0, step), nanf("")));
    CASE("step so large the lattice overflows", SKR_ERR_CORRUPT_SECTION,
         wrf(&q, TRACK_AT(2, 0, step), 3e38f));
    CASE("key_bits 25", SKR_ERR_CORRUPT_SECTION, wr8(&q, TRACK_AT(2, 0, key_bits), 25));
    CASE("base 2^24 + 1", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, TRACK_AT(2, 0, base), (uint32_t)(SKP_MAX_LATTICE_BASE + 1)));
    CASE("base[3] set without four components", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, TRACK_AT(2, 0, base) + 12, 1));
    CASE("flags bit 2", SKR_ERR_CORRUPT_SECTION, wr8(&q, TRACK_AT(2, 1, flags), 5));
    CASE("relative flag on a translation", SKR_ERR_CORRUPT_SECTION,
         wr8(&q, TRACK_AT(2, 0, flags), SKP_TRACK_RELATIVE_TO_BIND));
    CASE("four components on a scale", SKR_ERR_CORRUPT_SECTION,
         wr8(&q, TRACK_AT(2, 3, flags), SKP_TRACK_FOUR_COMPONENTS));
    CASE("data set on a quantized track", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, TRACK_AT(2, 0, data), 16));
    CASE("shift on a fourth component of a translation", SKR_ERR_CORRUPT_SECTION,
         wr8(&q, TRACK_AT(2, 0, shifts) + 1, 0x10));
    CASE("shifts in a 2.0 file", SKR_ERR_CORRUPT_SECTION, q.version_minor = 0);
    CASE("a short end on a stream laid out without it", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, CLIP_AT(0, flags), SKP_CLIP_LOOP | SKP_CLIP_SHORT_END));
    CASE("clip flag bit 3", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, CLIP_AT(1, flags), SKP_CLIP_SHORT_END | 8u));
    CASE("a closing key on a stream laid out without it", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, CLIP_AT(1, flags), SKP_CLIP_SHORT_END | SKP_CLIP_CLOSING_KEY));
    CASE("key shift on a fourth component of a translation", SKR_ERR_CORRUPT_SECTION,
         wr8(&q, TRACK_AT(2, 4, key_shifts) + 1, 0x10));
    CASE("a key shift the key rows were not laid out for", SKR_ERR_CORRUPT_SECTION,
         wr8(&q, TRACK_AT(2, 4, key_shifts),
             *(uint8_t *)tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(2, 4, key_shifts)) ^ 1u));
    CASE("a shift the stream was not laid out for", SKR_ERR_CORRUPT_SECTION,
         wr8(&q, TRACK_AT(2, 4, shifts), 0x21));
    CASE("clips share their quantized tracks", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, CLIP_AT(1, first_track), 0));
    CASE("a quantized track no clip claims", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, CLIP_AT(1, track_count), 3));
    CASE("segment_log2 0 with a stream", SKR_ERR_CORRUPT_SECTION,
         wr8(&q, CLIP_AT(0, segment_log2), 0));
    CASE("segment_log2 6", SKR_ERR_CORRUPT_SECTION, wr8(&q, CLIP_AT(0, segment_log2), 6));
    CASE("segment_log2 4 (the layout was made for 3)", SKR_ERR_CORRUPT_SECTION,
         wr8(&q, CLIP_AT(0, segment_log2), 4));
    CASE("stream 0 with quantized tracks", SKR_ERR_OUT_OF_RANGE, wr32(&q, CLIP_AT(0, stream), 0));
    CASE("stream misaligned", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, CLIP_AT(0, stream), rd32(&q, CLIP_AT(0, stream)) + 4));
    CASE("stream_size 16 short", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, CLIP_AT(0, stream_size), rd32(&q, CLIP_AT(0, stream_size)) - 16));
    CASE("stream_size past the payload", SKR_ERR_OUT_OF_RANGE,
         wr32(&q, CLIP_AT(1, stream_size), 1u << 30));
    CASE("segment offset 1 too far", SKR_ERR_CORRUPT_SECTION, *stream_byte(&q, 4) += 1);
    CASE("a closing zero byte set", SKR_ERR_CORRUPT_SECTION,
         *stream_byte(&q, rd32(&q, CLIP_AT(0, stream_size)) - 3) = 1);
    CASE("max_error NaN", SKR_ERR_CORRUPT_SECTION, wrf(&q, CLIP_AT(0, max_error), nanf("")));
    CASE("max_error -1", SKR_ERR_CORRUPT_SECTION, wrf(&q, CLIP_AT(0, max_error), -1.0f));
    CASE("clip reserved set", SKR_ERR_CORRUPT_SECTION, wr8(&q, CLIP_AT(0, reserved0) + 1, 1));
    {
        /* The first track's first header, for clip a (levels, g 3: 2
         * header bytes): the header block starts where the key block ends,
         * just before the first data block, at 4 N + R (N + 1) / 8 bytes
         * with N = 3 and R = 3 * 3 * b rounded up; found here as the first
         * data block less the header block (4 tracks, 3 headers each). */
        tpb_pack_copy(&q, &base);
        {
            const uint32_t first = *(uint32_t *)(void *)stream_byte(&q, 0) - 4 * 3 * 2;
            uint8_t *h = stream_byte(&q, first);
            h[0] = (uint8_t)(h[0] | 0x3Eu); /* level 1 width 31 */
        }
        expect("level width 31", &q, SKR_ERR_CORRUPT_SECTION);
        tpb_pack_free(&q);
        tpb_pack_copy(&q, &base);
        {
            const uint32_t first = *(uint32_t *)(void *)stream_byte(&q, 0) - 4 * 3 * 2;
            uint8_t *h = stream_byte(&q, first);
            h[1] = (uint8_t)(h[1] | 0x80u); /* past the three levels of g 3 */
        }
        expect("a header bit past its fields", &q, SKR_ERR_CORRUPT_SECTION);
        tpb_pack_free(&q);
    }
    tpb_pack_free(&base);
}

/* Clip flag bit 2 (2.2): the closing widths. Three quantized tracks, so
 * one zero byte pads the widths to four; the builder gives the third track
 * (slot 2) its last key in full. */
static void test_closing_rules(void)
{
    const float step = 1.0f / 4096.0f;
    tpb_pack base, q;
    printf("reader rules for closing keys\n");
    make_motion(20, 0);
    {
        const tpb_track_desc tracks[3] = {
            {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0, 0x520u, 1},
            {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r[0][0], 1, 0, 0, 0},
            {2, SKP_TRACK_SCALE, SKP_TRACK_QUANTIZED, &g_s[0][0], 0, 0, 0, 0},
        };
        const tpb_clip_desc clip = {
            "a", 19.0f / 30.0f, 30.0f, 20, SKP_CLIP_LOOP, 0, tracks, 3, step, 3, 0, 1, 1};
        tpb_make_clips(&base, k_joints, JOINTS, &clip, 1);
    }
    /* N = 3: the widths at stream bytes 12 .. 14, the pad at 15. */
    expect("unchanged", &base, SKR_OK);
    CHECK(*stream_byte(&base, 12) > 0 && *stream_byte(&base, 13) > 0 &&
              *stream_byte(&base, 14) == 0,
          "closing widths %u %u %u", *stream_byte(&base, 12), *stream_byte(&base, 13),
          *stream_byte(&base, 14));
    CASE("a closing key in a 2.1 file", SKR_ERR_CORRUPT_SECTION, q.version_minor = 1);
    CASE("closing width 26", SKR_ERR_CORRUPT_SECTION, *stream_byte(&q, 12) = 26);
    CASE("a closing width the key row was not laid out for", SKR_ERR_CORRUPT_SECTION,
         *stream_byte(&q, 13) += 1);
    CASE("the closing widths' pad byte set", SKR_ERR_CORRUPT_SECTION, *stream_byte(&q, 15) = 1);
    CASE("no closing key on a stream laid out with one", SKR_ERR_CORRUPT_SECTION,
         wr32(&q, CLIP_AT(0, flags), SKP_CLIP_LOOP | SKP_CLIP_SHORT_END));
    tpb_pack_free(&base);
    /* A clip of one frame has no segments, and so no last key of its own. */
    {
        const tpb_track_desc one[1] = {
            {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0, 0, 0}};
        const tpb_clip_desc clip = {"one", 0.0f, 30.0f, 1, 0, 0, one, 1, step, 3, 0, 0, 0};
        tpb_make_clips(&base, k_joints, JOINTS, &clip, 1);
        CASE("a closing key on a clip of one frame", SKR_ERR_CORRUPT_SECTION,
             wr32(&q, CLIP_AT(0, flags), SKP_CLIP_CLOSING_KEY));
        tpb_pack_free(&base);
    }
}

/* ---- every byte of a quantized payload ------------------------------------- */

static void test_every_byte(void)
{
    const float step = 1.0f / 2048.0f;
    tpb_pack base;
    size_t size, loaded = 0, refused = 0, insane;
    printf("every byte of a quantized CLIP payload, checksums recomputed\n");
    make_motion(13, 1);
    {
        const tpb_track_desc tracks[4] = {
            {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0},
            {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r[0][0], 1, 1},
            {2, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r2[0][0], 0, 0},
            {2, SKP_TRACK_SCALE, SKP_TRACK_QUANTIZED, &g_s[0][0], 0, 0},
        };
        const tpb_track_desc shifted[4] = {
            {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0, k_shifts[0], 1},
            {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r[0][0], 1, 1, k_shifts[1], 1},
            {2, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r2[0][0], 0, 0, k_shifts[2], 1},
            {2, SKP_TRACK_SCALE, SKP_TRACK_QUANTIZED, &g_s[0][0], 0, 0, k_shifts[3], 1},
        };
        const tpb_clip_desc clips[2] = {
            {"a", 12.0f / 30.0f, 30.0f, 13, SKP_CLIP_LOOP, 0, tracks, 4, step, 2, 0},
            {"b", 12.0f / 30.0f, 30.0f, 13, 0, 0, shifted, 4, step, 3, 1, 1, 1},
        };
        tpb_make_clips(&base, k_joints, JOINTS, clips, 2);
    }
    size = tpb_find(&base, SKP_TAG_CLIPS)->payload.size;
    insane = tcd_every_clip_byte(&base, JOINTS, 40, &refused, &loaded);
    CHECK(insane == 0, "%zu damaged packs sample outside their declared ranges", insane);
    printf("  %zu bytes x 2 changes: %zu refused, %zu load and sample inside their ranges\n", size,
           refused, loaded);
    tpb_pack_free(&base);
}

int main(void)
{
    test_sampling();
    test_shifts_smaller();
    test_rules();
    test_closing_rules();
    test_every_byte();
    return tc_summary("test_clip_decode");
}
