/* skr_zstd.c - the runtime's one use of zstd: checking a section's frame
 * before anything is allocated, and decoding it.
 *
 * Decoding uses one context for all of a pack's sections, made at the first
 * compressed one (a context is about 100 KB to set up; one per section, as
 * ZSTD_decompress() makes, was a third of a small pack's load time). zstd
 * allocates it with malloc: routing it through the pack's allocator
 * (ZSTD_createDCtx_advanced, which Debian's libzstd exports) would break the
 * promise that a loaded pack is exactly one allocation from it. */
#include "skr_pack_internal.h"

#include <zstd.h>

/* The most bytes one zstd frame can decode to, read from its block headers
 * (RFC 8878, section 3.1.1): a raw or RLE block gives exactly its size, a
 * compressed block at most the block maximum, min(window, 128 KiB). A frame
 * header may claim any content size, so without this bound a file of a few
 * hundred bytes could make the reader allocate gigabytes before decoding
 * fails. The frame's structure was already checked by
 * ZSTD_findFrameCompressedSize(); anything unexpected gives 0, which no
 * non-empty payload passes. */
static uint64_t skr_zstd_bound(const uint8_t *p, uint64_t size)
{
    static const uint8_t dict_bytes[4] = {0, 1, 2, 4};
    static const uint8_t fcs_bytes[4] = {0, 2, 4, 8};
    uint64_t at = 5, window = 0, block_max, total = 0;
    uint8_t fhd;
    unsigned single, fcs_len, i;

    if (size < 5)
        return 0;
    fhd = p[4];
    single = (fhd >> 5) & 1u;
    fcs_len = fcs_bytes[fhd >> 6];
    if (single && fcs_len == 0)
        fcs_len = 1;
    if (!single) {
        const uint8_t wd = p[at++];
        const uint64_t base = (uint64_t)1 << (10 + (wd >> 3));
        window = base + (base / 8) * (wd & 7u);
    }
    at += dict_bytes[fhd & 3u];
    if (at + fcs_len > size)
        return 0;
    if (single) {
        uint64_t fcs = 0;
        for (i = 0; i < fcs_len; ++i)
            fcs |= (uint64_t)p[at + i] << (8 * i);
        window = fcs_len == 2 ? fcs + 256 : fcs;
    }
    at += fcs_len;
    block_max = window < ((uint64_t)128 << 10) ? window : ((uint64_t)128 << 10);
    for (;;) {
        uint32_t header, type, block_size;

        if (at + 3 > size)
            return 0;
        header = (uint32_t)p[at] | ((uint32_t)p[at + 1] << 8) | ((uint32_t)p[at + 2] << 16);
        at += 3;
        type = (header >> 1) & 3u;
        block_size = header >> 3;
        if (type == 0) {
            total += block_size;
            at += block_size;
        } else if (type == 1) {
            total += block_size;
            at += 1;
        } else if (type == 2) {
            total += block_max;
            at += block_size;
        } else {
            return 0;
        }
        if (header & 1u)
            return total;
    }
}

int skr_zstd_frame_ok(const uint8_t *stored, uint64_t stored_size, uint64_t raw_size)
{
    const unsigned long long content = ZSTD_getFrameContentSize(stored, (size_t)stored_size);
    const size_t frame = ZSTD_findFrameCompressedSize(stored, (size_t)stored_size);

    return !(content == ZSTD_CONTENTSIZE_ERROR ||
             (content != ZSTD_CONTENTSIZE_UNKNOWN && content != raw_size) || ZSTD_isError(frame) ||
             frame != stored_size || raw_size > skr_zstd_bound(stored, stored_size));
}

skr_result skr_zstd_decode(skr_zstd_decoder *d, void *dst, uint64_t raw_size, const void *src,
                           uint64_t stored_size)
{
    size_t got;

    if (!d->dctx) {
        d->dctx = ZSTD_createDCtx();
        if (!d->dctx)
            return SKR_ERR_OUT_OF_MEMORY;
    }
    got =
        ZSTD_decompressDCtx((ZSTD_DCtx *)d->dctx, dst, (size_t)raw_size, src, (size_t)stored_size);
    if (ZSTD_isError(got) || got != raw_size)
        return SKR_ERR_DECOMPRESS;
    return SKR_OK;
}

void skr_zstd_decoder_free(skr_zstd_decoder *d)
{
    ZSTD_freeDCtx((ZSTD_DCtx *)d->dctx);
    d->dctx = NULL;
}
