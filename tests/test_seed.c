/*
 * test_seed.c - bake the seed characters with the skelconv binary and check
 * what the packs hold through `--dump --json`.
 *
 * usage: test_seed PATH/TO/skelconv
 *
 * The seed assets are third-party and never committed; they are read from
 * $SKELCONV_SEED_DIR and baked into a temporary directory. Each missing
 * asset prints a SKIP line; exit 77 only when none is present.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "test_check.h"
#include "test_spawn.h"

static const char *exe;
static char dir[] = "/tmp/skc-test-seed-XXXXXX";

enum { CLIPS_SOME = -1, CLIPS_ANY = -2 };

typedef struct seed {
    const char *file;        /* relative to the seed dir */
    int clips;               /* expected clip count, CLIPS_SOME or CLIPS_ANY */
    int meshes;              /* 1: at least one mesh; 0: none (motion only) */
    const char *textures[4]; /* image files embedded, next to the model */
} seed;

static const seed seeds[] = {
    {"armypilot/ArmyPilot.x", 20, 1, {"body01.png", "head01.png", "m4tex.png", NULL}},
    {"dwarf/dwarf.x", 1, 1, {"dwarf.jpg", "axe.jpg", NULL}},
    {"mannequin/mannequin.fbx", CLIPS_ANY, 1, {NULL}},
    {"mannequin/run.fbx", 1, 0, {NULL}},
    {"dwarf/avatar_walk.bvh", CLIPS_SOME, 0, {NULL}},
};

static spawn_result run3(const char *a, const char *b, const char *c, const char *d)
{
    char *argv[] = {(char *)(uintptr_t)exe, (char *)(uintptr_t)a, (char *)(uintptr_t)b,
                    (char *)(uintptr_t)c,   (char *)(uintptr_t)d, NULL};
    return spawn_run(argv);
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

/* The texture entry whose name ends with file, or NULL. */
static cJSON *find_texture(cJSON *textures, const char *file)
{
    cJSON *t;
    cJSON_ArrayForEach(t, textures)
    {
        cJSON *name = cJSON_GetObjectItemCaseSensitive(t, "name");
        if (cJSON_IsString(name) && strcmp(base_name(name->valuestring), file) == 0) {
            return t;
        }
    }
    return NULL;
}

static int count_of(cJSON *doc, const char *key)
{
    return cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, key));
}

static void check_seed(const char *seed_dir, const seed *s)
{
    char input[4096], out[4096];
    snprintf(input, sizeof(input), "%s/%s", seed_dir, s->file);
    snprintf(out, sizeof(out), "%s/%s.pack", dir, base_name(s->file));
    int before = tc_failures;

    spawn_result bake = run3(input, "-o", out, NULL);
    CHECK(bake.status == 0, "%s: bake exit %d: %s", s->file, bake.status, bake.err);
    CHECK(spawn_count_entries(dir, ".tmp-") == 0, "%s: temporary file left", s->file);

    spawn_result dump = run3("--dump", out, "--json", NULL);
    CHECK(dump.status == 0, "%s: --dump --json exit %d: %s", s->file, dump.status, dump.err);
    cJSON *doc = cJSON_Parse(dump.out);
    CHECK(doc != NULL, "%s: dump is JSON", s->file);
    int joints = 0, meshes = 0, clips = 0, textures = 0;
    if (doc) {
        joints = count_of(doc, "joints");
        meshes = count_of(doc, "meshes");
        clips = count_of(doc, "clips");
        textures = count_of(doc, "textures");
        CHECK(joints > 0, "%s: has joints", s->file);
        if (s->clips >= 0) {
            CHECK(clips == s->clips, "%s: %d clips, expected %d", s->file, clips, s->clips);
        } else if (s->clips == CLIPS_SOME) {
            CHECK(clips >= 1, "%s: at least one clip", s->file);
        }
        if (s->meshes) {
            CHECK(meshes >= 1, "%s: has a mesh", s->file);
        } else {
            CHECK(meshes == 0 && textures == 0, "%s: motion only, got %d meshes", s->file, meshes);
        }
        int expected_textures = 0;
        cJSON *tex = cJSON_GetObjectItemCaseSensitive(doc, "textures");
        for (int i = 0; s->textures[i]; ++i, ++expected_textures) {
            char image[4096];
            snprintf(image, sizeof(image), "%s/%s", seed_dir, s->file);
            char *slash = strrchr(image, '/');
            snprintf(slash + 1, sizeof(image) - (size_t)(slash + 1 - image), "%s", s->textures[i]);
            struct stat st;
            cJSON *t = find_texture(tex, s->textures[i]);
            CHECK(t != NULL, "%s: texture %s embedded", s->file, s->textures[i]);
            if (t && stat(image, &st) == 0) {
                double bytes = cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(t, "bytes"));
                CHECK(bytes == (double)st.st_size, "%s: %s holds the file's %lld bytes (%g)",
                      s->file, s->textures[i], (long long)st.st_size, bytes);
                const char *dot = strrchr(s->textures[i], '.');
                const char *want = strcmp(dot, ".png") == 0 ? "PNG" : "JPEG";
                cJSON *format = cJSON_GetObjectItemCaseSensitive(t, "format");
                CHECK(cJSON_IsString(format) && strcmp(format->valuestring, want) == 0,
                      "%s: %s format %s", s->file, s->textures[i], want);
            }
        }
        CHECK(textures == expected_textures, "%s: %d textures, expected %d", s->file, textures,
              expected_textures);
        cJSON_Delete(doc);
    }

    /* Warnings become errors under --strict, and then nothing is written. */
    if (strstr(bake.err, "skelconv: warning: ")) {
        char strict_out[4096];
        snprintf(strict_out, sizeof(strict_out), "%s/strict.pack", dir);
        spawn_result strict = run3(input, "-o", strict_out, "--strict");
        CHECK(strict.status == 1 && strstr(strict.err, "skelconv: error: ") &&
                  !spawn_exists(strict_out),
              "%s: --strict fails on a warning (exit %d)", s->file, strict.status);
        spawn_result_free(&strict);
        printf("     %s: --strict turns its warning into a failure\n", s->file);
    }

    printf("%s %s: %d joints, %d meshes, %d textures, %d clips\n",
           tc_failures == before ? "ok  " : "FAIL", s->file, joints, meshes, textures, clips);
    spawn_result_free(&bake);
    spawn_result_free(&dump);
    unlink(out);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_seed PATH/TO/skelconv\n");
        return 1;
    }
    exe = argv[1];
    const char *seed_dir = getenv("SKELCONV_SEED_DIR");
    if (!seed_dir || !*seed_dir) {
        printf("SKIP: SKELCONV_SEED_DIR is not set\n");
        return 77;
    }
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    int present = 0;
    for (size_t i = 0; i < sizeof(seeds) / sizeof(seeds[0]); ++i) {
        char path[4096];
        snprintf(path, sizeof(path), "%s/%s", seed_dir, seeds[i].file);
        if (!spawn_exists(path)) {
            printf("SKIP: %s not present\n", path);
            continue;
        }
        ++present;
        check_seed(seed_dir, &seeds[i]);
    }
    spawn_remove_tree(dir);
    if (present == 0) {
        printf("SKIP: no seed asset present in %s\n", seed_dir);
        return 77;
    }
    printf("%d seed assets\n", present);
    return tc_summary("test_seed");
}
