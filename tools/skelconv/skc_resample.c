/*
 * skc_resample.c - source animations (keys at any times) -> clips sampled
 * at one uniform rate.
 *
 * Rate: desc->rate when given (0 < rate <= 1000), else derived per clip
 * from the source keys (skc_resample_default_rate, rule in
 * tools/skelconv/README.md). Frame count = ceil(duration * rate - 1e-9) + 1
 * and the effective sample rate is (frame_count - 1) / duration, so the
 * last sample lies exactly at the clip's end. Every channel's translation,
 * rotation and scale keys give one track; a track whose samples all equal
 * the first within 1e-7 is stored constant.
 */
#include "skc_pipeline.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skelpack.h"
#include "skr_math.h"

#define SKC_CONSTANT_EPSILON 1e-7f

/* The index of the first key with time >= t (count when none). */
static size_t lower_bound3(const skc_key3 *k, size_t n, double t)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (k[mid].time < t) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return lo;
}

static size_t lower_bound4(const skc_key4 *k, size_t n, double t)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (k[mid].time < t) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return lo;
}

void skc_sample_key3(const skc_key3 *keys, size_t count, double t, float out[3])
{
    size_t i = lower_bound3(keys, count, t);
    if (i == 0 || count == 1) {
        memcpy(out, keys[0].value, sizeof(float) * 3);
        return;
    }
    if (i == count) {
        memcpy(out, keys[count - 1].value, sizeof(float) * 3);
        return;
    }
    /* keys[i - 1].time < t <= keys[i].time */
    const skc_key3 *a = &keys[i - 1], *b = &keys[i];
    const double span = b->time - a->time;
    if (t >= b->time || !(span > 0.0)) {
        memcpy(out, b->value, sizeof(float) * 3);
        return;
    }
    const double f = (t - a->time) / span;
    for (int k = 0; k < 3; ++k) {
        out[k] = (float)((1.0 - f) * a->value[k] + f * b->value[k]);
    }
}

void skc_sample_key4(const skc_key4 *keys, size_t count, double t, float out[4])
{
    size_t i = lower_bound4(keys, count, t);
    if (i == 0 || count == 1) {
        memcpy(out, keys[0].value, sizeof(float) * 4);
        return;
    }
    if (i == count) {
        memcpy(out, keys[count - 1].value, sizeof(float) * 4);
        return;
    }
    const skc_key4 *a = &keys[i - 1], *b = &keys[i];
    const double span = b->time - a->time;
    if (t >= b->time || !(span > 0.0)) {
        memcpy(out, b->value, sizeof(float) * 4);
        return;
    }
    skr_quat_slerp(out, a->value, b->value, (float)((t - a->time) / span));
}

/* A key within SKC_GRID_FIT samples of a sample is on it (float32 key
 * times of a long clip are off by 1e-3 samples). */
#define SKC_GRID_FIT 0.01

/* ---- default rate -------------------------------------------------------- */

/* The k-th smallest of v[0..n) (Hoare's selection, O(n) on average; the
 * middle element as pivot, so sorted and constant runs stay linear). v is
 * reordered. A long clip has a hundred thousand gaps, and sorting them all
 * for one median was a tenth of a bake. */
static double select_kth(double *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        const double pivot = v[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (v[i] < pivot) {
                ++i;
            }
            while (v[j] > pivot) {
                --j;
            }
            if (i <= j) {
                const double t = v[i];
                v[i] = v[j];
                v[j] = t;
                ++i;
                if (j == 0) {
                    break;
                }
                --j;
            }
        }
        if (k <= j) {
            hi = j;
        } else if (k >= i) {
            lo = i;
        } else {
            break; /* v[k] equals the pivot */
        }
    }
    return v[k];
}

/* Append the positive gaps between consecutive key times; keys has stride
 * bytes between entries, each starting with its double time. */
static size_t add_gaps(const void *keys, size_t count, size_t stride, double *gaps, size_t n)
{
    for (size_t i = 1; i < count; ++i) {
        const double t0 = *(const double *)((const char *)keys + (i - 1) * stride);
        const double t1 = *(const double *)((const char *)keys + i * stride);
        if (t1 - t0 > 1e-9) {
            gaps[n++] = t1 - t0;
        }
    }
    return n;
}

/* Rates that source material is usually keyed at; a derived rate within 1%
 * of one of them is taken to be it (a BVH "Frame Time: 0.008333" is 120 Hz,
 * assimp's 14.9999 ticks per second is 15). */
static const double skc_common_rates[] = {10, 12, 15, 20,  24,  25,  30,  48,  50, 60,
                                          72, 90, 96, 100, 120, 144, 180, 200, 240};

/* The largest distance, in samples, of a key time of keys (stride bytes
 * apart, each starting with its double time) from the nearest sample
 * (per_second samples a second), or worst if larger; stops once past
 * limit, as the answer is then only "does not fit". */
static double keys_misfit(const void *keys, size_t count, size_t stride, double per_second,
                          double worst, double limit)
{
    for (size_t i = 0; i < count && worst <= limit; ++i) {
        const double at = *(const double *)((const char *)keys + i * stride) * per_second;
        worst = fmax(worst, fabs(at - nearbyint(at)));
    }
    return worst;
}

/* The same over every key of anim on intervals samples over its duration;
 * anything above limit only means "above limit". */
static double anim_misfit(const skc_anim *anim, double intervals, double limit)
{
    const double per_second = intervals / anim->duration;
    double worst = 0.0;
    for (size_t c = 0; c < anim->channel_count && worst <= limit; ++c) {
        const skc_channel *ch = &anim->channels[c];
        worst = keys_misfit(ch->translation, ch->translation_count, sizeof(skc_key3), per_second,
                            worst, limit);
        worst = keys_misfit(ch->rotation, ch->rotation_count, sizeof(skc_key4), per_second, worst,
                            limit);
        worst = keys_misfit(ch->scale, ch->scale_count, sizeof(skc_key3), per_second, worst, limit);
    }
    return worst;
}

/* Keys on a uniform grid that the median gap only approximates: a 37.5 Hz
 * glTF whose float32 key times make the median gap 0.02664 s gives 37.537
 * Hz, 1310 intervals over 34.88 s where the keys have 1308, so samples
 * drift up to half a frame from the keys and sharp motion loses its peaks
 * (the BrainStem sample, 9 degrees at its keys). When the clip's keys do
 * not already sit on the samples, the interval count within 0.5 % of the
 * rate's that puts every key within SKC_GRID_FIT of a sample is taken
 * instead (the one whose keys fit best); keys on no such grid keep the
 * rate. */
static double grid_rate(const skc_anim *anim, double rate)
{
    const double duration = anim->duration;
    if (!(duration > 0.0) || !isfinite(duration)) {
        return rate;
    }
    const double base = ceil(duration * rate - 1e-9);
    if (base < 1.0 || base > (double)SKP_MAX_FRAMES ||
        anim_misfit(anim, base, SKC_GRID_FIT) <= SKC_GRID_FIT) {
        return rate;
    }
    const double spread = fmax(2.0, ceil(base * 0.005));
    double best = 0.0, best_fit = SKC_GRID_FIT;
    for (double n = fmax(1.0, base - spread); n <= base + spread; n += 1.0) {
        /* Only a better fit than the best so far matters: stop past it. */
        const double fit = anim_misfit(anim, n, best_fit);
        const double r = n / duration;
        if (fit < best_fit && r >= SKC_MIN_DEFAULT_RATE * 0.995 && r <= SKC_MAX_DEFAULT_RATE) {
            best = n;
            best_fit = fit;
        }
    }
    return best > 0.0 ? best / duration : rate;
}

double skc_resample_default_rate(const skc_anim *anim)
{
    /* The median over every channel and kind together, not per channel:
     * run.fbx has a few stretches where assimp's FBX importer added keys
     * 0.1 tick apart, and those should not decide the rate of the clip. */
    size_t total = 0;
    for (size_t c = 0; c < anim->channel_count; ++c) {
        const skc_channel *ch = &anim->channels[c];
        total += ch->translation_count + ch->rotation_count + ch->scale_count;
    }
    double gap = 0.0;
    double *gaps = total > 1 ? malloc(total * sizeof(double)) : NULL;
    if (gaps) {
        size_t n = 0;
        for (size_t c = 0; c < anim->channel_count; ++c) {
            const skc_channel *ch = &anim->channels[c];
            n = add_gaps(ch->translation, ch->translation_count, sizeof(skc_key3), gaps, n);
            n = add_gaps(ch->rotation, ch->rotation_count, sizeof(skc_key4), gaps, n);
            n = add_gaps(ch->scale, ch->scale_count, sizeof(skc_key3), gaps, n);
        }
        if (n > 0) {
            gap = select_kth(gaps, n, (n - 1) / 2);
        }
        free(gaps);
    }
    if (gap <= 0.0) {
        return SKC_MIN_DEFAULT_RATE;
    }
    double rate = 1.0 / gap;
    int common = 0;
    for (size_t i = 0; i < sizeof(skc_common_rates) / sizeof(skc_common_rates[0]); ++i) {
        if (fabs(rate - skc_common_rates[i]) <= 0.01 * skc_common_rates[i]) {
            rate = skc_common_rates[i];
            common = 1;
            break;
        }
    }
    if (rate > SKC_MAX_DEFAULT_RATE) {
        return SKC_MAX_DEFAULT_RATE;
    }
    if (rate < SKC_MIN_DEFAULT_RATE) {
        /* Keys on a common rate's grid stay on samples at a whole multiple
         * of it; irregular sparse keys are not on any grid worth keeping. */
        rate = common ? rate * ceil(SKC_MIN_DEFAULT_RATE / rate - 1e-9) : SKC_MIN_DEFAULT_RATE;
    }
    return grid_rate(anim, rate);
}

/* ---- clips ------------------------------------------------------------------- */

static int joint_depth(const skc_model *model, uint32_t j)
{
    int depth = 0;
    for (int32_t p = model->joints[j].parent; p >= 0 && depth <= (int)model->joint_count;
         p = model->joints[p].parent) {
        ++depth;
    }
    return depth;
}

static int keys_move(const skc_key3 *k, size_t n)
{
    for (size_t i = 1; i < n; ++i) {
        for (int c = 0; c < 3; ++c) {
            if (fabsf(k[i].value[c] - k[0].value[c]) > SKC_CONSTANT_EPSILON) {
                return 1;
            }
        }
    }
    return 0;
}

/* Root motion belongs to one joint for the whole model: the topmost (least
 * deep, then lowest index) joint whose translation keys move in any clip.
 * -1 when no translation moves anywhere. */
static int32_t model_root_joint(const skc_model *model)
{
    int32_t best = -1;
    int best_depth = 0;
    for (size_t a = 0; a < model->anim_count; ++a) {
        const skc_anim *an = &model->anims[a];
        for (size_t c = 0; c < an->channel_count; ++c) {
            const skc_channel *ch = &an->channels[c];
            if (ch->joint >= model->joint_count ||
                !keys_move(ch->translation, ch->translation_count)) {
                continue;
            }
            const int depth = joint_depth(model, ch->joint);
            if (best < 0 || depth < best_depth ||
                (depth == best_depth && (int32_t)ch->joint < best)) {
                best = (int32_t)ch->joint;
                best_depth = depth;
            }
        }
    }
    return best;
}

static int track_constant(const float *v, uint32_t frames, int width)
{
    for (uint32_t f = 1; f < frames; ++f) {
        for (int k = 0; k < width; ++k) {
            if (fabsf(v[f * (uint32_t)width + (uint32_t)k] - v[k]) > SKC_CONSTANT_EPSILON) {
                return 0;
            }
        }
    }
    return 1;
}

static void clip_free(skc_clip *c)
{
    free(c->name);
    for (size_t i = 0; i < c->track_count; ++i) {
        free(c->tracks[i].values);
    }
    free(c->tracks);
    memset(c, 0, sizeof(*c));
}

/* One track, sampled at the clip's times; 0, or -1 when out of memory. */
static int make_track(skc_track *tr, const skc_channel *ch, uint8_t kind, uint32_t frames,
                      double duration)
{
    const int width = kind == SKP_TRACK_ROTATION ? 4 : 3;
    float *v = malloc((size_t)frames * (size_t)width * sizeof(float));
    if (!v) {
        return -1;
    }
    for (uint32_t f = 0; f < frames; ++f) {
        /* i * duration / (n - 1) puts the last sample exactly at duration. */
        const double t = frames > 1 ? duration * (double)f / (double)(frames - 1) : 0.0;
        float *o = &v[f * (uint32_t)width];
        if (kind == SKP_TRACK_TRANSLATION) {
            skc_sample_key3(ch->translation, ch->translation_count, t, o);
        } else if (kind == SKP_TRACK_SCALE) {
            skc_sample_key3(ch->scale, ch->scale_count, t, o);
        } else {
            skc_sample_key4(ch->rotation, ch->rotation_count, t, o);
            /* Keep neighbouring samples in one hemisphere, so whatever
             * interpolates between them takes the short way. */
            if (f > 0 && skr_quat_dot(o, o - 4) < 0.0f) {
                for (int k = 0; k < 4; ++k) {
                    o[k] = -o[k];
                }
            }
        }
    }
    tr->joint = (uint16_t)ch->joint;
    tr->kind = kind;
    if (track_constant(v, frames, width)) {
        tr->encoding = SKP_TRACK_CONSTANT;
        float *one = realloc(v, (size_t)width * sizeof(float));
        tr->values = one ? one : v;
    } else {
        tr->encoding = SKP_TRACK_UNIFORM;
        tr->values = v;
    }
    return 0;
}

static int resample_anim(const skc_model *model, const skc_anim *a, double wanted,
                         int32_t model_root, skc_clip *clip, const char *file, skc_logger *log)
{
    const double rate = wanted > 0.0 ? wanted : skc_resample_default_rate(a);
    const double duration = a->duration > 0.0 && isfinite(a->duration) ? a->duration : 0.0;
    uint32_t frames = 1;
    if (duration > 0.0) {
        const double n = ceil(duration * rate - 1e-9) + 1.0;
        if (n > (double)SKP_MAX_FRAMES) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_TOO_MANY_FRAMES, file,
                    "animation '%s': %.3f s at %g Hz needs %.0f frames; a clip holds at most "
                    "%u (pass a lower --rate)",
                    a->name, duration, rate, n, SKP_MAX_FRAMES);
            return -1;
        }
        frames = (uint32_t)n;
    }
    clip->name = skc_strdup(a->name ? a->name : "");
    clip->duration = (float)duration;
    clip->frame_count = frames;
    clip->sample_rate = frames > 1 ? (float)((double)(frames - 1) / duration) : (float)rate;
    clip->flags = SKP_CLIP_LOOP;
    clip->root_joint = SKP_NONE;
    const size_t most = a->channel_count * 3;
    clip->tracks = calloc(most ? most : 1, sizeof(*clip->tracks));
    if (!clip->name || !clip->tracks) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        return -1;
    }

    /* Channels in joint order (a stable insertion sort on indices), so
     * tracks come out sorted by joint, then kind. */
    size_t *order = malloc((a->channel_count ? a->channel_count : 1) * sizeof(size_t));
    if (!order) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        return -1;
    }
    for (size_t i = 0; i < a->channel_count; ++i) {
        size_t j = i;
        while (j > 0 && a->channels[order[j - 1]].joint > a->channels[i].joint) {
            order[j] = order[j - 1];
            --j;
        }
        order[j] = i;
    }

    int best_depth = -1;
    for (size_t oi = 0; oi < a->channel_count; ++oi) {
        const skc_channel *ch = &a->channels[order[oi]];
        if (ch->joint >= model->joint_count || ch->joint > 0xFFFFu) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_CHANNEL_WITHOUT_NODE, file,
                    "animation '%s': channel names joint %u of %zu", a->name, ch->joint,
                    model->joint_count);
            free(order);
            return -1;
        }
        if (oi > 0 && a->channels[order[oi - 1]].joint == ch->joint) {
            skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_DUPLICATE_CHANNEL, file,
                    "animation '%s': joint '%s' has more than one channel; the first is used",
                    a->name, model->joints[ch->joint].name);
            continue;
        }
        const size_t counts[3] = {ch->translation_count, ch->rotation_count, ch->scale_count};
        const uint8_t kinds[3] = {SKP_TRACK_TRANSLATION, SKP_TRACK_ROTATION, SKP_TRACK_SCALE};
        for (int k = 0; k < 3; ++k) {
            if (counts[k] == 0) {
                continue;
            }
            skc_track *tr = &clip->tracks[clip->track_count];
            if (make_track(tr, ch, kinds[k], frames, duration) != 0) {
                skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
                free(order);
                return -1;
            }
            clip->track_count++;
            if (kinds[k] == SKP_TRACK_TRANSLATION && clip->root_joint != (uint32_t)model_root) {
                /* The model's root-motion joint when this clip moves it;
                 * otherwise the topmost joint with a translation here. */
                const int depth = joint_depth(model, ch->joint);
                if ((int32_t)ch->joint == model_root || best_depth < 0 || depth < best_depth) {
                    best_depth = depth;
                    clip->root_joint = ch->joint;
                }
            }
        }
    }
    free(order);
    return 0;
}

int skc_resample(skc_model *model, const skc_resample_desc *desc, const char *file, skc_logger *log)
{
    if (!model) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, file, "skc_resample: model is required");
        return -1;
    }
    const double rate = desc ? desc->rate : 0.0;
    if (rate != 0.0 && !(rate > 0.0 && rate <= SKC_MAX_RATE)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_RATE, file,
                "sample rate %g is out of range: it must be above 0 and at most %g Hz", rate,
                SKC_MAX_RATE);
        return -1;
    }
    if (model->anim_count > SKP_MAX_CLIPS) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_LIMIT_EXCEEDED, file,
                "%zu animations; a pack holds at most %u clips", model->anim_count, SKP_MAX_CLIPS);
        return -1;
    }
    for (size_t i = 0; i < model->clip_count; ++i) {
        clip_free(&model->clips[i]);
    }
    free(model->clips);
    model->clips = NULL;
    model->clip_count = 0;
    if (model->anim_count == 0) {
        return 0;
    }
    skc_clip *clips = calloc(model->anim_count, sizeof(*clips));
    if (!clips) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        return -1;
    }
    const int32_t model_root = model_root_joint(model);
    for (size_t i = 0; i < model->anim_count; ++i) {
        if (resample_anim(model, &model->anims[i], rate, model_root, &clips[i], file, log) != 0) {
            for (size_t k = 0; k <= i; ++k) {
                clip_free(&clips[k]);
            }
            free(clips);
            return -1;
        }
    }
    model->clips = clips;
    model->clip_count = model->anim_count;
    return 0;
}
