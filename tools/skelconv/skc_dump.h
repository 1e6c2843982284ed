/*
 * skc_dump.h - `skelconv --dump`: describe a pack, or one pose of a clip.
 *
 * Both functions read the pack with the runtime only (skr_pack_load_file),
 * so what they show is what a game would see. Output goes to out; problems
 * go to log with the pack's path as the file, and the function returns -1:
 *   SKC_MSG_FILE_NOT_FOUND, SKC_MSG_IS_DIRECTORY, SKC_MSG_FILE_UNREADABLE;
 *   SKC_MSG_PACK_INVALID    the runtime refused the pack; the message holds
 *                           skr_result_str() and the section and offset;
 *   SKC_MSG_CLIP_NOT_FOUND  skc_dump_pose() was given an unknown clip; the
 *                           message lists the clips the pack has;
 *   SKC_MSG_BAD_NUMBER      skc_dump_pose() was given a non-finite time;
 *   SKC_MSG_OUT_OF_MEMORY.
 * Both return 0 on success.
 */
#ifndef SKC_DUMP_H
#define SKC_DUMP_H

#include <stdio.h>

#include "skc_log.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Everything in the pack: format version, sections (tag, encoding, stored
 * and raw size, items; unknown ones marked), the skeleton as a tree,
 * meshes, materials, textures, clips and meta. json != 0 prints the same as
 * one JSON document (cJSON_Print, so the layout is stable). */
int skc_dump_pack(const char *path, FILE *out, int json, skc_logger *log);

/* The pose of clip_name at seconds (the clip's own wrap mode) as JSON:
 * {"clip", "time", "joints": [{"name", "index", "parent" (index, -1 for a
 * root), "parent_name" (or null), "position": [x, y, z], "rotation":
 * [x, y, z, w]}]}, positions and rotations in model space (from
 * skr_sample_job, skr_model_job and skr_mat4_to_trs). */
int skc_dump_pose(const char *path, const char *clip_name, double seconds, FILE *out,
                  skc_logger *log);

#ifdef __cplusplus
}
#endif

#endif /* SKC_DUMP_H */
