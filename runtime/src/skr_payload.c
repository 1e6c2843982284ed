/* skr_payload.c - checked access to one decoded payload: records, blobs,
 * strings and the value rules every section shares. */
#include "skr_pack_internal.h"

#include <math.h>

skr_result skr_fail(const skr_ctx *ctx, skr_result result, uint32_t tag, uint64_t offset)
{
    if (ctx->report) {
        ctx->report->section_tag = tag;
        ctx->report->offset = offset;
        ctx->report->file_major = ctx->file_major;
        ctx->report->file_minor = ctx->file_minor;
    }
    return result;
}

skr_result skr_payload_fail(const skr_ctx *ctx, skr_result result, const skr_payload *p,
                            uint64_t at)
{
    return skr_fail(ctx, result, p->tag, p->file_offset + (p->raw ? at : 0));
}

uint64_t skr_record_at(const skr_payload *p, uint32_t i)
{
    return sizeof(skp_payload_header) + (uint64_t)i * p->record_size;
}

uint64_t skr_aux_record_at(const skr_payload *p, uint32_t i)
{
    return sizeof(skp_payload_header) + (uint64_t)p->count * p->record_size +
           (uint64_t)i * p->aux_record_size;
}

/* Locates a blob of bytes at payload offset offset; field_at is where the
 * reference was read, for the report. */
skr_result skr_blob(const skr_ctx *ctx, const skr_payload *p, uint32_t offset, uint64_t bytes,
                    uint64_t field_at, const void **out)
{
    if (offset % SKP_ALIGN != 0)
        return skr_payload_fail(ctx, SKR_ERR_CORRUPT_SECTION, p, field_at);
    if (offset < p->records_end || offset > p->size || bytes > p->size - offset)
        return skr_payload_fail(ctx, SKR_ERR_OUT_OF_RANGE, p, field_at);
    *out = p->data + offset;
    return SKR_OK;
}

skr_result skr_string(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *p,
                      uint32_t ref, uint64_t field_at, const char **out)
{
    if (ref >= strs->size)
        return skr_payload_fail(ctx, SKR_ERR_OUT_OF_RANGE, p, field_at);
    if (ref != 0 && strs->data[ref - 1] != 0)
        return skr_payload_fail(ctx, SKR_ERR_CORRUPT_SECTION, p, field_at);
    *out = (const char *)strs->data + ref;
    return SKR_OK;
}

int skr_finite_all(const float *v, uint64_t n)
{
    uint64_t i;

    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i]))
            return 0;
    }
    return 1;
}

int skr_unit_quat(const float q[4])
{
    const double len =
        sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    return fabs(len - 1.0) <= SKR_UNIT_TOLERANCE;
}
