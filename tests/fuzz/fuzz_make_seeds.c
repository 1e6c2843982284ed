/* fuzz_make_seeds.c - writes the synthetic seeds of tests/fuzz/corpus/
 * pack_load with the test pack builder (tests/test_pack_builder.h): the
 * builder's three-joint character with raw and zstd sections, records
 * grown as a newer minor version might grow them, unknown sections, a pack
 * with nothing but a skeleton, and quantized clips (format 2.0) in both
 * segment modes, with relative and four-component rotations. Raw seeds matter most: the fuzz target
 * recomputes checksums, so mutations of raw payloads reach the reader's
 * semantic checks. Usage: fuzz_make_seeds DIR (see docs/fuzzing.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skr.h"
#include "test_pack_builder.h"

static int write_seed(const char *dir, const char *name, const tpb_pack *p)
{
    char path[4096];
    size_t size;
    uint8_t *file = tpb_assemble(p, &size);
    skr_pack *pack = NULL;
    FILE *f;
    int ok;

    /* Seeds are valid packs, so the fuzzer starts past every check. */
    if (skr_pack_load_memory(file, size, NULL, &pack) != SKR_OK) {
        fprintf(stderr, "fuzz_make_seeds: seed %s does not load\n", name);
        free(file);
        return 1;
    }
    skr_pack_free(pack);
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    ok = f && fwrite(file, 1, size, f) == size;
    if (f)
        ok = fclose(f) == 0 && ok;
    free(file);
    if (!ok) {
        fprintf(stderr, "fuzz_make_seeds: cannot write %s\n", path);
        return 1;
    }
    printf("%s: %zu bytes\n", path, size);
    return 0;
}

int main(int argc, char **argv)
{
    tpb_pack p;
    tpb_options opt;
    int failed = 0;

    if (argc != 2) {
        fprintf(stderr, "usage: fuzz_make_seeds DIR\n");
        return 2;
    }

    memset(&opt, 0, sizeof opt);
    opt.encoding = SKP_ENCODING_RAW;
    tpb_make_sample(&p, &opt);
    failed |= write_seed(argv[1], "builder_raw.pack", &p);
    tpb_pack_free(&p);

    opt.encoding = SKP_ENCODING_ZSTD;
    tpb_make_sample(&p, &opt);
    failed |= write_seed(argv[1], "builder_zstd.pack", &p);
    tpb_pack_free(&p);

    opt.encoding = SKP_ENCODING_RAW;
    opt.extra_record_bytes = 8;
    tpb_make_sample(&p, &opt);
    failed |= write_seed(argv[1], "builder_raw_grown_records.pack", &p);
    tpb_pack_free(&p);

    /* A newer minor with an unknown raw section. */
    opt.extra_record_bytes = 0;
    tpb_make_sample(&p, &opt);
    p.version_minor = SKP_VERSION_MINOR + 1;
    {
        tpb_section *x = tpb_add(&p, SKP_TAG('X', 'T', 'R', 'A'), SKP_ENCODING_RAW);
        tpb_buf_put(&x->payload, "future", 6);
        x->item_count = 1;
    }
    failed |= write_seed(argv[1], "builder_raw_unknown_section.pack", &p);
    tpb_pack_free(&p);

    /* 2.0 mesh encodings: quantised streams, uncoded and with the meshopt
     * codecs, raw (so mutations reach the decoders) and zstd. */
    opt.quantized_mesh = 1;
    tpb_make_sample(&p, &opt);
    failed |= write_seed(argv[1], "builder_raw_mesh_quantized.pack", &p);
    tpb_pack_free(&p);
    opt.quantized_mesh = 2;
    tpb_make_sample(&p, &opt);
    failed |= write_seed(argv[1], "builder_raw_mesh_meshopt.pack", &p);
    tpb_pack_free(&p);
    opt.encoding = SKP_ENCODING_ZSTD;
    tpb_make_sample(&p, &opt);
    failed |= write_seed(argv[1], "builder_zstd_mesh_meshopt.pack", &p);
    tpb_pack_free(&p);
    opt.encoding = SKP_ENCODING_RAW;
    opt.quantized_mesh = 0;

    /* Strings and a skeleton only. */
    tpb_make_sample(&p, &opt);
    tpb_remove(&p, SKP_TAG_MESHES);
    tpb_remove(&p, SKP_TAG_MATERIALS);
    tpb_remove(&p, SKP_TAG_TEXTURES);
    tpb_remove(&p, SKP_TAG_META);
    failed |= write_seed(argv[1], "builder_raw_skeleton_clips.pack", &p);
    tpb_pack_free(&p);

    /* Quantized clips: a root that travels and spins past half a turn
     * (four components), an arm relative to its bind pose, 21 frames in
     * segments of 8 (levels) and of 4 (keys). */
    {
        enum { F = 21 };
        static float t[F][3], r[F][4], a[F][4];
        static const tpb_joint_desc joints[2] = {
            {"root", -1, {0, 1, 0}, {0, 0, 0, 1}, {1, 1, 1}},
            {"arm", 0, {0.3f, 0.2f, 0}, {0, 0, 0.38268343f, 0.92387953f}, {1, 1, 1}},
        };
        const tpb_track_desc tracks[3] = {
            {0, SKP_TRACK_TRANSLATION, SKP_TRACK_QUANTIZED, &t[0][0], 0, 0},
            {0, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &r[0][0], 0, 1},
            {1, SKP_TRACK_ROTATION, SKP_TRACK_QUANTIZED, &a[0][0], 1, 0},
        };
        const tpb_clip_desc clips[2] = {
            {"levels", (F - 1) / 16.0f, 16.0f, F, SKP_CLIP_LOOP, 0, tracks, 3, 1.0f / 1024, 3, 0},
            {"keys", (F - 1) / 16.0f, 16.0f, F, 0, 0, tracks, 3, 1.0f / 512, 2, 1},
        };
        for (int f = 0; f < F; ++f) {
            const float u = (float)f / 16.0f;
            t[f][0] = 0.5f * u;
            t[f][1] = 1.0f + 0.1f * (float)(f % 3);
            t[f][2] = 0.0f;
            r[f][0] = 0.0f;
            r[f][1] = sinf(2.5f * u);
            r[f][2] = 0.0f;
            r[f][3] = cosf(2.5f * u);
            a[f][0] = 0.1f * sinf(3 * u);
            a[f][1] = 0.0f;
            a[f][2] = 0.3826834f + 0.05f * cosf(2 * u);
            a[f][3] = 0.9238795f;
        }
        tpb_make_clips(&p, joints, 2, clips, 2);
        failed |= write_seed(argv[1], "builder_raw_quantized_clips.pack", &p);
        tpb_pack_free(&p);
        /* 2.1: the same tracks with residual and key width shifts, and the
         * last segments ending at the last frame. */
        {
            tpb_track_desc shifted[3];
            tpb_clip_desc shifted_clips[2];
            memcpy(shifted, tracks, sizeof shifted);
            memcpy(shifted_clips, clips, sizeof shifted_clips);
            shifted[0].shifts = 0x302u;
            shifted[1].shifts = 0x1020u;
            shifted[2].shifts = 0x011u;
            shifted[0].tight_keys = shifted[1].tight_keys = shifted[2].tight_keys = 1;
            shifted_clips[0].tracks = shifted_clips[1].tracks = shifted;
            /* 21 frames in segments of 8 and of 4: both end inside the
             * last one. */
            shifted_clips[0].short_end = shifted_clips[1].short_end = 1;
            tpb_make_clips(&p, joints, 2, shifted_clips, 2);
            failed |= write_seed(argv[1], "builder_raw_shifted_clips.pack", &p);
            tpb_pack_free(&p);
            /* 2.2: the same with closing keys, and the compact track
             * table. */
            shifted_clips[0].closing = shifted_clips[1].closing = 1;
            tpb_make_clips(&p, joints, 2, shifted_clips, 2);
            tpb_compact_tracks(&p);
            failed |= write_seed(argv[1], "builder_raw_table_clips.pack", &p);
            tpb_pack_free(&p);
        }
    }
    return failed;
}
