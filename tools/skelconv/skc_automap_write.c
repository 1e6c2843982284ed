/*
 * skc_automap_write.c - a suggested map as map JSON, and as a text report
 * of the two skeletons side by side (skc_automap_write and
 * skc_automap_report in skc_automap.h).
 *
 * The JSON is written by hand rather than printed by cJSON so that it
 * reads like the maps in assets/maps: one bone a line or three, comments
 * as arrays of short strings.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_automap.h"
#include "skc_pipeline.h"
#include "skc_pose.h"

/* ---- a growing text ------------------------------------------------------ */

typedef struct text {
    char *s;
    size_t n, cap;
    int failed;
} text;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void
put(text *t, const char *fmt, ...)
{
    if (t->failed) {
        return;
    }
    for (;;) {
        va_list args;
        va_start(args, fmt);
        int n = vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, args);
        va_end(args);
        if (n < 0) {
            t->failed = 1;
            return;
        }
        if (t->s && t->n + (size_t)n < t->cap) {
            t->n += (size_t)n;
            return;
        }
        size_t cap = t->cap ? t->cap : 4096;
        while (cap <= t->n + (size_t)n) {
            cap *= 2;
        }
        char *grown = realloc(t->s, cap);
        if (!grown) {
            t->failed = 1;
            return;
        }
        t->s = grown;
        t->cap = cap;
    }
}

/* s as a JSON string, quotes included. */
static void put_string(text *t, const char *s)
{
    put(t, "\"");
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; ++p) {
        if (*p == '"' || *p == '\\') {
            put(t, "\\%c", *p);
        } else if (*p < 0x20) {
            put(t, "\\u%04x", *p);
        } else {
            put(t, "%c", *p);
        }
    }
    put(t, "\"");
}

/* A comment line, continued on further lines at spaces so that none is
 * much longer than 96 characters. */
static void put_comment_line(text *t, const char *indent, const char *line, int *first)
{
    const size_t width = 96;
    const char *p = line;
    while (*p) {
        size_t len = strlen(p);
        size_t take = len;
        if (len > width) {
            take = width;
            while (take > width / 2 && p[take] != ' ') {
                --take;
            }
            if (p[take] != ' ') {
                take = width;
            }
        }
        char chunk[256];
        size_t n = take < sizeof(chunk) - 1 ? take : sizeof(chunk) - 1;
        memcpy(chunk, p, n);
        chunk[n] = '\0';
        put(t, "%s\n%s", *first ? "" : ",", indent);
        put_string(t, chunk);
        *first = 0;
        p += n;
        while (*p == ' ') {
            ++p;
        }
    }
}

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path ? path : "", '/');
    return slash ? slash + 1 : path ? path : "";
}

static const char *joint_name(const skc_model *m, int j)
{
    return j >= 0 && (size_t)j < m->joint_count && m->joints[j].name ? m->joints[j].name : "";
}

static void axis_text(char *out, size_t size, const float v[3])
{
    static const char *const names[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        if (v[a] == 1.0f || v[a] == -1.0f) {
            snprintf(out, size, "%s%s", v[a] < 0.0f ? "-" : "+", names[a]);
            return;
        }
    }
    snprintf(out, size, "(%.3f %.3f %.3f)", (double)v[0], (double)v[1], (double)v[2]);
}

static int paired_target(const skc_automap *map, int j)
{
    for (size_t i = 0; i < map->pair_count; ++i) {
        if (map->pairs[i].target == j) {
            return (int)i;
        }
    }
    return -1;
}

static int paired_source(const skc_automap *map, int j)
{
    for (size_t i = 0; i < map->pair_count; ++i) {
        if (map->pairs[i].source == j) {
            return (int)i;
        }
    }
    return -1;
}

static int animated(const skc_model *m, int j)
{
    for (size_t a = 0; a < m->anim_count; ++a) {
        for (size_t c = 0; c < m->anims[a].channel_count; ++c) {
            if (m->anims[a].channels[c].joint == (uint32_t)j) {
                return 1;
            }
        }
    }
    return 0;
}

/* "Target bones not mapped ...: a, b, c" as one line for the comment. */
static void unmapped_line(text *t, const skc_automap *map, int target, const char *intro)
{
    const skc_model *m = target ? map->target_model : map->source_model;
    const skc_body *b = target ? &map->target : &map->source;
    text line = {0};
    put(&line, "%s", intro);
    int n = 0;
    for (size_t j = 0; j < m->joint_count; ++j) {
        int used = target ? paired_target(map, (int)j) >= 0 : paired_source(map, (int)j) >= 0;
        int counts = target ? b->joints[j].relevant : animated(m, (int)j);
        if (!used && counts) {
            put(&line, "%s%s", n++ ? ", " : " ", joint_name(m, (int)j));
        }
    }
    if (n == 0) {
        put(&line, " none");
    }
    put(&line, ".");
    if (line.failed) {
        t->failed = 1;
    } else {
        int first = 0;
        put_comment_line(t, "    ", line.s, &first);
    }
    free(line.s);
}

static void body_line(char *out, size_t size, const char *role, const char *file,
                      const skc_model *m, const skc_body *b)
{
    char up[32], fwd[32];
    axis_text(up, sizeof(up), b->up);
    axis_text(fwd, sizeof(fwd), b->forward);
    int n = snprintf(out, size, "%s %s: %zu joints, stands along %s and faces %s (%s).", role,
                     base_name(file), m->joint_count, up, fwd, b->facing_why);
    if (n > 0 && (size_t)n < size && b->mirrored) {
        snprintf(out + n, size - (size_t)n,
                 " Its names put left on the right of the body, as in a file mirrored between "
                 "left- and right-handed axes: sides follow geometry, not names.");
    }
}

/* ---- the map ------------------------------------------------------------------ */

static void put_map_comment(text *t, const skc_automap *map)
{
    const skc_body *tb = &map->target, *sb = &map->source;
    const skc_model *tm = map->target_model, *sm = map->source_model;
    char line[768];
    int first = 1;
    put(t, "  \"comment\": [");
    snprintf(line, sizeof(line),
             "Suggested by skelconv %s: skelconv --suggest-map %s %s. Bake with: skelconv %s "
             "--anim %s --map THIS.json -o OUT.pack",
             SKC_VERSION, base_name(map->target_file), base_name(map->source_file),
             base_name(map->target_file), base_name(map->source_file));
    put_comment_line(t, "    ", line, &first);
    body_line(line, sizeof(line), "Target", map->target_file, tm, tb);
    put_comment_line(t, "    ", line, &first);
    body_line(line, sizeof(line), "Source", map->source_file, sm, sb);
    put_comment_line(t, "    ", line, &first);
    if (map->has_rotation) {
        snprintf(line, sizeof(line),
                 "Axes: source_rotation [%g, %g, %g] turns the source to stand and face as the "
                 "target does.",
                 (double)map->euler[0], (double)map->euler[1], (double)map->euler[2]);
    } else {
        snprintf(line, sizeof(line), "Axes: both stand and face alike; no source_rotation.");
    }
    put_comment_line(t, "    ", line, &first);
    snprintf(line, sizeof(line),
             "Root: %s <- %s, translation \"scaled\" by height_ratio %.4g: %s's hips stand %.4g "
             "above its lowest joint, %s's %.4g (their legs), so the feet meet the floor.",
             joint_name(tm, tb->root), joint_name(sm, sb->root), map->height_ratio,
             base_name(map->target_file), (double)tb->height, base_name(map->source_file),
             (double)sb->height);
    put_comment_line(t, "    ", line, &first);
    float arm = -1.0f;
    for (size_t i = 0; i < map->pair_count; ++i) {
        if (map->pairs[i].part == SKC_PART_UPPERARM && map->pairs[i].rest_degrees > arm) {
            arm = map->pairs[i].rest_degrees;
        }
    }
    if (arm >= 0.0f) {
        snprintf(line, sizeof(line),
                 "Rest poses: the upper arms' rest directions differ by up to %.0f degrees%s. "
                 "Limbs use the default \"rest\": \"align\", which first turns each target bone "
                 "onto its source bone's rest direction; the torso uses \"delta\" (its rest "
                 "shape follows the body).",
                 (double)arm, arm > 20.0f ? " (T-pose against A-pose)" : "");
    } else {
        snprintf(line, sizeof(line),
                 "Rest poses: limbs use the default \"rest\": \"align\" (each target bone turned "
                 "onto its source bone's rest direction first); the torso uses \"delta\".");
    }
    put_comment_line(t, "    ", line, &first);
    char feet[256];
    snprintf(feet, sizeof(feet), "%s, %s", joint_name(tm, map->feet[0]),
             joint_name(tm, map->feet[1]));
    if (map->in_place) {
        snprintf(line, sizeof(line),
                 "Travel: the motion walks in place (its hips travel %.2f leg lengths a second), "
                 "so each clip's \"speed\": \"auto\" measures the walk from the feet (%s).",
                 (double)map->source_speed, feet);
    } else {
        snprintf(line, sizeof(line),
                 "Travel: the motion travels %.2f leg lengths a second; the root's scaled "
                 "translation carries it. \"feet\" (%s) are there for \"speed\": \"auto\".",
                 (double)map->source_speed, feet);
    }
    put_comment_line(t, "    ", line, &first);
    size_t sure = 0;
    for (size_t i = 0; i < map->pair_count; ++i) {
        sure += map->pairs[i].sure == SKC_AUTOMAP_SURE_HIGH;
    }
    snprintf(line, sizeof(line),
             "Pairs: %zu, %zu sure (structure, geometry and both names agree), %zu likely (a name "
             "says nothing); each bone's comment says why.",
             map->pair_count, sure, map->pair_count - sure);
    put_comment_line(t, "    ", line, &first);
    for (size_t i = 0; i < map->left_out_count; ++i) {
        const skc_automap_unpaired *u = &map->left_out[i];
        char who[160];
        if (u->target >= 0 && u->source >= 0) {
            snprintf(who, sizeof(who), "%s <- %s", joint_name(tm, u->target),
                     joint_name(sm, u->source));
        } else {
            snprintf(who, sizeof(who), "%s",
                     u->target >= 0 ? joint_name(tm, u->target) : joint_name(sm, u->source));
        }
        snprintf(line, sizeof(line), "Left out: %s: %s.", who, u->why);
        put_comment_line(t, "    ", line, &first);
    }
    unmapped_line(t, map, 1, "Target bones not mapped (they keep their rest pose):");
    unmapped_line(t, map, 0,
                  "Source bones not mapped (their motion still turns the mapped bones below "
                  "them):");
    put(t, "\n  ],\n");
}

int skc_automap_write(const skc_automap *map, char **out, size_t *size)
{
    text t = {0};
    const skc_model *tm = map->target_model, *sm = map->source_model;
    put(&t, "{\n  \"version\": 1,\n");
    put_map_comment(&t, map);
    char up[32];
    axis_text(up, sizeof(up), map->target.up);
    if (up[0] == '+' || up[0] == '-') {
        put(&t, "  \"up\": \"%s\",\n", up[0] == '+' ? up + 1 : up);
    } else {
        put(&t, "  \"up\": [%.6g, %.6g, %.6g],\n", (double)map->target.up[0],
            (double)map->target.up[1], (double)map->target.up[2]);
    }
    if (map->has_rotation) {
        put(&t, "  \"source_rotation\": [%g, %g, %g],\n", (double)map->euler[0],
            (double)map->euler[1], (double)map->euler[2]);
    }
    put(&t, "  \"root\": ");
    put_string(&t, joint_name(tm, map->target.root));
    put(&t, ",\n  \"height_ratio\": %.6g,\n  \"feet\": [", map->height_ratio);
    for (size_t i = 0; i < map->foot_count; ++i) {
        put(&t, "%s", i ? ", " : "");
        put_string(&t, joint_name(tm, map->feet[i]));
    }
    put(&t, "],\n  \"bones\": {");
    /* In the target's joint order, so the map reads like its tree. */
    int n = 0;
    for (size_t j = 0; j < tm->joint_count; ++j) {
        int i = paired_target(map, (int)j);
        if (i < 0) {
            continue;
        }
        const skc_automap_pair *p = &map->pairs[i];
        put(&t, "%s\n    ", n++ ? "," : "");
        put_string(&t, joint_name(tm, p->target));
        put(&t, ": {\n      \"source\": ");
        put_string(&t, joint_name(sm, p->source));
        if (p->is_root) {
            put(&t, ",\n      \"translation\": \"scaled\"");
        }
        if (p->rest == SKC_MAP_REST_DELTA) {
            put(&t, ",\n      \"rest\": \"delta\"");
        }
        put(&t, ",\n      \"comment\": ");
        put_string(&t, p->why);
        put(&t, "\n    }");
    }
    put(&t, "\n  },\n  \"clips\": [");
    for (size_t c = 0; c < map->clip_count; ++c) {
        const skc_anim *anim = &sm->anims[c];
        put(&t, "%s\n    {\"name\": ", c ? "," : "");
        put_string(&t, map->clip_names[c]);
        if (sm->anim_count > 1) {
            put(&t, ", \"anim\": %zu", c);
        }
        put(&t, ", \"loop\": true");
        if (map->in_place) {
            put(&t, ", \"speed\": \"auto\"");
        }
        put(&t, ",\n     \"comment\": ");
        char line[256];
        snprintf(line, sizeof(line), "%s's anim %zu ('%s', %.3g s), named after the motion file",
                 base_name(map->source_file), c, anim->name ? anim->name : "", anim->duration);
        put_string(&t, line);
        put(&t, "}");
    }
    put(&t, "\n  ]\n}\n");
    if (t.failed) {
        free(t.s);
        return -1;
    }
    *out = t.s;
    *size = t.n;
    return 0;
}

/* ---- the report ------------------------------------------------------------------- */

void skc_automap_report(const skc_automap *map, FILE *out)
{
    const skc_model *tm = map->target_model, *sm = map->source_model;
    const skc_body *tb = &map->target, *sb = &map->source;
    fprintf(out, "%-40s %-22s %-28s %s\n", base_name(map->target_file), "part",
            base_name(map->source_file), "sure");
    for (size_t j = 0; j < tm->joint_count; ++j) {
        const skc_body_joint *bj = &tb->joints[j];
        if (!bj->relevant) {
            continue;
        }
        int depth = skc_joint_depth(tm, j);
        char name[128], part[64];
        snprintf(name, sizeof(name), "%*s%s", 2 * (depth < 16 ? depth : 16), "",
                 joint_name(tm, (int)j));
        int i = paired_target(map, (int)j);
        part[0] = '\0';
        if (bj->part != SKC_PART_NONE) {
            if (bj->side != SKC_SIDE_NONE) {
                snprintf(part, sizeof(part), "%s %s", skc_side_name(bj->side),
                         skc_part_name(bj->part));
            } else {
                snprintf(part, sizeof(part), "%s", skc_part_name(bj->part));
            }
        } else if (bj->skipped) {
            snprintf(part, sizeof(part), "(helper or twist)");
        }
        const char *source = i >= 0 ? joint_name(sm, map->pairs[i].source) : "";
        const char *sure = i < 0                                         ? ""
                           : map->pairs[i].sure == SKC_AUTOMAP_SURE_HIGH ? "sure"
                                                                         : "likely";
        fprintf(out, "%-40s %-22s %s%-26s %s\n", name, part, i >= 0 ? "<- " : "   ", source, sure);
    }
    fprintf(out, "\nsource joints not paired:\n");
    int n = 0;
    for (size_t j = 0; j < sm->joint_count; ++j) {
        const skc_body_joint *bj = &sb->joints[j];
        if (!bj->relevant || paired_source(map, (int)j) >= 0) {
            continue;
        }
        char part[64] = "";
        if (bj->part != SKC_PART_NONE) {
            snprintf(part, sizeof(part), "%s%s%s", skc_side_name(bj->side), bj->side ? " " : "",
                     skc_part_name(bj->part));
        } else if (bj->skipped) {
            snprintf(part, sizeof(part), "(helper or twist)");
        }
        fprintf(out, "  %-38s %s\n", joint_name(sm, (int)j), part);
        n++;
    }
    if (!n) {
        fprintf(out, "  none\n");
    }
    if (map->left_out_count) {
        fprintf(out, "\nleft out:\n");
        for (size_t i = 0; i < map->left_out_count; ++i) {
            const skc_automap_unpaired *u = &map->left_out[i];
            fprintf(out, "  %s%s%s: %s\n", joint_name(tm, u->target),
                    u->target >= 0 && u->source >= 0 ? " <- " : "", joint_name(sm, u->source),
                    u->why);
        }
    }
    char line[768];
    fprintf(out, "\n");
    body_line(line, sizeof(line), "target", map->target_file, tm, tb);
    fprintf(out, "%s\n", line);
    body_line(line, sizeof(line), "source", map->source_file, sm, sb);
    fprintf(out, "%s\n", line);
    if (map->has_rotation) {
        fprintf(out, "source_rotation [%g, %g, %g]\n", (double)map->euler[0], (double)map->euler[1],
                (double)map->euler[2]);
    }
    fprintf(out, "height_ratio %.4g; the motion %s (%.2f leg lengths a second)\n",
            map->height_ratio, map->in_place ? "walks in place" : "travels",
            (double)map->source_speed);
}
