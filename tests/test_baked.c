/* test_baked.c - every pack kept in baked/ still loads and holds what
 * baked/README.md says: a reader must keep reading the files of every
 * released format version. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skr.h"
#include "test_check.h"

typedef struct expected_clip {
    const char *name;
    float duration;
} expected_clip;

typedef struct expected_pack {
    const char *file;
    uint16_t major, minor;
    uint32_t joints, meshes, textures;
    const char *root_joint;
    expected_clip clips[4];
    uint32_t clip_count;
    uint32_t quantized_clips; /* clips with quantized tracks (format 2.0's codec) */
} expected_pack;

static const expected_pack k_packs[] = {
    {"sample.pack", 1, 0, 21, 1, 1, "sample_root", {{"wave", 2.0f}, {"walk", 2.2f}}, 2, 0},
    {"sample-2.0.pack", 2, 0, 21, 1, 1, "sample_root", {{"wave", 2.0f}, {"walk", 2.2f}}, 2, 2},
    {"sample-2.1.pack", 2, 1, 21, 1, 1, "sample_root", {{"wave", 2.0f}, {"walk", 2.2f}}, 2, 2},
    {"sample-2.2.pack", 2, 2, 21, 1, 1, "sample_root", {{"wave", 2.0f}, {"walk", 2.2f}}, 2, 2},
};

static void check_pack(const char *dir, const expected_pack *e)
{
    char path[1024];
    skr_pack *pack = NULL;
    skr_load_report report;
    skr_load_desc desc;
    skr_result r;
    uint32_t i;

    memset(&desc, 0, sizeof desc);
    desc.report = &report;
    snprintf(path, sizeof path, "%s/baked/%s", dir, e->file);
    printf("%s\n", e->file);
    r = skr_pack_load_file(path, &desc, &pack);
    CHECK(r == SKR_OK, "%s: %s", path, skr_result_str(r));
    if (r != SKR_OK)
        return;
    printf("  format %u.%u, %u joints, %u meshes, %u textures, %u clips\n", pack->version_major,
           pack->version_minor, pack->joint_count, pack->mesh_count, pack->texture_count,
           pack->clip_count);
    CHECK(pack->version_major == e->major && pack->version_minor == e->minor,
          "format %u.%u, expected %u.%u", pack->version_major, pack->version_minor, e->major,
          e->minor);
    CHECK(pack->joint_count == e->joints, "%u joints, expected %u", pack->joint_count, e->joints);
    CHECK(pack->mesh_count == e->meshes, "%u meshes, expected %u", pack->mesh_count, e->meshes);
    CHECK(pack->texture_count == e->textures, "%u textures, expected %u", pack->texture_count,
          e->textures);
    CHECK(pack->joint_count > 0 && strcmp(pack->joints[0].name, e->root_joint) == 0,
          "first joint '%s', expected '%s'", pack->joint_count ? pack->joints[0].name : "",
          e->root_joint);
    CHECK(pack->clip_count == e->clip_count, "%u clips, expected %u", pack->clip_count,
          e->clip_count);
    for (i = 0; i < e->clip_count && i < pack->clip_count; ++i) {
        const skr_clip *c = &pack->clips[i];
        printf("  clip %s: %.3f s, %u frames at %.3f Hz\n", c->name, c->duration, c->frame_count,
               c->sample_rate);
        CHECK(strcmp(c->name, e->clips[i].name) == 0, "clip %u is '%s', expected '%s'", i, c->name,
              e->clips[i].name);
        CHECK(fabsf(c->duration - e->clips[i].duration) < 1e-3f, "clip '%s' lasts %.4f s, not %.4f",
              c->name, c->duration, e->clips[i].duration);
        CHECK(skr_pack_find_clip(pack, e->clips[i].name) == (int32_t)i, "find_clip('%s')",
              e->clips[i].name);
    }
    {
        uint32_t quantized = 0;
        for (i = 0; i < pack->clip_count; ++i)
            quantized += pack->clips[i].stream_size > 0;
        CHECK(quantized == e->quantized_clips, "%u clips with quantized tracks, expected %u",
              quantized, e->quantized_clips);
    }
    for (i = 0; i < pack->meta_count; ++i)
        if (strcmp(pack->meta[i].key, "converter") == 0)
            printf("  written by %s\n", pack->meta[i].value);
    skr_pack_free(pack);
}

int main(void)
{
    const char *dir = getenv("SKELCONV_SOURCE_DIR");
    size_t i;

    if (!dir) {
        printf("SKIP: SKELCONV_SOURCE_DIR is not set (run through ctest)\n");
        return 77;
    }
    for (i = 0; i < sizeof k_packs / sizeof k_packs[0]; ++i)
        check_pack(dir, &k_packs[i]);
    return tc_summary("test_baked");
}
