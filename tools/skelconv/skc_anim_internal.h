/*
 * skc_anim_internal.h - what the clip codec's files share and nobody else
 * needs: one clip's coding state (skc_anim_encode.c, which searches each
 * track's lattice and the error budget), coding one track on its lattice
 * (skc_anim_track.c) and laying out the clip's stream (skc_anim_stream.c).
 */
#ifndef SKC_ANIM_INTERNAL_H
#define SKC_ANIM_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "skc_anim_error.h"
#include "skc_model.h"
#include "skelpack.h"

typedef struct skc_enc_seg {
    uint8_t keys;     /* mode */
    uint8_t width[6]; /* levels: width[d]; keys: width[0] */
    uint32_t mask;    /* keys: bit j - 1 for frame j */
    size_t res_count; /* residuals, C per node or key, in data order */
    int32_t *res;
    uint8_t *res_width;
    uint64_t bits; /* data bits */
} skc_enc_seg;

typedef struct skc_enc_code {
    float step;
    double delta; /* the tolerance per component it was coded with */
    int32_t base[4];
    uint8_t key_bits, flags;
    uint16_t shifts;     /* residual width shifts (SKP_TRACK_SHIFT) */
    uint16_t key_shifts; /* key width shifts: component k's indices take key_bits_of[k] bits */
    uint8_t key_bits_of[4];
    uint32_t key_row_bits; /* the sum of key_bits_of */
    uint32_t comps;        /* C: 3, or 4 for SKP_TRACK_FOUR_COMPONENTS */
    int64_t *keys;         /* (N + 1) * C */
    skc_enc_seg *segs;     /* N */
    /* Every segment's residuals and widths (segs[s].res and .res_width
     * point into these): N + 1 slots of 4 S, one spare for the mode not
     * chosen. */
    int32_t *res_pool;
    uint8_t *width_pool;
    uint64_t bits; /* total, keys and headers included */
} skc_enc_code;

typedef enum skc_enc_status {
    SKC_ENC_BIND,
    SKC_ENC_CONST,
    SKC_ENC_QUANT,
    SKC_ENC_FLOAT
} skc_enc_status;

/* Where a joint's error is measured: at its own virtual vertices (the
 * metric), or there and at the points its reach carries its errors to (the
 * search's share of a joint: pt_start, pt_q). */
typedef enum skc_enc_measure { SKC_ENC_AT_SHELL, SKC_ENC_AT_REACH } skc_enc_measure;

typedef struct skc_enc_track {
    uint16_t joint;
    uint8_t kind;
    skc_enc_status status;
    int present;       /* the clip has this track */
    float value[4];    /* constant */
    skc_enc_code code; /* quantized */
} skc_enc_track;

typedef struct skc_enc_clip {
    const skc_model *model;
    const skc_clip *clip;
    size_t F, J, N;
    uint32_t g, S;
    double eps, shell, tighten;
    int32_t *parents;
    /* Local transforms [f * J + j]: reference and lossy. */
    float (*rt)[3], (*rr)[4], (*rs)[3];
    float (*lt)[3], (*lr)[4], (*ls)[3];
    skc_xform *ref, *lossy; /* model transforms [f * J + j] */
    /* The virtual vertices' offsets along each ref transform's axes
     * (skc_vertex_offsets) at the shell. */
    double (*o_shell)[3];
    /* reach: how far out a joint's errors carry, as one distance (the
     * search's first guess); share: its part of the budget. */
    double *reach, *share;
    /* The reach measure's points (reach_points): joint j's are pt_q[f * P
     * + k] for k in pt_start[j] .. pt_start[j + 1], in its reference frame. */
    size_t *pt_start, P;
    double (*pt_q)[3];
    skc_enc_track *tracks; /* 3 per joint: [j * 3 + kind - 1] */
    int failed;            /* out of memory */
    /* Scratch for one track: F padded frames. */
    size_t pad;
    uint32_t C;      /* components of the track being coded */
    double (*x)[4];  /* values to code, padded */
    int64_t (*n)[4]; /* their lattice indices */
    int64_t (*rec)[4];
    float (*samples)[4];      /* decoded samples of real frames */
    float (*best_samples)[4]; /* the search's: those of the best code so far */
    /* Scratch for the refinement: a joint's subtree, the lossy model
     * transforms and a track's locals as they were before a trial. */
    uint32_t *sub;
    uint8_t *in_sub;
    skc_xform *saved;
    float (*saved_local)[4];
    /* Per joint: the frame of its largest error at the shell, and scratch
     * for a subtree's new ones and for a path down the hierarchy. */
    uint32_t *worst_f, *new_worst_f, *path;
    /* Compensation: a joint that moves (moves[j]: it turns further than
     * twice the tolerance's angle at the shell) codes the local rotation
     * that turns it as the reference does under its parent's lossy model
     * transform (tq: the joint being coded, F frames), so that a parent's
     * rotation error does not turn its children. */
    float (*tq)[4];
    uint8_t *moves;
    skc_xform *mid; /* 2 J: reference and lossy model transforms between two samples */
    double err;     /* final metric */
    int short_end;  /* the last segment ends at the last frame (SKP_CLIP_SHORT_END) */
} skc_enc_clip;

/* L, the real intervals of segment s. */
static inline uint32_t skc_enc_seg_length(const skc_enc_clip *e, size_t s)
{
    const size_t left = e->F - 1 - s * e->S;
    return (uint32_t)(left < e->S ? left : e->S);
}

/* Segment s's end: frame S, or frame L where the clip's last segment ends
 * at its last frame (which is then key N). */
static inline uint32_t skc_enc_seg_end(const skc_enc_clip *e, size_t s)
{
    return e->short_end && s + 1 == e->N ? skc_enc_seg_length(e, s) : e->S;
}

/* The nodes of level d in segment s that are stored: those before the
 * segment's end, and of them those a real frame needs (formats/pack.md). */
static inline uint32_t skc_enc_level_count(const skc_enc_clip *e, size_t s, uint32_t d)
{
    const uint32_t L = skc_enc_seg_length(e, s), h = e->S >> d;
    if (skc_enc_seg_end(e, s) < e->S)
        return L > h ? (L - h - 1) / (2 * h) + 1 : 0;
    return (L + 2 * h - 1) / (2 * h);
}

/* The reference value of (joint j, kind) at frame f. */
static inline const float *skc_enc_ref_slot(const skc_enc_clip *e, uint8_t kind, size_t f, size_t j)
{
    const size_t i = f * e->J + j;
    return kind == SKP_TRACK_TRANSLATION ? e->rt[i]
           : kind == SKP_TRACK_ROTATION  ? e->rr[i]
                                         : e->rs[i];
}

/* Releases what c holds and zeroes it. */
void skc_enc_code_free(skc_enc_code *c);

/* Codes e->x (e->F frames, padded to e->pad with the last one; e->C
 * components) on a lattice for tolerance delta per component: fills c and
 * e->samples (the decoded sample of every real frame, as the runtime gives
 * it). Returns 0, or -1 when the lattice cannot reach delta (more than 24
 * bits) or memory ran out. */
int skc_enc_code_track(skc_enc_clip *e, uint8_t kind, uint8_t flags, const float bind[4],
                       double delta, skc_enc_code *c);

/* Bits of residuals from lo to hi: the w with -2^(w-1) <= r < 2^(w-1)
 * for both (0 when both are 0). */
uint8_t skc_enc_residual_width(int64_t lo, int64_t hi);

/* The residual width shifts of coded track c that make its data smallest
 * (skc_anim_shift.c): sets c->shifts and, where they are not all 0, each
 * segment's header widths, residual widths and bits, and c->bits. The
 * residuals do not change. 0, or -1 when memory ran out (c unchanged). */
int skc_enc_code_shift(const skc_enc_clip *e, skc_enc_code *c);

/* Shared by the search (skc_anim_encode.c) and the refinement
 * (skc_anim_refine.c). */

/* Joint j's lossy model transforms from its lossy locals and its parent's
 * lossy model transforms (lossy[.. j] at every frame), and its largest
 * error over the frames with the virtual-vertex offsets o; it stops at the
 * first frame whose error is above limit and returns that error.
 * worst_frame, when not NULL, gets the frame of the largest. */
double skc_enc_joint_pass(skc_enc_clip *e, size_t j, skc_enc_measure at, double limit,
                          uint32_t *worst_frame);

/* The lossy local of (joint j, kind) at frame f. */
float *skc_enc_local_slot(skc_enc_clip *e, uint8_t kind, size_t f, size_t j);

/* e->samples (what skc_enc_code_track decoded) as the lossy locals of
 * (j, kind). */
void skc_enc_set_samples(skc_enc_clip *e, uint8_t kind, size_t j);

/* e->tq: the rotation joint j codes at each frame, under its parent's
 * lossy model transform (e->lossy, current) when it moves
 * (compensation). */
void skc_enc_rotation_target(skc_enc_clip *e, size_t j);

/* e->x and e->C: the values track (j, kind) codes with these flags. */
void skc_enc_track_values(skc_enc_clip *e, size_t j, uint8_t kind, uint8_t flags);

/* The clip's largest error at the samples, from e->lossy, at the shell. */
double skc_enc_clip_metric(skc_enc_clip *e);

/* Refinement: e meets the tolerance and e->lossy holds its model
 * transforms; each quantized track is tried on a coarser lattice and kept
 * where the clip still meets it. Sets e->err. */
void skc_enc_clip_refine(skc_enc_clip *e);

/* Replaces cl's tracks with what e chose and lays out its stream; 0, or -1
 * when memory ran out (cl unchanged). */
int skc_enc_clip_store(const skc_enc_clip *e, skc_clip *cl);

#endif /* SKC_ANIM_INTERNAL_H */
