/*
 * fuzz_pack_load.c - libFuzzer target: arbitrary bytes into the pack reader,
 * and everything a player does with a pack that loads.
 *
 * Each input is loaded twice: as given (so the header, table, checksum and
 * layout checks see every mutation), and with its checksums and file_size
 * recomputed (so mutations reach the payload rules, which a stale CRC would
 * otherwise hide from the fuzzer). A pack that loads is then used the way
 * the player uses one: every clip sampled at many times under every wrap
 * (NaN and infinite times must be refused by _validate), local-to-model,
 * palette and skinning for every mesh, every root motion call, a blend.
 *
 * The checks are the headers' promises (runtime/include/skr.h, skr_pose.h):
 * one allocation per pack and none left after skr_pack_free; output
 * pointers untouched on failure; skr_pack_size() and skr_pack_load_into()
 * agree with skr_pack_load_memory(); every index in a loaded pack is in
 * range; names the spec calls unique are; a sampled translation or scale
 * lies between the keys it came from and a sampled rotation is unit.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_check.h"
#include "skr.h"
#include "skr_pose.h"
#include "test_alloc.h"

const char *const fuzz_target_name = "fuzz_pack_load";

/* Bigger packs are still loaded and checked, just not skinned. */
#define FUZZ_MAX_SKIN_VERTICES (1u << 18)
#define FUZZ_MAX_LOAD_INTO_BYTES ((size_t)64 << 20)

/* ---- checksum fix-up ---------------------------------------------------- */

/* A copy of data with file_size, every in-range section checksum and the
 * table checksum recomputed; NULL when data has no readable table. */
static uint8_t *fuzz_fix_checksums(const uint8_t *data, size_t size)
{
    skp_file_header h;
    uint8_t *copy;
    size_t table_end;
    uint32_t i;

    if (size < sizeof h)
        return NULL;
    memcpy(&h, data, sizeof h);
    if (memcmp(h.magic, SKP_MAGIC, SKP_MAGIC_SIZE) != 0 || h.section_count == 0 ||
        h.section_count > SKP_MAX_SECTIONS)
        return NULL;
    table_end = sizeof h + (size_t)h.section_count * sizeof(skp_section_entry);
    if (table_end > size)
        return NULL;
    copy = (uint8_t *)malloc(size);
    if (!copy)
        return NULL;
    memcpy(copy, data, size);
    for (i = 0; i < h.section_count; ++i) {
        skp_section_entry e;
        uint8_t *at = copy + sizeof h + (size_t)i * sizeof e;
        memcpy(&e, at, sizeof e);
        if (e.offset <= size && e.stored_size <= size - e.offset) {
            e.checksum = skr_crc32(0, copy + e.offset, (size_t)e.stored_size);
            memcpy(at, &e, sizeof e);
        }
    }
    h.file_size = size;
    h.table_checksum = 0;
    memcpy(copy, &h, sizeof h);
    h.table_checksum = skr_crc32(0, copy, table_end);
    memcpy(copy, &h, sizeof h);
    return copy;
}

/* ---- what a loaded pack promises ---------------------------------------- */

static void fuzz_check_structure(const skr_pack *pack)
{
    uint32_t i, j;

    FUZZ_CHECK(pack->joint_count <= SKP_MAX_JOINTS);
    FUZZ_CHECK(pack->mesh_count <= SKP_MAX_MESHES);
    FUZZ_CHECK(pack->clip_count <= SKP_MAX_CLIPS);
    FUZZ_CHECK(pack->joint_count > 0 || (pack->mesh_count == 0 && pack->clip_count == 0));
    FUZZ_CHECK(pack->section_count >= 2 && pack->section_count <= SKP_MAX_SECTIONS);
    for (i = 0; i < pack->joint_count; ++i) {
        const skr_joint *jt = &pack->joints[i];
        FUZZ_CHECK(jt->name != NULL);
        FUZZ_CHECK(jt->parent >= -1 && jt->parent < (int32_t)i);
        FUZZ_CHECK(fuzz_finite(jt->translation, 3) && fuzz_finite(jt->rotation, 4) &&
                   fuzz_finite(jt->scale, 3) && fuzz_finite(jt->inverse_bind, 16));
        FUZZ_CHECK(jt->inverse_bind[3] == 0.0f && jt->inverse_bind[7] == 0.0f &&
                   jt->inverse_bind[11] == 0.0f && jt->inverse_bind[15] == 1.0f);
        /* Names are unique, so a look-up finds this very joint. */
        FUZZ_CHECK(skr_pack_find_joint(pack, jt->name) == (int32_t)i);
    }
    for (i = 0; i < pack->mesh_count; ++i) {
        const skr_mesh *m = &pack->meshes[i];
        FUZZ_CHECK(m->name != NULL);
        FUZZ_CHECK(m->vertex_count >= 1 && m->vertex_count <= SKP_MAX_VERTICES);
        FUZZ_CHECK(m->index_count >= 3 && m->index_count % 3 == 0);
        FUZZ_CHECK(m->material == SKP_NONE || m->material < pack->material_count);
        FUZZ_CHECK(m->positions && m->normals && m->uvs && m->joints && m->weights && m->indices);
        for (j = 0; j < m->index_count; ++j)
            FUZZ_CHECK(m->indices[j] < m->vertex_count);
        for (j = 0; j < m->vertex_count * 4u; ++j) {
            FUZZ_CHECK(m->joints[j] < pack->joint_count);
            FUZZ_CHECK(m->weights[j] >= 0.0f && isfinite(m->weights[j]));
        }
        FUZZ_CHECK(fuzz_finite(m->positions, (size_t)m->vertex_count * 3));
        /* The stored form: every stream lies in the pack (its last byte is
         * read; ASan checks), has its count, and its indices are in range;
         * quantised positions decode by offset and scale to the floats. */
        for (j = 0; j < SKP_STREAM_COUNT; ++j) {
            const skr_stream *st = &m->streams[j];
            const uint32_t count = j == SKP_STREAM_INDICES ? m->index_count : m->vertex_count;
            FUZZ_CHECK(st->data != NULL && st->count == count && st->stride >= 2);
            FUZZ_CHECK(((const uint8_t *)st->data)[(size_t)count * st->stride - 1] ==
                       ((const uint8_t *)st->data)[(size_t)count * st->stride - 1]);
        }
        {
            const skr_stream *ix = &m->streams[SKP_STREAM_INDICES];
            for (j = 0; j < m->index_count; ++j) {
                const uint32_t x = ix->scalar == SKR_SCALAR_U16 ? ((const uint16_t *)ix->data)[j]
                                                                : ((const uint32_t *)ix->data)[j];
                FUZZ_CHECK(x == m->indices[j]);
            }
        }
        if (m->streams[SKP_STREAM_POSITIONS].format == SKP_FORMAT_UNORM16X4) {
            const skr_stream *ps = &m->streams[SKP_STREAM_POSITIONS];
            const uint16_t *q = (const uint16_t *)ps->data;
            for (j = 0; j < m->vertex_count * 3u; ++j) {
                const float want = ps->offset[j % 3] +
                                   ps->scale[j % 3] * ((float)q[4 * (j / 3) + j % 3] / 65535.0f);
                FUZZ_CHECK(m->positions[j] == want);
            }
        }
    }
    for (i = 0; i < pack->material_count; ++i) {
        FUZZ_CHECK(pack->materials[i].name != NULL);
        FUZZ_CHECK(pack->materials[i].texture == SKP_NONE ||
                   pack->materials[i].texture < pack->texture_count);
    }
    for (i = 0; i < pack->texture_count; ++i) {
        const skr_texture *t = &pack->textures[i];
        FUZZ_CHECK(t->name != NULL && t->data != NULL);
        FUZZ_CHECK(t->size >= 1 && t->size <= SKP_MAX_TEXTURE_BYTES);
        /* Reading the whole blob must stay inside the pack (ASan checks). */
        FUZZ_CHECK(skr_crc32(0, t->data, t->size) == skr_crc32(0, t->data, t->size));
    }
    for (i = 0; i < pack->meta_count; ++i)
        FUZZ_CHECK(pack->meta[i].key != NULL && pack->meta[i].value != NULL);
    for (i = 0; i < pack->clip_count; ++i) {
        const skr_clip *c = &pack->clips[i];
        FUZZ_CHECK(c->name != NULL);
        FUZZ_CHECK(skr_pack_find_clip(pack, c->name) == (int32_t)i);
        FUZZ_CHECK(isfinite(c->duration) && c->duration >= 0.0f);
        FUZZ_CHECK(isfinite(c->sample_rate) && c->sample_rate > 0.0f);
        FUZZ_CHECK(c->frame_count >= 1 && c->frame_count <= SKP_MAX_FRAMES);
        FUZZ_CHECK(c->root_joint == SKP_NONE || c->root_joint < pack->joint_count);
        FUZZ_CHECK(c->track_count == 0 || c->tracks != NULL);
        for (j = 0; j < c->track_count; ++j) {
            const skr_track *t = &c->tracks[j];
            skr_track_lattice lat;
            FUZZ_CHECK(t->joint < pack->joint_count);
            FUZZ_CHECK(t->kind >= SKP_TRACK_TRANSLATION && t->kind <= SKP_TRACK_SCALE);
            FUZZ_CHECK(t->encoding >= SKP_TRACK_CONSTANT && t->encoding <= SKP_TRACK_QUANTIZED);
            FUZZ_CHECK(t->data != NULL);
            FUZZ_CHECK((skr_track_quantization(c, j, &lat) == SKR_OK) ==
                       (t->encoding == SKP_TRACK_QUANTIZED));
            FUZZ_CHECK(t->encoding != SKP_TRACK_QUANTIZED ||
                       (c->stream != NULL && lat.step > 0.0f && lat.key_bits <= SKP_MAX_KEY_BITS));
            if (j > 0) {
                const skr_track *p = &c->tracks[j - 1];
                FUZZ_CHECK(p->joint < t->joint || (p->joint == t->joint && p->kind < t->kind));
            }
        }
    }
    for (i = 0; i < pack->section_count; ++i) {
        char tag[5];
        skr_tag_str(pack->sections[i].tag, tag);
        FUZZ_CHECK(tag[4] == '\0');
    }
}

/* The track of clip for (joint, kind), or NULL. */
static const skr_track *fuzz_find_track(const skr_clip *clip, uint32_t joint, uint8_t kind)
{
    uint32_t i;
    for (i = 0; i < clip->track_count; ++i) {
        if (clip->tracks[i].joint == joint && clip->tracks[i].kind == kind)
            return &clip->tracks[i];
    }
    return NULL;
}

/* Per component, the smallest and largest value a track can give: its
 * samples for float tracks (all finite), its lattice for quantized ones. */
static void fuzz_track_range(const skr_pack *pack, const skr_clip *clip, const skr_track *track,
                             float lo[3], float hi[3])
{
    const uint32_t index = (uint32_t)(track - clip->tracks);
    const size_t width = track->kind == SKP_TRACK_ROTATION ? 4 : 3;
    skr_track_lattice lat;
    size_t need = 0, i, k;
    float *v;

    if (skr_track_quantization(clip, index, &lat) == SKR_OK) {
        for (k = 0; k < 3; ++k) {
            lo[k] = (float)lat.base[k] * lat.step;
            hi[k] = (float)((double)lat.base[k] + (double)((1u << lat.key_bits) - 1u)) * lat.step;
        }
        return;
    }
    FUZZ_CHECK(skr_track_unpack(pack, clip, index, NULL, 0, &need) == SKR_OK);
    v = (float *)malloc(need * sizeof(float));
    FUZZ_CHECK(v != NULL);
    FUZZ_CHECK(skr_track_unpack(pack, clip, index, v, need, NULL) == SKR_OK);
    FUZZ_CHECK(fuzz_finite(v, need));
    for (k = 0; k < 3; ++k) {
        lo[k] = hi[k] = v[k];
        for (i = 1; i < need / width; ++i) {
            const float x = v[i * width + k];
            lo[k] = x < lo[k] ? x : lo[k];
            hi[k] = x > hi[k] ? x : hi[k];
        }
    }
    free(v);
}

/* Each component of a sampled translation or scale is finite and lies
 * between the smallest and largest value its track can give (or equals the
 * bind value when there is no track). a + (b - a) * t may round a few ulps
 * past an end, which is allowed; overflowing to infinity or NaN between
 * finite keys is not. */
static void fuzz_check_between(const skr_pack *pack, const skr_clip *clip, const skr_track *track,
                               const float *bind, const float *got, size_t width)
{
    float lo[3], hi[3];
    size_t k;

    if (!track) {
        for (k = 0; k < width; ++k)
            FUZZ_CHECK(got[k] == bind[k]);
        return;
    }
    fuzz_track_range(pack, clip, track, lo, hi);
    for (k = 0; k < width; ++k) {
        {
            const double mag = fabs((double)lo[k]) > fabs((double)hi[k]) ? fabs((double)lo[k])
                                                                         : fabs((double)hi[k]);
            const double tol = 4.0 * FLT_EPSILON * mag;
            const int ok = isfinite(got[k]) && got[k] >= lo[k] - tol && got[k] <= hi[k] + tol;
            if (!ok)
                fprintf(stderr,
                        "track of joint %u kind %u: component %zu is %.9g, values span "
                        "[%.9g, %.9g]\n",
                        track->joint, track->kind, k, got[k], lo[k], hi[k]);
            FUZZ_CHECK(ok);
        }
    }
}

static void fuzz_check_pose(const skr_pack *pack, const skr_clip *clip, const skr_transform *pose)
{
    uint32_t j;
    for (j = 0; j < pack->joint_count; ++j) {
        const skr_joint *bind = &pack->joints[j];
        const skr_track *rt = fuzz_find_track(clip, j, SKP_TRACK_ROTATION);
        fuzz_check_between(pack, clip, fuzz_find_track(clip, j, SKP_TRACK_TRANSLATION),
                           bind->translation, pose[j].translation, 3);
        fuzz_check_between(pack, clip, fuzz_find_track(clip, j, SKP_TRACK_SCALE), bind->scale,
                           pose[j].scale, 3);
        FUZZ_CHECK(fuzz_finite(pose[j].rotation, 4));
        if (rt) {
            const float *q = pose[j].rotation;
            const double len = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] +
                                    (double)q[2] * q[2] + (double)q[3] * q[3]);
            FUZZ_CHECK(fabs(len - 1.0) < 1e-2);
        } else {
            FUZZ_CHECK(memcmp(pose[j].rotation, bind->rotation, sizeof bind->rotation) == 0);
        }
    }
}

/* ---- using a loaded pack ------------------------------------------------ */

static void fuzz_skin(const skr_pack *pack, const skr_transform *pose, float *model, float *palette)
{
    skr_model_job mj;
    skr_palette_job pj;
    uint32_t i, skinned = 0;

    memset(&mj, 0, sizeof mj);
    mj.pack = pack;
    mj.local = pose;
    mj.local_count = pack->joint_count;
    mj.output = model;
    mj.output_count = pack->joint_count;
    FUZZ_CHECK(skr_model_job_run(&mj) == SKR_OK);
    mj.output_count = pack->joint_count - 1;
    FUZZ_CHECK(skr_model_job_validate(&mj) == SKR_ERR_INVALID_ARGUMENT);

    memset(&pj, 0, sizeof pj);
    pj.pack = pack;
    pj.model = model;
    pj.model_count = pack->joint_count;
    pj.output = palette;
    pj.output_count = pack->joint_count;
    FUZZ_CHECK(skr_palette_job_run(&pj) == SKR_OK);

    /* The dual-quaternion palette of the same pose. */
    float *dq = (float *)malloc((size_t)pack->joint_count * SKR_DQ_PALETTE_FLOATS * sizeof(float));
    FUZZ_CHECK(dq != NULL);
    skr_dq_palette_job dj;
    memset(&dj, 0, sizeof dj);
    dj.palette = palette;
    dj.palette_count = pack->joint_count;
    dj.output = dq;
    FUZZ_CHECK(skr_dq_palette_job_run(&dj) == SKR_OK);

    for (i = 0; i < pack->mesh_count; ++i) {
        const skr_mesh *m = &pack->meshes[i];
        skr_skin_job sj;
        float *out_p, *out_n;

        if (skinned + m->vertex_count > FUZZ_MAX_SKIN_VERTICES)
            break;
        skinned += m->vertex_count;
        out_p = (float *)malloc((size_t)m->vertex_count * 12);
        out_n = (float *)malloc((size_t)m->vertex_count * 12);
        FUZZ_CHECK(out_p && out_n);
        memset(&sj, 0, sizeof sj);
        sj.vertex_count = m->vertex_count;
        sj.palette = palette;
        sj.palette_count = pack->joint_count;
        sj.joints = m->joints;
        sj.weights = m->weights;
        sj.in_positions = m->positions;
        sj.in_normals = m->normals;
        sj.out_positions = out_p;
        sj.out_normals = out_n;
        FUZZ_CHECK(skr_skin_job_run(&sj) == SKR_OK);
        /* Dual quaternions, same streams. */
        sj.palette = dq;
        sj.method = SKR_SKINNING_DUAL_QUATERNION;
        FUZZ_CHECK(skr_skin_job_run(&sj) == SKR_OK);
        /* Positions only, through explicit strides. */
        sj.in_normals = NULL;
        sj.out_normals = NULL;
        sj.joints_stride = 8;
        sj.weights_stride = 16;
        sj.in_positions_stride = 12;
        sj.out_positions_stride = 12;
        FUZZ_CHECK(skr_skin_job_run(&sj) == SKR_OK);
        free(out_p);
        free(out_n);
    }
    free(dq);
}

static void fuzz_root_motion(const skr_pack *pack, const skr_clip *clip, skr_transform *pose,
                             const float *times, int time_count)
{
    static const float up[3] = {0.0f, 1.0f, 0.0f};
    static const float zero_up[3] = {0.0f, 0.0f, 0.0f};
    float out[3] = {0.0f, 0.0f, 0.0f};
    int i, w;

    if (clip->root_joint == SKP_NONE) {
        FUZZ_CHECK(skr_root_motion_sample(pack, clip, 0.0f, out) == SKR_ERR_INVALID_ARGUMENT);
        FUZZ_CHECK(skr_root_motion_velocity(pack, clip, up, out) == SKR_ERR_INVALID_ARGUMENT);
        return;
    }
    for (i = 0; i < time_count; ++i) {
        FUZZ_CHECK(skr_root_motion_sample(pack, clip, times[i], out) == SKR_OK);
        fuzz_check_between(pack, clip,
                           fuzz_find_track(clip, clip->root_joint, SKP_TRACK_TRANSLATION),
                           pack->joints[clip->root_joint].translation, out, 3);
        for (w = SKR_WRAP_DEFAULT; w <= SKR_WRAP_LOOP; ++w) {
            FUZZ_CHECK(skr_root_motion_delta(pack, clip, times[i], times[(i + 1) % time_count],
                                             (skr_wrap)w, out) == SKR_OK);
        }
    }
    FUZZ_CHECK(skr_root_motion_sample(pack, clip, NAN, out) == SKR_ERR_INVALID_ARGUMENT);
    FUZZ_CHECK(skr_root_motion_delta(pack, clip, 0.0f, INFINITY, SKR_WRAP_LOOP, out) ==
               SKR_ERR_INVALID_ARGUMENT);
    FUZZ_CHECK(skr_root_motion_delta(pack, clip, 0.0f, 1.0f, (skr_wrap)3, out) ==
               SKR_ERR_INVALID_ARGUMENT);
    FUZZ_CHECK(skr_root_motion_velocity(pack, clip, NULL, out) == SKR_OK);
    FUZZ_CHECK(skr_root_motion_velocity(pack, clip, up, out) == SKR_OK);
    FUZZ_CHECK(skr_root_motion_velocity(pack, clip, zero_up, out) == SKR_ERR_INVALID_ARGUMENT);
    FUZZ_CHECK(skr_root_motion_extract(pack, clip, up, pose, pack->joint_count) == SKR_OK);
    FUZZ_CHECK(skr_root_motion_extract(pack, clip, up, pose, clip->root_joint) ==
               SKR_ERR_INVALID_ARGUMENT);
}

static void fuzz_use(const skr_pack *pack)
{
    const uint32_t n = pack->joint_count;
    skr_transform *bind, *a, *b, *mixed;
    float *model, *palette, *mask;
    uint32_t c, j;

    fuzz_check_structure(pack);
    if (n == 0)
        return;
    bind = (skr_transform *)malloc(n * sizeof *bind);
    a = (skr_transform *)malloc(n * sizeof *a);
    b = (skr_transform *)malloc(n * sizeof *b);
    mixed = (skr_transform *)malloc(n * sizeof *mixed);
    model = (float *)malloc((size_t)n * 16 * sizeof(float));
    palette = (float *)malloc((size_t)n * 16 * sizeof(float));
    mask = (float *)malloc(n * sizeof(float));
    FUZZ_CHECK(bind && a && b && mixed && model && palette && mask);

    FUZZ_CHECK(skr_pack_bind_pose(pack, bind, n) == SKR_OK);
    FUZZ_CHECK(skr_pack_bind_pose(pack, bind, n - 1) == SKR_ERR_INVALID_ARGUMENT);
    fuzz_skin(pack, bind, model, palette);

    for (c = 0; c < pack->clip_count; ++c) {
        const skr_clip *clip = &pack->clips[c];
        const float d = clip->duration;
        /* 1 / a denormal rate is infinite; such a clip has one frame. */
        const float step = isfinite(1.0f / clip->sample_rate) ? 1.0f / clip->sample_rate : 0.0f;
        float times[] = {0.0f,      -1.0f, -d - 0.25f,  0.5f * d, d,       d + 1.0f, 1e6f,  -1e6f,
                         0.37f * d, step,  1.5f * step, d - step, 3.0e38f, -3.0e38f, 1e-30f};
        const int time_count = (int)(sizeof times / sizeof times[0]);
        skr_sample_job job;
        int i, w;

        /* Near FLT_MAX (a rate near 1e-39 has a step near 3e38) a time
         * can overflow; those are the refusal cases tested below. */
        for (i = 0; i < time_count; ++i) {
            if (!isfinite(times[i]))
                times[i] = 0.0f;
        }
        memset(&job, 0, sizeof job);
        job.pack = pack;
        job.clip = clip;
        job.output = a;
        job.output_count = n;
        for (i = 0; i < time_count; ++i) {
            for (w = SKR_WRAP_DEFAULT; w <= SKR_WRAP_LOOP; ++w) {
                job.time = times[i];
                job.wrap = (skr_wrap)w;
                FUZZ_CHECK(skr_sample_job_run(&job) == SKR_OK);
                fuzz_check_pose(pack, clip, a);
            }
        }
        /* Non-finite times and bad wraps are refused and write nothing. */
        memcpy(b, a, n * sizeof *a);
        job.wrap = SKR_WRAP_LOOP;
        job.time = NAN;
        FUZZ_CHECK(skr_sample_job_validate(&job) == SKR_ERR_INVALID_ARGUMENT);
        FUZZ_CHECK(skr_sample_job_run(&job) == SKR_ERR_INVALID_ARGUMENT);
        job.time = -INFINITY;
        FUZZ_CHECK(skr_sample_job_run(&job) == SKR_ERR_INVALID_ARGUMENT);
        job.time = 0.0f;
        job.wrap = (skr_wrap)7;
        FUZZ_CHECK(skr_sample_job_run(&job) == SKR_ERR_INVALID_ARGUMENT);
        job.wrap = SKR_WRAP_DEFAULT;
        job.output_count = n - 1;
        FUZZ_CHECK(skr_sample_job_run(&job) == SKR_ERR_INVALID_ARGUMENT);
        FUZZ_CHECK(memcmp(a, b, n * sizeof *a) == 0);

        /* The pose the player would draw: sample, skin, move, blend. */
        job.output_count = n;
        job.time = 0.5f * d;
        FUZZ_CHECK(skr_sample_job_run(&job) == SKR_OK);
        fuzz_skin(pack, a, model, palette);
        fuzz_root_motion(pack, clip, a, times, time_count);

        job.clip = &pack->clips[(c + 1) % pack->clip_count];
        job.output = b;
        job.time = 0.25f * d;
        FUZZ_CHECK(skr_sample_job_run(&job) == SKR_OK);
        for (j = 0; j < n; ++j)
            mask[j] = (float)(j % 3) * 0.5f;
        {
            skr_blend_layer layers[2];
            skr_blend_job bj;

            memset(layers, 0, sizeof layers);
            layers[0].pose = a;
            layers[0].weight = 0.3f;
            layers[1].pose = b;
            layers[1].weight = 0.7f;
            layers[1].joint_weights = mask;
            memset(&bj, 0, sizeof bj);
            bj.layers = layers;
            bj.layer_count = 2;
            bj.rest_pose = bind;
            bj.threshold = 0.5f;
            bj.joint_count = n;
            bj.output = mixed;
            FUZZ_CHECK(skr_blend_job_run(&bj) == SKR_OK);
            for (j = 0; j < n; ++j)
                FUZZ_CHECK(fuzz_finite(mixed[j].rotation, 4));
            bj.output = a; /* in place over a layer */
            FUZZ_CHECK(skr_blend_job_run(&bj) == SKR_OK);
            layers[0].weight = NAN;
            FUZZ_CHECK(skr_blend_job_validate(&bj) == SKR_ERR_INVALID_ARGUMENT);
        }
    }
    free(bind);
    free(a);
    free(b);
    free(mixed);
    free(model);
    free(palette);
    free(mask);
}

/* ---- one input ---------------------------------------------------------- */

/* Loads data every way the runtime offers and checks they agree; returns
 * the result of skr_pack_load_memory and, on success, uses the pack. */
static skr_result fuzz_load(const uint8_t *data, size_t size)
{
    test_alloc_counter counter = {0, 0, 0, 0};
    skr_allocator allocator;
    skr_load_desc desc;
    skr_load_report report;
    skr_pack *pack = (skr_pack *)&counter; /* must stay untouched on failure */
    skr_pack *const sentinel = pack;
    skr_result r, rs;
    size_t need = 0;

    allocator.alloc = test_alloc_count;
    allocator.free = test_alloc_free;
    allocator.user = &counter;
    memset(&desc, 0, sizeof desc);
    desc.allocator = &allocator;
    desc.report = &report;
    r = skr_pack_load_memory(data, size, &desc, &pack);
    FUZZ_CHECK((int)r >= 0 && r < SKR_RESULT_COUNT);
    FUZZ_CHECK(r != SKR_ERR_INVALID_ARGUMENT && r != SKR_ERR_IO && r != SKR_ERR_BUFFER_TOO_SMALL);
    FUZZ_CHECK(counter.allocs <= 1);
    if (r != SKR_OK) {
        FUZZ_CHECK(pack == sentinel);
        FUZZ_CHECK(counter.live == 0);
    } else {
        FUZZ_CHECK(pack != sentinel && pack != NULL);
        FUZZ_CHECK(pack->file_size == size);
    }

    /* skr_pack_size runs the same checks up to decoding. */
    rs = skr_pack_size(data, size, &need);
    /* Nothing the reader allocates may be out of proportion to the file: a
     * zstd block of 4 bytes decodes to at most 128 KiB, and the descriptor
     * arrays are no larger than the records they describe. */
    if (rs == SKR_OK)
        FUZZ_CHECK(need <= (size_t)1 << 20 || need / 100000u <= size);
    if (r == SKR_OK)
        FUZZ_CHECK(rs == SKR_OK);
    if (rs != SKR_OK)
        FUZZ_CHECK(rs == r);
    if (rs == SKR_OK && need <= FUZZ_MAX_LOAD_INTO_BYTES) {
        const size_t rounded = (need + 15) / 16 * 16;
        void *buffer = aligned_alloc(16, rounded ? rounded : 16);
        skr_pack *placed = NULL;
        skr_result ri;

        FUZZ_CHECK(buffer != NULL);
        ri = skr_pack_load_into(data, size, buffer, need, NULL, &placed);
        FUZZ_CHECK(ri == r || (r == SKR_ERR_OUT_OF_MEMORY && ri == SKR_OK));
        if (ri == SKR_OK) {
            FUZZ_CHECK((void *)placed == buffer && placed->owns_memory == 0);
            if (r == SKR_OK) {
                FUZZ_CHECK(placed->joint_count == pack->joint_count);
                FUZZ_CHECK(placed->clip_count == pack->clip_count);
                FUZZ_CHECK(placed->mesh_count == pack->mesh_count);
            }
            skr_pack_free(placed); /* a no-op for caller memory */
        } else {
            FUZZ_CHECK(placed == NULL);
        }
        if (need > 0) {
            placed = NULL;
            FUZZ_CHECK(skr_pack_load_into(data, size, buffer, need - 1, NULL, &placed) ==
                       SKR_ERR_BUFFER_TOO_SMALL);
            FUZZ_CHECK(placed == NULL);
        }
        free(buffer);
    }

    if (r == SKR_OK) {
        fuzz_use(pack);
        skr_pack_free(pack);
        FUZZ_CHECK(counter.allocs == 1 && counter.frees == 1 && counter.live == 0);
    }
    return r;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    uint8_t *fixed;

    /* An exactly sized copy, so ASan sees any read past the end. */
    if (size > 0) {
        uint8_t *copy = (uint8_t *)malloc(size);
        FUZZ_CHECK(copy != NULL);
        memcpy(copy, data, size);
        fuzz_load(copy, size);
        free(copy);
    } else {
        FUZZ_CHECK(fuzz_load(NULL, 0) == SKR_ERR_TRUNCATED);
    }
    fixed = fuzz_fix_checksums(data, size);
    if (fixed) {
        fuzz_load(fixed, size);
        free(fixed);
    }
    return 0;
}
