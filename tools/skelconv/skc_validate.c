/*
 * skc_validate.c - the writer's first step: check a whole model against
 * every limit and rule the reader enforces (formats/pack.md), so a bad model
 * is refused with a message naming the joint, mesh or clip instead of
 * producing a pack the runtime rejects.
 *
 * A count or size above an SKP_MAX_* limit is reported as
 * SKC_MSG_LIMIT_EXCEEDED, every other rule (names, order, ranges, numbers)
 * as SKC_MSG_INVALID_MODEL.
 */
#include "skc_validate.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <stb/stb_image.h>

#include "skc_utf8.h"
#include "skelpack.h"

/* Tolerances of formats/pack.md, the same the reader applies. */
#define SKC_WEIGHT_SUM_TOLERANCE 1e-3
#define SKC_UNIT_QUAT_TOLERANCE 1e-3
#define SKC_DURATION_TOLERANCE 1e-4

typedef struct skc_check {
    skc_logger *log;
    const char *file;
    int ok;
} skc_check;

static void refuse_va(skc_check *c, skc_msg id, const char *fmt, va_list args)
{
    char message[768];
    vsnprintf(message, sizeof(message), fmt, args);
    skc_log(c->log, SKC_LEVEL_ERROR, id, c->file, "%s", message);
    c->ok = 0;
}

/* A rule the reader enforces is broken (SKC_MSG_INVALID_MODEL). */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void
refuse(skc_check *c, const char *fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    refuse_va(c, SKC_MSG_INVALID_MODEL, fmt, args);
    va_end(args);
}

/* over_limit: a count or size is above its SKP_MAX_* limit
 * (SKC_MSG_LIMIT_EXCEEDED); else as refuse, for a value below the range
 * the same message gives. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void
refuse_limit(skc_check *c, int over_limit, const char *fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    refuse_va(c, over_limit ? SKC_MSG_LIMIT_EXCEEDED : SKC_MSG_INVALID_MODEL, fmt, args);
    va_end(args);
}

static const char *nm(const char *s)
{
    return s ? s : "";
}

static int all_finite(const float *v, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

/* First index of a non-finite value, or n. */
static size_t first_non_finite(const float *v, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return i;
        }
    }
    return n;
}

static int is_unit_quat(const float q[4])
{
    double len =
        sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    return isfinite(len) && fabs(len - 1.0) <= SKC_UNIT_QUAT_TOLERANCE;
}

/* Strings must be UTF-8 (the spec says so; JSON dumps and viewers rely on
 * it). */
static void check_string(skc_check *c, const char *what, const char *s)
{
    if (s && !skc_utf8_valid(s)) {
        refuse(c, "%s is not valid UTF-8", what);
    }
}

static void check_joints(skc_check *c, const skc_model *m)
{
    if (m->joint_count == 0) {
        refuse(c, "the skeleton has no joints; a pack needs at least one");
        return;
    }
    if (m->joint_count > SKP_MAX_JOINTS) {
        refuse_limit(c, 1, "%zu joints, more than the pack limit of %u", m->joint_count,
                     SKP_MAX_JOINTS);
        return;
    }
    for (size_t i = 0; i < m->joint_count; ++i) {
        const skc_joint *j = &m->joints[i];
        char what[320];
        snprintf(what, sizeof(what), "joint %zu '%s'", i, nm(j->name));
        if (!j->name || !*j->name) {
            refuse(c, "joint %zu has no name", i);
            continue;
        }
        check_string(c, what, j->name);
        for (size_t k = 0; k < i; ++k) {
            if (m->joints[k].name && strcmp(m->joints[k].name, j->name) == 0) {
                refuse(c, "%s has the same name as joint %zu", what, k);
                break;
            }
        }
        if (j->parent < -1 || j->parent >= (int32_t)i) {
            refuse(c,
                   "%s: parent %d must be -1 or an earlier joint (joints are "
                   "in topological order)",
                   what, (int)j->parent);
        }
        if (!all_finite(j->translation, 3) || !all_finite(j->rotation, 4) ||
            !all_finite(j->scale, 3) || !all_finite(j->inverse_bind, 16)) {
            refuse(c, "%s: bind pose or inverse bind matrix is not finite", what);
        } else if (!is_unit_quat(j->rotation)) {
            refuse(c, "%s: bind rotation (%g %g %g %g) is not a unit quaternion", what,
                   j->rotation[0], j->rotation[1], j->rotation[2], j->rotation[3]);
        }
        const float *ib = j->inverse_bind;
        if (fabsf(ib[3]) > 1e-4f || fabsf(ib[7]) > 1e-4f || fabsf(ib[11]) > 1e-4f ||
            fabsf(ib[15] - 1.0f) > 1e-4f) {
            refuse(c, "%s: inverse bind matrix row 3 is (%g %g %g %g), not (0 0 0 1)", what, ib[3],
                   ib[7], ib[11], ib[15]);
        }
    }
}

static void check_meshes(skc_check *c, const skc_model *m)
{
    if (m->mesh_count > SKP_MAX_MESHES) {
        refuse_limit(c, 1, "%zu meshes, more than the pack limit of %u", m->mesh_count,
                     SKP_MAX_MESHES);
        return;
    }
    for (size_t i = 0; i < m->mesh_count; ++i) {
        const skc_mesh *me = &m->meshes[i];
        char what[320];
        snprintf(what, sizeof(what), "mesh %zu '%s'", i, nm(me->name));
        check_string(c, what, me->name);
        if (me->vertex_count == 0 || me->vertex_count > SKP_MAX_VERTICES) {
            refuse_limit(c, me->vertex_count > SKP_MAX_VERTICES, "%s: %u vertices, must be 1 .. %u",
                         what, me->vertex_count, SKP_MAX_VERTICES);
            continue;
        }
        if (me->index_count < 3 || me->index_count % 3 != 0 || me->index_count > SKP_MAX_INDICES) {
            refuse_limit(c, me->index_count > SKP_MAX_INDICES,
                         "%s: %u indices, must be a multiple of 3 in 3 .. %u", what,
                         me->index_count, SKP_MAX_INDICES);
            continue;
        }
        if (me->material != SKP_NONE && me->material >= m->material_count) {
            refuse(c, "%s: material %u out of range (%zu materials)", what, me->material,
                   m->material_count);
        }
        if (!me->positions || !me->normals || !me->indices) {
            refuse(c, "%s: positions, normals or indices missing", what);
            continue;
        }
        if (!me->joints || !me->weights) {
            refuse(c, "%s: has no 4-weight skin (skc_process did not run)", what);
            continue;
        }
        size_t n = (size_t)me->vertex_count;
        size_t bad;
        if ((bad = first_non_finite(me->positions, n * 3)) < n * 3) {
            refuse(c, "%s: vertex %zu position is not finite", what, bad / 3);
        }
        if ((bad = first_non_finite(me->normals, n * 3)) < n * 3) {
            refuse(c, "%s: vertex %zu normal is not finite", what, bad / 3);
        }
        if (me->uvs && (bad = first_non_finite(me->uvs, n * 2)) < n * 2) {
            refuse(c, "%s: vertex %zu uv is not finite", what, bad / 2);
        }
        for (size_t k = 0; k < me->index_count; ++k) {
            if (me->indices[k] >= me->vertex_count) {
                refuse(c, "%s: index %zu is %u, out of range (%u vertices)", what, k,
                       me->indices[k], me->vertex_count);
                break;
            }
        }
        for (size_t v = 0; v < n; ++v) {
            const uint16_t *vj = me->joints + v * 4;
            const float *vw = me->weights + v * 4;
            double sum = 0.0;
            int bad_weight = 0;
            for (int k = 0; k < 4; ++k) {
                if (vj[k] >= m->joint_count) {
                    refuse(c,
                           "%s: vertex %zu joint index %u out of range (%zu "
                           "joints)",
                           what, v, vj[k], m->joint_count);
                    bad_weight = 1;
                    break;
                }
                if (!isfinite(vw[k]) || vw[k] < 0.0f) {
                    refuse(c, "%s: vertex %zu weight %d is %g, must be >= 0", what, v, k, vw[k]);
                    bad_weight = 1;
                    break;
                }
                sum += vw[k];
            }
            if (bad_weight) {
                break;
            }
            if (fabs(sum - 1.0) > SKC_WEIGHT_SUM_TOLERANCE) {
                refuse(c, "%s: vertex %zu weights sum to %.7g, not 1", what, v, sum);
                break;
            }
        }
    }
}

static void check_materials(skc_check *c, const skc_model *m)
{
    if (m->material_count > SKP_MAX_MATERIALS) {
        refuse_limit(c, 1, "%zu materials, more than the pack limit of %u", m->material_count,
                     SKP_MAX_MATERIALS);
        return;
    }
    for (size_t i = 0; i < m->material_count; ++i) {
        const skc_material *ma = &m->materials[i];
        char what[320];
        snprintf(what, sizeof(what), "material %zu '%s'", i, nm(ma->name));
        check_string(c, what, ma->name);
        if (ma->texture != SKP_NONE && ma->texture >= m->texture_count) {
            refuse(c, "%s: texture %u out of range (%zu textures)", what, ma->texture,
                   m->texture_count);
        }
        for (int k = 0; k < 4; ++k) {
            if (!(ma->diffuse[k] >= 0.0f && ma->diffuse[k] <= 1.0f)) {
                refuse(c, "%s: diffuse component %d is %g, must be 0 .. 1", what, k,
                       ma->diffuse[k]);
                break;
            }
        }
    }
}

static void check_textures(skc_check *c, const skc_model *m)
{
    if (m->texture_count > SKP_MAX_TEXTURES) {
        refuse_limit(c, 1, "%zu textures, more than the pack limit of %u", m->texture_count,
                     SKP_MAX_TEXTURES);
        return;
    }
    for (size_t i = 0; i < m->texture_count; ++i) {
        const skc_texture *t = &m->textures[i];
        char what[320];
        snprintf(what, sizeof(what), "texture %zu '%s'", i, nm(t->name));
        check_string(c, what, t->name);
        if (!t->data || t->size == 0 || t->size > SKP_MAX_TEXTURE_BYTES) {
            refuse_limit(c, t->size > SKP_MAX_TEXTURE_BYTES, "%s: %zu bytes, must be 1 .. %u", what,
                         t->size, SKP_MAX_TEXTURE_BYTES);
            continue;
        }
        if (t->format < SKP_IMAGE_PNG || t->format > SKP_IMAGE_OTHER) {
            refuse(c, "%s: image format %u is not a skp_image_format", what, t->format);
        }
        if (t->width < 1 || t->width > SKP_MAX_TEXTURE_SIZE || t->height < 1 ||
            t->height > SKP_MAX_TEXTURE_SIZE || t->channels < 1 || t->channels > 4) {
            refuse_limit(c, t->width > SKP_MAX_TEXTURE_SIZE || t->height > SKP_MAX_TEXTURE_SIZE,
                         "%s: %ux%ux%u is outside 1 .. %u pixels and 1 .. 4 channels", what,
                         t->width, t->height, t->channels, SKP_MAX_TEXTURE_SIZE);
            continue;
        }
        /* The pack promises the size as decoded at bake time; confirm the
         * bytes agree, so a player never meets a surprise. */
        int w = 0, h = 0, ch = 0;
        if (!stbi_info_from_memory(t->data, (int)t->size, &w, &h, &ch)) {
            refuse(c, "%s: the bytes are not an image stb_image can read", what);
        } else if ((uint32_t)w != t->width || (uint32_t)h != t->height ||
                   (uint32_t)ch != t->channels) {
            refuse(c, "%s: says %ux%ux%u but the image is %dx%dx%d", what, t->width, t->height,
                   t->channels, w, h, ch);
        }
    }
}

static void check_clips(skc_check *c, const skc_model *m)
{
    if (m->clip_count > SKP_MAX_CLIPS) {
        refuse_limit(c, 1, "%zu clips, more than the pack limit of %u", m->clip_count,
                     SKP_MAX_CLIPS);
        return;
    }
    size_t total_tracks = 0;
    for (size_t i = 0; i < m->clip_count; ++i) {
        const skc_clip *cl = &m->clips[i];
        char what[320];
        snprintf(what, sizeof(what), "clip %zu '%s'", i, nm(cl->name));
        total_tracks += cl->track_count;
        if (!cl->name || !*cl->name) {
            refuse(c, "clip %zu has no name", i);
        } else {
            check_string(c, what, cl->name);
            for (size_t k = 0; k < i; ++k) {
                if (m->clips[k].name && strcmp(m->clips[k].name, cl->name) == 0) {
                    refuse(c, "%s has the same name as clip %zu", what, k);
                    break;
                }
            }
        }
        if (!isfinite(cl->duration) || cl->duration < 0.0f) {
            refuse(c, "%s: duration %g must be finite and >= 0", what, cl->duration);
            continue;
        }
        if (!isfinite(cl->sample_rate) || cl->sample_rate <= 0.0f) {
            refuse(c, "%s: sample rate %g must be finite and > 0", what, cl->sample_rate);
            continue;
        }
        if (cl->frame_count < 1 || cl->frame_count > SKP_MAX_FRAMES) {
            refuse_limit(c, cl->frame_count > SKP_MAX_FRAMES, "%s: %u frames, must be 1 .. %u",
                         what, cl->frame_count, SKP_MAX_FRAMES);
            continue;
        }
        double implied = (double)(cl->frame_count - 1) / cl->sample_rate;
        if (fabs(implied - cl->duration) >
            SKC_DURATION_TOLERANCE * fmax(1.0, (double)cl->duration)) {
            refuse(c, "%s: %u frames at %g Hz last %g s, but the duration is %g s", what,
                   cl->frame_count, cl->sample_rate, implied, cl->duration);
        }
        if (cl->root_joint != SKP_NONE && cl->root_joint >= m->joint_count) {
            refuse(c, "%s: root joint %u out of range (%zu joints)", what, cl->root_joint,
                   m->joint_count);
        }
        if ((cl->flags & ~(uint32_t)(SKP_CLIP_LOOP | SKP_CLIP_SHORT_END | SKP_CLIP_CLOSING_KEY)) ||
            ((cl->flags & (SKP_CLIP_SHORT_END | SKP_CLIP_CLOSING_KEY)) && !cl->stream)) {
            refuse(c, "%s: unknown flags 0x%x", what, cl->flags);
        }
        if (cl->track_count && !cl->tracks) {
            refuse(c, "%s: tracks missing", what);
            continue;
        }
        for (size_t t = 0; t < cl->track_count; ++t) {
            const skc_track *tr = &cl->tracks[t];
            if (tr->joint >= m->joint_count) {
                refuse(c, "%s: track %zu joint %u out of range (%zu joints)", what, t, tr->joint,
                       m->joint_count);
                break;
            }
            const char *jn = nm(m->joints[tr->joint].name);
            if (tr->kind < SKP_TRACK_TRANSLATION || tr->kind > SKP_TRACK_SCALE) {
                refuse(c, "%s: track %zu (joint '%s') kind %u is not a track kind", what, t, jn,
                       tr->kind);
                break;
            }
            if (tr->encoding != SKP_TRACK_CONSTANT && tr->encoding != SKP_TRACK_UNIFORM &&
                tr->encoding != SKP_TRACK_QUANTIZED) {
                refuse(c,
                       "%s: track %zu (joint '%s') encoding %u is not a track "
                       "encoding",
                       what, t, jn, tr->encoding);
                break;
            }
            if (t > 0) {
                const skc_track *prev = &cl->tracks[t - 1];
                if (prev->joint > tr->joint ||
                    (prev->joint == tr->joint && prev->kind >= tr->kind)) {
                    refuse(c,
                           "%s: track %zu (joint '%s') is not sorted by joint "
                           "then kind, or repeats a (joint, kind)",
                           what, t, jn);
                    break;
                }
            }
            if (tr->encoding == SKP_TRACK_QUANTIZED) {
                /* The stream's layout is the encoder's; the reader checks it
                 * in the self-check. Here: the lattice fits its fields. */
                double reach = 0.0;
                const int comps = (tr->flags & SKP_TRACK_FOUR_COMPONENTS) ? 4 : 3;
                if (comps == 3 && tr->base[3] != 0)
                    reach = INFINITY;
                for (int k = 0; k < comps; ++k) {
                    const double b = fabs((double)tr->base[k]);
                    reach = fmax(reach, b);
                    if (b > SKP_MAX_LATTICE_BASE)
                        reach = INFINITY;
                }
                reach += ldexp(1.0, tr->key_bits);
                if (!cl->stream || !(isfinite(tr->step) && tr->step > 0.0f) ||
                    tr->key_bits > SKP_MAX_KEY_BITS || !(reach * tr->step <= FLT_MAX) ||
                    (tr->flags &
                     ~(uint32_t)(SKP_TRACK_RELATIVE_TO_BIND | SKP_TRACK_FOUR_COMPONENTS)) ||
                    (tr->flags && tr->kind != SKP_TRACK_ROTATION) ||
                    ((uint32_t)tr->shifts >> (4 * comps)) != 0 ||
                    ((uint32_t)tr->key_shifts >> (4 * comps)) != 0) {
                    refuse(c, "%s: track %zu (joint '%s') has a lattice the pack cannot hold", what,
                           t, jn);
                    break;
                }
                continue;
            }
            if (!tr->values) {
                refuse(c, "%s: track %zu (joint '%s') has no values", what, t, jn);
                break;
            }
            size_t width = tr->kind == SKP_TRACK_ROTATION ? 4 : 3;
            size_t count = tr->encoding == SKP_TRACK_UNIFORM ? cl->frame_count : 1;
            size_t bad = first_non_finite(tr->values, width * count);
            if (bad < width * count) {
                refuse(c, "%s: track %zu (joint '%s') value %zu is not finite", what, t, jn,
                       bad / width);
                break;
            }
            if (tr->kind == SKP_TRACK_ROTATION) {
                for (size_t k = 0; k < count; ++k) {
                    if (!is_unit_quat(tr->values + k * 4)) {
                        refuse(c,
                               "%s: track %zu (joint '%s') rotation %zu is not a "
                               "unit quaternion",
                               what, t, jn, k);
                        break;
                    }
                }
            }
        }
    }
    if (total_tracks > SKP_MAX_TRACKS) {
        refuse_limit(c, 1, "%zu tracks in all clips, more than the pack limit of %u", total_tracks,
                     SKP_MAX_TRACKS);
    }
}

static void check_meta(skc_check *c, const skc_model *m)
{
    if (m->meta_count > SKP_MAX_META) {
        refuse_limit(c, 1, "%zu meta entries, more than the pack limit of %u", m->meta_count,
                     SKP_MAX_META);
        return;
    }
    for (size_t i = 0; i < m->meta_count; ++i) {
        char what[320];
        snprintf(what, sizeof(what), "meta %zu '%s'", i, nm(m->meta[i].key));
        check_string(c, what, m->meta[i].key);
        check_string(c, what, m->meta[i].value);
    }
}

int skc_validate(const skc_model *model, const char *file, skc_logger *log)
{
    skc_check check = {log, file, 1};
    check_joints(&check, model);
    if (model->joint_count == 0 || model->joint_count > SKP_MAX_JOINTS) {
        /* Every joint index elsewhere would be reported as out of range too. */
        return -1;
    }
    check_meshes(&check, model);
    check_materials(&check, model);
    check_textures(&check, model);
    check_clips(&check, model);
    check_meta(&check, model);
    return check.ok ? 0 : -1;
}
