/*
 * test_map.c - retarget map parsing and validation (tools/skelconv/skc_map.c).
 *
 * Parses a map using every key and checks each field; then feeds one
 * mistake at a time and checks the message id, the file named and the key
 * path in the text; then validates against two small synthetic skeletons.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_log.h"
#include "skc_map.h"
#include "skc_model.h"
#define TEST_CHECK_VERBOSE
#include "test_check.h"

/* ---- a logger that remembers ---------------------------------------------- */

typedef struct logged {
    skc_level level;
    skc_msg id;
    char file[128];
    char text[1024];
} logged;

typedef struct capture {
    logged items[64];
    int count;
} capture;

static void capture_fn(void *user, skc_level level, skc_msg id, const char *file,
                       const char *message)
{
    capture *c = user;
    if (c->count < 64) {
        logged *l = &c->items[c->count++];
        l->level = level;
        l->id = id;
        snprintf(l->file, sizeof(l->file), "%s", file ? file : "");
        snprintf(l->text, sizeof(l->text), "%s", message ? message : "");
    }
}

static capture cap;
static skc_logger logger;

static void reset_log(void)
{
    memset(&cap, 0, sizeof(cap));
    memset(&logger, 0, sizeof(logger));
    logger.fn = capture_fn;
    logger.user = &cap;
}

/* The first message with this id, or NULL. */
static const logged *find_msg(skc_msg id)
{
    for (int i = 0; i < cap.count; ++i) {
        if (cap.items[i].id == id) {
            return &cap.items[i];
        }
    }
    return NULL;
}

static void dump_log(void)
{
    for (int i = 0; i < cap.count; ++i) {
        printf("      [%d %s] %s: %s\n", (int)cap.items[i].id,
               cap.items[i].level == SKC_LEVEL_ERROR ? "error" : "warning", cap.items[i].file,
               cap.items[i].text);
    }
}

static skc_map *parse(const char *text)
{
    reset_log();
    return skc_map_parse(text, strlen(text), "test.json", &logger);
}

/* Parse text expecting failure with id, message containing `needle`. */
static void expect_parse_error(const char *what, const char *text, skc_msg id, const char *needle)
{
    skc_map *map = parse(text);
    const logged *l = find_msg(id);
    CHECK(map == NULL && l && l->level == SKC_LEVEL_ERROR && strcmp(l->file, "test.json") == 0 &&
              strstr(l->text, needle),
          "%s: error %d naming test.json and \"%s\"", what, (int)id, needle);
    if (!l || !strstr(l->text, needle)) {
        dump_log();
    }
    skc_map_free(map);
}

/* ---- synthetic models ----------------------------------------------------- */

static void add_joint(skc_model *m, const char *name, int parent, float x, float y, float z)
{
    m->joints = realloc(m->joints, (m->joint_count + 1) * sizeof(*m->joints));
    skc_joint *j = &m->joints[m->joint_count++];
    memset(j, 0, sizeof(*j));
    j->name = skc_strdup(name);
    j->parent = parent;
    j->translation[0] = x;
    j->translation[1] = y;
    j->translation[2] = z;
    j->rotation[3] = 1.0f;
    j->scale[0] = j->scale[1] = j->scale[2] = 1.0f;
}

/* An anim with a two-key rotation channel on each listed joint. */
static void add_anim(skc_model *m, const char *name, double duration, const int *joints,
                     size_t joint_count)
{
    m->anims = realloc(m->anims, (m->anim_count + 1) * sizeof(*m->anims));
    skc_anim *a = &m->anims[m->anim_count++];
    memset(a, 0, sizeof(*a));
    a->name = skc_strdup(name);
    a->duration = duration;
    a->ticks_per_second = 30.0;
    a->channels = calloc(joint_count ? joint_count : 1, sizeof(*a->channels));
    a->channel_count = joint_count;
    for (size_t i = 0; i < joint_count; ++i) {
        skc_channel *ch = &a->channels[i];
        ch->joint = (uint32_t)joints[i];
        ch->rotation = calloc(2, sizeof(*ch->rotation));
        ch->rotation_count = 2;
        ch->rotation[0].value[3] = 1.0f;
        ch->rotation[1].time = duration;
        ch->rotation[1].value[3] = 1.0f;
    }
}

/* target: Root > hip > (spine > head, lThigh > lShin) */
static void make_target(skc_model *m, const char *anim)
{
    memset(m, 0, sizeof(*m));
    add_joint(m, "Root", -1, 0, 0, 0);
    add_joint(m, "hip", 0, 0, 1, 0);
    add_joint(m, "spine", 1, 0, 0.3f, 0);
    add_joint(m, "head", 2, 0, 0.5f, 0);
    add_joint(m, "lThigh", 1, 0.1f, 0, 0);
    add_joint(m, "lShin", 4, 0, -0.5f, 0);
    const int idle[] = {2, 3};
    add_anim(m, anim, 2.0, idle, 2);
}

/* source: Hips > (Spine > Head, LeftUpLeg > LeftLeg), Prop (animated, unused) */
static void make_source(skc_model *m, int anims)
{
    memset(m, 0, sizeof(*m));
    add_joint(m, "Hips", -1, 0, 90, 0);
    add_joint(m, "Spine", 0, 0, 30, 0);
    add_joint(m, "Head", 1, 0, 50, 0);
    add_joint(m, "LeftUpLeg", 0, 10, 0, 0);
    add_joint(m, "LeftLeg", 3, 0, -45, 0);
    add_joint(m, "Prop", -1, 50, 0, 0);
    const int all[] = {0, 1, 2, 3, 4, 5};
    add_anim(m, "walk_take", 1.0, all, 6);
    if (anims > 1) {
        add_anim(m, "run_take", 0.8, all, 6);
    }
}

static int validate(const char *text, const skc_model *t, const skc_model *s, skc_map **out)
{
    skc_map *map = parse(text);
    if (!map) {
        dump_log();
        *out = NULL;
        return -2;
    }
    int rc = skc_map_validate(map, t, s, &logger);
    *out = map;
    return rc;
}

static void expect_validate_error(const char *what, const char *text, const skc_model *t,
                                  const skc_model *s, skc_msg id, const char *needle)
{
    skc_map *map = NULL;
    int rc = validate(text, t, s, &map);
    const logged *l = find_msg(id);
    CHECK(rc == -1 && l && l->level == SKC_LEVEL_ERROR && strcmp(l->file, "test.json") == 0 &&
              strstr(l->text, needle),
          "%s: error %d naming \"%s\"", what, (int)id, needle);
    if (!l || !strstr(l->text, needle)) {
        dump_log();
    }
    skc_map_free(map);
}

static int near_d(double a, double b)
{
    return fabs(a - b) < 1e-5;
}

/* ---- tests ------------------------------------------------------------------ */

static void test_every_feature(void)
{
    printf("-- a map with every key\n");
    const char *text =
        "{\n"
        "  \"version\": 1,\n"
        "  \"comment\": \"every key once\",\n"
        "  \"root\": {\"target\": \"hip\", \"source\": \"Hips\"},\n"
        "  \"auto_match\": true,\n"
        "  \"rest\": \"delta\",\n"
        "  \"translation\": \"all\",\n"
        "  \"unit_scale\": 0.01,\n"
        "  \"height_ratio\": 0.5,\n"
        "  \"source_rotation\": [0, 90, 0],\n"
        "  \"up\": \"z\",\n"
        "  \"bones\": {\n"
        "    \"spine\": \"Spine\",\n"
        "    \"lThigh\": {\"source\": \"LeftUpLeg\", \"translation\": \"scaled\",\n"
        "               \"rest\": \"copy\", \"offset\": [90, 0, 0], \"comment\": \"x\"},\n"
        "    \"lShin\": {\"source\": \"LeftLeg\", \"translation\": \"first\"},\n"
        "    \"head\": {\"source\": \"Head\", \"translation\": \"none\", \"rest\": \"align\"}\n"
        "  },\n"
        "  \"clips\": [\n"
        "    {\"name\": \"walk\", \"anim\": \"walk_take\", \"start\": 0.25, \"end\": 0.75,\n"
        "     \"loop\": false, \"base\": \"idle\", \"speed\": 1.5, \"direction\": [2, 0, 0]},\n"
        "    {\"name\": \"run\", \"anim\": 1},\n"
        "    {}\n"
        "  ]\n"
        "}\n";
    skc_map *map = parse(text);
    CHECK(map != NULL && cap.count == 0, "parses with no message");
    if (!map) {
        dump_log();
        return;
    }
    CHECK(strcmp(map->path, "test.json") == 0, "path kept for messages");
    CHECK(map->target_root && strcmp(map->target_root, "hip") == 0 && map->source_root &&
              strcmp(map->source_root, "Hips") == 0,
          "root.target hip, root.source Hips");
    CHECK(map->auto_match == 1, "auto_match true");
    CHECK(map->rest == SKC_MAP_REST_DELTA, "rest delta");
    CHECK(map->translation == SKC_MAP_TRANSLATION_ALL, "translation all");
    CHECK(near_d(map->unit_scale, 0.01), "unit_scale 0.01");
    CHECK(map->has_height_ratio && near_d(map->height_ratio, 0.5), "height_ratio 0.5");
    const float s45 = (float)sin(3.14159265358979 / 4.0);
    CHECK(near_d(map->source_rotation[1], s45) && near_d(map->source_rotation[3], s45) &&
              near_d(map->source_rotation[0], 0) && near_d(map->source_rotation[2], 0),
          "source_rotation [0,90,0] is a quarter turn about y");
    CHECK(map->up[0] == 0.0f && map->up[1] == 0.0f && map->up[2] == 1.0f, "up z");
    CHECK(map->bone_count == 4, "4 bones (got %zu)", map->bone_count);
    if (map->bone_count == 4) {
        const skc_map_bone *b = map->bones;
        CHECK(strcmp(b[0].target, "spine") == 0 && strcmp(b[0].source, "Spine") == 0 &&
                  b[0].translation == SKC_MAP_TRANSLATION_DEFAULT &&
                  b[0].rest == SKC_MAP_REST_DEFAULT && !b[0].has_offset,
              "bones.spine: a plain string, defaults");
        CHECK(strcmp(b[1].target, "lThigh") == 0 && strcmp(b[1].source, "LeftUpLeg") == 0 &&
                  b[1].translation == SKC_MAP_TRANSLATION_SCALED &&
                  b[1].rest == SKC_MAP_REST_COPY && b[1].has_offset &&
                  near_d(b[1].offset[0], s45) && near_d(b[1].offset[3], s45),
              "bones.lThigh: object with translation scaled, rest copy, offset 90 about x");
        CHECK(b[2].translation == SKC_MAP_TRANSLATION_FIRST, "bones.lShin: translation first");
        CHECK(b[3].translation == SKC_MAP_TRANSLATION_NONE && b[3].rest == SKC_MAP_REST_ALIGN,
              "bones.head: translation none, rest align");
    }
    CHECK(map->clip_count == 3, "3 clips");
    if (map->clip_count == 3) {
        const skc_map_clip *c = map->clips;
        CHECK(strcmp(c[0].name, "walk") == 0 && strcmp(c[0].anim_name, "walk_take") == 0 &&
                  c[0].anim_index == -1 && c[0].has_start && near_d(c[0].start, 0.25) &&
                  c[0].has_end && near_d(c[0].end, 0.75) && c[0].loop == 0 &&
                  strcmp(c[0].base, "idle") == 0 && c[0].has_speed && near_d(c[0].speed, 1.5) &&
                  near_d(c[0].direction[0], 1.0) && near_d(c[0].direction[2], 0.0),
              "clips[0]: name, anim by name, start/end, loop false, base, speed, direction "
              "normalised");
        CHECK(strcmp(c[1].name, "run") == 0 && c[1].anim_index == 1 && !c[1].anim_name &&
                  c[1].loop == 1 && !c[1].base && !c[1].has_speed && !c[1].has_start,
              "clips[1]: anim by index, loop defaults to true");
        CHECK(!c[2].name && c[2].anim_index == -1 && !c[2].anim_name &&
                  near_d(c[2].direction[2], 1.0),
              "clips[2]: all defaults (name from the anim, direction +z)");
    }
    skc_map_free(map);

    map = parse("{}");
    CHECK(map && map->bone_count == 0 && map->clip_count == 0 && map->unit_scale == 1.0 &&
              map->up[1] == 1.0f && map->source_rotation[3] == 1.0f &&
              map->rest == SKC_MAP_REST_DEFAULT && !map->has_height_ratio,
          "{}: defaults (unit_scale 1, up y, no rotation, rest default)");
    skc_map_free(map);

    map = parse("{\"root\": \"hip\", \"height_ratio\": \"auto\", \"up\": [0, 0, -2]}");
    CHECK(map && strcmp(map->target_root, "hip") == 0 && !map->source_root &&
              !map->has_height_ratio && map->up[2] == -1.0f,
          "root as a string, height_ratio \"auto\", up as a vector (normalised)");
    skc_map_free(map);

    map = parse("{\"up\": \"-y\"}");
    CHECK(map && map->up[1] == -1.0f, "up \"-y\"");
    skc_map_free(map);
}

static void test_parse_errors(void)
{
    printf("-- parse errors, one at a time\n");
    expect_parse_error("bad JSON", "{\n  \"bones\": {\n    \"a\": \"b\",,\n  }\n}\n",
                       SKC_MSG_MAP_SYNTAX, "line 3, column 14");
    expect_parse_error("truncated JSON", "{\n  \"bones\": {\n", SKC_MSG_MAP_SYNTAX,
                       "line 3, column 1");
    expect_parse_error("text after the value", "{}\n{}", SKC_MSG_MAP_SYNTAX, "line 2, column 1");
    expect_parse_error("not an object", "[1, 2]", SKC_MSG_MAP_TYPE, "a map is a JSON object");
    expect_parse_error("empty file", "", SKC_MSG_MAP_SYNTAX, "line 1, column 1");
    expect_parse_error("unknown top-level key", "{\"bnoes\": {}}", SKC_MSG_MAP_UNKNOWN_KEY,
                       "bnoes: unknown key");
    expect_parse_error("unknown bone key",
                       "{\"bones\": {\"a\": {\"source\": \"b\", "
                       "\"tranlsation\": \"all\"}}}",
                       SKC_MSG_MAP_UNKNOWN_KEY, "bones.a.tranlsation: unknown key");
    expect_parse_error("unknown clip key", "{\"clips\": [{\"lop\": true}]}",
                       SKC_MSG_MAP_UNKNOWN_KEY, "clips[0].lop: unknown key");
    expect_parse_error("bone of the wrong type", "{\"bones\": {\"lThigh\": 5}}", SKC_MSG_MAP_TYPE,
                       "bones.lThigh: expected a string or object");
    expect_parse_error("bone object without source", "{\"bones\": {\"a\": {}}}", SKC_MSG_MAP_TYPE,
                       "bones.a: missing \"source\"");
    expect_parse_error("bones not an object", "{\"bones\": [\"a\"]}", SKC_MSG_MAP_TYPE,
                       "bones: expected an object");
    expect_parse_error("clips not an array", "{\"clips\": {}}", SKC_MSG_MAP_TYPE,
                       "clips: expected an array");
    expect_parse_error("clip not an object", "{\"clips\": [3]}", SKC_MSG_MAP_TYPE,
                       "clips[0]: expected an object");
    expect_parse_error("unknown translation mode",
                       "{\"bones\": {\"a\": {\"source\": \"b\", \"translation\": \"some\"}}}",
                       SKC_MSG_MAP_BAD_VALUE, "bones.a.translation: \"some\" is not one of");
    expect_parse_error("rest of the wrong type", "{\"rest\": 1}", SKC_MSG_MAP_TYPE,
                       "rest: expected one of");
    expect_parse_error("offset with 2 numbers",
                       "{\"bones\": {\"a\": {\"source\": \"b\", \"offset\": [1, 2]}}}",
                       SKC_MSG_MAP_TYPE, "bones.a.offset: expected an array of 3 numbers");
    expect_parse_error("offset with a string",
                       "{\"bones\": {\"a\": {\"source\": \"b\", \"offset\": [1, \"x\", 2]}}}",
                       SKC_MSG_MAP_TYPE, "bones.a.offset[1]: expected a number");
    expect_parse_error("target bone mapped twice", "{\"bones\": {\"a\": \"b\", \"a\": \"c\"}}",
                       SKC_MSG_MAP_DUPLICATE_BONE, "bones.a: target bone mapped twice");
    expect_parse_error("key given twice", "{\"up\": \"y\", \"up\": \"z\"}",
                       SKC_MSG_MAP_DUPLICATE_KEY, "up: key given twice");
    expect_parse_error("newer version", "{\"version\": 2}", SKC_MSG_MAP_BAD_VALUE,
                       "version: this skelconv reads map version 1");
    expect_parse_error("unit_scale zero", "{\"unit_scale\": 0}", SKC_MSG_MAP_BAD_VALUE,
                       "unit_scale: must be > 0");
    expect_parse_error("height_ratio string", "{\"height_ratio\": \"big\"}", SKC_MSG_MAP_TYPE,
                       "height_ratio: expected a number or \"auto\"");
    expect_parse_error("end before start", "{\"clips\": [{\"start\": 1, \"end\": 0.5}]}",
                       SKC_MSG_MAP_BAD_VALUE, "clips[0].end: must be greater than start");
    expect_parse_error("negative start", "{\"clips\": [{\"start\": -1}]}", SKC_MSG_MAP_BAD_VALUE,
                       "clips[0].start: must be >= 0");
    expect_parse_error("loop not a boolean", "{\"clips\": [{\"loop\": 1}]}", SKC_MSG_MAP_TYPE,
                       "clips[0].loop: expected true or false");
    expect_parse_error("anim index fractional", "{\"clips\": [{\"anim\": 1.5}]}",
                       SKC_MSG_MAP_BAD_VALUE, "clips[0].anim: an anim index");
    expect_parse_error("anim of the wrong type", "{\"clips\": [{\"anim\": true}]}",
                       SKC_MSG_MAP_TYPE, "clips[0].anim: expected an anim name or index");
    expect_parse_error("zero direction", "{\"clips\": [{\"direction\": [0, 0, 0]}]}",
                       SKC_MSG_MAP_BAD_VALUE, "clips[0].direction: must not be zero");
    expect_parse_error("negative speed", "{\"clips\": [{\"speed\": -1}]}", SKC_MSG_MAP_BAD_VALUE,
                       "clips[0].speed: must be >= 0");
    expect_parse_error("empty source name", "{\"bones\": {\"a\": \"\"}}", SKC_MSG_MAP_BAD_VALUE,
                       "bones.a: must not be empty");
    expect_parse_error("unknown up", "{\"up\": \"w\"}", SKC_MSG_MAP_BAD_VALUE,
                       "up: \"w\" is not one of");
    expect_parse_error("root of the wrong type", "{\"root\": 3}", SKC_MSG_MAP_TYPE,
                       "root: expected a bone name or an object");
    expect_parse_error("root with unknown key", "{\"root\": {\"tagret\": \"a\"}}",
                       SKC_MSG_MAP_UNKNOWN_KEY, "root.tagret: unknown key");

    /* Several mistakes in one file are all reported, not only the first. */
    skc_map *map = parse("{\"bnoes\": 1, \"bones\": {\"a\": 1, \"b\": [2]}}");
    int n = 0;
    for (int i = 0; i < cap.count; ++i) {
        n += cap.items[i].level == SKC_LEVEL_ERROR;
    }
    CHECK(!map && n == 3 && logger.error_count == 3, "three mistakes give three errors (got %d)",
          n);
    skc_map_free(map);

    reset_log();
    map = skc_map_load("/nonexistent/dir/map.json", &logger);
    const logged *l = find_msg(SKC_MSG_FILE_NOT_FOUND);
    CHECK(!map && l && strcmp(l->file, "/nonexistent/dir/map.json") == 0,
          "a missing file: error %d naming the path", (int)SKC_MSG_FILE_NOT_FOUND);
}

static void test_load_file(void)
{
    printf("-- skc_map_load reads a file; errors name it\n");
    char path[] = "/tmp/test_map_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0, "temporary file");
    if (fd < 0) {
        return;
    }
    FILE *f = fdopen(fd, "w");
    fputs("{\n  \"bones\": {\n    \"lThigh\": true\n  }\n}\n", f);
    fclose(f);
    reset_log();
    skc_map *map = skc_map_load(path, &logger);
    const logged *l = find_msg(SKC_MSG_MAP_TYPE);
    CHECK(!map && l && strcmp(l->file, path) == 0 &&
              strstr(l->text, "bones.lThigh: expected a string or object, got a boolean"),
          "type error names the file and the key");
    f = fopen(path, "w");
    fputs("{\"bones\": {\"hip\": \"Hips\"}}", f);
    fclose(f);
    reset_log();
    map = skc_map_load(path, &logger);
    CHECK(map && map->bone_count == 1 && strcmp(map->path, path) == 0, "a good file loads");
    skc_map_free(map);
    remove(path);
}

static void test_validate(void)
{
    printf("-- validation against two skeletons\n");
    skc_model target, source, source2, twin;
    make_target(&target, "idle");
    make_target(&twin, "wave");
    make_source(&source, 1);
    make_source(&source2, 2);

    skc_map *map = NULL;
    int rc = validate("{\"bones\": {\"hip\": \"Hips\", \"spine\": \"Spine\", \"head\": \"Head\","
                      " \"lThigh\": \"LeftUpLeg\", \"lShin\": \"LeftLeg\"},"
                      " \"clips\": [{\"name\": \"walk\", \"base\": \"idle\"}]}",
                      &target, &source, &map);
    CHECK(rc == 0, "a good map validates");
    if (rc == 0) {
        CHECK(map->bones[0].target_joint == 1 && map->bones[0].source_joint == 0 &&
                  map->bones[4].target_joint == 5 && map->bones[4].source_joint == 4,
              "bone names resolved to joint indices");
        CHECK(map->target_root_joint == 1 && map->source_root_joint == 0,
              "root found: the top mapped bone (hip <- Hips)");
        CHECK(map->clips[0].source_anim == 0 && map->clips[0].base_anim == 0,
              "the only anim chosen; base clip idle resolved");
        const logged *l = find_msg(SKC_MSG_MAP_UNUSED_BONE);
        CHECK(l && l->level == SKC_LEVEL_WARNING && strstr(l->text, "\"Prop\"") &&
                  !strstr(l->text, "Spine"),
              "warning %d lists the animated source bone nothing uses (Prop)",
              (int)SKC_MSG_MAP_UNUSED_BONE);
    }
    skc_map_free(map);

    /* An unmapped source bone between mapped ones still moves them. */
    rc = validate("{\"bones\": {\"hip\": \"Hips\", \"head\": \"Head\", \"Root\": \"Prop\"}}",
                  &target, &source, &map);
    const logged *l = find_msg(SKC_MSG_MAP_UNUSED_BONE);
    CHECK(rc == 0 && l && strstr(l->text, "LeftUpLeg") && !strstr(l->text, "\"Spine\""),
          "Spine (parent of mapped Head) counts as used; the legs do not");
    CHECK(rc == 0 && map->target_root_joint == 0,
          "auto root is the topmost mapped bone (Root, above hip; got %d)",
          map ? map->target_root_joint : -9);
    skc_map_free(map);

    /* Two separate mapped trees: the one holding more mapped bones wins. */
    rc = validate("{\"bones\": {\"lThigh\": \"LeftUpLeg\", \"spine\": \"Spine\", "
                  "\"head\": \"Head\"}}",
                  &target, &source, &map);
    CHECK(rc == 0 && map->target_root_joint == 2 && map->source_root_joint == 1,
          "auto root among unrelated mapped bones: spine (1 mapped below) over lThigh");
    skc_map_free(map);

    rc = validate("{\"auto_match\": true, \"bones\": {\"hip\": \"Hips\"}}", &target, &source, &map);
    CHECK(rc == 0 && map->bone_count == 1, "auto_match with no same names adds nothing");
    skc_map_free(map);

    rc = validate("{\"auto_match\": true}", &target, &twin, &map);
    CHECK(rc == 0 && map->bone_count == 6 && map->target_root_joint == 0,
          "auto_match on identical skeletons maps all 6 joints, root is Root");
    CHECK(rc == 0 && map->clip_count == 1 && map->clips_implicit &&
              strcmp(map->clips[0].name, "wave") == 0,
          "no \"clips\": one clip per source anim, named after it");
    skc_map_free(map);

    rc = validate("{\"root\": {\"target\": \"hip\", \"source\": \"Hips\"},"
                  " \"bones\": {\"spine\": \"Spine\"}}",
                  &target, &source, &map);
    CHECK(rc == 0 && map->bone_count == 2 && map->target_root_joint == 1 &&
              map->source_root_joint == 0,
          "root object maps hip <- Hips when bones does not");
    skc_map_free(map);

    rc = validate("{\"root\": \"spine\", \"bones\": {\"hip\": \"Hips\", \"spine\": \"Spine\"}}",
                  &target, &source, &map);
    CHECK(rc == 0 && map->target_root_joint == 2 && map->source_root_joint == 1,
          "an explicit root overrides the automatic one");
    skc_map_free(map);

    expect_validate_error("unknown target bone", "{\"bones\": {\"lthigh\": \"LeftUpLeg\"}}",
                          &target, &source, SKC_MSG_MAP_UNKNOWN_BONE,
                          "bones.lthigh: the target has no bone \"lthigh\", did you mean "
                          "\"lThigh\"");
    expect_validate_error("unknown source bone", "{\"bones\": {\"lThigh\": \"LeftUpLge\"}}",
                          &target, &source, SKC_MSG_MAP_UNKNOWN_BONE,
                          "bones.lThigh: the source has no bone \"LeftUpLge\", did you mean "
                          "\"LeftUpLeg\"");
    expect_validate_error("unknown bone, nothing close", "{\"bones\": {\"xyzzy\": \"Hips\"}}",
                          &target, &source, SKC_MSG_MAP_UNKNOWN_BONE,
                          "the target has no bone \"xyzzy\"");
    expect_validate_error("source bone mapped twice",
                          "{\"bones\": {\"hip\": \"Hips\", \"Root\": \"Hips\"}}", &target, &source,
                          SKC_MSG_MAP_DUPLICATE_BONE,
                          "bones.Root: source bone \"Hips\" is already mapped to \"hip\"");
    expect_validate_error("root.source disagrees",
                          "{\"root\": {\"target\": \"hip\", \"source\": \"Spine\"},"
                          " \"bones\": {\"hip\": \"Hips\"}}",
                          &target, &source, SKC_MSG_MAP_DUPLICATE_BONE,
                          "root.source: \"Spine\" but bones.hip maps \"Hips\"");
    expect_validate_error("root not mapped",
                          "{\"root\": \"spine\", \"bones\": {\"hip\": \"Hips\"}}", &target, &source,
                          SKC_MSG_MAP_UNKNOWN_BONE, "root: \"spine\" is not mapped");
    expect_validate_error("nothing mapped", "{}", &target, &source, SKC_MSG_MAP_NO_MATCH,
                          "bones: no target bone is mapped");
    expect_validate_error("unknown anim name",
                          "{\"bones\": {\"hip\": \"Hips\"}, \"clips\": [{\"anim\": \"wlak\"}]}",
                          &target, &source, SKC_MSG_MAP_UNKNOWN_CLIP,
                          "clips[0].anim: the motion file has no anim \"wlak\" (it has: 0 "
                          "\"walk_take\")");
    expect_validate_error(
        "anim index out of range", "{\"bones\": {\"hip\": \"Hips\"}, \"clips\": [{\"anim\": 3}]}",
        &target, &source2, SKC_MSG_MAP_UNKNOWN_CLIP, "clips[0].anim: anim index 3 is out of range");
    expect_validate_error("several anims, none chosen",
                          "{\"bones\": {\"hip\": \"Hips\"}, \"clips\": [{\"name\": \"w\"}]}",
                          &target, &source2, SKC_MSG_MAP_UNKNOWN_CLIP,
                          "clips[0]: the motion file has several anims");
    expect_validate_error("unknown base clip",
                          "{\"bones\": {\"hip\": \"Hips\"}, \"clips\": [{\"name\": \"w\", "
                          "\"base\": \"idel\"}]}",
                          &target, &source, SKC_MSG_MAP_UNKNOWN_CLIP,
                          "clips[0].base: the target has no clip \"idel\" (it has: 0 \"idle\")");
    expect_validate_error("output name already a clip of the target",
                          "{\"bones\": {\"hip\": \"Hips\"}, \"clips\": [{\"name\": \"idle\"}]}",
                          &target, &source, SKC_MSG_DUPLICATE_CLIP,
                          "clips[0].name: the target already has a clip \"idle\"");
    expect_validate_error("no clips, and the source anim's name is taken", "{\"auto_match\": true}",
                          &target, &target, SKC_MSG_DUPLICATE_CLIP,
                          "the target already has a clip \"idle\" (name the output");
    expect_validate_error("one name produced twice",
                          "{\"bones\": {\"hip\": \"Hips\"}, \"clips\": [{\"name\": \"a\", "
                          "\"anim\": 0}, {\"name\": \"a\", \"anim\": 1}]}",
                          &target, &source2, SKC_MSG_DUPLICATE_CLIP,
                          "clips[1].name: clip \"a\" is produced twice");
    expect_validate_error("end past the anim",
                          "{\"bones\": {\"hip\": \"Hips\"}, \"clips\": [{\"name\": \"w\", "
                          "\"end\": 5}]}",
                          &target, &source, SKC_MSG_MAP_BAD_VALUE,
                          "clips[0].end: 5 is after the end of anim \"walk_take\"");

    rc = validate("{\"bones\": {\"hip\": \"Hips\"}, \"clips\": [{\"anim\": \"run_take\"}, "
                  "{\"anim\": 0, \"name\": \"w2\"}]}",
                  &target, &source2, &map);
    CHECK(rc == 0 && map->clips[0].source_anim == 1 &&
              strcmp(map->clips[0].name, "run_take") == 0 && map->clips[1].source_anim == 0,
          "anims chosen by name and by index");
    skc_map_free(map);

    skc_model_free(&target);
    skc_model_free(&source);
    skc_model_free(&source2);
    skc_model_free(&twin);
}

static void test_euler(void)
{
    printf("-- euler degrees: x first, then y, then z\n");
    float q[4];
    const float deg[3] = {90.0f, 90.0f, 0.0f};
    skc_map_euler_to_quat(q, deg);
    /* x then y: (qy * qx) has components 0.5 0.5 -0.5 0.5 */
    CHECK(near_d(q[0], 0.5) && near_d(q[1], 0.5) && near_d(q[2], -0.5) && near_d(q[3], 0.5),
          "[90, 90, 0] = qy(90) * qx(90) (got %.3f %.3f %.3f %.3f)", q[0], q[1], q[2], q[3]);
}

int main(void)
{
    test_every_feature();
    test_parse_errors();
    test_load_file();
    test_validate();
    test_euler();
    return tc_summary("test_map");
}
