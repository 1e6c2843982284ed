/* skr_blend.c - weighted blending of local poses (skr_blend_job). */
#include "skr_pose.h"

#include <math.h>

static int weight_ok(float w)
{
    return isfinite(w) && w >= 0.0f;
}

skr_result skr_blend_job_validate(const skr_blend_job *job)
{
    if (!job || !job->layers || job->layer_count == 0 || !job->rest_pose || !job->output ||
        job->joint_count == 0 || !weight_ok(job->threshold))
        return SKR_ERR_INVALID_ARGUMENT;
    for (uint32_t i = 0; i < job->layer_count; ++i) {
        const skr_blend_layer *layer = &job->layers[i];
        if (!layer->pose || !weight_ok(layer->weight))
            return SKR_ERR_INVALID_ARGUMENT;
        if (layer->joint_weights) {
            for (uint32_t j = 0; j < job->joint_count; ++j)
                if (!weight_ok(layer->joint_weights[j]))
                    return SKR_ERR_INVALID_ARGUMENT;
        }
    }
    return SKR_OK;
}

/* Running weighted sums for one joint. */
typedef struct blend_acc {
    float t[3], q[4], s[3];
    const float *ref; /* reference rotation for the hemisphere test */
} blend_acc;

static void acc_add(blend_acc *acc, const skr_transform *x, float w)
{
    const float *q = x->rotation;
    if (!acc->ref)
        acc->ref = q;
    const float *r = acc->ref;
    /* q and -q are the same rotation; take the one nearer the reference so
     * the sum follows the shortest arc. */
    float dot = q[0] * r[0] + q[1] * r[1] + q[2] * r[2] + q[3] * r[3];
    float wq = dot < 0.0f ? -w : w;
    for (int k = 0; k < 3; ++k) {
        acc->t[k] += w * x->translation[k];
        acc->s[k] += w * x->scale[k];
    }
    for (int k = 0; k < 4; ++k)
        acc->q[k] += wq * q[k];
}

skr_result skr_blend_job_run(const skr_blend_job *job)
{
    skr_result r = skr_blend_job_validate(job);
    if (r != SKR_OK)
        return r;

    for (uint32_t j = 0; j < job->joint_count; ++j) {
        float total = 0.0f;
        for (uint32_t i = 0; i < job->layer_count; ++i) {
            const skr_blend_layer *layer = &job->layers[i];
            total += layer->weight * (layer->joint_weights ? layer->joint_weights[j] : 1.0f);
        }
        float rest_weight = total < job->threshold ? job->threshold - total : 0.0f;
        float sum = total + rest_weight;

        skr_transform out;
        if (!(sum > 0.0f) || !isfinite(sum)) {
            /* No layer contributes (or the weights overflowed): the rest
             * pose is the only sensible answer. */
            out = job->rest_pose[j];
        } else {
            blend_acc acc = {{0}, {0}, {0}, NULL};
            /* Dividing each weight (<= sum) by sum stays finite even for
             * denormal totals, where 1 / sum would not. */
            for (uint32_t i = 0; i < job->layer_count; ++i) {
                const skr_blend_layer *layer = &job->layers[i];
                float w = layer->weight * (layer->joint_weights ? layer->joint_weights[j] : 1.0f);
                if (w > 0.0f)
                    acc_add(&acc, &layer->pose[j], w / sum);
            }
            if (rest_weight > 0.0f)
                acc_add(&acc, &job->rest_pose[j], rest_weight / sum);

            float len2 = acc.q[0] * acc.q[0] + acc.q[1] * acc.q[1] + acc.q[2] * acc.q[2] +
                         acc.q[3] * acc.q[3];
            for (int k = 0; k < 3; ++k) {
                out.translation[k] = acc.t[k];
                out.scale[k] = acc.s[k];
            }
            if (len2 > 1e-20f && isfinite(len2)) {
                float inv = 1.0f / sqrtf(len2);
                for (int k = 0; k < 4; ++k)
                    out.rotation[k] = acc.q[k] * inv;
            } else {
                /* sum > 0 means some weight was added, so ref is set; the
                 * rest pose is the fallback should that ever not hold. */
                const float *ref = acc.ref ? acc.ref : job->rest_pose[j].rotation;
                for (int k = 0; k < 4; ++k)
                    out.rotation[k] = ref[k];
            }
        }
        job->output[j] = out;
    }
    return SKR_OK;
}
