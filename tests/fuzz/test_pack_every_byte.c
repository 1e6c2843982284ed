/* test_pack_every_byte.c - baked/sample.pack with every byte changed in
 * turn, and cut at every length: each damaged copy is refused with the
 * result code of the check that covers that byte (formats/pack.md: "a
 * single changed byte anywhere is therefore detected"), and the report
 * names the section and offset. tests/test_pack.c walks the baked pack with
 * a stride to keep its run short; this test visits every position.
 *
 * Also: the same pack as a newer minor version with an extra, unknown
 * section loads (the section is listed as skipped), and as a newer major
 * version is refused as VERSION_TOO_NEW with both versions in the report.
 *
 * Usage: test_pack_every_byte PATH/TO/sample.pack   (exit 77 if absent) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../test_check.h"
#include "skr.h"
#include "../test_pack_builder.h"

static uint8_t *read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    long len;
    uint8_t *data;

    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) <= 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    data = (uint8_t *)malloc((size_t)len);
    if (data && fread(data, 1, (size_t)len, f) != (size_t)len) {
        free(data);
        data = NULL;
    }
    fclose(f);
    *size = (size_t)len;
    return data;
}

/* What covers each byte of a valid file. */
enum region { R_MAGIC, R_MAJOR, R_COUNT, R_TABLE, R_SECTION, R_PADDING };

typedef struct layout {
    skp_file_header h;
    skp_section_entry e[SKP_MAX_SECTIONS];
    size_t table_end;
} layout;

static void read_layout(const uint8_t *file, layout *l)
{
    uint32_t i;
    memcpy(&l->h, file, sizeof l->h);
    for (i = 0; i < l->h.section_count && i < SKP_MAX_SECTIONS; ++i)
        memcpy(&l->e[i], file + sizeof l->h + i * sizeof l->e[0], sizeof l->e[0]);
    l->table_end = sizeof l->h + (size_t)l->h.section_count * sizeof(skp_section_entry);
}

/* The region of byte pos; *section is the entry index for R_SECTION. */
static enum region region_of(const layout *l, size_t pos, uint32_t *section)
{
    uint32_t i;
    if (pos < 8)
        return R_MAGIC;
    if (pos < 10)
        return R_MAJOR;
    if (pos >= 12 && pos < 16)
        return R_COUNT;
    if (pos < l->table_end)
        return R_TABLE;
    for (i = 0; i < l->h.section_count; ++i) {
        if (pos >= l->e[i].offset && pos < l->e[i].offset + l->e[i].stored_size) {
            *section = i;
            return R_SECTION;
        }
    }
    return R_PADDING;
}

/* Whether result r (with report rep) is the specific refusal for a change
 * at pos. */
static int expected(const layout *l, size_t pos, const uint8_t *changed, skr_result r,
                    const skr_load_report *rep)
{
    uint32_t s = 0;
    skp_file_header h;

    memcpy(&h, changed, sizeof h);
    switch (region_of(l, pos, &s)) {
    case R_MAGIC:
        return r == SKR_ERR_BAD_MAGIC;
    case R_MAJOR:
        if (h.version_major == 0)
            return r == SKR_ERR_VERSION_TOO_OLD && rep->file_major == 0;
        return r == SKR_ERR_VERSION_TOO_NEW && rep->file_major == h.version_major &&
               rep->file_minor == h.version_minor;
    case R_COUNT:
        if (h.section_count == 0)
            return r == SKR_ERR_CORRUPT_SECTION;
        if (h.section_count > SKP_MAX_SECTIONS)
            return r == SKR_ERR_LIMIT_EXCEEDED;
        if (sizeof h + (size_t)h.section_count * sizeof(skp_section_entry) > l->h.file_size)
            return r == SKR_ERR_TRUNCATED;
        return r == SKR_ERR_TABLE_CHECKSUM;
    case R_TABLE:
        return r == SKR_ERR_TABLE_CHECKSUM && rep->offset == 16;
    case R_SECTION:
        return r == SKR_ERR_SECTION_CHECKSUM && rep->section_tag == l->e[s].tag &&
               rep->offset == l->e[s].offset;
    default:
        return r == SKR_ERR_BAD_LAYOUT && rep->offset == pos;
    }
}

static const char *region_name(enum region r)
{
    static const char *const names[] = {"magic",        "major version", "section count",
                                        "header/table", "section bytes", "padding"};
    return names[r];
}

static void test_every_byte(const uint8_t *file, size_t size)
{
    static const uint8_t patterns[2] = {0x01, 0x80};
    uint8_t *copy = (uint8_t *)malloc(size);
    layout l;
    size_t pos, tested = 0, wrong = 0, per_region[6] = {0};
    clock_t t0 = clock();
    int k;

    read_layout(file, &l);
    memcpy(copy, file, size);
    for (pos = 0; pos < size; ++pos) {
        uint32_t s;
        ++per_region[region_of(&l, pos, &s)];
        for (k = 0; k < 2; ++k) {
            skr_load_report rep;
            skr_load_desc desc;
            skr_pack *pack = NULL;
            skr_result r;

            memset(&rep, 0, sizeof rep);
            memset(&desc, 0, sizeof desc);
            desc.report = &rep;
            copy[pos] ^= patterns[k];
            r = skr_pack_load_memory(copy, size, &desc, &pack);
            ++tested;
            if (!expected(&l, pos, copy, r, &rep)) {
                if (wrong++ < 10)
                    printf("  byte %zu (%s) ^ 0x%02X -> %s (section %08X, offset %llu)\n", pos,
                           region_name(region_of(&l, pos, &s)), patterns[k], skr_result_str(r),
                           rep.section_tag, (unsigned long long)rep.offset);
            }
            if (r == SKR_OK)
                skr_pack_free(pack);
            copy[pos] = file[pos];
        }
    }
    CHECK(wrong == 0);
    printf("  %zu single-byte changes (every byte, ^0x01 and ^0x80) in %.1f s, %zu not refused "
           "with the expected code\n",
           tested, (double)(clock() - t0) / CLOCKS_PER_SEC, wrong);
    printf("  bytes per region: magic %zu, major %zu, section count %zu, header/table %zu, "
           "section bytes %zu, padding %zu\n",
           per_region[R_MAGIC], per_region[R_MAJOR], per_region[R_COUNT], per_region[R_TABLE],
           per_region[R_SECTION], per_region[R_PADDING]);
    CHECK(per_region[R_SECTION] > 0 && per_region[R_PADDING] > 0);
    free(copy);
}

static void test_every_prefix(const uint8_t *file, size_t size)
{
    size_t len, wrong = 0;

    for (len = 0; len < size; ++len) {
        /* Exactly sized, so ASan sees any read past the end. */
        uint8_t *prefix = (uint8_t *)malloc(len ? len : 1);
        skr_pack *pack = NULL;
        size_t need = 0;
        skr_result r, rs;

        memcpy(prefix, file, len);
        r = skr_pack_load_memory(len ? prefix : NULL, len, NULL, &pack);
        rs = skr_pack_size(len ? prefix : NULL, len, &need);
        if (r != SKR_ERR_TRUNCATED || rs != SKR_ERR_TRUNCATED) {
            if (wrong++ < 10)
                printf("  prefix %zu -> %s / size %s\n", len, skr_result_str(r),
                       skr_result_str(rs));
            if (r == SKR_OK)
                skr_pack_free(pack);
        }
        free(prefix);
    }
    CHECK(wrong == 0);
    printf("  %zu truncated prefixes (every length 0 .. %zu), %zu not TRUNCATED\n", size, size - 1,
           wrong);
}

/* file with version minor + 1 and a raw section of an unknown tag at the
 * end; the table grows by one entry (48 bytes, a multiple of 16), so every
 * section moves by 48. */
static uint8_t *with_unknown_section(const uint8_t *file, size_t size, size_t *out_size)
{
    static const char payload[] = "a section from the future";
    layout l;
    skp_section_entry extra;
    size_t new_size, i, end;
    uint8_t *out;

    read_layout(file, &l);
    end = size + sizeof(skp_section_entry);
    new_size = end + (sizeof payload + 15) / 16 * 16;
    out = (uint8_t *)calloc(1, new_size);
    memcpy(out + l.table_end + sizeof(skp_section_entry), file + l.table_end, size - l.table_end);
    for (i = 0; i < l.h.section_count; ++i)
        l.e[i].offset += sizeof(skp_section_entry);
    memset(&extra, 0, sizeof extra);
    extra.tag = SKP_TAG('F', 'U', 'T', 'R');
    extra.encoding = SKP_ENCODING_RAW;
    extra.offset = end;
    extra.stored_size = extra.raw_size = sizeof payload;
    extra.checksum = skr_crc32(0, payload, sizeof payload);
    extra.item_count = 1;
    memcpy(out + end, payload, sizeof payload);
    l.e[l.h.section_count] = extra;
    l.h.section_count += 1;
    l.h.version_minor += 1;
    l.h.file_size = new_size;
    memcpy(out, &l.h, sizeof l.h);
    memcpy(out + sizeof l.h, l.e, l.h.section_count * sizeof l.e[0]);
    tpb_fix_table_checksum(out);
    *out_size = new_size;
    return out;
}

static void test_versions(const uint8_t *file, size_t size)
{
    skr_pack *orig = NULL, *pack = NULL;
    skr_load_report rep;
    skr_load_desc desc;
    skp_file_header h;
    uint8_t *newer;
    size_t newer_size;
    uint32_t i;

    CHECK(skr_pack_load_memory(file, size, NULL, &orig) == SKR_OK);
    if (!orig)
        return;

    newer = with_unknown_section(file, size, &newer_size);
    CHECK(skr_pack_load_memory(newer, newer_size, NULL, &pack) == SKR_OK);
    if (pack) {
        const skr_section_info *last = &pack->sections[pack->section_count - 1];
        CHECK(pack->version_major == orig->version_major);
        CHECK(pack->version_minor == orig->version_minor + 1);
        CHECK(pack->section_count == orig->section_count + 1);
        CHECK(last->tag == SKP_TAG('F', 'U', 'T', 'R') && last->known == 0);
        for (i = 0; i + 1 < pack->section_count; ++i)
            CHECK(pack->sections[i].known == 1);
        CHECK(pack->joint_count == orig->joint_count && pack->clip_count == orig->clip_count &&
              pack->mesh_count == orig->mesh_count);
        for (i = 0; i < pack->joint_count && i < orig->joint_count; ++i)
            CHECK(strcmp(pack->joints[i].name, orig->joints[i].name) == 0);
        for (i = 0; i < pack->mesh_count && i < orig->mesh_count; ++i)
            CHECK(memcmp(pack->meshes[i].positions, orig->meshes[i].positions,
                         (size_t)orig->meshes[i].vertex_count * 12) == 0);
        printf("  version %u.%u with an unknown section 'FUTR' -> loads, %u sections, the "
               "last skipped\n",
               pack->version_major, pack->version_minor, pack->section_count);
        skr_pack_free(pack);
    }
    free(newer);

    newer = (uint8_t *)malloc(size);
    memcpy(newer, file, size);
    memcpy(&h, newer, sizeof h);
    h.version_major = SKP_VERSION_MAJOR + 1;
    h.version_minor = 3;
    memcpy(newer, &h, sizeof h);
    tpb_fix_table_checksum(newer);
    memset(&rep, 0, sizeof rep);
    memset(&desc, 0, sizeof desc);
    desc.report = &rep;
    pack = NULL;
    CHECK(skr_pack_load_memory(newer, size, &desc, &pack) == SKR_ERR_VERSION_TOO_NEW);
    CHECK(pack == NULL);
    CHECK(rep.file_major == SKP_VERSION_MAJOR + 1 && rep.file_minor == 3);
    printf("  version %u.3 -> %s, report says file %u.%u\n", SKP_VERSION_MAJOR + 1,
           skr_result_str(SKR_ERR_VERSION_TOO_NEW), rep.file_major, rep.file_minor);
    free(newer);
    skr_pack_free(orig);
}

int main(int argc, char **argv)
{
    size_t size = 0;
    uint8_t *file;

    setvbuf(stdout, NULL, _IONBF, 0);
    if (argc < 2) {
        printf("usage: test_pack_every_byte PACK\n");
        return 1;
    }
    file = read_file(argv[1], &size);
    if (!file) {
        printf("SKIP: cannot read %s\n", argv[1]);
        return 77;
    }
    printf("%s: %zu bytes\n", argv[1], size);
    test_every_byte(file, size);
    test_every_prefix(file, size);
    test_versions(file, size);
    free(file);
    return tc_summary("test_pack_every_byte");
}
