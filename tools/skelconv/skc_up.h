/*
 * skc_up.h - which way is up in a model (META "up", formats/pack.md).
 *
 * The importer records what the file says (FBX's UpAxis) or what its format
 * prescribes (.x, BVH and glTF are Y up; assimp turns Collada Y up). For a
 * file that says nothing, skc_up_guess looks at the character itself, as a
 * viewer cannot: its skeleton's names and its shape.
 */
#ifndef SKC_UP_H
#define SKC_UP_H

#include <stddef.h>

#include "skc_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* "+x", "-x", "+y", "-y", "+z", "-z"; NULL for SKC_AXIS_NONE. */
const char *skc_axis_name(skc_axis axis);
/* Parse one of those, or "x", "y", "z" (meaning +), in either case.
 * Returns 0, or -1 (out untouched). */
int skc_axis_parse(const char *text, skc_axis *out);
/* "file", "format", "guess", "option"; NULL for NONE. */
const char *skc_up_source_name(skc_up_source source);

typedef enum skc_up_basis {
    SKC_UP_BASIS_NONE = 0,  /* nothing to go by (no joint, no vertex) */
    SKC_UP_BASIS_NAMES = 1, /* joints named as feet lie below the rest of the skeleton */
    SKC_UP_BASIS_FLOOR = 2, /* the meshes stand on the origin */
    SKC_UP_BASIS_EXTENT = 3 /* the longest side, pointing + (nothing better) */
} skc_up_basis;

/* The guess for a model whose file says nothing, in order:
 *   1. names: a character's legs are below its head. Joints named like feet
 *      (foot, toe, ankle, heel, paw, hoof; and their children) lie below
 *      the rest of the skeleton: the mean of the other joints minus the
 *      mean of the feet, in the bind pose, within 45 degrees of an axis and
 *      longer than 5% of the skeleton's size. This holds for four-legged
 *      animals too, which are longer than they are tall, so the longest
 *      side is no guide for them;
 *   2. floor: meshes are modelled standing on the origin and centred on it
 *      the other ways: when one axis alone has the origin within 5% of an
 *      end of the meshes' box and the other two have it at least 15%
 *      inside, that axis, pointing away from the floor (not for a skeleton
 *      alone: its origin is wherever its root was put, often the hips);
 *   3. extent: the longest side of the box (meshes, else joints), +.
 * basis (may be NULL) says which decided. SKC_AXIS_NONE for an empty model.
 * Looking for ground contact (separate feet at the bottom) was tried and
 * left out: on real meshes the extremes of the back and front are as bumpy
 * as the soles (the sample and ArmyPilot, names removed, came out lying
 * down), where the longest side was right for every seed character. */
skc_axis skc_up_guess(const skc_model *model, skc_up_basis *basis);

#ifdef __cplusplus
}
#endif

#endif /* SKC_UP_H */
