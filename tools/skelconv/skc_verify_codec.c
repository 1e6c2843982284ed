/*
 * skc_verify_codec.c - --verify's codec part (skc_verify_codec.h): the
 * compressed clips of a pack against a lossless bake of their sources.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_verify_codec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "skc_anim_error.h"
#include "skc_model.h"

/* The tolerance is printed with 17 digits in META and the encoder measured
 * in double; the runtime samples in float, so a clip the encoder placed at
 * the tolerance can come out a few float roundings above it. */
#define SKC_CODEC_SLACK 1e-4

static double meta_number(const skr_pack *pack, const char *key)
{
    for (uint32_t i = 0; i < pack->meta_count; ++i) {
        if (strcmp(pack->meta[i].key, key) == 0) {
            char *end = NULL;
            const double v = strtod(pack->meta[i].value, &end);
            return end && *end == '\0' && isfinite(v) && v > 0.0 ? v : 0.0;
        }
    }
    return 0.0;
}

static int pack_lossless(const skr_pack *pack)
{
    for (uint32_t c = 0; c < pack->clip_count; ++c) {
        for (uint32_t t = 0; t < pack->clips[c].track_count; ++t) {
            if (pack->clips[c].tracks[t].encoding == SKP_TRACK_QUANTIZED) {
                return 0;
            }
        }
    }
    return 1;
}

/* The model-space bind position of the joint whose inverse bind matrix is
 * m (column-major): the point m takes to the origin. Returns 0 when m's
 * linear part is singular. */
static int bind_origin(const float m[16], double out[3])
{
    const double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6],
                 i = m[10];
    const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    if (!(fabs(det) > 1e-30) || !isfinite(det)) {
        return 0;
    }
    /* Solve M x = -t by Cramer's rule. */
    const double t0 = -m[12], t1 = -m[13], t2 = -m[14];
    out[0] = (t0 * (e * i - f * h) - b * (t1 * i - f * t2) + c * (t1 * h - e * t2)) / det;
    out[1] = (a * (t1 * i - f * t2) - t0 * (d * i - f * g) + c * (d * t2 - t1 * g)) / det;
    out[2] = (a * (e * t2 - t1 * h) - b * (d * t2 - t1 * g) + t0 * (d * h - e * g)) / det;
    return 1;
}

/* The weighted distance from vertex v of mesh to the bind positions of
 * the joints that weigh it: a vertex skinned by weights w_k moves by at
 * most the sum of w_k times what joint k moves a point that far from it. */
static double vertex_reach(const skr_pack *pack, const skr_mesh *mesh, uint32_t v)
{
    double r = 0.0;
    if (!mesh->joints || !mesh->weights || !mesh->positions || v >= mesh->vertex_count) {
        return 0.0;
    }
    for (int k = 0; k < 4; ++k) {
        const uint32_t j = mesh->joints[v * 4 + k];
        const double w = mesh->weights[v * 4 + k];
        double o[3];
        if (!(w > 0.0) || j >= pack->joint_count || !bind_origin(pack->joints[j].inverse_bind, o)) {
            continue;
        }
        const float *p = &mesh->positions[v * 3];
        const double dx = p[0] - o[0], dy = p[1] - o[1], dz = p[2] - o[2];
        r += w * sqrt(dx * dx + dy * dy + dz * dz);
    }
    return isfinite(r) ? r : 0.0;
}

/* The largest of vertex_reach over every skinned vertex of pack. */
static double skin_reach(const skr_pack *pack)
{
    double reach = 0.0;
    for (uint32_t m = 0; m < pack->mesh_count; ++m) {
        for (uint32_t v = 0; v < pack->meshes[m].vertex_count; ++v) {
            const double r = vertex_reach(pack, &pack->meshes[m], v);
            reach = r > reach ? r : reach;
        }
    }
    return reach;
}

double skc_verify_codec_skin_allow(const skr_pack *pack, const skc_verify_codec_allowance *a,
                                   uint32_t m, uint32_t v)
{
    if (!a->lossy || m >= pack->mesh_count) {
        return 0.0;
    }
    return a->position + a->angle * vertex_reach(pack, &pack->meshes[m], v);
}

skc_verify_codec_allowance skc_verify_codec_allow(const skr_pack *pack, double vertex_distance)
{
    skc_verify_codec_allowance a;
    memset(&a, 0, sizeof(a));
    const double e = meta_number(pack, "compression.max_error");
    const double shell = meta_number(pack, "compression.shell");
    if (!pack->clip_count || pack_lossless(pack) || !(e > 0.0) || !(shell > 0.0)) {
        return a;
    }
    /* Two of the three vertices at shell on the joint's axes move by the
     * chord 2 shell sin(angle / 2) under a turn, less what the origin's own
     * move (at most e) takes back: the chord is at most 2e. */
    const double angle = 2.0 * asin(fmin(1.0, e / shell));
    a.lossy = 1;
    a.angle = angle;
    a.position = e;
    a.rotation = angle * 180.0 / 3.14159265358979323846;
    a.vertex = e + angle * vertex_distance;
    a.skin = e + angle * skin_reach(pack);
    return a;
}

/* Bakes desc's sources --lossless into dir/reference.pack and loads it. */
static int bake_reference(const skc_verify_codec_desc *desc, const char *pack_path, char dir[4096],
                          skr_pack **ref, skc_logger *log)
{
    char path[4200];
    if (!mkdtemp(dir)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, dir,
                "cannot make a temporary directory for the lossless reference bake");
        return -1;
    }
    snprintf(path, sizeof(path), "%s/reference.pack", dir);
    skc_bake_desc bd;
    memset(&bd, 0, sizeof(bd));
    bd.input = desc->model;
    bd.output = path;
    bd.own_map = desc->own_map;
    bd.anims = desc->anims;
    bd.anim_count = desc->anim_count;
    bd.rate = desc->rate;
    bd.ticks_per_second = desc->ticks_per_second;
    bd.lossless = 1;
    skc_logger quiet = {skc_log_errors_only, log, 0, 0, 0};
    int rc = skc_bake(&bd, &quiet);
    if (rc == 0) {
        skr_result r = skr_pack_load_file(path, NULL, ref);
        if (r != SKR_OK) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_PACK_INVALID, path,
                    "the lossless reference bake does not load: %s", skr_result_str(r));
            rc = -1;
        }
    } else {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_VERIFY_NO_REFERENCE, pack_path,
                "the lossless reference bake of '%s' failed; the codec's error is not measured",
                desc->model);
    }
    unlink(path);
    rmdir(dir);
    return rc;
}

int skc_verify_codec_run(const skr_pack *pack, const char *pack_path,
                         const skc_verify_codec_desc *desc, skc_verify_codec *out, skc_logger *log)
{
    memset(out, 0, sizeof(*out));
    out->pass = 1;
    if (!pack->clip_count || pack_lossless(pack)) {
        return 0;
    }
    out->tolerance = meta_number(pack, "compression.max_error");
    out->shell = meta_number(pack, "compression.shell");
    if (!(out->tolerance > 0.0) || !(out->shell > 0.0)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_PACK_INVALID, pack_path,
                "has compressed clips but no META compression.max_error and compression.shell; "
                "the codec's error cannot be judged");
        return -1;
    }
    const char *tmp = getenv("TMPDIR");
    char dir[4096];
    snprintf(dir, sizeof(dir), "%s/skelconv-verify-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    skr_pack *ref = NULL;
    if (bake_reference(desc, pack_path, dir, &ref, log) != 0) {
        return -1;
    }
    int rc = -1;
    out->clips = calloc(pack->clip_count, sizeof(*out->clips));
    if (!out->clips) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, pack_path, "out of memory");
        goto done;
    }
    out->clip_count = pack->clip_count;
    out->measured = 1;
    for (uint32_t c = 0; c < pack->clip_count; ++c) {
        const skr_clip *clip = &pack->clips[c];
        skc_verify_codec_clip *vc = &out->clips[c];
        vc->name = skc_strdup(clip->name);
        vc->stored_error = clip->max_error;
        const int32_t rc_index = skr_pack_find_clip(ref, clip->name);
        if (!vc->name) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, pack_path, "out of memory");
            goto done;
        }
        if (rc_index < 0) {
            /* A clip none of the sources given explains: not verified, and
             * the report says so already. */
            vc->error = -1.0;
            vc->pass = 1;
            continue;
        }
        const double e = skc_clip_error(pack, clip, ref, &ref->clips[rc_index], out->shell, 1);
        if (e < 0.0) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_VERIFY_NO_REFERENCE, pack_path,
                    "clip '%s' does not have the samples of its lossless reference bake (were "
                    "the same --anim, --map and --rate given?)",
                    clip->name);
            goto done;
        }
        vc->error = e;
        vc->pass = e <= out->tolerance * (1.0 + SKC_CODEC_SLACK);
        out->pass &= vc->pass;
    }
    rc = 0;
done:
    skr_pack_free(ref);
    if (rc != 0) {
        skc_verify_codec_free(out);
    }
    return rc;
}

void skc_verify_codec_print(const skc_verify_codec *c, FILE *out, int json)
{
    if (json) {
        fprintf(out, "  \"codec\": {\"measured\": %s, \"tolerance\": %.9g, \"shell\": %.9g, ",
                c->measured ? "true" : "false", c->tolerance, c->shell);
        fprintf(out, "\"pass\": %s, \"clips\": [", c->pass ? "true" : "false");
        for (size_t i = 0; i < c->clip_count; ++i) {
            const skc_verify_codec_clip *v = &c->clips[i];
            fprintf(out, "%s\n    {\"name\": ", i ? "," : "");
            skc_verify_json_string(out, v->name);
            fprintf(out,
                    ", \"error\": %.9g, \"of_tolerance\": %.6g, \"stored_error\": %.9g, "
                    "\"pass\": %s}",
                    v->error, v->error / c->tolerance, v->stored_error, v->pass ? "true" : "false");
        }
        fprintf(out, "]},\n");
        return;
    }
    if (!c->measured) {
        return;
    }
    fprintf(out,
            "\ncodec: each clip against its lossless bake, at every sample and midpoint "
            "(tolerance %.4g units, virtual vertices %.4g units from each joint)\n",
            c->tolerance, c->shell);
    for (size_t i = 0; i < c->clip_count; ++i) {
        const skc_verify_codec_clip *v = &c->clips[i];
        if (v->error < 0.0) {
            fprintf(out, "  clip '%s': not measured (no source given for it)\n", v->name);
            continue;
        }
        fprintf(
            out, "  clip '%s': error %.4g (%.3f of the tolerance; the writer measured %.4g): %s\n",
            v->name, v->error, v->error / c->tolerance, v->stored_error, v->pass ? "PASS" : "FAIL");
    }
}

void skc_verify_codec_free(skc_verify_codec *c)
{
    for (size_t i = 0; c->clips && i < c->clip_count; ++i) {
        free(c->clips[i].name);
    }
    free(c->clips);
    memset(c, 0, sizeof(*c));
}
