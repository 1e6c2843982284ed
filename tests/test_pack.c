/* test_pack.c - the pack reader: a valid pack loads with every field intact,
 * in one allocation or in a caller's buffer; every kind of damage is
 * refused with its own result code. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "skr.h"
#include "test_alloc.h"
#include "test_check.h"
#include "test_pack_builder.h"

#define CHECK_CODE(got, want)                                                                      \
    do {                                                                                           \
        const skr_result got_ = (got), want_ = (want);                                             \
        ++tc_checks;                                                                               \
        if (got_ != want_) {                                                                       \
            ++tc_failures;                                                                         \
            printf("%s:%d: got %d (%s), want %d (%s)\n", __FILE__, __LINE__, (int)got_,            \
                   skr_result_str(got_), (int)want_, skr_result_str(want_));                       \
        }                                                                                          \
    } while (0)

static const char *enc_name(uint32_t enc)
{
    return enc == SKP_ENCODING_ZSTD ? "zstd" : "raw";
}

/* ---- helpers ------------------------------------------------------------ */

static skr_result load(const uint8_t *data, size_t size, skr_load_report *report, skr_pack **out)
{
    skr_load_desc desc = {0};
    desc.report = report;
    return skr_pack_load_memory(data, size, &desc, out);
}

/* Assembles p, loads it and expects code (and, when tag != 0, the report's
 * section tag). Frees the pack when it loads. */
static void expect(const char *what, const tpb_pack *p, skr_result code, uint32_t tag)
{
    size_t size;
    uint8_t *file = tpb_assemble(p, &size);
    skr_load_report rep;
    skr_pack *pack = NULL;
    skr_result r;
    char t[5];

    memset(&rep, 0, sizeof rep);
    r = load(file, size, &rep, &pack);
    CHECK_CODE(r, code);
    if (r != SKR_OK && tag != 0)
        CHECK(rep.section_tag == tag);
    if (r == SKR_OK)
        skr_pack_free(pack);
    else
        CHECK(pack == NULL);
    skr_tag_str(tag, t);
    printf("  %-44s -> %s%s%s\n", what, skr_result_str(r), tag ? " in " : "", tag ? t : "");
    free(file);
}

/* The same, for an assembled file edited afterwards. */
static void expect_file(const char *what, const uint8_t *file, size_t size, skr_result code)
{
    skr_pack *pack = NULL;
    const skr_result r = load(file, size, NULL, &pack);

    CHECK_CODE(r, code);
    if (r == SKR_OK)
        skr_pack_free(pack);
    printf("  %-44s -> %s\n", what, skr_result_str(r));
}

static int feq(float a, float b)
{
    return fabsf(a - b) <= 1e-6f;
}

static int farr_eq(const float *a, const float *b, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!feq(a[i], b[i]))
            return 0;
    }
    return 1;
}

/* ---- tests -------------------------------------------------------------- */

static void test_basics(void)
{
    int i;
    char tag[5];

    printf("basics: crc32, result strings, tag strings\n");
    CHECK(skr_crc32(0, "123456789", 9) == 0xCBF43926u);
    CHECK(skr_crc32(skr_crc32(0, "1234", 4), "56789", 5) == 0xCBF43926u);
    CHECK(skr_crc32(0, "", 0) == 0);
    for (i = 0; i < SKR_RESULT_COUNT; ++i) {
        int j;
        CHECK(skr_result_str((skr_result)i) != NULL);
        for (j = 0; j < i; ++j)
            CHECK(strcmp(skr_result_str((skr_result)i), skr_result_str((skr_result)j)) != 0);
    }
    CHECK(skr_result_str(SKR_RESULT_COUNT) != NULL);
    CHECK(skr_result_str((skr_result)-1) != NULL);
    skr_tag_str(SKP_TAG_SKELETON, tag);
    CHECK(strcmp(tag, "SKEL") == 0);
    skr_tag_str(SKP_TAG('A', 0, '\n', 'z'), tag);
    CHECK(strcmp(tag, "A??z") == 0);
}

/* clip->tracks[t] unpacks to the bytes of expect (frame_count values, or
 * one value repeated when constant is set). */
static int track_is(const skr_pack *pack, const skr_clip *clip, uint32_t t, const float *expect,
                    size_t expect_bytes, int constant)
{
    float got[64];
    size_t need = 0, per;
    uint32_t f;

    if (skr_track_unpack(pack, clip, t, NULL, 0, &need) != SKR_OK || need > 64)
        return 0;
    if (skr_track_unpack(pack, clip, t, got, 64, NULL) != SKR_OK)
        return 0;
    per = need / clip->frame_count;
    if (!constant)
        return need * sizeof(float) == expect_bytes && memcmp(got, expect, expect_bytes) == 0;
    for (f = 0; f < clip->frame_count; ++f) {
        if (per * sizeof(float) != expect_bytes || memcmp(got + per * f, expect, expect_bytes) != 0)
            return 0;
    }
    return 1;
}

static void check_sample_fields(const skr_pack *pack, uint32_t enc)
{
    uint32_t i;
    const skr_mesh *m;
    const skr_clip *walk, *idle;

    CHECK(pack->version_major == SKP_VERSION_MAJOR);
    CHECK(pack->version_minor == SKP_VERSION_MINOR);
    CHECK(pack->joint_count == TPB_JOINT_COUNT);
    for (i = 0; i < pack->joint_count && i < TPB_JOINT_COUNT; ++i) {
        const skr_joint *j = &pack->joints[i];
        CHECK(strcmp(j->name, tpb_joint_names[i]) == 0);
        CHECK(j->parent == tpb_joint_parents[i]);
        CHECK(farr_eq(j->translation, tpb_joint_t[i], 3));
        CHECK(farr_eq(j->rotation, tpb_joint_r[i], 4));
        CHECK(farr_eq(j->scale, tpb_joint_s[i], 3));
        CHECK(j->inverse_bind[15] == 1.0f);
    }
    /* spine's model bind is T(0,1,0) R90z: its inverse sends (0,1,0) home. */
    CHECK(feq(pack->joints[1].inverse_bind[13], 0.0f) &&
          feq(pack->joints[1].inverse_bind[12], -1.0f));

    CHECK(pack->mesh_count == 1);
    m = &pack->meshes[0];
    CHECK(strcmp(m->name, tpb_mesh_name) == 0);
    CHECK(m->material == 0);
    CHECK(m->flags == SKP_MESH_HAS_UVS);
    CHECK(m->vertex_count == TPB_VERTEX_COUNT && m->index_count == TPB_INDEX_COUNT);
    CHECK(memcmp(m->positions, tpb_positions, sizeof tpb_positions) == 0);
    CHECK(memcmp(m->normals, tpb_normals, sizeof tpb_normals) == 0);
    CHECK(memcmp(m->uvs, tpb_uvs, sizeof tpb_uvs) == 0);
    CHECK(memcmp(m->joints, tpb_joints, sizeof tpb_joints) == 0);
    CHECK(memcmp(m->weights, tpb_weights, sizeof tpb_weights) == 0);
    CHECK(memcmp(m->indices, tpb_indices, sizeof tpb_indices) == 0);
    CHECK(m->bounds_max[1] == 2.0f && m->bounds_min[0] == 0.0f);
    CHECK(((uintptr_t)m->positions % 16) == 0 && ((uintptr_t)m->indices % 16) == 0);

    CHECK(pack->material_count == 1);
    CHECK(strcmp(pack->materials[0].name, tpb_material_name) == 0);
    CHECK(pack->materials[0].texture == 0);
    CHECK(farr_eq(pack->materials[0].diffuse, tpb_diffuse, 4));

    CHECK(pack->texture_count == 1);
    CHECK(strcmp(pack->textures[0].name, tpb_texture_name) == 0);
    CHECK(pack->textures[0].format == SKP_IMAGE_PNG);
    CHECK(pack->textures[0].width == 2 && pack->textures[0].height == 2);
    CHECK(pack->textures[0].channels == 4);
    CHECK(pack->textures[0].size == TPB_TEXTURE_BYTES);
    CHECK(memcmp(pack->textures[0].data, tpb_texture_bytes, TPB_TEXTURE_BYTES) == 0);

    CHECK(pack->clip_count == 2);
    walk = &pack->clips[0];
    idle = &pack->clips[1];
    CHECK(strcmp(walk->name, "walk") == 0 && strcmp(idle->name, "idle") == 0);
    CHECK(walk->duration == 1.0f && walk->sample_rate == 4.0f);
    CHECK(walk->frame_count == TPB_WALK_FRAMES && walk->flags == SKP_CLIP_LOOP);
    CHECK(walk->root_joint == 0 && idle->root_joint == SKP_NONE);
    CHECK(walk->track_count == TPB_WALK_TRACKS && idle->track_count == 1);
    CHECK(walk->tracks[0].joint == 0 && walk->tracks[0].kind == SKP_TRACK_TRANSLATION &&
          walk->tracks[0].encoding == SKP_TRACK_UNIFORM);
    CHECK(track_is(pack, walk, 0, &tpb_walk_root_t[0][0], sizeof tpb_walk_root_t, 0));
    CHECK(track_is(pack, walk, 1, &tpb_walk_spine_r[0][0], sizeof tpb_walk_spine_r, 0));
    CHECK(walk->tracks[2].encoding == SKP_TRACK_CONSTANT &&
          track_is(pack, walk, 2, tpb_walk_spine_s, sizeof tpb_walk_spine_s, 1));
    CHECK(walk->tracks[3].joint == 2 && walk->tracks[3].kind == SKP_TRACK_ROTATION);
    CHECK(idle->tracks[0].joint == 2 && track_is(pack, idle, 0, tpb_idle_head_t, 12, 1));

    CHECK(pack->meta_count == 2);
    CHECK(strcmp(pack->meta[0].key, "converter") == 0);
    CHECK(strcmp(pack->meta[1].value, "builder.x") == 0);

    CHECK(pack->section_count == 7);
    for (i = 0; i < pack->section_count; ++i) {
        CHECK(pack->sections[i].known == 1);
        CHECK(pack->sections[i].encoding == enc);
    }
    CHECK(pack->sections[0].tag == SKP_TAG_STRINGS);
    CHECK(pack->sections[2].tag == SKP_TAG_SKELETON && pack->sections[2].item_count == 3);

    CHECK(skr_pack_find_joint(pack, "head") == 2);
    CHECK(skr_pack_find_joint(pack, "nope") == -1);
    CHECK(skr_pack_find_clip(pack, "idle") == 1);
    CHECK(skr_pack_find_clip(pack, "") == -1);
    CHECK(skr_pack_find_clip(NULL, "idle") == -1);
}

static void test_valid(uint32_t enc, uint32_t extra)
{
    tpb_pack p;
    tpb_options opt = {0};
    size_t size, need = 0;
    uint8_t *file;
    skr_pack *pack = NULL;
    skr_load_desc desc = {0};
    skr_allocator a;
    test_alloc_counter c = {0};
    void *buffer;

    printf("valid pack, %s sections, %u extra bytes per record: loads, fields match\n",
           enc_name(enc), extra);
    opt.encoding = enc;
    opt.extra_record_bytes = extra;
    tpb_make_sample(&p, &opt);
    file = tpb_assemble(&p, &size);

    a.alloc = test_alloc_count;
    a.free = test_alloc_free;
    a.user = &c;
    desc.allocator = &a;
    CHECK_CODE(skr_pack_load_memory(file, size, &desc, &pack), SKR_OK);
    CHECK(c.allocs == 1 && c.live == 1);
    if (pack) {
        check_sample_fields(pack, enc);
        CHECK(pack->file_size == size);
        CHECK(skr_pack_size(file, size, &need) == SKR_OK);
        CHECK(need == c.bytes);
        skr_pack_free(pack);
    }
    CHECK(c.allocs == 1 && c.frees == 1 && c.live == 0);
    printf("  one allocation of %zu bytes, freed (allocs %d, frees %d)\n", c.bytes, c.allocs,
           c.frees);

    /* Into a caller's buffer. */
    need = 0;
    CHECK_CODE(skr_pack_size(file, size, &need), SKR_OK);
    buffer = aligned_alloc(16, (need + 15) / 16 * 16);
    pack = NULL;
    CHECK_CODE(skr_pack_load_into(file, size, buffer, need - 1, NULL, &pack),
               SKR_ERR_BUFFER_TOO_SMALL);
    CHECK(pack == NULL);
    CHECK_CODE(skr_pack_load_into(file, size, (uint8_t *)buffer + 4, need, NULL, &pack),
               SKR_ERR_INVALID_ARGUMENT);
    CHECK_CODE(skr_pack_load_into(file, size, buffer, need, NULL, &pack), SKR_OK);
    if (pack) {
        CHECK((void *)pack == buffer);
        CHECK(pack->owns_memory == 0);
        check_sample_fields(pack, enc);
        skr_pack_free(pack); /* does nothing: the caller owns buffer */
    }
    free(buffer);
    printf("  skr_pack_size %zu, load_into works, BUFFER_TOO_SMALL with one byte less\n", need);

    /* The input is not kept: wipe it and the pack still reads back. */
    CHECK_CODE(skr_pack_load_memory(file, size, NULL, &pack), SKR_OK);
    memset(file, 0, size);
    if (pack) {
        CHECK(strcmp(pack->joints[2].name, "head") == 0);
        CHECK(pack->textures[0].data[0] == 0x89);
        skr_pack_free(pack);
    }
    skr_pack_free(NULL);
    free(file);
    tpb_pack_free(&p);
}

static void test_arguments(void)
{
    tpb_pack p;
    size_t size, need;
    uint8_t *file;
    skr_pack *pack = NULL;
    skr_load_desc desc = {0}, d;
    skr_allocator bad = {0};
    uint8_t buf[64];

    printf("arguments\n");
    tpb_make_sample(&p, NULL);
    file = tpb_assemble(&p, &size);
    CHECK_CODE(skr_pack_load_memory(file, size, NULL, NULL), SKR_ERR_INVALID_ARGUMENT);
    CHECK_CODE(skr_pack_load_memory(NULL, size, NULL, &pack), SKR_ERR_INVALID_ARGUMENT);
    CHECK_CODE(skr_pack_load_memory(NULL, 0, NULL, &pack), SKR_ERR_TRUNCATED);
    desc.allocator = &bad;
    CHECK_CODE(skr_pack_load_memory(file, size, &desc, &pack), SKR_ERR_INVALID_ARGUMENT);
    CHECK_CODE(skr_pack_size(file, size, NULL), SKR_ERR_INVALID_ARGUMENT);
    CHECK_CODE(skr_pack_load_into(file, size, NULL, 100, NULL, &pack), SKR_ERR_INVALID_ARGUMENT);
    CHECK_CODE(skr_pack_load_into(file, size, buf, sizeof buf, NULL, NULL),
               SKR_ERR_INVALID_ARGUMENT);
    CHECK_CODE(skr_pack_size(file, 8, &need), SKR_ERR_TRUNCATED);
    CHECK_CODE(skr_pack_load_file(NULL, NULL, &pack), SKR_ERR_INVALID_ARGUMENT);
    CHECK(pack == NULL);
    d = skr_load_desc_defaults(NULL);
    CHECK(d.allocator != NULL && d.allocator->alloc != NULL && d.allocator->free != NULL);
    CHECK(d.report == NULL);
    free(file);
    tpb_pack_free(&p);
}

static void test_file(void)
{
    tpb_pack p;
    size_t size;
    uint8_t *file;
    skr_pack *pack = NULL;
    skr_load_desc desc = {0};
    skr_allocator a;
    test_alloc_counter c = {0};
    skr_load_report rep;
    const char *path = "test_pack_tmp.pack";
    FILE *f;

    printf("skr_pack_load_file\n");
    tpb_make_sample(&p, NULL);
    file = tpb_assemble(&p, &size);
    f = fopen(path, "wb");
    CHECK(f != NULL);
    if (!f)
        return;
    CHECK(fwrite(file, 1, size, f) == size);
    fclose(f);
    a.alloc = test_alloc_count;
    a.free = test_alloc_free;
    a.user = &c;
    desc.allocator = &a;
    CHECK_CODE(skr_pack_load_file(path, &desc, &pack), SKR_OK);
    CHECK(c.allocs == 2 && c.live == 1); /* the read buffer, already freed, and the pack */
    if (pack) {
        CHECK(pack->joint_count == TPB_JOINT_COUNT);
        skr_pack_free(pack);
    }
    CHECK(c.live == 0);
    printf("  loads; %d allocations (file buffer + pack), none live after free\n", c.allocs);

    /* A file with one byte more is refused, and the buffer is still freed. */
    f = fopen(path, "ab");
    if (f) {
        fputc(0, f);
        fclose(f);
    }
    c.live = 0;
    pack = NULL;
    CHECK_CODE(skr_pack_load_file(path, &desc, &pack), SKR_ERR_TRAILING_BYTES);
    CHECK(c.live == 0 && pack == NULL);
    remove(path);
    desc.report = &rep;
    CHECK_CODE(skr_pack_load_file("no/such/file.pack", &desc, &pack), SKR_ERR_IO);
    printf("  trailing byte -> TRAILING_BYTES, missing file -> IO\n");
    free(file);
    tpb_pack_free(&p);
}

static void test_header(void)
{
    tpb_pack p, q;
    size_t size;
    uint8_t *file;
    skr_load_report rep;
    skr_pack *pack = NULL;
    skp_file_header h;

    printf("header and versions\n");
    tpb_make_sample(&p, NULL);

    file = tpb_assemble(&p, &size);
    file[1] = 'X';
    expect_file("wrong magic", file, size, SKR_ERR_BAD_MAGIC);
    free(file);

    tpb_pack_copy(&q, &p);
    q.version_major = SKP_VERSION_MAJOR + 1;
    file = tpb_assemble(&q, &size);
    memset(&rep, 0, sizeof rep);
    CHECK_CODE(load(file, size, &rep, &pack), SKR_ERR_VERSION_TOO_NEW);
    CHECK(rep.file_major == SKP_VERSION_MAJOR + 1 && rep.file_minor == SKP_VERSION_MINOR);
    printf("  major %u -> VERSION_TOO_NEW, report says %u.%u\n", SKP_VERSION_MAJOR + 1,
           rep.file_major, rep.file_minor);
    free(file);
    /* A newer major may change the table too: its version is reported even
     * when nothing else would pass. */
    file = tpb_assemble(&q, &size);
    file[16] ^= 0xFF;
    CHECK_CODE(load(file, 40, &rep, &pack), SKR_ERR_VERSION_TOO_NEW);
    free(file);

    q.version_major = 0;
    file = tpb_assemble(&q, &size);
    CHECK_CODE(load(file, size, &rep, &pack), SKR_ERR_VERSION_TOO_OLD);
    CHECK(rep.file_major == 0);
    printf("  major 0 -> VERSION_TOO_OLD\n");
    free(file);
    tpb_pack_free(&q);

    /* A newer minor with unknown sections (one raw, one in an encoding this
     * reader has never heard of) loads; the sections are listed, skipped. */
    tpb_pack_copy(&q, &p);
    q.version_minor = SKP_VERSION_MINOR + 1;
    {
        tpb_section *x = tpb_add(&q, SKP_TAG('X', 'T', 'R', 'A'), SKP_ENCODING_RAW);
        tpb_section *y = tpb_add(&q, SKP_TAG('Y', 'N', 'E', 'W'), 7);
        tpb_buf_put(&x->payload, "hello, future", 13);
        x->item_count = 99;
        tpb_buf_put(&y->payload, "\x01\x02\x03", 3);
    }
    file = tpb_assemble(&q, &size);
    CHECK_CODE(load(file, size, NULL, &pack), SKR_OK);
    if (pack) {
        CHECK(pack->version_minor == SKP_VERSION_MINOR + 1);
        CHECK(pack->section_count == 9);
        CHECK(pack->sections[7].tag == SKP_TAG('X', 'T', 'R', 'A') && pack->sections[7].known == 0);
        CHECK(pack->sections[7].item_count == 99 && pack->sections[7].raw_size == 13);
        CHECK(pack->sections[8].known == 0 && pack->sections[8].encoding == 7);
        CHECK(pack->joint_count == TPB_JOINT_COUNT);
        skr_pack_free(pack);
    }
    printf("  minor %u with two unknown sections -> OK, listed as skipped\n",
           SKP_VERSION_MINOR + 1);
    /* ... but the checksum of a skipped section still counts. */
    {
        const skp_section_entry e = tpb_entry_get(file, 7);
        file[e.offset + 2] ^= 0x20;
        expect_file("flipped byte in an unknown section", file, size, SKR_ERR_SECTION_CHECKSUM);
    }
    free(file);
    tpb_pack_free(&q);

    file = tpb_assemble(&p, &size);
    memcpy(&h, file, sizeof h);
    h.section_count = SKP_MAX_SECTIONS + 1;
    memcpy(file, &h, sizeof h);
    expect_file("section_count 65", file, size, SKR_ERR_LIMIT_EXCEEDED);
    h.section_count = 0;
    memcpy(file, &h, sizeof h);
    expect_file("section_count 0", file, size, SKR_ERR_CORRUPT_SECTION);
    h.section_count = p.section_count;
    h.flags = 1;
    memcpy(file, &h, sizeof h);
    tpb_fix_table_checksum(file);
    expect_file("header flags 1 (checksum fixed)", file, size, SKR_ERR_CORRUPT_SECTION);
    h.flags = 0;
    memcpy(file, &h, sizeof h);
    tpb_fix_table_checksum(file);
    expect_file("header restored", file, size, SKR_OK);
    file[20 + 3] ^= 1;
    expect_file("header flags changed, checksum stale", file, size, SKR_ERR_TABLE_CHECKSUM);
    free(file);

    file = tpb_assemble(&p, &size);
    {
        uint8_t *longer = (uint8_t *)malloc(size + 1);
        memcpy(longer, file, size);
        longer[size] = 0;
        expect_file("one trailing byte", longer, size + 1, SKR_ERR_TRAILING_BYTES);
        free(longer);
    }
    free(file);
    tpb_pack_free(&p);
}

/* Every prefix in its own exactly-sized allocation. */
static void truncation_test(const char *name, const uint8_t *file, size_t size, size_t stride)
{
    size_t len, tested = 0, wrong = 0;
    skp_file_header h;
    size_t table_end;

    memcpy(&h, file, sizeof h);
    table_end = sizeof h + (size_t)h.section_count * sizeof(skp_section_entry);
    for (len = 0; len < size; len += (len < table_end + 64 ? 1 : stride)) {
        uint8_t *prefix = (uint8_t *)malloc(len ? len : 1);
        skr_pack *pack = NULL;
        skr_result r;

        memcpy(prefix, file, len);
        r = load(len ? prefix : NULL, len, NULL, &pack);
        ++tested;
        /* Every prefix of a valid pack is refused as truncated: the header,
         * the table or file_size shows the data ends early. */
        if (r != SKR_ERR_TRUNCATED) {
            if (wrong++ < 5)
                printf("  prefix %zu -> %s\n", len, skr_result_str(r));
            if (r == SKR_OK)
                skr_pack_free(pack);
        }
        free(prefix);
    }
    CHECK(wrong == 0);
    printf("  %s: %zu truncated prefixes (stride %zu after the table) -> TRUNCATED, %zu wrong\n",
           name, tested, stride, wrong);
}

/* Each position changed in turn; also checks that nothing is left behind
 * for the next load. */
static void flip_test(const char *name, const uint8_t *file, size_t size, size_t stride)
{
    uint8_t *copy = (uint8_t *)malloc(size);
    size_t pos, tested = 0, accepted = 0;
    skp_file_header h;
    size_t table_end;
    int codes[SKR_RESULT_COUNT] = {0};
    int k;
    static const uint8_t patterns[2] = {0x01, 0xFF};

    memcpy(&h, file, sizeof h);
    table_end = sizeof h + (size_t)h.section_count * sizeof(skp_section_entry);
    memcpy(copy, file, size);
    for (pos = 0; pos < size; pos += (pos < table_end ? 1 : stride)) {
        for (k = 0; k < 2; ++k) {
            skr_pack *pack = NULL;
            skr_result r;

            copy[pos] ^= patterns[k];
            r = load(copy, size, NULL, &pack);
            copy[pos] = file[pos];
            ++tested;
            if (r == SKR_OK) {
                if (accepted++ < 5)
                    printf("  byte %zu ^ 0x%02X was accepted\n", pos, patterns[k]);
                skr_pack_free(pack);
            } else if ((int)r < SKR_RESULT_COUNT) {
                ++codes[r];
            }
        }
    }
    CHECK(accepted == 0);
    printf("  %s: %zu single-byte changes (every byte of header and table, stride %zu "
           "after), %zu accepted; codes:",
           name, tested, stride, accepted);
    for (k = 0; k < SKR_RESULT_COUNT; ++k) {
        if (codes[k])
            printf(" %s=%d", skr_result_str((skr_result)k), codes[k]);
    }
    printf("\n");
    free(copy);
}

static void test_damage(uint32_t enc)
{
    tpb_pack p;
    tpb_options opt = {0};
    size_t size;
    uint8_t *file;

    printf("damage, %s sections\n", enc_name(enc));
    opt.encoding = enc;
    tpb_make_sample(&p, &opt);
    file = tpb_assemble(&p, &size);
    truncation_test("in-test pack", file, size, 1);
    flip_test("in-test pack", file, size, 1);
    free(file);
    tpb_pack_free(&p);
}

static void test_layout(uint32_t enc)
{
    tpb_pack p, q;
    tpb_options opt = {0};
    size_t size;
    uint8_t *file;
    skp_section_entry e0, e1, e;
    uint32_t i, n;

    printf("layout, %s sections\n", enc_name(enc));
    opt.encoding = enc;
    tpb_make_sample(&p, &opt);
    n = p.section_count;

    file = tpb_assemble(&p, &size);
    e1 = tpb_entry_get(file, 1);
    e1.offset += 4;
    tpb_entry_set(file, 1, &e1);
    expect_file("section offset not a multiple of 16", file, size, SKR_ERR_BAD_LAYOUT);
    free(file);

    file = tpb_assemble(&p, &size);
    e0 = tpb_entry_get(file, 0);
    e1 = tpb_entry_get(file, 1);
    e1.offset = e0.offset;
    tpb_entry_set(file, 1, &e1);
    expect_file("section 1 overlaps section 0", file, size, SKR_ERR_BAD_LAYOUT);
    free(file);

    file = tpb_assemble(&p, &size);
    e0 = tpb_entry_get(file, 0);
    e1 = tpb_entry_get(file, 1);
    tpb_entry_set(file, 0, &e1);
    tpb_entry_set(file, 1, &e0);
    expect_file("table not in offset order", file, size, SKR_ERR_BAD_LAYOUT);
    free(file);

    file = tpb_assemble(&p, &size);
    e = tpb_entry_get(file, n - 1);
    e.stored_size += 64;
    tpb_entry_set(file, n - 1, &e);
    expect_file("last section runs past the end", file, size, SKR_ERR_OUT_OF_RANGE);
    e.stored_size = (uint64_t)SKP_MAX_SECTION_BYTES + 1;
    tpb_entry_set(file, n - 1, &e);
    expect_file("stored_size above 2^30", file, size, SKR_ERR_LIMIT_EXCEEDED);
    free(file);
    file = tpb_assemble(&p, &size);
    e = tpb_entry_get(file, n - 1);
    e.offset = UINT64_MAX - 15;
    tpb_entry_set(file, n - 1, &e);
    expect_file("offset near 2^64", file, size, SKR_ERR_OUT_OF_RANGE);
    free(file);

    file = tpb_assemble(&p, &size);
    e = tpb_entry_get(file, 2);
    e.decoded_size = 1;
    tpb_entry_set(file, 2, &e);
    expect_file("table entry decoded_size 1 (1.0 file: reserved)", file, size,
                SKR_ERR_CORRUPT_SECTION);
    e.decoded_size = 0;
    e.encoding = 9;
    tpb_entry_set(file, 2, &e);
    expect_file("unknown encoding on SKEL", file, size, SKR_ERR_CORRUPT_SECTION);
    free(file);

    /* Nonzero padding after a section, and in the final padding. */
    file = tpb_assemble(&p, &size);
    {
        int found = 0;
        for (i = 0; i < n; ++i) {
            e = tpb_entry_get(file, i);
            if ((e.offset + e.stored_size) % 16 != 0) {
                found = 1;
                file[e.offset + e.stored_size] = 0x01;
                break;
            }
        }
        CHECK(found);
        expect_file("nonzero padding after a section", file, size, SKR_ERR_BAD_LAYOUT);
    }
    free(file);

    /* The last section ends before the file does (the file grew by 16
     * bytes of zeros: file_size updated, checksum fixed). */
    file = tpb_assemble(&p, &size);
    {
        uint8_t *longer = (uint8_t *)calloc(1, size + 16);
        skp_file_header h;
        memcpy(longer, file, size);
        memcpy(&h, longer, sizeof h);
        h.file_size += 16;
        memcpy(longer, &h, sizeof h);
        tpb_fix_table_checksum(longer);
        expect_file("16 zero bytes after the last padding", longer, size + 16, SKR_ERR_BAD_LAYOUT);
        free(longer);
    }
    free(file);

    if (enc == SKP_ENCODING_RAW) {
        file = tpb_assemble(&p, &size);
        e = tpb_entry_get(file, 2);
        e.raw_size += 16;
        tpb_entry_set(file, 2, &e);
        expect_file("raw section with raw_size != stored_size", file, size,
                    SKR_ERR_CORRUPT_SECTION);
        free(file);
    } else {
        file = tpb_assemble(&p, &size);
        e = tpb_entry_get(file, 2);
        e.raw_size += 16;
        tpb_entry_set(file, 2, &e);
        expect_file("zstd frame size differs from raw_size", file, size, SKR_ERR_DECOMPRESS);
        free(file);
    }

    tpb_pack_copy(&q, &p);
    {
        tpb_section *s = tpb_add(&q, SKP_TAG_SKELETON, enc);
        tpb_buf_put(&s->payload, tpb_find(&q, SKP_TAG_SKELETON)->payload.data,
                    tpb_find(&q, SKP_TAG_SKELETON)->payload.size);
        s->item_count = tpb_find(&q, SKP_TAG_SKELETON)->item_count;
    }
    expect("SKEL twice", &q, SKR_ERR_MISSING_SECTION, SKP_TAG_SKELETON);
    tpb_pack_free(&q);

    tpb_pack_copy(&q, &p);
    tpb_remove(&q, SKP_TAG_STRINGS);
    expect("no STRS", &q, SKR_ERR_MISSING_SECTION, SKP_TAG_STRINGS);
    tpb_pack_free(&q);

    tpb_pack_copy(&q, &p);
    tpb_remove(&q, SKP_TAG_SKELETON);
    expect("no SKEL", &q, SKR_ERR_MISSING_SECTION, SKP_TAG_SKELETON);
    tpb_pack_free(&q);

    tpb_pack_copy(&q, &p);
    tpb_remove(&q, SKP_TAG_META);
    tpb_remove(&q, SKP_TAG_TEXTURES);
    {
        /* The material then points at a texture that is not there. */
        expect("MATL names a texture, TEXS absent", &q, SKR_ERR_OUT_OF_RANGE, SKP_TAG_MATERIALS);
        {
            const uint32_t none = SKP_NONE;
            memcpy(tpb_at(&q, SKP_TAG_MATERIALS, 16 + 4), &none, 4);
        }
        expect("optional META and TEXS absent", &q, SKR_OK, 0);
    }
    tpb_pack_free(&q);

    /* A joint count above the limit is refused before any allocation. */
    tpb_pack_copy(&q, &p);
    tpb_find(&q, SKP_TAG_SKELETON)->item_count = SKP_MAX_JOINTS + 1;
    {
        test_alloc_counter c = {0};
        skr_allocator a;
        skr_load_desc desc = {0};
        skr_load_report rep;
        skr_pack *pack = NULL;
        uint8_t *f2 = tpb_assemble(&q, &size);

        a.alloc = test_alloc_count;
        a.free = test_alloc_free;
        a.user = &c;
        desc.allocator = &a;
        desc.report = &rep;
        CHECK_CODE(skr_pack_load_memory(f2, size, &desc, &pack), SKR_ERR_LIMIT_EXCEEDED);
        CHECK(c.allocs == 0);
        CHECK(rep.section_tag == SKP_TAG_SKELETON);
        printf("  %-44s -> %s, %d allocations\n", "SKEL item_count 4097",
               skr_result_str(SKR_ERR_LIMIT_EXCEEDED), c.allocs);
        free(f2);
    }
    tpb_find(&q, SKP_TAG_SKELETON)->item_count = 40; /* in limits, payload too short */
    expect("SKEL item_count beyond its raw_size", &q, SKR_ERR_OUT_OF_RANGE, SKP_TAG_SKELETON);
    tpb_find(&q, SKP_TAG_SKELETON)->item_count = 3;
    tpb_find(&q, SKP_TAG_SKELETON)->aux_count = 1;
    expect("SKEL aux_count 1", &q, SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON);
    tpb_find(&q, SKP_TAG_SKELETON)->aux_count = 0;
    tpb_find(&q, SKP_TAG_CLIPS)->aux_count = SKP_MAX_TRACKS + 1;
    expect("CLIP aux_count above 2^20", &q, SKR_ERR_LIMIT_EXCEEDED, SKP_TAG_CLIPS);
    tpb_find(&q, SKP_TAG_CLIPS)->aux_count = TPB_WALK_TRACKS + 1;
    tpb_find(&q, SKP_TAG_META)->item_count = SKP_MAX_META + 1;
    expect("META item_count above 256", &q, SKR_ERR_LIMIT_EXCEEDED, SKP_TAG_META);
    tpb_pack_free(&q);
    tpb_pack_free(&p);
}

/* ---- semantic violations: checksums pass, the rules do not --------------- */

static uint32_t rd32(tpb_pack *p, uint32_t tag, size_t at)
{
    uint32_t v;
    memcpy(&v, tpb_at(p, tag, at), 4);
    return v;
}

static void wr32(tpb_pack *p, uint32_t tag, size_t at, uint32_t v)
{
    memcpy(tpb_at(p, tag, at), &v, 4);
}

static void wrf(tpb_pack *p, uint32_t tag, size_t at, float v)
{
    memcpy(tpb_at(p, tag, at), &v, 4);
}

#define JOINT_AT(i, field) (16 + (i) * sizeof(skp_joint) + offsetof(skp_joint, field))
#define MESH_AT(field) (16 + offsetof(skp_mesh, field))
#define CLIP_AT(i, field) (16 + (i) * sizeof(skp_clip) + offsetof(skp_clip, field))
#define TRACK_AT(i, field)                                                                         \
    (16 + 2 * sizeof(skp_clip) + (i) * sizeof(skp_track) + offsetof(skp_track, field))

static void test_semantics(uint32_t enc)
{
    tpb_pack base, q;
    tpb_options opt = {0};
    const float nan = nanf("");

    printf("semantic violations, %s sections (checksums recomputed)\n", enc_name(enc));
    opt.encoding = enc;
    tpb_make_sample(&base, &opt);
    expect("unchanged", &base, SKR_OK, 0);

#define CASE(what, code, tag, edit)                                                                \
    do {                                                                                           \
        tpb_pack_copy(&q, &base);                                                                  \
        edit;                                                                                      \
        expect(what, &q, code, tag);                                                               \
        tpb_pack_free(&q);                                                                         \
    } while (0)

    /* strings */
    CASE("STRS first byte not NUL", SKR_ERR_CORRUPT_SECTION, SKP_TAG_STRINGS,
         *(uint8_t *)tpb_at(&q, SKP_TAG_STRINGS, 0) = 'x');
    CASE("STRS last byte not NUL", SKR_ERR_CORRUPT_SECTION, SKP_TAG_STRINGS,
         *(uint8_t *)tpb_at(&q, SKP_TAG_STRINGS, tpb_find(&q, SKP_TAG_STRINGS)->payload.size - 1) =
             'x');
    CASE("joint name ref past STRS", SKR_ERR_OUT_OF_RANGE, SKP_TAG_SKELETON,
         wr32(&q, SKP_TAG_SKELETON, JOINT_AT(1, name),
              (uint32_t)tpb_find(&q, SKP_TAG_STRINGS)->payload.size));
    CASE("joint name ref mid-string", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wr32(&q, SKP_TAG_SKELETON, JOINT_AT(1, name),
              rd32(&q, SKP_TAG_SKELETON, JOINT_AT(1, name)) + 1));
    CASE("meta value ref mid-string", SKR_ERR_CORRUPT_SECTION, SKP_TAG_META,
         wr32(&q, SKP_TAG_META, 16 + 12, rd32(&q, SKP_TAG_META, 16 + 12) + 2));
    CASE("meta key ref 0xFFFFFFFF", SKR_ERR_OUT_OF_RANGE, SKP_TAG_META,
         wr32(&q, SKP_TAG_META, 16, 0xFFFFFFFFu));

    /* payload headers */
    CASE("SKEL payload count 2, table 3", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wr32(&q, SKP_TAG_SKELETON, 0, 2));
    CASE("CLIP payload aux_count differs", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wr32(&q, SKP_TAG_CLIPS, 8, 3));
    CASE("SKEL record_size 108 (too small)", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wr32(&q, SKP_TAG_SKELETON, 4, 108));
    CASE("MESH record_size 74 (not a multiple of 4)", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, 4, 74));
    CASE("CLIP aux_record_size 4", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wr32(&q, SKP_TAG_CLIPS, 12, 4));
    CASE("MATL aux_record_size 8 without aux records", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MATERIALS,
         wr32(&q, SKP_TAG_MATERIALS, 12, 8));
    CASE("MESH record_size so large records pass the end", SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, 4, 0xFFFFFFFCu));

    /* joints */
    CASE("parent == own index", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wr32(&q, SKP_TAG_SKELETON, JOINT_AT(1, parent), 1));
    CASE("parent > own index", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wr32(&q, SKP_TAG_SKELETON, JOINT_AT(0, parent), 2));
    CASE("parent 7 (no such joint)", SKR_ERR_OUT_OF_RANGE, SKP_TAG_SKELETON,
         wr32(&q, SKP_TAG_SKELETON, JOINT_AT(2, parent), 7));
    CASE("parent -2", SKR_ERR_OUT_OF_RANGE, SKP_TAG_SKELETON,
         wr32(&q, SKP_TAG_SKELETON, JOINT_AT(2, parent), (uint32_t)-2));
    CASE("joint translation NaN", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wrf(&q, SKP_TAG_SKELETON, JOINT_AT(1, translation), nan));
    CASE("joint scale infinite", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wrf(&q, SKP_TAG_SKELETON, JOINT_AT(2, scale), INFINITY));
    CASE("joint rotation length 1.01", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wrf(&q, SKP_TAG_SKELETON, JOINT_AT(0, rotation) + 12, 1.01f));
    CASE("inverse_bind bottom row 0 0 0.5 1", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wrf(&q, SKP_TAG_SKELETON, JOINT_AT(1, inverse_bind) + 11 * 4, 0.5f));
    CASE("two joints named alike", SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
         wr32(&q, SKP_TAG_SKELETON, JOINT_AT(2, name),
              rd32(&q, SKP_TAG_SKELETON, JOINT_AT(0, name))));

    /* meshes */
    {
        tpb_pack_copy(&q, &base);
        {
            const uint32_t ind = rd32(&q, SKP_TAG_MESHES, MESH_AT(indices));
            wr32(&q, SKP_TAG_MESHES, ind + 4 * 4, TPB_VERTEX_COUNT);
        }
        expect("index == vertex_count", &q, SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES);
        tpb_pack_free(&q);
    }
    {
        tpb_pack_copy(&q, &base);
        {
            const uint32_t jo = rd32(&q, SKP_TAG_MESHES, MESH_AT(joints));
            const uint16_t bad = TPB_JOINT_COUNT;
            memcpy(tpb_at(&q, SKP_TAG_MESHES, jo + 8 * 3 + 2), &bad, 2);
        }
        expect("vertex joint index == joint_count", &q, SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES);
        tpb_pack_free(&q);
    }
    {
        tpb_pack_copy(&q, &base);
        wrf(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(weights)) + 16 * 2, 0.8f);
        expect("weights sum to 1.05", &q, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES);
        tpb_pack_free(&q);
    }
    {
        tpb_pack_copy(&q, &base);
        wrf(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(weights)) + 4, -0.5f);
        wrf(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(weights)), 1.5f);
        expect("negative weight (sum still 1)", &q, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES);
        tpb_pack_free(&q);
    }
    {
        tpb_pack_copy(&q, &base);
        wrf(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(positions)) + 4 * 7, nan);
        expect("position NaN", &q, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES);
        tpb_pack_free(&q);
    }
    {
        tpb_pack_copy(&q, &base);
        wrf(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(uvs)) + 4, INFINITY);
        expect("uv infinite", &q, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES);
        tpb_pack_free(&q);
    }
    CASE("positions blob misaligned", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(positions),
              rd32(&q, SKP_TAG_MESHES, MESH_AT(positions)) + 4));
    CASE("indices blob past the payload", SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(indices),
              (uint32_t)tpb_find(&q, SKP_TAG_MESHES)->payload.size));
    CASE("normals blob offset 0xFFFFFFF0", SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(normals), 0xFFFFFFF0u));
    CASE("weights blob inside the records", SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(weights), 16));
    CASE("index_count 5", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(index_count), 5));
    CASE("index_count 0", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(index_count), 0));
    CASE("vertex_count 0", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(vertex_count), 0));
    CASE("vertex_count above 2^24", SKR_ERR_LIMIT_EXCEEDED, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(vertex_count), SKP_MAX_VERTICES + 1));
    CASE("vertex_count larger than its blobs", SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(vertex_count), 1000));
    CASE("mesh material 1 of 1", SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(material), 1));
    CASE("mesh material none", SKR_OK, 0, wr32(&q, SKP_TAG_MESHES, MESH_AT(material), SKP_NONE));
    CASE("mesh flags bit 5", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(flags), 1u << 5));
    CASE("mesh reserved 1", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
         wr32(&q, SKP_TAG_MESHES, MESH_AT(reserved), 1));
    CASE("bounds_min > bounds_max", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
         wrf(&q, SKP_TAG_MESHES, MESH_AT(bounds_min), 5.0f));

    /* materials and textures */
    CASE("material diffuse 1.5", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MATERIALS,
         wrf(&q, SKP_TAG_MATERIALS, 16 + offsetof(skp_material, diffuse) + 4, 1.5f));
    CASE("material diffuse NaN", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MATERIALS,
         wrf(&q, SKP_TAG_MATERIALS, 16 + offsetof(skp_material, diffuse), nan));
    CASE("material texture 1 of 1", SKR_ERR_OUT_OF_RANGE, SKP_TAG_MATERIALS,
         wr32(&q, SKP_TAG_MATERIALS, 16 + offsetof(skp_material, texture), 1));
    CASE("material flags 1", SKR_ERR_CORRUPT_SECTION, SKP_TAG_MATERIALS,
         wr32(&q, SKP_TAG_MATERIALS, 16 + offsetof(skp_material, flags), 1));
    CASE("texture format 0", SKR_ERR_CORRUPT_SECTION, SKP_TAG_TEXTURES,
         wr32(&q, SKP_TAG_TEXTURES, 16 + offsetof(skp_texture, format), 0));
    CASE("texture format 4", SKR_ERR_CORRUPT_SECTION, SKP_TAG_TEXTURES,
         wr32(&q, SKP_TAG_TEXTURES, 16 + offsetof(skp_texture, format), 4));
    CASE("texture width 0", SKR_ERR_CORRUPT_SECTION, SKP_TAG_TEXTURES,
         wr32(&q, SKP_TAG_TEXTURES, 16 + offsetof(skp_texture, width), 0));
    CASE("texture height 16385", SKR_ERR_LIMIT_EXCEEDED, SKP_TAG_TEXTURES,
         wr32(&q, SKP_TAG_TEXTURES, 16 + offsetof(skp_texture, height), 16385));
    CASE("texture channels 5", SKR_ERR_CORRUPT_SECTION, SKP_TAG_TEXTURES,
         wr32(&q, SKP_TAG_TEXTURES, 16 + offsetof(skp_texture, channels), 5));
    CASE("texture size 0", SKR_ERR_CORRUPT_SECTION, SKP_TAG_TEXTURES,
         wr32(&q, SKP_TAG_TEXTURES, 16 + offsetof(skp_texture, size), 0));
    CASE("texture size above 64 MiB", SKR_ERR_LIMIT_EXCEEDED, SKP_TAG_TEXTURES,
         wr32(&q, SKP_TAG_TEXTURES, 16 + offsetof(skp_texture, size), SKP_MAX_TEXTURE_BYTES + 1));
    CASE("texture size past the payload", SKR_ERR_OUT_OF_RANGE, SKP_TAG_TEXTURES,
         wr32(&q, SKP_TAG_TEXTURES, 16 + offsetof(skp_texture, size), 4096));

    /* clips and tracks */
    CASE("track value NaN", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wrf(&q, SKP_TAG_CLIPS, rd32(&q, SKP_TAG_CLIPS, TRACK_AT(0, data)) + 4 * 13, nan));
    CASE("rotation track value not unit", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wrf(&q, SKP_TAG_CLIPS, rd32(&q, SKP_TAG_CLIPS, TRACK_AT(1, data)) + 4 * 7, 0.5f));
    {
        tpb_pack_copy(&q, &base);
        {
            skp_track a, b;
            memcpy(&a, tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(1, joint)), sizeof a);
            memcpy(&b, tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(2, joint)), sizeof b);
            memcpy(tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(1, joint)), &b, sizeof b);
            memcpy(tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(2, joint)), &a, sizeof a);
        }
        expect("tracks (1,S) before (1,R)", &q, SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS);
        tpb_pack_free(&q);
    }
    {
        tpb_pack_copy(&q, &base);
        {
            skp_track t;
            memcpy(&t, tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(2, joint)), sizeof t);
            t.kind = SKP_TRACK_ROTATION; /* a second (1, R) */
            t.data = rd32(&q, SKP_TAG_CLIPS, TRACK_AT(3, data));
            memcpy(tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(2, joint)), &t, sizeof t);
        }
        expect("two tracks for (1,R)", &q, SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS);
        tpb_pack_free(&q);
    }
    {
        tpb_pack_copy(&q, &base);
        {
            const uint16_t j = TPB_JOINT_COUNT;
            memcpy(tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(3, joint)), &j, 2);
        }
        expect("track joint == joint_count", &q, SKR_ERR_OUT_OF_RANGE, SKP_TAG_CLIPS);
        tpb_pack_free(&q);
    }
    CASE("track kind 4", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         *(uint8_t *)tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(0, kind)) = 4);
    CASE("track encoding 3", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         *(uint8_t *)tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(0, encoding)) = 3);
    CASE("constant track made uniform (blob too short)", SKR_ERR_OUT_OF_RANGE, SKP_TAG_CLIPS,
         *(uint8_t *)tpb_at(&q, SKP_TAG_CLIPS, TRACK_AT(4, encoding)) = SKP_TRACK_UNIFORM;
         wr32(&q, SKP_TAG_CLIPS, TRACK_AT(4, data),
              (uint32_t)tpb_find(&q, SKP_TAG_CLIPS)->payload.size - 16);
         wr32(&q, SKP_TAG_CLIPS, CLIP_AT(1, frame_count), 31);
         wrf(&q, SKP_TAG_CLIPS, CLIP_AT(1, duration), 1.0f));
    CASE("first_track + track_count > aux_count", SKR_ERR_OUT_OF_RANGE, SKP_TAG_CLIPS,
         wr32(&q, SKP_TAG_CLIPS, CLIP_AT(1, track_count), 2));
    CASE("first_track 0xFFFFFFFF (sum wraps)", SKR_ERR_OUT_OF_RANGE, SKP_TAG_CLIPS,
         wr32(&q, SKP_TAG_CLIPS, CLIP_AT(1, first_track), 0xFFFFFFFFu));
    CASE("clip duration 2 with 5 samples at 4 Hz", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wrf(&q, SKP_TAG_CLIPS, CLIP_AT(0, duration), 2.0f));
    CASE("clip duration -1", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wrf(&q, SKP_TAG_CLIPS, CLIP_AT(0, duration), -1.0f));
    CASE("clip sample_rate 0", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wrf(&q, SKP_TAG_CLIPS, CLIP_AT(0, sample_rate), 0.0f));
    CASE("clip sample_rate NaN", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wrf(&q, SKP_TAG_CLIPS, CLIP_AT(0, sample_rate), nan));
    CASE("clip frame_count 0", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wr32(&q, SKP_TAG_CLIPS, CLIP_AT(1, frame_count), 0));
    CASE("clip frame_count above 2^20", SKR_ERR_LIMIT_EXCEEDED, SKP_TAG_CLIPS,
         wr32(&q, SKP_TAG_CLIPS, CLIP_AT(0, frame_count), SKP_MAX_FRAMES + 1));
    CASE("clip root_joint 3 of 3", SKR_ERR_OUT_OF_RANGE, SKP_TAG_CLIPS,
         wr32(&q, SKP_TAG_CLIPS, CLIP_AT(0, root_joint), 3));
    CASE("clip flags bit 1", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wr32(&q, SKP_TAG_CLIPS, CLIP_AT(0, flags), 2));
    CASE("two clips named alike", SKR_ERR_CORRUPT_SECTION, SKP_TAG_CLIPS,
         wr32(&q, SKP_TAG_CLIPS, CLIP_AT(1, name), rd32(&q, SKP_TAG_CLIPS, CLIP_AT(0, name))));

    /* an empty skeleton is allowed only without meshes and clips */
    {
        tpb_pack_copy(&q, &base);
        tpb_remove(&q, SKP_TAG_SKELETON);
        {
            tpb_section *s = tpb_add(&q, SKP_TAG_SKELETON, enc);
            skp_payload_header ph = {0, sizeof(skp_joint), 0, 0};
            tpb_buf_put(&s->payload, &ph, sizeof ph);
        }
        expect("empty SKEL with meshes and clips", &q, SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON);
        tpb_remove(&q, SKP_TAG_MESHES);
        tpb_remove(&q, SKP_TAG_CLIPS);
        expect("empty SKEL, no meshes or clips", &q, SKR_OK, 0);
        tpb_pack_free(&q);
    }
#undef CASE
    tpb_pack_free(&base);
}

/* ---- 2.0 mesh encodings ------------------------------------------------- */

#define STREAM_AT(k, field)                                                                        \
    (16 + offsetof(skp_mesh, streams) + (k) * sizeof(skp_stream) + offsetof(skp_stream, field))

static void wr8(tpb_pack *p, uint32_t tag, size_t at, uint8_t v)
{
    *(uint8_t *)tpb_at(p, tag, at) = v;
}

/* The quantised sample (uncoded, or with meshopt codecs) loads with both
 * forms of every stream as the builder made them. */
static void check_quantized_sample(const skr_pack *pack, int coded)
{
    const skr_mesh *m = &pack->meshes[0];
    const skr_stream *st = m->streams;
    uint32_t v, c;
    int ok = 1;

    for (v = 0; v < TPB_VERTEX_COUNT; ++v) {
        for (c = 0; c < 3; ++c)
            ok &= m->positions[3 * v + c] == tpb_positions[v][c];
        for (c = 0; c < 3; ++c)
            ok &= m->normals[3 * v + c] == tpb_normals[v][c];
        for (c = 0; c < 2; ++c)
            ok &= m->uvs[2 * v + c] == tpb_uvs[v][c];
        for (c = 0; c < 4; ++c) {
            ok &= m->joints[4 * v + c] == tpb_joints[v][c];
            ok &= m->weights[4 * v + c] == (float)tpb_q_weights[v][c] / 255.0f;
            ok &= fabsf(m->weights[4 * v + c] - tpb_weights[v][c]) < 1.0f / 255.0f;
        }
    }
    for (v = 0; v < TPB_INDEX_COUNT; ++v)
        ok &= m->indices[v] == tpb_indices[v];
    CHECK(ok, "quantised sample (%s): the float form decodes as built",
          coded ? "meshopt" : "plain");
    CHECK(st[SKP_STREAM_POSITIONS].format == SKP_FORMAT_UNORM16X4 &&
              st[SKP_STREAM_POSITIONS].scalar == SKR_SCALAR_U16 &&
              st[SKP_STREAM_POSITIONS].components == 3 && st[SKP_STREAM_POSITIONS].stride == 8 &&
              st[SKP_STREAM_POSITIONS].normalized &&
              memcmp(st[SKP_STREAM_POSITIONS].data, tpb_q_positions, sizeof tpb_q_positions) == 0,
          "positions stream as stored");
    CHECK(st[SKP_STREAM_POSITIONS].offset[1] == 0.0f && st[SKP_STREAM_POSITIONS].scale[0] == 1.0f &&
              st[SKP_STREAM_POSITIONS].scale[1] == 2.0f &&
              st[SKP_STREAM_POSITIONS].scale[2] == 0.0f,
          "positions offset and scale are the bounds");
    CHECK(st[SKP_STREAM_NORMALS].octahedral && st[SKP_STREAM_NORMALS].scalar == SKR_SCALAR_S8 &&
              st[SKP_STREAM_NORMALS].components == 2,
          "normals stream octahedral");
    CHECK(st[SKP_STREAM_UVS].scale[0] == 1.0f && st[SKP_STREAM_UVS].offset[0] == 0.0f &&
              memcmp(st[SKP_STREAM_UVS].data, tpb_q_uvs, sizeof tpb_q_uvs) == 0,
          "uvs stream and range");
    CHECK(memcmp(st[SKP_STREAM_WEIGHTS].data, tpb_q_weights, sizeof tpb_q_weights) == 0 &&
              st[SKP_STREAM_WEIGHTS].normalized && st[SKP_STREAM_JOINTS].scalar == SKR_SCALAR_U8 &&
              !st[SKP_STREAM_JOINTS].normalized,
          "weights and joints streams");
    CHECK(st[SKP_STREAM_INDICES].scalar == SKR_SCALAR_U16 && st[SKP_STREAM_INDICES].stride == 2 &&
              st[SKP_STREAM_INDICES].count == TPB_INDEX_COUNT,
          "indices stream u16");
    for (c = 0; c < SKP_STREAM_COUNT; ++c) {
        CHECK(((uintptr_t)st[c].data & 15u) == 0, "stream %u 16-aligned", c);
        CHECK(st[c].codec == (coded ? (c == SKP_STREAM_INDICES ? SKP_CODEC_MESHOPT_INDEX
                                                               : SKP_CODEC_MESHOPT_VERTEX)
                                    : SKP_CODEC_NONE),
              "stream %u codec", c);
    }
}

static void test_mesh_v2(uint32_t enc)
{
    tpb_pack base, coded, q;
    tpb_options opt = {0};
    const float nan = nanf("");
    size_t size;
    uint8_t *file;
    skr_pack *pack = NULL;

    printf("2.0 mesh encodings, %s sections\n", enc_name(enc));
    opt.encoding = enc;
    opt.quantized_mesh = 1;
    tpb_make_sample(&base, &opt);
    opt.quantized_mesh = 2;
    tpb_make_sample(&coded, &opt);
    expect("quantised, uncoded", &base, SKR_OK, 0);
    expect("quantised, meshopt codecs", &coded, SKR_OK, 0);
    for (int which = 0; which < 2; ++which) {
        size_t need = 0;
        file = tpb_assemble(which ? &coded : &base, &size);
        CHECK(load(file, size, NULL, &pack) == SKR_OK);
        CHECK(skr_pack_size(file, size, &need) == SKR_OK);
        if (pack) {
            check_quantized_sample(pack, which);
            skr_pack_free(pack);
            pack = NULL;
        }
        free(file);
    }

#define CASE2(what, src, code, tag, edit)                                                          \
    do {                                                                                           \
        tpb_pack_copy(&q, (src));                                                                  \
        edit;                                                                                      \
        expect(what, &q, code, tag);                                                               \
        tpb_pack_free(&q);                                                                         \
    } while (0)

    /* the table and the record */
    CASE2("decoded_size 16 short", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          tpb_find(&q, SKP_TAG_MESHES)->decoded_size -= 16);
    CASE2("decoded_size 16 over", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          tpb_find(&q, SKP_TAG_MESHES)->decoded_size += 16);
    CASE2("decoded_size 0 (the float form has no room)", &coded, SKR_ERR_CORRUPT_SECTION,
          SKP_TAG_MESHES, tpb_find(&q, SKP_TAG_MESHES)->decoded_size = 0);
    CASE2("decoded_size 2^31 + 16", &base, SKR_ERR_LIMIT_EXCEEDED, SKP_TAG_MESHES,
          tpb_find(&q, SKP_TAG_MESHES)->decoded_size = (1u << 31) + 16);
    CASE2("decoded_size above 4096 x stored", &base, SKR_ERR_LIMIT_EXCEEDED, SKP_TAG_MESHES,
          tpb_find(&q, SKP_TAG_MESHES)->decoded_size = 1u << 30);
    CASE2("decoded_size on SKEL", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_SKELETON,
          tpb_find(&q, SKP_TAG_SKELETON)->decoded_size = 16);
    CASE2("2.0 encodings in a 1.0 file", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          q.version_major = 1);
    CASE2("2.0 file, 72-byte mesh records", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr32(&q, SKP_TAG_MESHES, 4, SKP_MESH_RECORD_SIZE_1));
    CASE2("uv_min NaN", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wrf(&q, SKP_TAG_MESHES, MESH_AT(uv_min), nan));
    CASE2("uv_min above uv_max", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wrf(&q, SKP_TAG_MESHES, MESH_AT(uv_min) + 4, 2.0f));
    CASE2("positions bounds decode to infinity", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          (wrf(&q, SKP_TAG_MESHES, MESH_AT(bounds_min), -3e38f),
           wrf(&q, SKP_TAG_MESHES, MESH_AT(bounds_max), 3e38f)));

    /* stream descriptors */
    CASE2("positions format OCT8", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, STREAM_AT(0, format), SKP_FORMAT_OCT8));
    CASE2("normals format 0", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, STREAM_AT(1, format), 0));
    CASE2("uvs format 13 (unknown)", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, STREAM_AT(2, format), SKP_FORMAT_COUNT));
    CASE2("joints format U16 (an index format)", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, STREAM_AT(3, format), SKP_FORMAT_U16));
    CASE2("weights codec 0", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, STREAM_AT(4, codec), 0));
    CASE2("positions codec meshopt index", &coded, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, STREAM_AT(0, codec), SKP_CODEC_MESHOPT_INDEX));
    CASE2("indices codec meshopt vertex", &coded, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, STREAM_AT(5, codec), SKP_CODEC_MESHOPT_VERTEX));
    CASE2("codec 4 (unknown)", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, STREAM_AT(2, codec), 4));
    CASE2("stream reserved 1", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, STREAM_AT(3, reserved), 1));
    CASE2("uncoded size one element short", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr32(&q, SKP_TAG_MESHES, STREAM_AT(0, size), 3 * 8));
    CASE2("uncoded blob past the payload", &base, SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
          wr32(&q, SKP_TAG_MESHES, MESH_AT(indices),
               (uint32_t)tpb_find(&q, SKP_TAG_MESHES)->payload.size));
    CASE2("coded blob size past the payload", &coded, SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
          wr32(&q, SKP_TAG_MESHES, STREAM_AT(1, size), 0x7FFFFFF0u));

    /* values */
    CASE2("positions 4th u16 not 0", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(positions)) + 8 * 2 + 6, 1));
    CASE2("OCT8 padding not 0", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(normals)) + 4 * 3 + 2, 1));
    CASE2("OCT8 -128 decodes (clamped to -1)", &base, SKR_OK, 0,
          wr8(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(normals)), 0x80));
    CASE2("weights sum 254", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(weights)) + 4, 254));
    CASE2("weights sum 256 (wraps in no byte)", &base, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(weights)) + 4 * 3 + 1, 1));
    CASE2("U8X4 joint 3 of 3", &base, SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(joints)) + 5, 3));
    CASE2("U16 index 4 of 4", &base, SKR_ERR_OUT_OF_RANGE, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(indices)) + 2 * 5, 4));

    /* meshopt blobs */
    CASE2("meshopt vertex blob one byte short", &coded, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr32(&q, SKP_TAG_MESHES, STREAM_AT(0, size),
               rd32(&q, SKP_TAG_MESHES, STREAM_AT(0, size)) - 1));
    CASE2("meshopt vertex blob one byte long", &coded, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr32(&q, SKP_TAG_MESHES, STREAM_AT(0, size),
               rd32(&q, SKP_TAG_MESHES, STREAM_AT(0, size)) + 1));
    CASE2("meshopt vertex blob version 1 (0xA1)", &coded, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(weights)), 0xA1));
    CASE2("meshopt vertex blob size 0", &coded, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr32(&q, SKP_TAG_MESHES, STREAM_AT(2, size), 0));
    CASE2("meshopt index blob one byte short", &coded, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr32(&q, SKP_TAG_MESHES, STREAM_AT(5, size),
               rd32(&q, SKP_TAG_MESHES, STREAM_AT(5, size)) - 1));
    CASE2("meshopt index blob header 0xE2", &coded, SKR_ERR_CORRUPT_SECTION, SKP_TAG_MESHES,
          wr8(&q, SKP_TAG_MESHES, rd32(&q, SKP_TAG_MESHES, MESH_AT(indices)), 0xE2));
    CASE2("meshopt index decodes out of range (3 vertices)", &coded, SKR_ERR_OUT_OF_RANGE,
          SKP_TAG_MESHES, wr32(&q, SKP_TAG_MESHES, MESH_AT(vertex_count), 3));
#undef CASE2

    /* Every byte of the coded mesh payload changed in turn: refused or
     * loaded, never a crash or a read past the buffers (ASan). */
    {
        const tpb_section *ms = tpb_find(&coded, SKP_TAG_MESHES);
        size_t accepted = 0, refused = 0;
        for (size_t at = 16; at < ms->payload.size; ++at) {
            for (int flip = 0; flip < 2; ++flip) {
                tpb_pack_copy(&q, &coded);
                *(uint8_t *)tpb_at(&q, SKP_TAG_MESHES, at) ^= flip ? 0xFF : 0x01;
                file = tpb_assemble(&q, &size);
                if (load(file, size, NULL, &pack) == SKR_OK) {
                    ++accepted;
                    skr_pack_free(pack);
                    pack = NULL;
                } else {
                    ++refused;
                }
                free(file);
                tpb_pack_free(&q);
            }
        }
        CHECK(refused > 0);
        printf("  every byte of the coded MESH payload changed: %zu refused, %zu loaded\n", refused,
               accepted);
    }
    tpb_pack_free(&base);
    tpb_pack_free(&coded);
}

static void test_baked(void)
{
    const char *dir = getenv("SKELCONV_SOURCE_DIR");
    char path[4096];
    FILE *f;
    long len;
    uint8_t *file;
    size_t size, stride;
    skr_pack *pack = NULL;
    clock_t t0;
    double one;
    int i;

    printf("baked/sample.pack\n");
    if (!dir) {
        printf("  note: SKELCONV_SOURCE_DIR not set; baked pack not checked\n");
        return;
    }
    snprintf(path, sizeof path, "%s/baked/sample.pack", dir);
    f = fopen(path, "rb");
    if (!f) {
        printf("  note: %s does not exist yet; baked pack not checked\n", path);
        return;
    }
    fseek(f, 0, SEEK_END);
    len = ftell(f);
    fseek(f, 0, SEEK_SET);
    CHECK(len > 0);
    if (len <= 0) {
        fclose(f);
        return;
    }
    size = (size_t)len;
    file = (uint8_t *)malloc(size);
    CHECK(fread(file, 1, size, f) == size);
    fclose(f);

    CHECK_CODE(skr_pack_load_file(path, NULL, &pack), SKR_OK);
    if (!pack) {
        free(file);
        return;
    }
    CHECK(pack->joint_count > 0);
    CHECK(pack->clip_count >= 1);
    printf("  loads: %zu bytes, version %u.%u, %u joints, %u meshes, %u clips", size,
           pack->version_major, pack->version_minor, pack->joint_count, pack->mesh_count,
           pack->clip_count);
    for (i = 0; i < (int)pack->clip_count; ++i)
        printf("%s %s (%.3f s)", i ? "," : ":", pack->clips[i].name, pack->clips[i].duration);
    printf("\n");
    skr_pack_free(pack);

    /* Pick strides so each pass takes a few seconds at most. */
    t0 = clock();
    for (i = 0; i < 10; ++i) {
        CHECK_CODE(load(file, size, NULL, &pack), SKR_OK);
        skr_pack_free(pack);
    }
    one = (double)(clock() - t0) / CLOCKS_PER_SEC / 10.0;
    stride = (size_t)(one * 2.0 * (double)size / 5.0) + 1; /* two patterns per position */
    flip_test("baked/sample.pack", file, size, stride);
    /* A prefix costs a copy of itself, size/2 bytes on average: keep the
     * copying to about 2 GB in all. */
    stride = (size_t)((double)size * (double)size / 4e9) + 1;
    truncation_test("baked/sample.pack", file, size, stride);
    free(file);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    test_basics();
    test_arguments();
    test_valid(SKP_ENCODING_RAW, 0);
    test_valid(SKP_ENCODING_ZSTD, 0);
    test_valid(SKP_ENCODING_ZSTD, 12);
    test_valid(SKP_ENCODING_RAW, 4);
    test_file();
    test_header();
    test_layout(SKP_ENCODING_RAW);
    test_layout(SKP_ENCODING_ZSTD);
    test_semantics(SKP_ENCODING_RAW);
    test_semantics(SKP_ENCODING_ZSTD);
    test_damage(SKP_ENCODING_RAW);
    test_damage(SKP_ENCODING_ZSTD);
    test_mesh_v2(SKP_ENCODING_RAW);
    test_mesh_v2(SKP_ENCODING_ZSTD);
    test_baked();
    return tc_summary("test_pack");
}
