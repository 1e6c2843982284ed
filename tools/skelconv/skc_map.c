/*
 * skc_map.c - reading and checking retarget maps (docs/retarget-maps.md).
 *
 * Loading only checks the JSON against the schema; names are resolved by
 * skc_map_validate once both models exist. Every message carries the map's
 * path as its file and starts with the key path ("clips[0].base: ...").
 * cJSON parses; when it fails, skc_json_scan finds the exact place.
 */
#include "skc_map.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "skc_file.h"
#include "skc_json_scan.h"
#include "skelpack.h"
#include "skr_math.h"

#define SKC_MAP_MAX_FILE_BYTES (16u << 20)

typedef struct map_parser {
    const char *name;
    skc_logger *log;
    int errors;
} map_parser;

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static void
map_error(map_parser *p, skc_msg id, const char *path, const char *fmt, ...)
{
    char text[768];
    va_list args;
    va_start(args, fmt);
    vsnprintf(text, sizeof(text), fmt, args);
    va_end(args);
    p->errors++;
    if (path && path[0]) {
        skc_log(p->log, SKC_LEVEL_ERROR, id, p->name, "%s: %s", path, text);
    } else {
        skc_log(p->log, SKC_LEVEL_ERROR, id, p->name, "%s", text);
    }
}

void skc_map_euler_to_quat(float out[4], const float degrees[3])
{
    const double k = 3.14159265358979323846 / 360.0; /* half angle, radians */
    const float qx[4] = {(float)sin(degrees[0] * k), 0.0f, 0.0f, (float)cos(degrees[0] * k)};
    const float qy[4] = {0.0f, (float)sin(degrees[1] * k), 0.0f, (float)cos(degrees[1] * k)};
    const float qz[4] = {0.0f, 0.0f, (float)sin(degrees[2] * k), (float)cos(degrees[2] * k)};
    float qyx[4];
    skr_quat_mul(qyx, qy, qx);
    skr_quat_mul(out, qz, qyx);
    skr_quat_normalize(out, out);
}

/* ---- small JSON helpers -------------------------------------------------- */

static const char *json_kind(const cJSON *item)
{
    if (cJSON_IsString(item))
        return "a string";
    if (cJSON_IsNumber(item))
        return "a number";
    if (cJSON_IsBool(item))
        return "a boolean";
    if (cJSON_IsNull(item))
        return "null";
    if (cJSON_IsArray(item))
        return "an array";
    if (cJSON_IsObject(item))
        return "an object";
    return "an unknown value";
}

static void path_join(char *out, size_t size, const char *base, const char *key)
{
    if (base && base[0]) {
        snprintf(out, size, "%s.%s", base, key);
    } else {
        snprintf(out, size, "%s", key);
    }
}

/* Keys outside `allowed` are errors (typos would otherwise be silently
 * ignored); so are keys given twice, which cJSON keeps both of. */
static void check_keys(map_parser *p, const cJSON *object, const char *path,
                       const char *const *allowed)
{
    for (const cJSON *child = object->child; child; child = child->next) {
        const char *key = child->string ? child->string : "";
        char where[512];
        path_join(where, sizeof(where), path, key);
        int known = strcmp(key, "comment") == 0;
        for (size_t i = 0; !known && allowed[i]; ++i) {
            known = strcmp(key, allowed[i]) == 0;
        }
        if (!known) {
            char list[384] = "";
            size_t used = 0;
            for (size_t i = 0; allowed[i]; ++i) {
                int n =
                    snprintf(list + used, sizeof(list) - used, "%s%s", i ? ", " : "", allowed[i]);
                if (n < 0 || (size_t)n >= sizeof(list) - used) {
                    break;
                }
                used += (size_t)n;
            }
            map_error(p, SKC_MSG_MAP_UNKNOWN_KEY, where,
                      "unknown key (expected one of: %s, comment)", list);
            continue;
        }
        for (const cJSON *prev = object->child; prev != child; prev = prev->next) {
            if (prev->string && strcmp(prev->string, key) == 0) {
                map_error(p, SKC_MSG_MAP_DUPLICATE_KEY, where, "key given twice");
                break;
            }
        }
    }
}

static int get_string(map_parser *p, const cJSON *item, const char *path, char **out)
{
    if (!cJSON_IsString(item) || !item->valuestring) {
        map_error(p, SKC_MSG_MAP_TYPE, path, "expected a string, got %s", json_kind(item));
        return -1;
    }
    if (!item->valuestring[0]) {
        map_error(p, SKC_MSG_MAP_BAD_VALUE, path, "must not be empty");
        return -1;
    }
    free(*out);
    *out = skc_strdup(item->valuestring);
    if (!*out) {
        map_error(p, SKC_MSG_OUT_OF_MEMORY, path, "out of memory");
        return -1;
    }
    return 0;
}

static int get_number(map_parser *p, const cJSON *item, const char *path, double *out)
{
    if (!cJSON_IsNumber(item)) {
        map_error(p, SKC_MSG_MAP_TYPE, path, "expected a number, got %s", json_kind(item));
        return -1;
    }
    if (!isfinite(item->valuedouble)) {
        map_error(p, SKC_MSG_MAP_BAD_VALUE, path, "must be finite");
        return -1;
    }
    *out = item->valuedouble;
    return 0;
}

static int get_bool(map_parser *p, const cJSON *item, const char *path, int *out)
{
    if (!cJSON_IsBool(item)) {
        map_error(p, SKC_MSG_MAP_TYPE, path, "expected true or false, got %s", json_kind(item));
        return -1;
    }
    *out = cJSON_IsTrue(item) ? 1 : 0;
    return 0;
}

static int get_vec3(map_parser *p, const cJSON *item, const char *path, float out[3])
{
    if (!cJSON_IsArray(item) || cJSON_GetArraySize(item) != 3) {
        map_error(p, SKC_MSG_MAP_TYPE, path, "expected an array of 3 numbers, got %s",
                  json_kind(item));
        return -1;
    }
    float got[3] = {0.0f, 0.0f, 0.0f};
    int i = 0;
    for (const cJSON *e = item->child; e && i < 3; e = e->next, ++i) {
        char where[512];
        snprintf(where, sizeof(where), "%s[%d]", path, i);
        double v = 0.0;
        if (get_number(p, e, where, &v) != 0) {
            return -1;
        }
        got[i] = (float)v;
    }
    memcpy(out, got, sizeof(got));
    return 0;
}

static int get_enum(map_parser *p, const cJSON *item, const char *path, const char *const *names,
                    int *out)
{
    if (cJSON_IsString(item) && item->valuestring) {
        for (int i = 0; names[i]; ++i) {
            if (strcmp(item->valuestring, names[i]) == 0) {
                *out = i + 1;
                return 0;
            }
        }
    }
    char list[256] = "";
    size_t used = 0;
    for (int i = 0; names[i]; ++i) {
        int n = snprintf(list + used, sizeof(list) - used, "%s\"%s\"", i ? ", " : "", names[i]);
        if (n < 0 || (size_t)n >= sizeof(list) - used) {
            break;
        }
        used += (size_t)n;
    }
    if (!cJSON_IsString(item)) {
        map_error(p, SKC_MSG_MAP_TYPE, path, "expected one of %s, got %s", list, json_kind(item));
    } else {
        map_error(p, SKC_MSG_MAP_BAD_VALUE, path, "\"%s\" is not one of %s", item->valuestring,
                  list);
    }
    return -1;
}

/* Index order matches the enums (value = index + 1). */
static const char *const translation_names[] = {"none", "first", "all", "scaled", NULL};
static const char *const rest_names[] = {"align", "delta", "copy", NULL};

/* ---- sections ------------------------------------------------------------ */

static void parse_bone(map_parser *p, skc_map *map, const cJSON *item)
{
    char where[512];
    path_join(where, sizeof(where), "bones", item->string ? item->string : "");
    skc_map_bone bone;
    memset(&bone, 0, sizeof(bone));
    bone.target_joint = -1;
    bone.source_joint = -1;
    skr_quat_identity(bone.offset);

    if (!item->string || !item->string[0]) {
        map_error(p, SKC_MSG_MAP_BAD_VALUE, where, "a bone name must not be empty");
        return;
    }
    for (size_t i = 0; i < map->bone_count; ++i) {
        if (strcmp(map->bones[i].target, item->string) == 0) {
            map_error(p, SKC_MSG_MAP_DUPLICATE_BONE, where, "target bone mapped twice");
            return;
        }
    }
    if (cJSON_IsString(item)) {
        if (get_string(p, item, where, &bone.source) != 0) {
            return;
        }
    } else if (cJSON_IsObject(item)) {
        static const char *const keys[] = {"source", "translation", "rest", "offset", NULL};
        check_keys(p, item, where, keys);
        const cJSON *v;
        char sub[600];
        if ((v = cJSON_GetObjectItemCaseSensitive(item, "source")) != NULL) {
            path_join(sub, sizeof(sub), where, "source");
            get_string(p, v, sub, &bone.source);
        } else {
            map_error(p, SKC_MSG_MAP_TYPE, where, "missing \"source\"");
        }
        if ((v = cJSON_GetObjectItemCaseSensitive(item, "translation")) != NULL) {
            int e = 0;
            path_join(sub, sizeof(sub), where, "translation");
            if (get_enum(p, v, sub, translation_names, &e) == 0) {
                bone.translation = (skc_map_translation)e;
            }
        }
        if ((v = cJSON_GetObjectItemCaseSensitive(item, "rest")) != NULL) {
            int e = 0;
            path_join(sub, sizeof(sub), where, "rest");
            if (get_enum(p, v, sub, rest_names, &e) == 0) {
                bone.rest = (skc_map_rest)e;
            }
        }
        if ((v = cJSON_GetObjectItemCaseSensitive(item, "offset")) != NULL) {
            float deg[3] = {0.0f, 0.0f, 0.0f};
            path_join(sub, sizeof(sub), where, "offset");
            if (get_vec3(p, v, sub, deg) == 0) {
                bone.has_offset = 1;
                skc_map_euler_to_quat(bone.offset, deg);
            }
        }
        if (!bone.source) {
            return;
        }
    } else {
        map_error(p, SKC_MSG_MAP_TYPE, where, "expected a string or object, got %s",
                  json_kind(item));
        return;
    }

    skc_map_bone *grown = realloc(map->bones, (map->bone_count + 1) * sizeof(*grown));
    bone.target = skc_strdup(item->string);
    if (grown) {
        map->bones = grown;
    }
    if (!grown || !bone.target) {
        free(bone.target);
        free(bone.source);
        map_error(p, SKC_MSG_OUT_OF_MEMORY, where, "out of memory");
        return;
    }
    map->bones[map->bone_count++] = bone;
}

/* "feet": an array of target joint names. */
static void parse_feet(map_parser *p, skc_map *map, const cJSON *v)
{
    if (!cJSON_IsArray(v)) {
        map_error(p, SKC_MSG_MAP_TYPE, "feet", "expected an array of joint names, got %s",
                  json_kind(v));
        return;
    }
    const size_t n = (size_t)cJSON_GetArraySize(v);
    char **feet = calloc(n ? n : 1, sizeof(*feet));
    if (!feet) {
        map_error(p, SKC_MSG_OUT_OF_MEMORY, "feet", "out of memory");
        return;
    }
    /* The map owns the names as they are added (skc_map_free). */
    map->feet = feet;
    map->foot_count = 0;
    size_t count = 0;
    size_t i = 0;
    for (const cJSON *f = v->child; f && i < n; f = f->next, ++i) {
        char sub[64];
        snprintf(sub, sizeof(sub), "feet[%zu]", i);
        char *name = NULL;
        if (get_string(p, f, sub, &name) != 0) {
            continue;
        }
        for (size_t k = 0; k < count; ++k) {
            if (strcmp(feet[k], name) == 0) {
                map_error(p, SKC_MSG_MAP_DUPLICATE_BONE, sub, "\"%s\" is listed twice", name);
            }
        }
        feet[count++] = name;
        map->foot_count = count;
    }
    if (map->foot_count == 0 && !p->errors) {
        map_error(p, SKC_MSG_MAP_BAD_VALUE, "feet", "must name at least one joint");
    }
}

static void parse_clip(map_parser *p, skc_map *map, const cJSON *item, int index)
{
    char where[64];
    snprintf(where, sizeof(where), "clips[%d]", index);
    if (!cJSON_IsObject(item)) {
        map_error(p, SKC_MSG_MAP_TYPE, where, "expected an object, got %s", json_kind(item));
        return;
    }
    static const char *const keys[] = {"name",  "anim",      "start",      "end",
                                       "loop",  "base",      "base_start", "base_end",
                                       "speed", "direction", NULL};
    check_keys(p, item, where, keys);

    skc_map_clip clip;
    memset(&clip, 0, sizeof(clip));
    clip.anim_index = -1;
    clip.loop = 1;
    clip.direction[2] = 1.0f;
    clip.source_anim = -1;
    clip.base_anim = -1;

    const cJSON *v;
    char sub[128];
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "name")) != NULL) {
        path_join(sub, sizeof(sub), where, "name");
        get_string(p, v, sub, &clip.name);
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "anim")) != NULL) {
        path_join(sub, sizeof(sub), where, "anim");
        if (cJSON_IsNumber(v)) {
            double d = v->valuedouble;
            if (!(d >= 0.0 && d <= 1e6) || floor(d) != d) {
                map_error(p, SKC_MSG_MAP_BAD_VALUE, sub,
                          "an anim index must be a whole number >= 0");
            } else {
                clip.anim_index = (int)d;
            }
        } else if (cJSON_IsString(v)) {
            get_string(p, v, sub, &clip.anim_name);
        } else {
            map_error(p, SKC_MSG_MAP_TYPE, sub, "expected an anim name or index, got %s",
                      json_kind(v));
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "start")) != NULL) {
        path_join(sub, sizeof(sub), where, "start");
        if (get_number(p, v, sub, &clip.start) == 0) {
            clip.has_start = 1;
            if (clip.start < 0.0) {
                map_error(p, SKC_MSG_MAP_BAD_VALUE, sub, "must be >= 0");
            }
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "end")) != NULL) {
        path_join(sub, sizeof(sub), where, "end");
        if (get_number(p, v, sub, &clip.end) == 0) {
            clip.has_end = 1;
            if (clip.has_start && clip.end <= clip.start) {
                map_error(p, SKC_MSG_MAP_BAD_VALUE, sub, "must be greater than start (%g)",
                          clip.start);
            }
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "loop")) != NULL) {
        path_join(sub, sizeof(sub), where, "loop");
        get_bool(p, v, sub, &clip.loop);
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "base")) != NULL) {
        path_join(sub, sizeof(sub), where, "base");
        get_string(p, v, sub, &clip.base);
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "base_start")) != NULL) {
        path_join(sub, sizeof(sub), where, "base_start");
        if (get_number(p, v, sub, &clip.base_start) == 0) {
            clip.has_base_start = 1;
            if (clip.base_start < 0.0) {
                map_error(p, SKC_MSG_MAP_BAD_VALUE, sub, "must be >= 0");
            }
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "base_end")) != NULL) {
        path_join(sub, sizeof(sub), where, "base_end");
        if (get_number(p, v, sub, &clip.base_end) == 0) {
            clip.has_base_end = 1;
            if (clip.base_end < (clip.has_base_start ? clip.base_start : 0.0)) {
                map_error(p, SKC_MSG_MAP_BAD_VALUE, sub, "must not be before base_start (%g)",
                          clip.has_base_start ? clip.base_start : 0.0);
            }
        }
    }
    if ((clip.has_base_start || clip.has_base_end) && !clip.base) {
        path_join(sub, sizeof(sub), where, clip.has_base_start ? "base_start" : "base_end");
        map_error(p, SKC_MSG_MAP_BAD_VALUE, sub, "needs \"base\"");
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "speed")) != NULL) {
        path_join(sub, sizeof(sub), where, "speed");
        if (cJSON_IsString(v) && v->valuestring && strcmp(v->valuestring, "auto") == 0) {
            clip.speed_auto = 1;
        } else if (cJSON_IsString(v)) {
            map_error(p, SKC_MSG_MAP_BAD_VALUE, sub,
                      "expected a number >= 0 or \"auto\", got \"%s\"", v->valuestring);
        } else if (get_number(p, v, sub, &clip.speed) == 0) {
            clip.has_speed = 1;
            if (clip.speed < 0.0) {
                map_error(p, SKC_MSG_MAP_BAD_VALUE, sub,
                          "must be >= 0 (give the way with \"direction\")");
            }
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(item, "direction")) != NULL) {
        path_join(sub, sizeof(sub), where, "direction");
        if (get_vec3(p, v, sub, clip.direction) == 0) {
            clip.has_direction = 1;
            float len = sqrtf(clip.direction[0] * clip.direction[0] +
                              clip.direction[1] * clip.direction[1] +
                              clip.direction[2] * clip.direction[2]);
            if (!(len > 1e-6f)) {
                map_error(p, SKC_MSG_MAP_BAD_VALUE, sub, "must not be zero");
            } else {
                for (int k = 0; k < 3; ++k) {
                    clip.direction[k] /= len;
                }
            }
        }
    }

    skc_map_clip *grown = realloc(map->clips, (map->clip_count + 1) * sizeof(*grown));
    if (!grown) {
        free(clip.name);
        free(clip.anim_name);
        free(clip.base);
        map_error(p, SKC_MSG_OUT_OF_MEMORY, where, "out of memory");
        return;
    }
    map->clips = grown;
    map->clips[map->clip_count++] = clip;
}

static void parse_up(map_parser *p, skc_map *map, const cJSON *v)
{
    static const char *const axes[] = {"x", "y", "z", "-x", "-y", "-z", NULL};
    if (cJSON_IsArray(v)) {
        float u[3] = {0.0f, 0.0f, 0.0f};
        if (get_vec3(p, v, "up", u) != 0) {
            return;
        }
        float len = sqrtf(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        if (!(len > 1e-6f)) {
            map_error(p, SKC_MSG_MAP_BAD_VALUE, "up", "must not be zero");
            return;
        }
        for (int k = 0; k < 3; ++k) {
            map->up[k] = u[k] / len;
        }
        return;
    }
    int e = 0;
    if (get_enum(p, v, "up", axes, &e) == 0) {
        memset(map->up, 0, sizeof(map->up));
        map->up[(e - 1) % 3] = e > 3 ? -1.0f : 1.0f;
    }
}

static void parse_root(map_parser *p, skc_map *map, const cJSON *v)
{
    if (cJSON_IsString(v)) {
        get_string(p, v, "root", &map->target_root);
        return;
    }
    if (!cJSON_IsObject(v)) {
        map_error(p, SKC_MSG_MAP_TYPE, "root", "expected a bone name or an object, got %s",
                  json_kind(v));
        return;
    }
    static const char *const keys[] = {"target", "source", NULL};
    check_keys(p, v, "root", keys);
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(v, "target");
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(v, "source");
    if (t) {
        get_string(p, t, "root.target", &map->target_root);
    }
    if (s) {
        get_string(p, s, "root.source", &map->source_root);
    }
    if (!t && !s) {
        map_error(p, SKC_MSG_MAP_TYPE, "root", "needs \"target\" or \"source\"");
    }
}

static skc_map *map_new(const char *name)
{
    skc_map *map = calloc(1, sizeof(*map));
    if (!map) {
        return NULL;
    }
    map->path = skc_strdup(name ? name : "");
    if (!map->path) {
        free(map);
        return NULL;
    }
    map->unit_scale = 1.0;
    skr_quat_identity(map->source_rotation);
    map->up[1] = 1.0f;
    map->target_root_joint = -1;
    map->source_root_joint = -1;
    return map;
}

skc_map *skc_map_parse(const char *text, size_t size, const char *name, skc_logger *log)
{
    map_parser p = {name ? name : "", log, 0};
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(text, size, &end, 0);
    size_t bad = 0;
    const char *why = NULL;
    int trailing = 0;
    if (root && end) {
        /* cJSON accepts text after the value; a map file may not have any. */
        size_t off = (size_t)(end - text);
        while (off < size &&
               (text[off] == ' ' || text[off] == '\t' || text[off] == '\n' || text[off] == '\r')) {
            off++;
        }
        if (off < size) {
            trailing = 1;
            bad = off;
            why = "text after the end of the JSON value";
        }
    }
    if (!root && !skc_json_scan(text, size, &bad, &why)) {
        const char *at = end ? end : cJSON_GetErrorPtr();
        bad = at && at >= text ? (size_t)(at - text) : 0;
        why = "not valid JSON";
    }
    if (!root || trailing) {
        int line, column;
        skc_json_line_column(text, size, bad, &line, &column);
        char near[24];
        size_t n = 0;
        while (n + 1 < sizeof(near) && bad + n < size && text[bad + n] != '\n' &&
               text[bad + n] != '\r' && text[bad + n] != '\0') {
            near[n] = text[bad + n];
            n++;
        }
        near[n] = '\0';
        if (n) {
            map_error(&p, SKC_MSG_MAP_SYNTAX, NULL, "line %d, column %d: %s at \"%s\"", line,
                      column, why, near);
        } else {
            map_error(&p, SKC_MSG_MAP_SYNTAX, NULL, "line %d, column %d: %s", line, column, why);
        }
        cJSON_Delete(root);
        return NULL;
    }
    if (!cJSON_IsObject(root)) {
        map_error(&p, SKC_MSG_MAP_TYPE, NULL, "a map is a JSON object, got %s", json_kind(root));
        cJSON_Delete(root);
        return NULL;
    }

    skc_map *map = map_new(name);
    if (!map) {
        map_error(&p, SKC_MSG_OUT_OF_MEMORY, NULL, "out of memory");
        cJSON_Delete(root);
        return NULL;
    }

    static const char *const keys[] = {
        "version",     "root",       "auto_match",   "rest",
        "translation", "unit_scale", "height_ratio", "source_rotation",
        "up",          "feet",       "bones",        "clips",
        NULL};
    check_keys(&p, root, "", keys);

    const cJSON *v;
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "version")) != NULL) {
        double version = 0.0;
        if (get_number(&p, v, "version", &version) == 0 && version != SKC_MAP_VERSION) {
            map_error(&p, SKC_MSG_MAP_BAD_VALUE, "version",
                      "this skelconv reads map version %d, not %g", SKC_MAP_VERSION, version);
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "root")) != NULL) {
        parse_root(&p, map, v);
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "auto_match")) != NULL) {
        get_bool(&p, v, "auto_match", &map->auto_match);
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "rest")) != NULL) {
        int e = 0;
        if (get_enum(&p, v, "rest", rest_names, &e) == 0) {
            map->rest = (skc_map_rest)e;
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "translation")) != NULL) {
        int e = 0;
        if (get_enum(&p, v, "translation", translation_names, &e) == 0) {
            map->translation = (skc_map_translation)e;
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "unit_scale")) != NULL) {
        if (get_number(&p, v, "unit_scale", &map->unit_scale) == 0 && !(map->unit_scale > 0.0)) {
            map_error(&p, SKC_MSG_MAP_BAD_VALUE, "unit_scale", "must be > 0");
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "height_ratio")) != NULL) {
        if (cJSON_IsString(v) && v->valuestring && strcmp(v->valuestring, "auto") == 0) {
            map->has_height_ratio = 0;
        } else if (cJSON_IsNumber(v)) {
            if (get_number(&p, v, "height_ratio", &map->height_ratio) == 0) {
                if (map->height_ratio > 0.0) {
                    map->has_height_ratio = 1;
                } else {
                    map_error(&p, SKC_MSG_MAP_BAD_VALUE, "height_ratio", "must be > 0");
                }
            }
        } else {
            map_error(&p, SKC_MSG_MAP_TYPE, "height_ratio", "expected a number or \"auto\", got %s",
                      json_kind(v));
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "source_rotation")) != NULL) {
        float deg[3] = {0.0f, 0.0f, 0.0f};
        if (get_vec3(&p, v, "source_rotation", deg) == 0) {
            skc_map_euler_to_quat(map->source_rotation, deg);
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "up")) != NULL) {
        parse_up(&p, map, v);
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "feet")) != NULL) {
        parse_feet(&p, map, v);
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "bones")) != NULL) {
        if (!cJSON_IsObject(v)) {
            map_error(&p, SKC_MSG_MAP_TYPE, "bones",
                      "expected an object of target bone: source bone, got %s", json_kind(v));
        } else {
            for (const cJSON *b = v->child; b; b = b->next) {
                parse_bone(&p, map, b);
            }
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(root, "clips")) != NULL) {
        if (!cJSON_IsArray(v)) {
            map_error(&p, SKC_MSG_MAP_TYPE, "clips", "expected an array, got %s", json_kind(v));
        } else {
            int i = 0;
            for (const cJSON *c = v->child; c; c = c->next, ++i) {
                parse_clip(&p, map, c, i);
            }
        }
    }
    cJSON_Delete(root);

    if (p.errors) {
        skc_map_free(map);
        return NULL;
    }
    return map;
}

skc_map *skc_map_load(const char *path, skc_logger *log)
{
    char *text = NULL;
    size_t size = 0;
    switch (path ? skc_file_read(path, SKC_MAP_MAX_FILE_BYTES, &text, &size)
                 : SKC_READ_CANNOT_OPEN) {
    case SKC_READ_OK:
        break;
    case SKC_READ_CANNOT_OPEN:
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_NOT_FOUND, path ? path : "",
                "cannot open the retarget map");
        return NULL;
    case SKC_READ_NO_MEMORY:
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path,
                "out of memory reading the retarget map");
        return NULL;
    case SKC_READ_TOO_LARGE:
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_LIMIT_EXCEEDED, path,
                "retarget map larger than %u bytes", SKC_MAP_MAX_FILE_BYTES);
        return NULL;
    case SKC_READ_ERROR:
    default:
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNREADABLE, path,
                "cannot read the retarget map");
        return NULL;
    }
    skc_map *map = skc_map_parse(text, size, path, log);
    free(text);
    return map;
}

void skc_map_free(skc_map *map)
{
    if (!map) {
        return;
    }
    for (size_t i = 0; i < map->bone_count; ++i) {
        free(map->bones[i].target);
        free(map->bones[i].source);
    }
    free(map->bones);
    for (size_t i = 0; i < map->foot_count; ++i) {
        free(map->feet[i]);
    }
    free(map->feet);
    free(map->foot_joints);
    for (size_t i = 0; i < map->clip_count; ++i) {
        free(map->clips[i].name);
        free(map->clips[i].anim_name);
        free(map->clips[i].base);
    }
    free(map->clips);
    free(map->target_root);
    free(map->source_root);
    free(map->path);
    free(map);
}

/* ---- validation ------------------------------------------------------------ */

static int edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) {
        return 99;
    }
    int row[64];
    for (size_t j = 0; j <= lb; ++j) {
        row[j] = (int)j;
    }
    for (size_t i = 1; i <= la; ++i) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; ++j) {
            int up = row[j];
            int cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int best = diag + cost;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            if (up + 1 < best)
                best = up + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

static int contains_nocase(const char *hay, const char *needle)
{
    size_t n = strlen(needle);
    if (n < 3) {
        return 0;
    }
    for (const char *h = hay; *h; ++h) {
        size_t i = 0;
        while (i < n && h[i] && tolower((unsigned char)h[i]) == tolower((unsigned char)needle[i])) {
            i++;
        }
        if (i == n) {
            return 1;
        }
    }
    return 0;
}

/* Up to three joint names close to `name` (edit distance, or one name inside
 * the other), as `, did you mean "a", "b"?`, or "" when none is close. */
static void close_names(char *out, size_t size, const skc_model *model, const char *name)
{
    int best[3] = {-1, -1, -1};
    int score[3] = {1 << 30, 1 << 30, 1 << 30};
    int limit = (int)strlen(name) / 3;
    if (limit < 2) {
        limit = 2;
    }
    for (size_t j = 0; j < model->joint_count; ++j) {
        const char *cand = model->joints[j].name ? model->joints[j].name : "";
        int d = edit_distance(name, cand);
        if (d > limit && !contains_nocase(cand, name) && !contains_nocase(name, cand)) {
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            if (d < score[k]) {
                for (int m = 2; m > k; --m) {
                    score[m] = score[m - 1];
                    best[m] = best[m - 1];
                }
                score[k] = d;
                best[k] = (int)j;
                break;
            }
        }
    }
    out[0] = '\0';
    if (best[0] < 0) {
        return;
    }
    size_t used = (size_t)snprintf(out, size, ", did you mean ");
    for (int k = 0; k < 3 && best[k] >= 0 && used < size; ++k) {
        int n = snprintf(out + used, size - used, "%s\"%s\"", k ? " or " : "",
                         model->joints[best[k]].name);
        if (n < 0) {
            break;
        }
        used += (size_t)n;
    }
    if (used < size) {
        snprintf(out + used, size - used, "?");
    }
}

static int is_ancestor(const skc_model *model, int ancestor, int joint)
{
    for (int j = joint >= 0 ? model->joints[joint].parent : -1; j >= 0;
         j = model->joints[j].parent) {
        if (j == ancestor) {
            return 1;
        }
        if (j >= (int)model->joint_count) {
            break;
        }
    }
    return 0;
}

static int find_anim(const skc_model *model, const char *name)
{
    for (size_t i = 0; i < model->anim_count; ++i) {
        if (model->anims[i].name && strcmp(model->anims[i].name, name) == 0) {
            return (int)i;
        }
    }
    return -1;
}

static void anim_names(char *out, size_t size, const skc_model *model)
{
    size_t used = 0;
    out[0] = '\0';
    for (size_t i = 0; i < model->anim_count && used < size; ++i) {
        int n = snprintf(out + used, size - used, "%s%zu \"%s\"", i ? ", " : "", i,
                         model->anims[i].name ? model->anims[i].name : "");
        if (n < 0) {
            break;
        }
        used += (size_t)n;
    }
    if (!model->anim_count) {
        snprintf(out, size, "none");
    }
}

static int add_bone(skc_map *map, const char *target, const char *source)
{
    skc_map_bone *grown = realloc(map->bones, (map->bone_count + 1) * sizeof(*grown));
    if (!grown) {
        return -1;
    }
    map->bones = grown;
    skc_map_bone *b = &map->bones[map->bone_count];
    memset(b, 0, sizeof(*b));
    b->target = skc_strdup(target);
    b->source = skc_strdup(source);
    b->target_joint = -1;
    b->source_joint = -1;
    skr_quat_identity(b->offset);
    if (!b->target || !b->source) {
        free(b->target);
        free(b->source);
        return -1;
    }
    map->bone_count++;
    return 0;
}

static int validate_bones(map_parser *p, skc_map *map, const skc_model *target,
                          const skc_model *source)
{
    char hint[256];
    char where[512];
    for (size_t i = 0; i < map->bone_count; ++i) {
        skc_map_bone *b = &map->bones[i];
        path_join(where, sizeof(where), "bones", b->target);
        b->target_joint = skc_model_find_joint(target, b->target);
        if (b->target_joint < 0) {
            close_names(hint, sizeof(hint), target, b->target);
            map_error(p, SKC_MSG_MAP_UNKNOWN_BONE, where, "the target has no bone \"%s\"%s",
                      b->target, hint);
        }
        b->source_joint = skc_model_find_joint(source, b->source);
        if (b->source_joint < 0) {
            close_names(hint, sizeof(hint), source, b->source);
            map_error(p, SKC_MSG_MAP_UNKNOWN_BONE, where, "the source has no bone \"%s\"%s",
                      b->source, hint);
        }
        for (size_t k = 0; k < i; ++k) {
            if (b->source_joint >= 0 && map->bones[k].source_joint == b->source_joint) {
                map_error(p, SKC_MSG_MAP_DUPLICATE_BONE, where,
                          "source bone \"%s\" is already mapped to \"%s\"", b->source,
                          map->bones[k].target);
                break;
            }
        }
    }
    return p->errors ? -1 : 0;
}

static int validate_root(map_parser *p, skc_map *map, const skc_model *target,
                         const skc_model *source)
{
    char hint[256];
    if (map->target_root) {
        const char *where = map->source_root ? "root.target" : "root";
        int tj = skc_model_find_joint(target, map->target_root);
        if (tj < 0) {
            close_names(hint, sizeof(hint), target, map->target_root);
            map_error(p, SKC_MSG_MAP_UNKNOWN_BONE, where, "the target has no bone \"%s\"%s",
                      map->target_root, hint);
            return -1;
        }
        int found = -1;
        for (size_t i = 0; i < map->bone_count; ++i) {
            if (map->bones[i].target_joint == tj) {
                found = (int)i;
            }
        }
        if (map->source_root) {
            int sj = skc_model_find_joint(source, map->source_root);
            if (sj < 0) {
                close_names(hint, sizeof(hint), source, map->source_root);
                map_error(p, SKC_MSG_MAP_UNKNOWN_BONE, "root.source",
                          "the source has no bone \"%s\"%s", map->source_root, hint);
                return -1;
            }
            if (found >= 0 && map->bones[found].source_joint != sj) {
                map_error(p, SKC_MSG_MAP_DUPLICATE_BONE, "root.source",
                          "\"%s\" but bones.%s maps \"%s\"", map->source_root, map->target_root,
                          map->bones[found].source);
                return -1;
            }
            if (found < 0) {
                for (size_t i = 0; i < map->bone_count; ++i) {
                    if (map->bones[i].source_joint == sj) {
                        map_error(p, SKC_MSG_MAP_DUPLICATE_BONE, "root.source",
                                  "source bone \"%s\" is already mapped to \"%s\"",
                                  map->source_root, map->bones[i].target);
                        return -1;
                    }
                }
                if (add_bone(map, map->target_root, map->source_root) != 0) {
                    map_error(p, SKC_MSG_OUT_OF_MEMORY, "root", "out of memory");
                    return -1;
                }
                map->bones[map->bone_count - 1].target_joint = tj;
                map->bones[map->bone_count - 1].source_joint = sj;
            }
        } else if (found < 0) {
            map_error(p, SKC_MSG_MAP_UNKNOWN_BONE, where,
                      "\"%s\" is not mapped in \"bones\" (or give root.source)", map->target_root);
            return -1;
        }
        map->target_root_joint = tj;
    } else if (map->source_root) {
        int sj = skc_model_find_joint(source, map->source_root);
        if (sj < 0) {
            close_names(hint, sizeof(hint), source, map->source_root);
            map_error(p, SKC_MSG_MAP_UNKNOWN_BONE, "root.source", "the source has no bone \"%s\"%s",
                      map->source_root, hint);
            return -1;
        }
        for (size_t i = 0; i < map->bone_count; ++i) {
            if (map->bones[i].source_joint == sj) {
                map->target_root_joint = map->bones[i].target_joint;
            }
        }
        if (map->target_root_joint < 0) {
            map_error(p, SKC_MSG_MAP_UNKNOWN_BONE, "root.source",
                      "\"%s\" is not mapped in \"bones\" (give root.target)", map->source_root);
            return -1;
        }
    } else {
        /* The top of the mapped hierarchy: among mapped bones with no mapped
         * ancestor, the one with most mapped descendants (the hips, not a
         * stray prop bone), the lower index on a tie. */
        int best = -1, best_count = -1;
        for (size_t i = 0; i < map->bone_count; ++i) {
            int tj = map->bones[i].target_joint;
            int covered = 0, count = 0;
            for (size_t k = 0; k < map->bone_count; ++k) {
                int other = map->bones[k].target_joint;
                if (is_ancestor(target, other, tj))
                    covered = 1;
                if (is_ancestor(target, tj, other))
                    count++;
            }
            if (covered) {
                continue;
            }
            if (count > best_count || (count == best_count && tj < best)) {
                best = tj;
                best_count = count;
            }
        }
        map->target_root_joint = best;
    }
    for (size_t i = 0; i < map->bone_count; ++i) {
        if (map->bones[i].target_joint == map->target_root_joint) {
            map->source_root_joint = map->bones[i].source_joint;
        }
    }
    return 0;
}

/* "feet" are target joints; "speed": "auto" needs them. */
static int validate_feet(map_parser *p, skc_map *map, const skc_model *target)
{
    int errors = p->errors;
    free(map->foot_joints);
    map->foot_joints = malloc((map->foot_count ? map->foot_count : 1) * sizeof(int));
    if (!map->foot_joints) {
        map_error(p, SKC_MSG_OUT_OF_MEMORY, "feet", "out of memory");
        return -1;
    }
    for (size_t i = 0; i < map->foot_count; ++i) {
        map->foot_joints[i] = skc_model_find_joint(target, map->feet[i]);
        if (map->foot_joints[i] < 0) {
            char where[64], hint[512];
            snprintf(where, sizeof(where), "feet[%zu]", i);
            close_names(hint, sizeof(hint), target, map->feet[i]);
            map_error(p, SKC_MSG_MAP_UNKNOWN_BONE, where, "the target has no joint \"%s\"%s",
                      map->feet[i], hint);
        }
    }
    for (size_t i = 0; i < map->clip_count; ++i) {
        if (map->clips[i].speed_auto && map->foot_count == 0) {
            char where[64];
            snprintf(where, sizeof(where), "clips[%zu].speed", i);
            map_error(p, SKC_MSG_MAP_BAD_VALUE, where,
                      "\"auto\" measures the speed from the feet: list them in \"feet\"");
        }
    }
    return p->errors != errors ? -1 : 0;
}

static int validate_clips(map_parser *p, skc_map *map, const skc_model *target,
                          const skc_model *source)
{
    char names[512];
    char where[64];
    if (map->clip_count == 0) {
        /* No "clips": one clip per source anim, under its own name. */
        if (source->anim_count == 0) {
            map_error(p, SKC_MSG_MAP_UNKNOWN_CLIP, NULL, "the motion file has no animation");
            return -1;
        }
        map->clips = calloc(source->anim_count, sizeof(*map->clips));
        if (!map->clips) {
            map_error(p, SKC_MSG_OUT_OF_MEMORY, NULL, "out of memory");
            return -1;
        }
        map->clip_count = source->anim_count;
        map->clips_implicit = 1;
        for (size_t i = 0; i < source->anim_count; ++i) {
            skc_map_clip *c = &map->clips[i];
            c->anim_index = (int)i;
            c->loop = 1;
            c->direction[2] = 1.0f;
            c->base_anim = -1;
        }
    }
    for (size_t i = 0; i < map->clip_count; ++i) {
        skc_map_clip *c = &map->clips[i];
        snprintf(where, sizeof(where), "clips[%zu]", i);
        char sub[96];
        c->source_anim = -1;
        if (c->anim_name) {
            snprintf(sub, sizeof(sub), "%s.anim", where);
            c->source_anim = find_anim(source, c->anim_name);
            if (c->source_anim < 0) {
                anim_names(names, sizeof(names), source);
                map_error(p, SKC_MSG_MAP_UNKNOWN_CLIP, sub,
                          "the motion file has no anim \"%s\" (it has: %s)", c->anim_name, names);
                continue;
            }
        } else if (c->anim_index >= 0) {
            snprintf(sub, sizeof(sub), "%s.anim", where);
            if ((size_t)c->anim_index >= source->anim_count) {
                anim_names(names, sizeof(names), source);
                map_error(p, SKC_MSG_MAP_UNKNOWN_CLIP, sub,
                          "anim index %d is out of range (the motion file has: %s)", c->anim_index,
                          names);
                continue;
            }
            c->source_anim = c->anim_index;
        } else if (source->anim_count == 1) {
            c->source_anim = 0;
        } else {
            anim_names(names, sizeof(names), source);
            map_error(p, SKC_MSG_MAP_UNKNOWN_CLIP, where,
                      source->anim_count ? "the motion file has several anims; "
                                           "choose one with \"anim\" (it has: %s)"
                                         : "the motion file has no animation (%s)",
                      names);
            continue;
        }
        const skc_anim *a = &source->anims[c->source_anim];
        if (!c->name) {
            if (a->name && a->name[0]) {
                c->name = skc_strdup(a->name);
            } else {
                char made[32];
                snprintf(made, sizeof(made), "anim%d", c->source_anim);
                c->name = skc_strdup(made);
            }
            if (!c->name) {
                map_error(p, SKC_MSG_OUT_OF_MEMORY, where, "out of memory");
                continue;
            }
        }
        double duration = a->duration;
        if (c->has_start && c->start > duration + 1e-9) {
            snprintf(sub, sizeof(sub), "%s.start", where);
            map_error(p, SKC_MSG_MAP_BAD_VALUE, sub, "%g is after the end of anim \"%s\" (%g s)",
                      c->start, a->name ? a->name : "", duration);
        }
        if (c->has_end && c->end > duration + 1e-6) {
            snprintf(sub, sizeof(sub), "%s.end", where);
            map_error(p, SKC_MSG_MAP_BAD_VALUE, sub, "%g is after the end of anim \"%s\" (%g s)",
                      c->end, a->name ? a->name : "", duration);
        }
        if (c->has_end && !c->has_start && c->end <= 0.0) {
            snprintf(sub, sizeof(sub), "%s.end", where);
            map_error(p, SKC_MSG_MAP_BAD_VALUE, sub, "must be greater than 0");
        }
        c->base_anim = -1;
        if (c->base) {
            snprintf(sub, sizeof(sub), "%s.base", where);
            c->base_anim = find_anim(target, c->base);
            if (c->base_anim < 0) {
                anim_names(names, sizeof(names), target);
                map_error(p, SKC_MSG_MAP_UNKNOWN_CLIP, sub,
                          "the target has no clip \"%s\" (it has: %s)", c->base, names);
            } else {
                double bd = target->anims[c->base_anim].duration;
                const char *late = c->has_base_start && c->base_start > bd + 1e-6 ? "base_start"
                                   : c->has_base_end && c->base_end > bd + 1e-6   ? "base_end"
                                                                                  : NULL;
                if (late) {
                    snprintf(sub, sizeof(sub), "%s.%s", where, late);
                    map_error(p, SKC_MSG_MAP_BAD_VALUE, sub,
                              "%g is after the end of clip \"%s\" (%g s)",
                              late[5] == 's' ? c->base_start : c->base_end, c->base, bd);
                }
            }
        }
        snprintf(sub, sizeof(sub), "%s.name", where);
        if (find_anim(target, c->name) >= 0) {
            map_error(p, SKC_MSG_DUPLICATE_CLIP, map->clips_implicit ? NULL : sub,
                      "the target already has a clip \"%s\"%s", c->name,
                      map->clips_implicit ? " (name the output: \"clips\": [{\"name\": ...}])"
                                          : "");
        }
        for (size_t k = 0; k < i; ++k) {
            if (map->clips[k].name && strcmp(map->clips[k].name, c->name) == 0) {
                map_error(p, SKC_MSG_DUPLICATE_CLIP, sub,
                          "clip \"%s\" is produced twice (also by clips[%zu])", c->name, k);
            }
        }
    }
    return p->errors ? -1 : 0;
}

/* Animated source bones that neither drive a target bone nor move one that
 * does (an unmapped ancestor's motion reaches its mapped descendants through
 * model space, so it is used). */
static void warn_unused(map_parser *p, const skc_map *map, const skc_model *source)
{
    char list[640];
    size_t used = 0;
    int count = 0;
    list[0] = '\0';
    for (size_t j = 0; j < source->joint_count; ++j) {
        int animated = 0;
        for (size_t c = 0; c < map->clip_count && !animated; ++c) {
            int ai = map->clips[c].source_anim;
            if (ai < 0) {
                continue;
            }
            const skc_anim *a = &source->anims[ai];
            for (size_t ch = 0; ch < a->channel_count; ++ch) {
                if (a->channels[ch].joint == j &&
                    (a->channels[ch].rotation_count || a->channels[ch].translation_count ||
                     a->channels[ch].scale_count)) {
                    animated = 1;
                }
            }
        }
        if (!animated) {
            continue;
        }
        int in_use = 0;
        for (size_t b = 0; b < map->bone_count && !in_use; ++b) {
            int sj = map->bones[b].source_joint;
            in_use = sj == (int)j || is_ancestor(source, (int)j, sj);
        }
        if (in_use) {
            continue;
        }
        count++;
        if (used + 64 < sizeof(list)) {
            int n = snprintf(list + used, sizeof(list) - used, "%s\"%s\"", count > 1 ? ", " : "",
                             source->joints[j].name ? source->joints[j].name : "");
            if (n > 0) {
                used += (size_t)n;
            }
        } else if (used + 5 < sizeof(list) && list[used - 1] != '.') {
            used += (size_t)snprintf(list + used, sizeof(list) - used, ", ...");
        }
    }
    if (count) {
        skc_log(p->log, SKC_LEVEL_WARNING, SKC_MSG_MAP_UNUSED_BONE, p->name,
                "bones: %d animated source bone%s drive%s nothing: %s", count,
                count == 1 ? "" : "s", count == 1 ? "s" : "", list);
    }
}

int skc_map_validate(skc_map *map, const skc_model *target, const skc_model *source,
                     skc_logger *log)
{
    map_parser p = {map && map->path ? map->path : "", log, 0};
    if (!map || !target || !source) {
        map_error(&p, SKC_MSG_USAGE, NULL, "skc_map_validate: missing argument");
        return -1;
    }
    if (validate_bones(&p, map, target, source) != 0) {
        return -1;
    }
    if (map->auto_match) {
        for (size_t tj = 0; tj < target->joint_count; ++tj) {
            const char *name = target->joints[tj].name;
            int sj = name ? skc_model_find_joint(source, name) : -1;
            if (sj < 0) {
                continue;
            }
            int taken = 0;
            for (size_t b = 0; b < map->bone_count && !taken; ++b) {
                taken = map->bones[b].target_joint == (int)tj || map->bones[b].source_joint == sj;
            }
            if (taken) {
                continue;
            }
            if (add_bone(map, name, name) != 0) {
                map_error(&p, SKC_MSG_OUT_OF_MEMORY, "auto_match", "out of memory");
                return -1;
            }
            map->bones[map->bone_count - 1].target_joint = (int)tj;
            map->bones[map->bone_count - 1].source_joint = sj;
        }
    }
    if (validate_root(&p, map, target, source) != 0) {
        return -1;
    }
    if (map->bone_count == 0) {
        map_error(&p, SKC_MSG_MAP_NO_MATCH, "bones", "no target bone is mapped to a source bone");
        return -1;
    }
    if (validate_feet(&p, map, target) != 0) {
        return -1;
    }
    if (validate_clips(&p, map, target, source) != 0) {
        return -1;
    }
    warn_unused(&p, map, source);
    return 0;
}

/* ---- a map for the model's own clips ------------------------------------ */

int skc_map_validate_own(skc_map *map, const skc_model *model, skc_logger *log)
{
    map_parser p = {map && map->path ? map->path : "", log, 0};
    if (!map || !model) {
        map_error(&p, SKC_MSG_USAGE, NULL, "skc_map_validate_own: missing argument");
        return -1;
    }
    /* Everything about a second skeleton means nothing here: say so rather
     * than ignore it. */
    const char *bad = map->bone_count    ? "bones"
                      : map->auto_match  ? "auto_match"
                      : map->source_root ? "root.source"
                                         : NULL;
    if (bad) {
        map_error(&p, SKC_MSG_MAP_BAD_VALUE, bad,
                  "a map for the model's own clips (--map before any --anim) maps no "
                  "bones; put --anim FILE before --map to retarget a motion file");
        return -1;
    }
    char names[512];
    if (map->clip_count == 0) {
        map_error(&p, SKC_MSG_MAP_NO_MATCH, "clips",
                  "a map for the model's own clips needs \"clips\" naming them");
        return -1;
    }
    if (model->anim_count == 0) {
        map_error(&p, SKC_MSG_MAP_UNKNOWN_CLIP, "clips",
                  "the model has no clips of its own; put --anim FILE before --map");
        return -1;
    }
    if (validate_feet(&p, map, model) != 0) {
        return -1;
    }
    map->target_root_joint = -1;
    map->source_root_joint = -1;
    if (map->target_root) {
        map->target_root_joint = skc_model_find_joint(model, map->target_root);
        if (map->target_root_joint < 0) {
            char hint[512];
            close_names(hint, sizeof(hint), model, map->target_root);
            map_error(&p, SKC_MSG_MAP_UNKNOWN_BONE, "root", "the model has no joint \"%s\"%s",
                      map->target_root, hint);
        }
    }
    for (size_t i = 0; i < map->clip_count; ++i) {
        skc_map_clip *c = &map->clips[i];
        char where[64], sub[96];
        snprintf(where, sizeof(where), "clips[%zu]", i);
        c->source_anim = -1;
        c->base_anim = -1;
        /* "anim" picks the clip and "name" renames it; "name" alone picks. */
        const char *pick = c->anim_name ? c->anim_name : c->anim_index < 0 ? c->name : NULL;
        snprintf(sub, sizeof(sub), "%s.%s", where,
                 c->anim_name || c->anim_index >= 0 ? "anim" : "name");
        if (pick) {
            c->source_anim = find_anim(model, pick);
        } else if (c->anim_index >= 0) {
            c->source_anim = (size_t)c->anim_index < model->anim_count ? c->anim_index : -1;
        } else if (model->anim_count == 1) {
            c->source_anim = 0;
        }
        if (c->source_anim < 0) {
            anim_names(names, sizeof(names), model);
            if (pick) {
                map_error(&p, SKC_MSG_MAP_UNKNOWN_CLIP, sub,
                          "the model has no clip \"%s\" (it has: %s)", pick, names);
            } else if (c->anim_index >= 0) {
                map_error(&p, SKC_MSG_MAP_UNKNOWN_CLIP, sub,
                          "anim index %d is out of range (the model has: %s)", c->anim_index,
                          names);
            } else {
                map_error(&p, SKC_MSG_MAP_UNKNOWN_CLIP, where,
                          "the model has several clips; choose one with \"anim\" or \"name\" "
                          "(it has: %s)",
                          names);
            }
            continue;
        }
        const char *only = c->has_start ? "start" : c->has_end ? "end" : c->base ? "base" : NULL;
        if (only) {
            snprintf(sub, sizeof(sub), "%s.%s", where, only);
            map_error(&p, SKC_MSG_MAP_BAD_VALUE, sub,
                      "only for clips from an --anim file; the model's own clips keep "
                      "their length and their motion");
        }
        for (size_t k = 0; k < i; ++k) {
            if (map->clips[k].source_anim == c->source_anim) {
                map_error(&p, SKC_MSG_DUPLICATE_CLIP, where,
                          "clip \"%s\" is already set by clips[%zu]",
                          model->anims[c->source_anim].name, k);
            }
        }
        const char *own =
            model->anims[c->source_anim].name ? model->anims[c->source_anim].name : "";
        if (!c->name) {
            c->name = skc_strdup(own);
            if (!c->name) {
                map_error(&p, SKC_MSG_OUT_OF_MEMORY, where, "out of memory");
                continue;
            }
        }
        snprintf(sub, sizeof(sub), "%s.name", where);
        int other = find_anim(model, c->name);
        if (other >= 0 && other != c->source_anim) {
            map_error(&p, SKC_MSG_DUPLICATE_CLIP, sub, "the model already has a clip \"%s\"",
                      c->name);
        }
        for (size_t k = 0; k < i; ++k) {
            if (map->clips[k].name && strcmp(map->clips[k].name, c->name) == 0) {
                map_error(&p, SKC_MSG_DUPLICATE_CLIP, sub,
                          "clip \"%s\" is produced twice (also by clips[%zu])", c->name, k);
            }
        }
    }
    return p.errors ? -1 : 0;
}
