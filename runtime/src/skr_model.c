/* skr_model.c - local transforms to model-space matrices.
 *
 * Joints are in topological order, so one forward pass suffices: a parent's
 * model matrix is final before any child reads it. */
#include "skr_math.h"

#include <string.h>

skr_result skr_model_job_validate(const skr_model_job *job)
{
    uint32_t i;

    if (!job || !job->pack || !job->local || !job->output)
        return SKR_ERR_INVALID_ARGUMENT;
    if (job->local_count < job->pack->joint_count || job->output_count < job->pack->joint_count)
        return SKR_ERR_INVALID_ARGUMENT;
    if (job->pack->joint_count > 0 && !job->pack->joints)
        return SKR_ERR_INVALID_ARGUMENT;
    /* A loaded pack always passes; a hand-made one could otherwise make the
     * job read a matrix before it is written. */
    for (i = 0; i < job->pack->joint_count; ++i) {
        const int32_t parent = job->pack->joints[i].parent;
        if (parent < -1 || parent >= (int32_t)i)
            return SKR_ERR_INVALID_ARGUMENT;
    }
    return SKR_OK;
}

skr_result skr_model_job_run(const skr_model_job *job)
{
    const skr_result r = skr_model_job_validate(job);
    uint32_t i;

    if (r != SKR_OK)
        return r;
    for (i = 0; i < job->pack->joint_count; ++i) {
        const int32_t parent = job->pack->joints[i].parent;
        float *out = job->output + 16 * (size_t)i;
        float local[16];

        skr_mat4_from_transform(local, &job->local[i]);
        if (parent < 0)
            memcpy(out, local, sizeof local);
        else
            skr_mat4_mul(out, job->output + 16 * (size_t)parent, local);
    }
    return SKR_OK;
}
