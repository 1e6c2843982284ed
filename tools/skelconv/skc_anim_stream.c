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

/* Format 2.2's closing widths (clip flag bit 2): for each quantized track,
 * the width of the residuals of key N from key 0 when they take fewer bits
 * than the key's indices, else 0 (the key in full). Returns the bits key
 * row N then saves (the closing widths' own bytes not counted); closing[]
 * has one entry per quantized track. */
static uint64_t closing_widths(const skc_enc_clip *e, uint8_t *closing)
{
    uint64_t saved = 0;
    size_t slot = 0;
    for (size_t i = 0; i < e->J * 3; ++i) {
        const skc_enc_track *t = &e->tracks[i];
        if (t->status != SKC_ENC_QUANT)
            continue;
        const uint32_t C = t->code.comps;
        uint32_t v = 1, coded = 0;
        for (uint32_t c = 0; c < C; ++c) {
            const int64_t d = (int64_t)t->code.keys[(size_t)C * e->N + c] - t->code.keys[c];
            const uint32_t w = skc_enc_residual_width(d, d);
            v = w > v ? w : v;
            coded += t->code.key_bits_of[c] > 0; /* the others have no residual */
        }
        closing[slot] = 0;
        if (v <= SKP_MAX_RESIDUAL_BITS && (uint64_t)v * coded < t->code.key_row_bits) {
            closing[slot] = (uint8_t)v;
            saved += t->code.key_row_bits - (uint64_t)v * coded;
        }
        ++slot;
    }
    return saved;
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
    uint8_t *closing = calloc(quantized ? quantized : 1, 1);
    int use_closing = 0;
    if (!closing) {
        for (size_t i = 0; i < out; ++i)
            free(tracks[i].values);
        free(tracks);
        return -1;
    }
    /* Key row N with closing widths takes what they save less; they pay
     * when that passes their own bytes. */
    const uint64_t saved = quantized && e->N > 0 ? closing_widths(e, closing) : 0;
    use_closing = saved > 8u * SKP_CLOSING_WIDTHS_BYTES((uint64_t)quantized);
    if (quantized) {
        /* Sizes first: offsets table, closing widths, key block, header
         * block, data blocks, tail. */
        const size_t N = e->N;
        const uint64_t z = use_closing ? SKP_CLOSING_WIDTHS_BYTES((uint64_t)quantized) : 0;
        const uint64_t last_row = row_bits - (use_closing ? saved : 0);
        size_t slot = 0;
        const uint64_t key_bits = 32u * (uint64_t)N + 8u * z + (uint64_t)N * row_bits + last_row;
        const uint64_t headers = (key_bits + 7) / 8;
        uint64_t at = headers + (uint64_t)quantized * N * hb;
        uint64_t *offsets = malloc((N ? N : 1) * sizeof(uint64_t));
        if (!offsets) {
            for (size_t i = 0; i < out; ++i)
                free(tracks[i].values);
            free(tracks);
            free(closing);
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
            free(closing);
            return -1;
        }
        bitw w = {stream, 0};
        for (size_t s = 0; s < N; ++s)
            put_bits(&w, offsets[s], 32);
        if (use_closing)
            memcpy(stream + 4 * N, closing, quantized);
        w.bit += 8u * z;
        for (size_t k = 0; k <= N; ++k) {
            slot = 0;
            for (size_t i = 0; i < e->J * 3; ++i) {
                const skc_enc_track *t = &e->tracks[i];
                if (t->status != SKC_ENC_QUANT)
                    continue;
                const uint32_t C = t->code.comps;
                const uint8_t v = k == N && use_closing ? closing[slot] : 0;
                ++slot;
                for (uint32_t c = 0; c < C; ++c) {
                    if (v && !t->code.key_bits_of[c])
                        continue; /* a component with no key bits has no residual */
                    if (v)
                        put_bits(&w,
                                 (uint64_t)((int64_t)t->code.keys[(size_t)C * k + c] -
                                            t->code.keys[c] + ((int64_t)1 << (v - 1))),
                                 v);
                    else
                        put_bits(&w, (uint64_t)t->code.keys[(size_t)C * k + c],
                                 t->code.key_bits_of[c]);
                }
            }
        }
        for (size_t s = 0; s < N; ++s) {
            slot = 0;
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
    free(closing);
    for (size_t i = 0; i < cl->track_count; ++i)
        free(cl->tracks[i].values);
    free(cl->tracks);
    free(cl->stream);
    cl->tracks = tracks;
    cl->track_count = out;
    cl->stream = stream;
    cl->stream_size = size;
    cl->segment_log2 = quantized ? (uint8_t)e->g : 0;
    cl->flags &= ~(uint32_t)(SKP_CLIP_SHORT_END | SKP_CLIP_CLOSING_KEY);
    if (quantized && e->short_end)
        cl->flags |= SKP_CLIP_SHORT_END;
    if (quantized && use_closing)
        cl->flags |= SKP_CLIP_CLOSING_KEY;
    cl->max_error = (float)e->err;
    return 0;
}
