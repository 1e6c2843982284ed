/*
 * skc_anim_refine.c - the clip codec's refinement (skc_anim_encode.c, step
 * 5; skc_anim_internal.h): each quantized track tried again on a coarser
 * lattice, kept where the clip still meets the tolerance.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <string.h>

#include "skc_anim_error.h"
#include "skc_anim_internal.h"
#include "skelpack.h"

/* ---- refinement -----------------------------------------------------------
 * The shares of step 2 model how errors add up along a chain; what is
 * measured afterwards mostly stays below that model. Each quantized track,
 * in hierarchy order, is tried again with a coarser lattice and kept when it
 * needs fewer bits and its joint and every joint below it (the only model
 * transforms that change) still meet the tolerance at the true shell. A
 * moving child keeps the rotation it coded under its parent's lossy one
 * before the trial (it is not coded again), so what the coarser parent
 * adds reaches the child; the check measures it. */

#define SKC_REFINE_PASSES 2
static const double k_refine_factor = 1.5;

/* Joint j and its descendants, in hierarchy order, into e->sub. */
static size_t subtree(skc_enc_clip *e, size_t j)
{
    size_t n = 0;
    memset(e->in_sub, 0, e->J);
    e->in_sub[j] = 1;
    e->sub[n++] = (uint32_t)j;
    for (size_t k = j + 1; k < e->J; ++k) {
        if (e->parents[k] >= 0 && e->in_sub[e->parents[k]]) {
            e->in_sub[k] = 1;
            e->sub[n++] = (uint32_t)k;
        }
    }
    return n;
}

/* Track (j, kind)'s lossy locals into e->saved_local, or back. */
static void locals_keep(skc_enc_clip *e, uint8_t kind, size_t j, int restore)
{
    const size_t n = (kind == SKP_TRACK_ROTATION ? 4 : 3) * sizeof(float);
    for (size_t f = 0; f < e->F; ++f) {
        if (restore)
            memcpy(skc_enc_local_slot(e, kind, f, j), e->saved_local[f], n);
        else
            memcpy(e->saved_local[f], skc_enc_local_slot(e, kind, f, j), n);
    }
}

static void subtree_keep(skc_enc_clip *e, size_t n, int restore)
{
    for (size_t i = 0; i < n; ++i) {
        for (size_t f = 0; f < e->F; ++f) {
            const size_t x = f * e->J + e->sub[i];
            if (restore)
                e->lossy[x] = e->saved[x];
            else
                e->saved[x] = e->lossy[x];
        }
    }
}

/* The lossy model transforms of the n joints of e->sub from their locals;
 * whether each stays within the tolerance at the shell (stops at the first
 * that does not). When all do, e->worst_f holds their new worst frames. */
static int subtree_within(skc_enc_clip *e, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        if (skc_enc_joint_pass(e, e->sub[i], SKC_ENC_AT_SHELL, e->eps, &e->new_worst_f[i]) > e->eps)
            return 0;
    }
    for (size_t i = 0; i < n; ++i)
        e->worst_f[e->sub[i]] = e->new_worst_f[i];
    return 1;
}

/* A quick no: whether each of the n joints of e->sub (the subtree of
 * e->sub[0]) stays within the tolerance at the frame of its largest error
 * so far, composed down from the joint's lossy parent with the current
 * locals (nothing stored). Most coarser lattices that fail, fail there. */
static int subtree_likely(skc_enc_clip *e, size_t n)
{
    const size_t top = e->sub[0];
    for (size_t i = 0; i < n; ++i) {
        const size_t f = e->worst_f[e->sub[i]];
        size_t depth = 0;
        for (size_t k = e->sub[i];; k = (size_t)e->parents[k]) {
            e->path[depth++] = (uint32_t)k;
            if (k == top)
                break;
        }
        /* path[depth - 1] is top, path[0] the joint itself. */
        const int32_t p = e->parents[top];
        skc_xform m, local;
        size_t x = f * e->J + top;
        skc_xform_from_trs(&local, e->lt[x], e->lr[x], e->ls[x]);
        if (p < 0)
            m = local;
        else
            skc_xform_mul(&m, &e->lossy[f * e->J + (size_t)p], &local);
        for (size_t d = depth - 1; d-- > 0;) {
            skc_xform next;
            x = f * e->J + e->path[d];
            skc_xform_from_trs(&local, e->lt[x], e->lr[x], e->ls[x]);
            skc_xform_mul(&next, &m, &local);
            m = next;
        }
        x = f * e->J + e->sub[i];
        if (skc_vertex_error_at(&e->ref[x], &m, e->o_shell[x]) > e->eps)
            return 0;
    }
    return 1;
}

/* e->worst_f of every joint from the current lossy transforms. */
static void worst_frames(skc_enc_clip *e)
{
    for (size_t j = 0; j < e->J; ++j) {
        double worst = -1.0;
        for (size_t f = 0; f < e->F; ++f) {
            const size_t x = f * e->J + j;
            const double err = skc_vertex_error_at(&e->ref[x], &e->lossy[x], e->o_shell[x]);
            if (err > worst) {
                worst = err;
                e->worst_f[j] = (uint32_t)f;
            }
        }
    }
}

static void refine_track(skc_enc_clip *e, size_t j, uint8_t kind)
{
    skc_enc_track *t = &e->tracks[j * 3 + kind - 1];
    skc_enc_code c;
    if (t->status != SKC_ENC_QUANT)
        return;
    memset(&c, 0, sizeof(c));
    if (kind == SKP_TRACK_ROTATION)
        skc_enc_rotation_target(e, j);
    skc_enc_track_values(e, j, kind, t->code.flags);
    if (skc_enc_code_track(e, kind, t->code.flags, e->model->joints[j].rotation,
                           t->code.delta * k_refine_factor, &c) != 0 ||
        c.bits >= t->code.bits) {
        skc_enc_code_free(&c);
        return;
    }
    const size_t n = subtree(e, j);
    locals_keep(e, kind, j, 0);
    skc_enc_set_samples(e, kind, j);
    if (!subtree_likely(e, n)) {
        skc_enc_code_free(&c);
        locals_keep(e, kind, j, 1);
        return;
    }
    subtree_keep(e, n, 0);
    if (subtree_within(e, n)) {
        skc_enc_code_free(&t->code);
        t->code = c;
        return;
    }
    skc_enc_code_free(&c);
    locals_keep(e, kind, j, 1);
    subtree_keep(e, n, 1);
}

/* The clip meets the tolerance and e->lossy holds its model transforms. */
void skc_enc_clip_refine(skc_enc_clip *e)
{
    worst_frames(e);
    for (int pass = 0; pass < SKC_REFINE_PASSES; ++pass) {
        for (size_t j = 0; j < e->J; ++j) {
            for (uint8_t kind = 1; kind <= 3; ++kind)
                refine_track(e, j, kind);
        }
    }
    e->err = skc_enc_clip_metric(e);
}
