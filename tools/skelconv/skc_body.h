/*
 * skc_body.h - which joint of a skeleton is which part of a body, found
 * from its topology, its rest pose and its names together.
 *
 * The map suggestion (skc_automap.h) reads both skeletons with this, then
 * pairs the joints that are the same part on the same side. Steps:
 *
 *   1. Limbs from topology and geometry: pairs of sibling chains that are
 *      mirror images of each other and long (at least a sixth of the
 *      skeleton). The legs are the pair nearest the top of the tree, the
 *      arms the next one up the spine (names that say leg or arm decide
 *      first). The legs also give the up axis (from the feet to the hips)
 *      and the axis across the body.
 *   2. Each limb's chain is cut into its parts: upper, lower and end bone
 *      (thigh, shin, foot; upper arm, forearm, hand), plus a clavicle
 *      before the arm and a toe after the foot. Every way to cut it is
 *      scored on bone lengths (upper and lower about equal, the hand or
 *      foot short), on bends (a skipped joint must not be a bend), on helper
 *      bones (a joint on the same spot as the next one gives the limb to
 *      the one below, which carries it), on twist bones (joints on the line
 *      between two parts, or named "twist"/"roll"/"Upper2"), and on what the
 *      names say; the best cut wins.
 *   3. The torso: the hips are the legs' parent (or a joint on the same
 *      spot named hips/pelvis above it); the chest is the last joint on the
 *      way from the hips to the arms that lies below the shoulders; the
 *      joints between are the spine, those above the chest the upper chest;
 *      the chain from there that rises is neck and head.
 *   4. Fingers under the hands and their segments come from names only
 *      (geometry cannot tell a thumb from a little finger reliably).
 *   5. The facing: toes and the mesh around the feet point forwards, knees
 *      bend forwards and elbows backwards (at rest and in the file's own
 *      motion). Sides are then geometry's: left is up x forward. When the
 *      names' sides say the opposite (a file mirrored between left- and
 *      right-handed axes), the body is marked mirrored; when geometry has
 *      no evidence, the names' sides set the facing.
 *
 * Ownership: a skc_body owns its joints array; skc_body_free releases it.
 */
#ifndef SKC_BODY_H
#define SKC_BODY_H

#include <stddef.h>

#include "skc_model.h"
#include "skc_names.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Where in a leg or arm a slot is: index into skc_body.legs / arms. */
enum { SKC_LEG_THIGH = 0, SKC_LEG_SHIN, SKC_LEG_FOOT, SKC_LEG_TOE, SKC_LEG_SLOTS };
enum { SKC_ARM_CLAVICLE = 0, SKC_ARM_UPPER, SKC_ARM_FORE, SKC_ARM_HAND, SKC_ARM_SLOTS };

typedef struct skc_body_joint {
    skc_part part;      /* what the skeleton says it is; SKC_PART_NONE: not found as a part */
    skc_side side;      /* sided parts: the side it lies on (geometry) */
    int index;          /* SPINE, NECK: 0 the lowest; CHEST: 0 the chest, 1.. above it;
                           fingers: segment, 1 at the hand */
    float fraction;     /* SPINE: how far up from the hips towards the chest (0..1);
                           NECK: from the chest towards the head */
    skc_name_info name; /* what its name says */
    int name_agrees;    /* 1: the name says this part; 0: it says nothing of use; -1: it
                           says another part */
    int relevant;       /* animated, skinned, or above such a joint */
    int skipped;        /* inside a limb or spine but no part: a helper or twist bone */
    float pos[3];       /* rest pose, model space */
    float dir[3];       /* towards the next part of its chain (unit), 0 0 0 if none */
    float length;       /* distance to that part; 0 if none */
    const char *how;    /* how the part was found (static text) */
} skc_body_joint;

typedef struct skc_body {
    const skc_model *model;
    skc_body_joint *joints; /* model->joint_count */
    size_t joint_count;
    int root;                         /* the hips, or -1 when no legs were found */
    int chest;                        /* -1 if none */
    int head;                         /* -1 if none */
    int legs[2][SKC_LEG_SLOTS];       /* [0] left, [1] right (geometry); -1 where none */
    int arms[2][SKC_ARM_SLOTS];       /* as legs; all -1 when no arms were found */
    int leg_chain[2], arm_chain[2];   /* the first joint of each limb chain, -1 */
    float up[3], forward[3], left[3]; /* model space, unit, left = up x forward */
    float leg_length;                 /* hips to ankles along up, rest pose */
    float height;                     /* the root's height above the lowest joint below it */
    float shoulder_height;            /* of the upper arms above the hips, along up */
    int mirrored;                     /* the names' sides are geometry's opposite */
    int facing_from_names;            /* no geometric evidence: the names' sides set it */
    int facing_assumed;               /* no evidence at all */
    int facing_votes;                 /* geometric evidence, signed towards forward */
    char facing_why[192];             /* the evidence in words */
    int names_sided;                  /* limbs whose names give a side */
} skc_body;

/* Find the body in model (its rest pose, names, anims and meshes). Returns
 * 0 when legs and hips were found (the minimum to retarget a walk), -1
 * otherwise (why receives a sentence) or when out of memory (why says so).
 * body is always filled enough for skc_body_free. */
int skc_body_find(const skc_model *model, skc_body *body, char *why, size_t why_size);

void skc_body_free(skc_body *body);

/* The joint labelled part on side (SKC_SIDE_NONE for the midline) with
 * index, or -1. */
int skc_body_find_part(const skc_body *body, skc_part part, skc_side side, int index);

/* 1 if joint a is an ancestor of joint b (a != b). */
int skc_body_is_ancestor(const skc_body *body, int a, int b);

#ifdef __cplusplus
}
#endif

#endif /* SKC_BODY_H */
