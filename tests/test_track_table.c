/* test_track_table.c - the compact track table of format 2.2
 * (runtime/src/skr_track_table.c; formats/pack.md, "The compact track
 * table"). Packs from the test pack builder, whose tpb_compact_tracks()
 * writes the table from the spec on its own: every pack gives, with the
 * table, exactly the tracks and the samples it gives with records. Then the
 * reader's rules for the table, and every byte of a CLIP payload with a
 * table changed in turn, checksums recomputed: each copy is refused or, if
 * it loads, samples to finite values inside the ranges its tracks declare
 * (AddressSanitizer watches the reads). */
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

enum { JOINTS = 3, FRAMES = 21 };

static const tpb_joint_desc k_joints[JOINTS] = {
    {"root", -1, {0, 1, 0}, {0, 0, 0, 1}, {1, 1, 1}},
    {"arm", 0, {0.3f, 0.2f, 0}, {0, 0, 0.38268343f, 0.92387953f}, {1, 1, 1}},
    {"hand", 1, {0.25f, 0, 0}, {0.2f, 0.1f, 0, 0.97467943f}, {1, 1, 1}},
};

/* A root that travels (far along x: large lattice bases), an arm that turns
 * by more than half a turn (four components), a hand that turns a little
 * and pulses; float copies of some for uniform and constant tracks. */
static float g_t[FRAMES][3], g_r[FRAMES][4], g_r2[FRAMES][4], g_s[FRAMES][3];
static const float k_const_t[3] = {0.1f, 0.2f, 0.3f};

static void make_motion(void)
{
    for (uint32_t f = 0; f < FRAMES; ++f) {
        const float t = (float)f / 30.0f;
        const float angle = 7.0f * t;
        const float q[4] = {0.3f * sinf(angle * 0.5f), 0.2f * sinf(angle * 0.5f),
                            0.93273791f * sinf(angle * 0.5f), cosf(angle * 0.5f)};
        const float q2[4] = {0.1f * sinf(5 * t), 0.05f * cosf(3 * t), 0.2f * sinf(2 * t), 1.0f};
        g_t[f][0] = 300.0f + 2.0f * t;
        g_t[f][1] = 1.0f + 0.05f * sinf(9.0f * t);
        g_t[f][2] = -0.2f * t * t;
        skr_quat_normalize(g_r[f], q);
        skr_quat_normalize(g_r2[f], q2);
        g_s[f][0] = g_s[f][1] = g_s[f][2] = 1.0f + 0.1f * sinf(4.0f * t);
    }
}

/* Three clips: quantized tracks with and without shifts, a four-component
 * rotation, float tracks beside them, a clip of floats only. */
static void make_clips(tpb_pack *p)
{
    const float step = 1.0f / 4096.0f;
    const tpb_track_desc a[4] = {
        {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &g_t[0][0], 0, 0, 0x520u, 1},
        {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r[0][0], 1, 1, 0x7301u, 1},
        {2, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r2[0][0], 0, 0, 0, 0},
        {2, SKP_TRACK_SCALE, SKP_TRACK_QUANTIZED, &g_s[0][0], 0, 0, 0x044u, 1},
    };
    const tpb_track_desc b[3] = {
        {0, SKP_TRACK_TRANSLATION, SKP_TRACK_CONSTANT, k_const_t},
        {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &g_r2[0][0], 0, 0, 0x206u, 1},
        {2, SKP_TRACK_SCALE, SKP_TRACK_UNIFORM, &g_s[0][0]},
    };
    const tpb_track_desc c[2] = {
        {1, SKP_TRACK_ROTATION, SKP_TRACK_UNIFORM, &g_r[0][0]},
        {2, SKP_TRACK_TRANSLATION, SKP_TRACK_CONSTANT, k_const_t},
    };
    const float d = (float)(FRAMES - 1) / 30.0f;
    const tpb_clip_desc clips[3] = {
        {"a", d, 30.0f, FRAMES, SKP_CLIP_LOOP, 0, a, 4, step, 3, 0, 1},
        {"b", d, 30.0f, FRAMES, 0, SKP_NONE, b, 3, step, 2, 1, 0},
        {"c", d, 30.0f, FRAMES, 0, SKP_NONE, c, 2, step, 0, 0, 0},
    };
    tpb_make_clips(p, k_joints, JOINTS, clips, 3);
}

/* The same tracks (fields and lattices) and bit-identical samples. */
static void check_same(const char *what, const skr_pack *a, const skr_pack *b)
{
    CHECK(a->clip_count == b->clip_count && a->joint_count == b->joint_count,
          "%s: %u clips, %u joints against %u, %u", what, a->clip_count, a->joint_count,
          b->clip_count, b->joint_count);
    if (a->clip_count != b->clip_count || a->joint_count != b->joint_count)
        return;
    skr_transform pa[8], pb[8];
    int differ = 0;
    for (uint32_t c = 0; c < a->clip_count; ++c) {
        const skr_clip *ca = &a->clips[c], *cb = &b->clips[c];
        CHECK(strcmp(ca->name, cb->name) == 0 && ca->track_count == cb->track_count &&
                  ca->frame_count == cb->frame_count && ca->stream_size == cb->stream_size,
              "%s: clip %u differs", what, c);
        if (ca->track_count != cb->track_count)
            continue;
        for (uint32_t t = 0; t < ca->track_count; ++t) {
            const skr_track *ta = &ca->tracks[t], *tb = &cb->tracks[t];
            skr_track_lattice la, lb;
            CHECK(ta->joint == tb->joint && ta->kind == tb->kind && ta->encoding == tb->encoding,
                  "%s: clip %u track %u differs", what, c, t);
            const skr_result ra = skr_track_quantization(ca, t, &la);
            const skr_result rb = skr_track_quantization(cb, t, &lb);
            CHECK(ra == rb && (ra != SKR_OK || memcmp(&la, &lb, sizeof la) == 0),
                  "%s: clip %u track %u: lattices differ", what, c, t);
        }
        for (int i = 0; i <= 80 && a->joint_count <= 8; ++i) {
            const float time = ca->duration * (float)i / 80.0f;
            skr_sample_job ja = {a, ca, time, SKR_WRAP_CLAMP, pa, a->joint_count};
            skr_sample_job jb = {b, cb, time, SKR_WRAP_CLAMP, pb, b->joint_count};
            if (skr_sample_job_run(&ja) != SKR_OK || skr_sample_job_run(&jb) != SKR_OK ||
                memcmp(pa, pb, sizeof(skr_transform) * a->joint_count) != 0)
                differ++;
        }
    }
    CHECK(differ == 0, "%s: %d samples differ between records and the table", what, differ);
}

static void test_same(void)
{
    printf("the compact track table gives what records give\n");
    const struct {
        const char *what;
        int clips, zstd;
    } cases[] = {
        {"builder clips, raw", 1, 0},
        {"builder clips, zstd", 1, 1},
        {"builder sample (float tracks), raw", 0, 0},
        {"builder sample (float tracks), zstd", 0, 1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        tpb_pack base, compact;
        if (cases[k].clips) {
            make_clips(&base);
            if (cases[k].zstd)
                for (uint32_t s = 0; s < base.section_count; ++s)
                    base.sections[s].encoding = SKP_ENCODING_ZSTD;
        } else {
            const tpb_options opt = {cases[k].zstd ? SKP_ENCODING_ZSTD : 0, 8, 0};
            tpb_make_sample(&base, &opt);
        }
        tpb_pack_copy(&compact, &base);
        tpb_compact_tracks(&compact);
        const tpb_section *sa = tpb_find(&base, SKP_TAG_CLIPS),
                          *sb = tpb_find(&compact, SKP_TAG_CLIPS);
        skp_payload_header ph;
        memcpy(&ph, sb->payload.data, sizeof ph);
        CHECK(ph.aux_record_size == 0 && ph.aux_count > 0 && sb->payload.size < sa->payload.size,
              "%s: not compacted (%zu bytes against %zu)", cases[k].what, sb->payload.size,
              sa->payload.size);
        skr_pack *pa = NULL, *pb = NULL;
        const skr_result ra = tcd_load(&base, &pa), rb = tcd_load(&compact, &pb);
        CHECK(ra == SKR_OK && rb == SKR_OK, "%s: records %s, table %s", cases[k].what,
              skr_result_str(ra), skr_result_str(rb));
        if (pa && pb)
            check_same(cases[k].what, pa, pb);
        printf("  %-40s CLIP %zu -> %zu bytes: %s\n", cases[k].what, sa->payload.size,
               sb->payload.size, skr_result_str(rb));
        skr_pack_free(pa);
        skr_pack_free(pb);
        tpb_pack_free(&base);
        tpb_pack_free(&compact);
    }
}

/* ---- the reader's rules ---------------------------------------------------- */

static uint8_t *clip_byte(tpb_pack *p, size_t at)
{
    return (uint8_t *)tpb_at(p, SKP_TAG_CLIPS, at);
}

static void expect(const char *what, const tpb_pack *p, skr_result want)
{
    skr_pack *pack = NULL;
    const skr_result r = tcd_load(p, &pack);
    CHECK(r == want, "%s: %s, expected %s", what, skr_result_str(r), skr_result_str(want));
    printf("  %-56s -> %s\n", what, skr_result_str(r));
    skr_pack_free(pack);
}

/* Replaces n bytes at at of p's CLIP payload by the m bytes of with. */
static void splice(tpb_pack *p, size_t at, size_t n, const uint8_t *with, size_t m)
{
    tpb_section *s = tpb_find(p, SKP_TAG_CLIPS);
    tpb_buf out = {0};
    tpb_buf_put(&out, s->payload.data, at);
    tpb_buf_put(&out, with, m);
    tpb_buf_put(&out, s->payload.data + at + n, s->payload.size - at - n);
    tpb_buf_free(&s->payload);
    s->payload = out;
}

static void test_rules(void)
{
    tpb_pack base, q;
    printf("reader rules for the compact track table\n");
    make_clips(&base);
    tpb_compact_tracks(&base);
    skp_payload_header ph;
    memcpy(&ph, tpb_find(&base, SKP_TAG_CLIPS)->payload.data, sizeof ph);
    /* Tracks: a (4), b (3), c (2); the joint column's entries are one byte
     * each here (deltas -2 .. 2), so the kind column starts nine bytes in. */
    const size_t joints = 16 + (size_t)ph.count * ph.record_size, kinds = joints + ph.aux_count;
    expect("unchanged", &base, SKR_OK);
#define CASE(what, code, edit)                                                                     \
    do {                                                                                           \
        tpb_pack_copy(&q, &base);                                                                  \
        edit;                                                                                      \
        expect(what, &q, code);                                                                    \
        tpb_pack_free(&q);                                                                         \
    } while (0)
    CASE("the table in a 2.1 file", SKR_ERR_CORRUPT_SECTION, q.version_minor = 1);
    CASE("kind byte bit 6", SKR_ERR_CORRUPT_SECTION, *clip_byte(&q, kinds) |= 0x40u);
    CASE("kind 0", SKR_ERR_CORRUPT_SECTION, *clip_byte(&q, kinds) &= (uint8_t)~3u);
    CASE("encoding 0", SKR_ERR_CORRUPT_SECTION, *clip_byte(&q, kinds + 1) &= (uint8_t)~0x0Cu);
    CASE("flags on a float track", SKR_ERR_CORRUPT_SECTION, *clip_byte(&q, kinds + 4) |= 0x10u);
    CASE("flags bit 1 on a scale", SKR_ERR_CORRUPT_SECTION, *clip_byte(&q, kinds + 3) |= 0x20u);
    CASE("a joint past the skeleton", SKR_ERR_OUT_OF_RANGE, *clip_byte(&q, joints) = 2 * JOINTS);
    CASE("a joint below 0", SKR_ERR_OUT_OF_RANGE, *clip_byte(&q, joints) = 1);
    {
        /* The first joint as a varint of six bytes, of five with a value
         * of 2^32, and as a two-byte varint (allowed: not the shortest
         * form, but a well-formed number). */
        const uint8_t six[6] = {0x80, 0x80, 0x80, 0x80, 0x80, 0x00};
        const uint8_t big[5] = {0x80, 0x80, 0x80, 0x80, 0x10};
        const uint8_t two[2] = {0x80, 0x00};
        CASE("a varint of six bytes", SKR_ERR_CORRUPT_SECTION, splice(&q, joints, 1, six, 6));
        CASE("a varint of 2^32", SKR_ERR_CORRUPT_SECTION, splice(&q, joints, 1, big, 5));
        /* Two bytes where one was: the blobs after the table no longer
         * line up with where the table says they start. */
        CASE("one entry a byte longer, blobs not moved", SKR_ERR_CORRUPT_SECTION,
             splice(&q, joints, 1, two, 2));
    }
    CASE("the table cut short (payload ends in it)", SKR_ERR_OUT_OF_RANGE,
         tpb_find(&q, SKP_TAG_CLIPS)->payload.size = kinds + 2);
    CASE("the payload ends after the table's data column", SKR_ERR_OUT_OF_RANGE,
         tpb_find(&q, SKP_TAG_CLIPS)->payload.size = kinds + ph.aux_count + 4);
    /* The walk then reads the kind bytes as joints, and so on: some field
     * breaks a rule before the payload ends. */
    CASE("more tracks than the table holds", SKR_ERR_CORRUPT_SECTION, {
        const uint32_t more = ph.aux_count + 200u;
        memcpy(clip_byte(&q, 8), &more, 4);
        tpb_find(&q, SKP_TAG_CLIPS)->aux_count = more;
    });
    CASE("a stream inside the table", SKR_ERR_OUT_OF_RANGE, {
        const uint32_t inside = 16u * (uint32_t)((kinds + 15) / 16) - 16u;
        memcpy(clip_byte(&q, 16 + offsetof(skp_clip, stream)), &inside, 4);
    });
    {
        /* Clip b's constant track is the first float track: its data entry
         * is the data column's first byte, right after the kind column. */
        const size_t data = kinds + ph.aux_count;
        CASE("float values past the payload", SKR_ERR_OUT_OF_RANGE, *clip_byte(&q, data) = 0x7F);
    }
    /* A 2.2 reader still reads records. */
    tpb_pack records;
    make_clips(&records);
    expect("records in a 2.2 file", &records, SKR_OK);
    tpb_pack_free(&records);
#undef CASE
    tpb_pack_free(&base);
}

static void test_every_byte(void)
{
    tpb_pack base;
    size_t loaded = 0, refused = 0, insane;
    printf("every byte of a CLIP payload with the compact track table, checksums recomputed\n");
    make_clips(&base);
    tpb_compact_tracks(&base);
    const size_t size = tpb_find(&base, SKP_TAG_CLIPS)->payload.size;
    insane = tcd_every_clip_byte(&base, JOINTS, 20, &refused, &loaded);
    CHECK(insane == 0, "%zu damaged packs sample outside their declared ranges", insane);
    CHECK(refused > 0 && loaded > 0, "every change refused (%zu) or none (%zu)", refused, loaded);
    printf("  %zu bytes x 2 changes: %zu refused, %zu load and sample inside their ranges\n", size,
           refused, loaded);
    tpb_pack_free(&base);
}

int main(void)
{
    make_motion();
    test_same();
    test_rules();
    test_every_byte();
    return tc_summary("test_track_table");
}
