/*
 * skc_names.h - what a bone's name says about the body part it is.
 *
 * Skeletons name the same bone in a dozen ways: lThigh, LeftUpLeg,
 * thigh.L, LLegUpper, lhip, LeftHip, mixamorig:LeftUpLeg, L_Thigh,
 * Bip01 L Thigh. skc_name_read splits a name into words (at separators,
 * camelCase and digit boundaries, and all-lowercase run-ons such as
 * "leftupleg" or "lknee"), drops namespace and rig prefixes (anything up
 * to a ':' or '|', "Bip01", "DEF", "ORG", "Joint", ...), reads the side
 * from its markers (l, left, L, Left, _l, .L, ...) and maps the remaining
 * words through synonyms per body part ("calf", "shin", "knee", "lower leg"
 * are all the shin; "collar", "clavicle", "collarbone" the clavicle).
 *
 * A name may mean several parts: "Shoulder" is the clavicle in one
 * convention (mixamo's LeftShoulder above LeftArm) and the upper arm in
 * another (a BVH's LeftShoulder below LeftCollar); "Leg" is mixamo's shin
 * but another rig's thigh; "Spine3" may be the chest. The caller decides
 * among them from the skeleton (skc_body.c). A name that says nothing
 * ("Joint76", "Bone.001") has no parts: it is silent, not wrong.
 *
 * Used by the map suggestion (skelconv --suggest-map, skc_automap.h). Pure
 * functions of the name; no allocation.
 */
#ifndef SKC_NAMES_H
#define SKC_NAMES_H

#ifdef __cplusplus
extern "C" {
#endif

/* Body parts. Limbs and fingers come in two sides; the rest are on the
 * midline. */
typedef enum skc_part {
    SKC_PART_NONE = 0,
    SKC_PART_ROOT,  /* hips, pelvis: the bone the legs and the spine hang from */
    SKC_PART_SPINE, /* abdomen, spine, lower back */
    SKC_PART_CHEST, /* the spine bone the arms hang from (and any above it) */
    SKC_PART_NECK,
    SKC_PART_HEAD,
    SKC_PART_CLAVICLE,
    SKC_PART_UPPERARM,
    SKC_PART_FOREARM,
    SKC_PART_HAND,
    SKC_PART_THIGH,
    SKC_PART_SHIN,
    SKC_PART_FOOT,
    SKC_PART_TOE,
    SKC_PART_THUMB,
    SKC_PART_INDEX,
    SKC_PART_MIDDLE,
    SKC_PART_RING,
    SKC_PART_PINKY,
    SKC_PART_COUNT
} skc_part;

#define SKC_PART_BIT(part) (1u << (unsigned)(part))
#define SKC_PART_FINGERS                                                                           \
    (SKC_PART_BIT(SKC_PART_THUMB) | SKC_PART_BIT(SKC_PART_INDEX) | SKC_PART_BIT(SKC_PART_MIDDLE) | \
     SKC_PART_BIT(SKC_PART_RING) | SKC_PART_BIT(SKC_PART_PINKY))

typedef enum skc_side {
    SKC_SIDE_NONE = 0, /* on the midline, or the name does not say */
    SKC_SIDE_LEFT = 1,
    SKC_SIDE_RIGHT = 2
} skc_side;

/* What else a name says. */
enum skc_name_flag {
    SKC_NAME_TWIST = 1,  /* "twist", "roll": a twist bone along a limb */
    SKC_NAME_END = 2,    /* "end", "nub", "tip", "site", "top": a leaf that only marks an end */
    SKC_NAME_HELPER = 4, /* "dummy", "helper", "offset", "null", "adjust" */
    SKC_NAME_FACE = 8,   /* eyes, lids, brows, jaw, mouth, hair, ears, ...: not the body */
    SKC_NAME_PROP = 16,  /* weapons and rig controls: "weapon", "gun", "ik", "pole", "ctrl" */
    SKC_NAME_ROOT = 32   /* "root": a skeleton's top node, not a body part by itself */
};

typedef struct skc_name_info {
    unsigned parts; /* SKC_PART_BIT()s of every part the name can mean; 0: it does not say */
    skc_side side;
    unsigned flags; /* enum skc_name_flag */
    int number;     /* the value of the last group of digits, -1 if none ("Spine2": 2) */
    int digits;     /* how many digits that group has ("Finger01": 2) */
    char words[96]; /* the words as understood, space-separated ("left up leg") */
} skc_name_info;

/* Read name (NULL reads as ""). Fills all of *out. */
void skc_name_read(const char *name, skc_name_info *out);

/* A part's name in messages: "thigh", "upper arm", ... ("none" for
 * SKC_PART_NONE or out of range). */
const char *skc_part_name(skc_part part);

/* "left", "right" or "" */
const char *skc_side_name(skc_side side);

/* 1 for the parts that come in a left and a right one. */
int skc_part_is_sided(skc_part part);

#ifdef __cplusplus
}
#endif

#endif /* SKC_NAMES_H */
