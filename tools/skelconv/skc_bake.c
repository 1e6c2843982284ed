/*
 * skc_bake.c - the whole bake as one call (skc_bake.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_bake.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_anim_error.h"
#include "skc_depfile.h"
#include "skc_map.h"
#include "skc_utf8.h"
#include "skc_file.h"
#include "skc_pipeline.h"
#include "skc_retarget.h"
#include "skc_texture_decode.h"
#include "skc_up.h"

/* What one bake is working on. */
typedef struct bake_ctx {
    const skc_bake_desc *desc;
    skc_logger *log;
    int errors_before;       /* log->error_count when the bake began */
    skc_bake_result *result; /* desc->result, or a private one */
    skc_model model;
    skc_retarget_result retarget;
    skc_texture_check textures; /* the model's textures, decoding meanwhile */
} bake_ctx;

/* Whether an error was reported since the bake began (a warning counts
 * with log->strict). */
static int failed(const bake_ctx *b)
{
    return b->log->error_count != b->errors_before;
}

static void oom(bake_ctx *b, const char *file)
{
    skc_log(b->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
}

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* An output (pack or depfile) must not be an input of the bake. */
static int check_not_input(const skc_bake_desc *d, const char *out, skc_logger *log)
{
    if (skc_file_same(d->input, out)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, out,
                "is the input file; refusing to overwrite it");
        return -1;
    }
    if (d->own_map && skc_file_same(d->own_map, out)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, out,
                "is the --map file; refusing to overwrite it");
        return -1;
    }
    for (size_t i = 0; i < d->anim_count; ++i) {
        const char *other[2] = {d->anims[i].path, d->anims[i].map};
        for (int k = 0; k < 2; ++k) {
            if (other[k] && skc_file_same(other[k], out)) {
                skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, out,
                        "is the %s file; refusing to overwrite it", k == 0 ? "--anim" : "--map");
                return -1;
            }
        }
    }
    return 0;
}

static int check_desc(const skc_bake_desc *d, skc_logger *log)
{
    if (!d->input || !d->output) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, NULL,
                "skc_bake: input and output are required");
        return -1;
    }
    if (d->rate != 0.0 && !(d->rate > 0.0 && d->rate <= SKC_MAX_RATE)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_RATE, d->input,
                "the sample rate must be in (0, %g], not %g", SKC_MAX_RATE, d->rate);
        return -1;
    }
    for (size_t i = 0; i < d->anim_count; ++i) {
        if (!d->anims || !d->anims[i].path || !d->anims[i].path[0]) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, d->input,
                    "skc_bake: motion file %zu has no path", i);
            return -1;
        }
    }
    if (skc_file_check(d->output, "-o", "NAME.pack", log) != 0 ||
        (d->depfile && skc_file_check(d->depfile, "--depfile", "NAME.d", log) != 0) ||
        check_not_input(d, d->output, log) != 0 ||
        (d->depfile && check_not_input(d, d->depfile, log) != 0)) {
        return -1;
    }
    if (d->depfile &&
        (skc_file_same(d->depfile, d->output) || strcmp(d->depfile, d->output) == 0)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, d->depfile,
                "is the pack itself; the depfile needs a file of its own");
        return -1;
    }
    return 0;
}

/* ---- META ---------------------------------------------------------------------- */

/* The shortest text that reads back as v, for meta options ("rate=30"). */
static void format_number(char *out, size_t size, double v)
{
    for (int digits = 1; digits <= 17; ++digits) {
        snprintf(out, size, "%.*g", digits, v);
        if (strtod(out, NULL) == v) {
            return;
        }
    }
}

static int add_option_meta(skc_model *model, const char *name, double v)
{
    char number[40];
    char text[80];
    format_number(number, sizeof(number), v);
    snprintf(text, sizeof(text), "%s=%s", name, number);
    return skc_model_add_meta(model, "option", text);
}

/* META key = the base name of path (option = "map=NAME" for key "map").
 * META strings are UTF-8; a file name on disk need not be, so it is made
 * UTF-8 (skc_utf8.h) with a warning when it had to be. */
static int add_file_meta(skc_model *model, const char *key, const char *path, skc_logger *log)
{
    skc_name_fix how = SKC_NAME_UTF8;
    char *name = skc_name_utf8(base_name(path), &how);
    if (!name) {
        return -1;
    }
    if (how != SKC_NAME_UTF8) {
        skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_NAME_NOT_UTF8, path,
                "the file's name is not UTF-8; META records it as '%s'", name);
    }
    int rc;
    if (strcmp(key, "map") == 0) {
        char text[512];
        snprintf(text, sizeof(text), "map=%s", name);
        rc = skc_model_add_meta(model, "option", text);
    } else {
        rc = skc_model_add_meta(model, key, name);
    }
    free(name);
    return rc;
}

/* Only what changes the output is recorded (formats/pack.md): maps in
 * command-line order, the model's own first. */
static int fill_meta(bake_ctx *b)
{
    const skc_bake_desc *d = b->desc;
    skc_model *model = &b->model;
    int rc = skc_model_add_meta(model, "converter", "skelconv " SKC_VERSION);
    rc |= add_file_meta(model, "source", d->input, b->log);
    if (d->rate > 0.0) {
        rc |= add_option_meta(model, "rate", d->rate);
    }
    for (size_t i = 0; i < d->anim_count; ++i) {
        rc |= add_file_meta(model, "anim", d->anims[i].path, b->log);
    }
    if (d->ticks_per_second > 0.0) {
        rc |= add_option_meta(model, "ticks-per-second", d->ticks_per_second);
    }
    if (d->max_error > 0.0) {
        rc |= add_option_meta(model, "max-error", d->max_error);
    }
    if (d->lossless) {
        rc |= skc_model_add_meta(model, "option", "lossless");
    } else if (model->clip_count) {
        /* What the compressor was held to, in model units. */
        const double height = skc_model_height(model);
        char number[40];
        format_number(number, sizeof(number),
                      (d->max_error > 0.0 ? d->max_error : SKC_DEFAULT_MAX_ERROR) * height);
        rc |= skc_model_add_meta(model, "compression.max_error", number);
        format_number(number, sizeof(number), SKC_DEFAULT_SHELL * height);
        rc |= skc_model_add_meta(model, "compression.shell", number);
    }
    if (d->own_map) {
        rc |= add_file_meta(model, "map", d->own_map, b->log);
    }
    for (size_t i = 0; i < d->anim_count; ++i) {
        if (d->anims[i].map) {
            rc |= add_file_meta(model, "map", d->anims[i].map, b->log);
        }
    }
    if (model->up != SKC_AXIS_NONE) {
        rc |= skc_model_add_meta(model, "up", skc_axis_name(model->up));
        rc |= skc_model_add_meta(model, "up.source", skc_up_source_name(model->up_source));
    }
    if (rc != 0) {
        oom(b, d->input);
        return -1;
    }
    return 0;
}

/* ---- the up axis ------------------------------------------------------------------ */

/* desc->up when given, else what the file or its format says (the
 * importer's), else the guess; a stated axis that the skeleton's feet
 * contradict gets a warning. */
static void resolve_up(bake_ctx *b)
{
    skc_model *model = &b->model;
    const char *in = b->desc->input;
    if (b->desc->up != SKC_AXIS_NONE) {
        model->up = b->desc->up;
        model->up_source = SKC_UP_SOURCE_OPTION;
        return;
    }
    skc_up_basis basis = SKC_UP_BASIS_NONE;
    const skc_axis guess = skc_up_guess(model, &basis);
    static const char *const why[] = {"", "the joints named as feet are below the rest of it",
                                      "its meshes stand on the origin",
                                      "from its longest side, as nothing better tells"};
    if (model->up == SKC_AXIS_NONE && guess != SKC_AXIS_NONE) {
        model->up = guess;
        model->up_source = SKC_UP_SOURCE_GUESS;
        skc_log(b->log, SKC_LEVEL_INFO, SKC_MSG_UP_GUESSED, in,
                "the file does not say which way is up; %s is guessed (%s); --up overrides it",
                skc_axis_name(guess), why[basis]);
    } else if (model->up != SKC_AXIS_NONE && basis == SKC_UP_BASIS_NAMES && guess != model->up) {
        skc_log(b->log, SKC_LEVEL_WARNING, SKC_MSG_UP_DISAGREES, in,
                "the %s says %s is up, but its skeleton stands along %s (%s); %s is recorded, "
                "--up %s would record the other",
                model->up_source == SKC_UP_SOURCE_FILE ? "file" : "format's convention",
                skc_axis_name(model->up), skc_axis_name(guess), why[basis],
                skc_axis_name(model->up), skc_axis_name(guess));
    }
}

/* ---- motion files ------------------------------------------------------------------- */

/* How many of source's animated joints (in any of its anims) have a joint
 * of the same name in model, out of how many: the summary of a by-name
 * motion file (the warnings list the misses). */
static int count_matches(const skc_model *model, const skc_model *source, size_t *matched,
                         size_t *total)
{
    *matched = 0;
    *total = 0;
    unsigned char *seen = calloc(source->joint_count ? source->joint_count : 1, 1);
    if (!seen) {
        return -1;
    }
    for (size_t a = 0; a < source->anim_count; ++a) {
        const skc_anim *anim = &source->anims[a];
        for (size_t c = 0; c < anim->channel_count; ++c) {
            uint32_t j = anim->channels[c].joint;
            if (j >= source->joint_count || seen[j]) {
                continue;
            }
            seen[j] = 1;
            *total += 1;
            *matched +=
                source->joints[j].name && skc_model_find_joint(model, source->joints[j].name) >= 0;
        }
    }
    free(seen);
    return 0;
}

/* The names of model's anims from first on, appended to the result. */
static int note_clips(bake_ctx *b, size_t first)
{
    skc_bake_result *r = b->result;
    const size_t n = b->model.anim_count - first;
    char **grown = realloc(r->clip_names, (r->clip_name_count + n + 1) * sizeof(char *));
    if (!grown) {
        return -1;
    }
    r->clip_names = grown;
    for (size_t a = first; a < b->model.anim_count; ++a) {
        char *name = skc_strdup(b->model.anims[a].name);
        if (!name) {
            return -1;
        }
        r->clip_names[r->clip_name_count++] = name;
    }
    return 0;
}

/* Import one motion file and add its clips to the model, through its map
 * or by joint name; the retarget result collects the clip settings
 * skc_retarget_apply needs after resampling. Returns 0, or -1 after
 * reporting. */
static int add_motion(bake_ctx *b, const skc_bake_anim *anim)
{
    skc_logger *log = b->log;
    skc_model *model = &b->model;
    skc_bake_result *r = b->result;
    const int errors_before = log->error_count;
    skc_map *map = NULL;
    skc_model source;
    memset(&source, 0, sizeof(source));
    int rc = -1;
    /* The map first: a typo in it is reported before a long import. */
    if (anim->map) {
        skc_file_list_add(&r->files, anim->map, 1);
        if (!(map = skc_map_load(anim->map, log))) {
            goto done;
        }
    }
    skc_import_desc import_desc;
    memset(&import_desc, 0, sizeof(import_desc));
    import_desc.max_memory = b->desc->max_memory;
    import_desc.files = &r->files;
    if (skc_import_file(anim->path, &import_desc, &source, log) != 0 ||
        log->error_count != errors_before) {
        goto done;
    }
    if (source.anim_count == 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, anim->path,
                "has no animation; --anim wants a file with motion in it");
        goto done;
    }
    skc_bake_motion *grown = realloc(r->motions, (r->motion_count + 1) * sizeof(*grown));
    if (!grown) {
        oom(b, anim->path);
        goto done;
    }
    r->motions = grown;
    skc_bake_motion *motion = &r->motions[r->motion_count];
    memset(motion, 0, sizeof(*motion));
    motion->path = anim->path;
    motion->map = anim->map;
    const size_t anims_before = model->anim_count;
    if (map) {
        if (skc_map_validate(map, model, &source, log) != 0 || log->error_count != errors_before ||
            skc_retarget(model, &source, map, anim->path, &b->retarget, log) != 0) {
            goto done;
        }
    } else {
        if (count_matches(model, &source, &motion->matched, &motion->total) != 0) {
            oom(b, anim->path);
            goto done;
        }
        if (skc_retarget_by_name(model, &source, anim->path, &b->retarget, log) != 0) {
            goto done;
        }
    }
    r->motion_count++;
    motion->first_clip = r->clip_name_count;
    motion->clip_count = model->anim_count - anims_before;
    if (note_clips(b, anims_before) != 0) {
        oom(b, anim->path);
        goto done;
    }
    if (log->error_count != errors_before) {
        goto done;
    }
    rc = 0;

done:
    skc_map_free(map);
    skc_model_free(&source);
    return rc;
}

/* ---- the bake ------------------------------------------------------------------------ */

static int run(bake_ctx *b)
{
    const skc_bake_desc *d = b->desc;
    skc_logger *log = b->log;
    skc_bake_result *r = b->result;
    if (check_desc(d, log) != 0) {
        return -1;
    }
    const char *in = d->input;

    skc_import_desc import_desc;
    memset(&import_desc, 0, sizeof(import_desc));
    import_desc.ticks_per_second = d->ticks_per_second;
    import_desc.max_memory = d->max_memory;
    import_desc.files = &r->files;
    import_desc.defer_texture_check = 1;
    if (skc_import_file(in, &import_desc, &b->model, log) != 0 || failed(b)) {
        return -1;
    }
    /* The textures decode on other threads while the motion files are read
     * and the clips resampled and compressed; nothing until the pack is
     * written touches their bytes. */
    if (skc_texture_check_start(&b->textures, &b->model) != 0) {
        oom(b, in);
        return -1;
    }
    resolve_up(b);
    if (note_clips(b, 0) != 0) {
        oom(b, in);
        return -1;
    }

    if (d->own_map) {
        skc_file_list_add(&r->files, d->own_map, 1);
        skc_map *own = skc_map_load(d->own_map, log);
        const int ok = own && skc_map_validate_own(own, &b->model, log) == 0 &&
                       skc_retarget_own(&b->model, own, in, &b->retarget, log) == 0 && !failed(b);
        skc_map_free(own);
        if (!ok) {
            return -1;
        }
    }
    for (size_t i = 0; i < d->anim_count; ++i) {
        if (add_motion(b, &d->anims[i]) != 0) {
            return -1;
        }
    }

    skc_process_desc process_desc;
    memset(&process_desc, 0, sizeof(process_desc));
    if (skc_process(&b->model, &process_desc, in, log) != 0 || failed(b)) {
        return -1;
    }
    skc_resample_desc resample_desc;
    memset(&resample_desc, 0, sizeof(resample_desc));
    resample_desc.rate = d->rate;
    if (skc_resample(&b->model, &resample_desc, in, log) != 0 || failed(b)) {
        return -1;
    }
    if (skc_retarget_apply(&b->model, &b->retarget, in, log) != 0 || failed(b)) {
        return -1;
    }
    skc_compress_desc compress_desc;
    memset(&compress_desc, 0, sizeof(compress_desc));
    compress_desc.max_error = d->max_error;
    compress_desc.lossless = d->lossless;
    compress_desc.threads = d->threads;
    if (skc_compress(&b->model, &compress_desc, in, log) != 0 || failed(b)) {
        return -1;
    }
    if (fill_meta(b) != 0) {
        return -1;
    }
    /* The clips are compressed and the pack laid out while the textures
     * decode (the writer only reads their bytes); a texture that does not
     * decode is dropped, and then the pack is laid out again without it. */
    uint8_t *bytes = NULL;
    size_t size = 0;
    if (skc_write_pack_memory(&b->model, &bytes, &size, log) != 0 || failed(b)) {
        free(bytes);
        return -1;
    }
    const size_t textures = b->model.texture_count;
    skc_texture_check_finish(&b->textures, &b->model, in, log);
    if (!failed(b) && b->model.texture_count != textures) {
        /* Its notes were said the first time. */
        skc_logger quiet = {skc_log_errors_only, log, 0, 0, 0};
        free(bytes);
        bytes = NULL;
        if (skc_write_pack_memory(&b->model, &bytes, &size, &quiet) != 0) {
            free(bytes);
            return -1;
        }
    }
    if (failed(b)) {
        free(bytes);
        return -1;
    }
    /* The depfile goes first: a pack that is new without one would look up
     * to date to a build system that does not know what it depends on. */
    if (d->depfile && skc_depfile_write(d->depfile, d->output, &r->files, log) != 0) {
        free(bytes);
        return -1;
    }
    const int written = skc_file_write_atomic(d->output, bytes, size, log);
    free(bytes);
    if (written != 0) {
        return -1;
    }
    r->joint_count = b->model.joint_count;
    r->mesh_count = b->model.mesh_count;
    r->texture_count = b->model.texture_count;
    r->clip_count = b->model.clip_count;
    r->bytes = size;
    return 0;
}

int skc_bake(const skc_bake_desc *desc, skc_logger *log)
{
    skc_logger silent;
    memset(&silent, 0, sizeof(silent));
    bake_ctx b;
    memset(&b, 0, sizeof(b));
    log = log ? log : &silent;
    if (!desc) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, NULL, "skc_bake: no desc");
        return -1;
    }
    b.errors_before = log->error_count;
    skc_bake_result own;
    memset(&own, 0, sizeof(own));
    b.desc = desc;
    b.log = log;
    b.result = desc->result ? desc->result : &own;
    const int rc = run(&b);
    skc_texture_check_abandon(&b.textures);
    skc_retarget_result_free(&b.retarget);
    skc_model_free(&b.model);
    skc_bake_result_free(&own);
    return rc;
}

void skc_bake_result_free(skc_bake_result *result)
{
    if (!result) {
        return;
    }
    for (size_t i = 0; i < result->clip_name_count; ++i) {
        free(result->clip_names[i]);
    }
    free(result->clip_names);
    free(result->motions);
    skc_file_list_free(&result->files);
    memset(result, 0, sizeof(*result));
}
