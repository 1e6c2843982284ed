/*
 * skc_anim_stream.c - a compressed clip as the pack stores it
 * (skc_anim_internal.h): its track records, and its stream laid out as
 * formats/pack.md says (segment offsets, key rows, segment headers by
 * track, data blocks by segment).
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_anim_internal.h"

#include <stdlib.h>
#include <string.h>

/* ---- the stream --------------------------------------------------------------- */

typedef struct bitw {
    uint8_t *p;
    uint64_t bit;
} bitw;

static void put_bits(bitw *w, uint64_t v, uint32_t n)
{
    for (uint32_t i = 0; i < n; ++i, ++w->bit) {
        if ((v >> i) & 1u)
            w->p[w->bit >> 3] |= (uint8_t)(1u << (w->bit & 7u));
    }
}

/* Replace the clip's tracks with what was chosen and lay out its stream. */
int skc_enc_clip_store(const skc_enc_clip *e, skc_clip *cl)
{
    size_t count = 0, quantized = 0;
    for (size_t i = 0; i < e->J * 3; ++i) {
        if (e->tracks[i].status != SKC_ENC_BIND)
            ++count;
        if (e->tracks[i].status == SKC_ENC_QUANT)
            ++quantized;
    }
    skc_track *tracks = calloc(count ? count : 1, sizeof(skc_track));
    if (!tracks)
        return -1;
    const uint32_t hb = SKP_SEGMENT_HEADER_BYTES(e->g);
    uint64_t row_bits = 0;
    size_t out = 0;
    for (size_t j = 0; j < e->J; ++j) {
        for (uint8_t kind = 1; kind <= 3; ++kind) {
            skc_enc_track *t = &e->tracks[j * 3 + kind - 1];
            const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
            if (t->status == SKC_ENC_BIND)
                continue;
            skc_track *o = &tracks[out++];
            o->joint = (uint16_t)j;
            o->kind = kind;
            if (t->status == SKC_ENC_CONST) {
                o->encoding = SKP_TRACK_CONSTANT;
                o->values = malloc(n * sizeof(float));
                if (o->values)
                    memcpy(o->values, t->value, n * sizeof(float));
            } else if (t->status == SKC_ENC_FLOAT) {
                o->encoding = SKP_TRACK_UNIFORM;
                o->values = malloc(e->F * n * sizeof(float));
                if (o->values) {
                    for (size_t f = 0; f < e->F; ++f)
                        memcpy(o->values + f * n, skc_enc_ref_slot(e, kind, f, j),
                               n * sizeof(float));
                }
            } else {
                o->encoding = SKP_TRACK_QUANTIZED;
                o->step = t->code.step;
                memcpy(o->base, t->code.base, sizeof(o->base));
                o->key_bits = t->code.key_bits;
                o->flags = t->code.flags;
                o->shifts = t->code.shifts;
                o->key_shifts = t->code.key_shifts;
                row_bits += t->code.key_row_bits;
            }
            if (o->encoding != SKP_TRACK_QUANTIZED && !o->values) {
                for (size_t i = 0; i < out; ++i)
                    free(tracks[i].values);
                free(tracks);
                return -1;
            }
        }
    }
    uint8_t *stream = NULL;
    size_t size = 0;
    if (quantized) {
        /* Sizes first: offsets table, key block, header block, data
         * blocks, tail. */
        const size_t N = e->N;
        const uint64_t key_bits = 32u * (uint64_t)N + (uint64_t)(N + 1) * row_bits;
        const uint64_t headers = (key_bits + 7) / 8;
        uint64_t at = headers + (uint64_t)quantized * N * hb;
        uint64_t *offsets = malloc((N ? N : 1) * sizeof(uint64_t));
        if (!offsets) {
            for (size_t i = 0; i < out; ++i)
                free(tracks[i].values);
            free(tracks);
            return -1;
        }
        for (size_t s = 0; s < N; ++s) {
            uint64_t data = 0;
            offsets[s] = at;
            for (size_t i = 0; i < e->J * 3; ++i) {
                if (e->tracks[i].status == SKC_ENC_QUANT)
                    data += e->tracks[i].code.segs[s].bits;
            }
            at += (data + 7) / 8;
        }
        size = (size_t)at + SKP_STREAM_TAIL;
        stream = calloc(1, size);
        if (!stream) {
            free(offsets);
            for (size_t i = 0; i < out; ++i)
                free(tracks[i].values);
            free(tracks);
            return -1;
        }
        bitw w = {stream, 0};
        for (size_t s = 0; s < N; ++s)
            put_bits(&w, offsets[s], 32);
        for (size_t k = 0; k <= N; ++k) {
            for (size_t i = 0; i < e->J * 3; ++i) {
                const skc_enc_track *t = &e->tracks[i];
                if (t->status != SKC_ENC_QUANT)
                    continue;
                for (uint32_t c = 0; c < t->code.comps; ++c)
                    put_bits(&w, (uint64_t)t->code.keys[(size_t)t->code.comps * k + c],
                             t->code.key_bits_of[c]);
            }
        }
        for (size_t s = 0; s < N; ++s) {
            size_t slot = 0;
            w.bit = 8u * offsets[s];
            for (size_t i = 0; i < e->J * 3; ++i) {
                const skc_enc_track *t = &e->tracks[i];
                if (t->status != SKC_ENC_QUANT)
                    continue;
                const skc_enc_seg *sg = &t->code.segs[s];
                const uint64_t hat = headers + ((uint64_t)slot++ * N + s) * hb;
                uint64_t H = sg->keys;
                if (sg->keys) {
                    H |= (uint64_t)sg->width[0] << 1;
                    H |= (uint64_t)sg->mask << 6;
                } else {
                    for (uint32_t d = 1; d <= e->g; ++d)
                        H |= (uint64_t)sg->width[d] << (1 + 5 * (d - 1));
                }
                for (uint32_t b = 0; b < hb; ++b)
                    stream[hat + b] = (uint8_t)(H >> (8 * b));
                for (size_t r = 0; r < sg->res_count; ++r) {
                    const uint8_t rw = sg->res_width[r];
                    if (rw)
                        put_bits(&w, (uint64_t)((int64_t)sg->res[r] + ((int64_t)1 << (rw - 1))),
                                 rw);
                }
            }
        }
        free(offsets);
    }
    for (size_t i = 0; i < cl->track_count; ++i)
        free(cl->tracks[i].values);
    free(cl->tracks);
    free(cl->stream);
    cl->tracks = tracks;
    cl->track_count = out;
    cl->stream = stream;
    cl->stream_size = size;
    cl->segment_log2 = quantized ? (uint8_t)e->g : 0;
    cl->flags &= ~(uint32_t)SKP_CLIP_SHORT_END;
    if (quantized && e->short_end)
        cl->flags |= SKP_CLIP_SHORT_END;
    cl->max_error = (float)e->err;
    return 0;
}
