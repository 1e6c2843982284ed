/* fuzz_make_seeds.c - writes the synthetic seeds of tests/fuzz/corpus/
 * pack_load with the test pack builder (tests/test_pack_builder.h): the
 * builder's three-joint character with raw and zstd sections, records
 * grown as a newer minor version might grow them, unknown sections, and a
 * pack with nothing but a skeleton. Raw seeds matter most: the fuzz target
 * recomputes checksums, so mutations of raw payloads reach the reader's
 * semantic checks. Usage: fuzz_make_seeds DIR (see docs/fuzzing.md). */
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

    /* Strings and a skeleton only. */
    tpb_make_sample(&p, &opt);
    tpb_remove(&p, SKP_TAG_MESHES);
    tpb_remove(&p, SKP_TAG_MATERIALS);
    tpb_remove(&p, SKP_TAG_TEXTURES);
    tpb_remove(&p, SKP_TAG_META);
    failed |= write_seed(argv[1], "builder_raw_skeleton_clips.pack", &p);
    tpb_pack_free(&p);
    return failed;
}
