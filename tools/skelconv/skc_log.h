/*
 * skc_log.h - diagnostics for the converter.
 *
 * Every stage reports through a skc_logger: a callback with a level, a
 * stable numeric id (tests check the id, not the text), the file the
 * problem is in, and a message naming the exact field at fault. The CLI's
 * callback prints "skelconv: error: FILE: message".
 */
#ifndef SKC_LOG_H
#define SKC_LOG_H

#include <stdarg.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum skc_level {
    SKC_LEVEL_INVALID = 0,
    SKC_LEVEL_ERROR = 1,
    SKC_LEVEL_WARNING = 2,
    SKC_LEVEL_INFO = 3
} skc_level;

/* Stable message ids. Numbers never change once released; add at the end
 * of a group. */
typedef enum skc_msg {
    SKC_MSG_NONE = 0,
    /* 100: files and input */
    SKC_MSG_FILE_NOT_FOUND = 100,
    SKC_MSG_FILE_UNREADABLE = 101,
    SKC_MSG_FILE_UNSUPPORTED = 102, /* assimp could not import it */
    SKC_MSG_FILE_EMPTY = 103,       /* nothing to convert: no mesh, no motion */
    SKC_MSG_IS_DIRECTORY = 104,
    SKC_MSG_NAME_NOT_UTF8 = 105, /* warning: a name that is not UTF-8, converted */
    /* 200: skeleton */
    SKC_MSG_BONE_WITHOUT_NODE = 200, /* an aiBone names a node that is missing */
    SKC_MSG_DUPLICATE_NODE = 201,    /* two nodes share a name; one was renamed */
    SKC_MSG_TOO_MANY_JOINTS = 202,
    SKC_MSG_CHANNEL_WITHOUT_NODE = 203,
    SKC_MSG_DUPLICATE_CHANNEL = 204, /* two channels of one anim on one node; first used */
    SKC_MSG_UP_GUESSED = 205,        /* note: the file says nothing of up; guessed */
    SKC_MSG_UP_DISAGREES = 206,      /* warning: the skeleton stands along another axis */
    /* 300: meshes */
    SKC_MSG_WEIGHTS_DROPPED = 300, /* a vertex had more than 4 influences */
    SKC_MSG_WEIGHTS_ZERO = 301,    /* a vertex had no usable weight; bound to its node */
    SKC_MSG_RIGID_MESH = 302,      /* a mesh without bones was bound to its node */
    SKC_MSG_NORMALS_GENERATED = 303,
    SKC_MSG_TOO_MANY_VERTICES = 304,
    SKC_MSG_MESH_EMPTY = 305,            /* a mesh with no triangles was dropped */
    SKC_MSG_BAD_NUMBER = 306,            /* NaN or infinite value in the source */
    SKC_MSG_MESH_PLACED_BY_BONES = 307,  /* note: bones' offsets, not the mesh node, place a mesh */
    SKC_MSG_SKELETON_MESH_DROPPED = 308, /* note: assimp's stand-in stick figure left out */
    SKC_MSG_MESH_ENCODED = 309,          /* note: a mesh's 2.0 streams, sizes and errors */
    SKC_MSG_TRIANGLES_DEGENERATE = 310,  /* note: degenerate triangles of a mesh left out */
    SKC_MSG_POINTS_LINES_DROPPED = 311,  /* note: points and lines of a mesh left out */
    SKC_MSG_VERTICES_NOT_JOINED = 312,   /* note: corners too close for assimp's joining */
    /* 400: materials and textures */
    SKC_MSG_TEXTURE_MISSING = 400,
    SKC_MSG_TEXTURE_UNDECODABLE = 401,
    SKC_MSG_TEXTURE_TOO_LARGE = 402,
    /* 500: animation */
    SKC_MSG_NO_TICKS_PER_SECOND = 500,
    SKC_MSG_KEYS_UNSORTED = 501,
    SKC_MSG_TOO_MANY_FRAMES = 502,
    SKC_MSG_BAD_RATE = 503,
    SKC_MSG_DUPLICATE_CLIP = 504,
    /* 600: output */
    SKC_MSG_WRITE_FAILED = 600,
    SKC_MSG_LIMIT_EXCEEDED = 601,    /* a count or size above an SKP_MAX_* limit */
    SKC_MSG_SELF_CHECK_FAILED = 602, /* the written pack did not read back */
    SKC_MSG_OUT_OF_MEMORY = 603,
    SKC_MSG_INVALID_MODEL = 604, /* the writer refuses a model that breaks a pack rule
                                    other than a limit (names, order, ranges, numbers) */
    /* 700: packs given to --dump */
    SKC_MSG_PACK_INVALID = 700,
    SKC_MSG_CLIP_NOT_FOUND = 701,
    /* 800: command line */
    SKC_MSG_USAGE = 800,
    /* 900: retarget maps (skc_map.c, skc_retarget*.c, skc_travel.c) */
    SKC_MSG_MAP_SYNTAX = 900,             /* not JSON; the message gives line and column */
    SKC_MSG_MAP_TYPE = 901,               /* a key holds the wrong kind of value */
    SKC_MSG_MAP_UNKNOWN_KEY = 902,        /* a key the schema does not have (a typo?) */
    SKC_MSG_MAP_UNKNOWN_BONE = 903,       /* a bone the named side's skeleton lacks */
    SKC_MSG_MAP_DUPLICATE_BONE = 904,     /* a target or source bone mapped twice */
    SKC_MSG_MAP_UNUSED_BONE = 905,        /* animated source bones nothing uses (warning) */
    SKC_MSG_MAP_UNKNOWN_CLIP = 906,       /* a source anim or base clip that does not exist */
    SKC_MSG_ANIM_UNMATCHED_CHANNEL = 907, /* a source channel with no target joint (warning) */
    SKC_MSG_MAP_BAD_VALUE = 908,          /* right type, value out of range */
    SKC_MSG_MAP_NO_MATCH = 909,           /* nothing in the motion drives the target */
    SKC_MSG_MAP_DUPLICATE_KEY = 910,      /* a JSON object gives the same key twice */
    SKC_MSG_MAP_SPEED_MEASURED = 911,     /* note: "speed": "auto" measured from the feet */
    /* 912..: --suggest-map (skc_automap.c, skc_body.c) */
    SKC_MSG_SUGGEST_NO_BODY = 912,  /* no legs and hips found in a skeleton */
    SKC_MSG_SUGGEST_LEFT_OUT = 913, /* warning: a part found on both sides, not paired */
    SKC_MSG_SUGGEST_MIRRORED = 914, /* note: a file whose names put left on the right */
    SKC_MSG_SUGGEST_GUESSED = 915,  /* warning: a facing neither geometry nor names show */
    /* 1000: verification (skc_verify.c, skelconv --verify) */
    SKC_MSG_VERIFY_FAILED = 1000,    /* an error exceeds its tolerance, or clips are unverified */
    SKC_MSG_VERIFY_NO_SOURCE = 1001, /* warning: a pack clip none of the sources explains */
    SKC_MSG_VERIFY_CLIP_MISSING = 1002,    /* a source animation (or map clip) the pack lacks */
    SKC_MSG_VERIFY_JOINT_MISSING = 1003,   /* warning: a pack joint that is not a source node */
    SKC_MSG_VERIFY_OTHER_SOURCE = 1004,    /* warning: META source names another file */
    SKC_MSG_VERIFY_TRAVEL_MISMATCH = 1005, /* warning: META clip.NAME.speed / direction
                                             disagree with the --map's travel */
    SKC_MSG_VERIFY_NO_REFERENCE = 1006     /* the lossless reference bake for the codec's
                                              error failed, or its clips are not the pack's */
} skc_msg;

typedef void (*skc_log_fn)(void *user, skc_level level, skc_msg id, const char *file,
                           const char *message);

typedef struct skc_logger {
    skc_log_fn fn; /* NULL: messages are only counted */
    void *user;
    int error_count; /* incremented by skc_log */
    int warning_count;
    int strict; /* warnings count as errors (--strict) */
} skc_logger;

/* Format and deliver a message. With strict set, a warning is delivered as
 * an error. log may be NULL. */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
void skc_log(skc_logger *log, skc_level level, skc_msg id, const char *file,
             const char *fmt, ...);

/* A skc_log_fn that passes only errors on, to the skc_logger user points
 * to (through skc_log, so its counts go up): for a step whose notes and
 * warnings were said already, such as a second import of the same file. */
void skc_log_errors_only(void *user, skc_level level, skc_msg id, const char *file,
                         const char *message);

#ifdef __cplusplus
}
#endif

#endif /* SKC_LOG_H */
