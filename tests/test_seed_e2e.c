/*
 * test_seed_e2e.c - the characters end to end: bake each with its motion
 * files and retarget maps through the skelconv binary, then check what the
 * packs hold (`--dump --json` for clips and META, `--pose` for one pose,
 * the runtime's sampler and root-motion calls for motion over time).
 *
 * usage: test_seed_e2e PATH/TO/skelconv
 *
 * Always: assets/sample/sample.x + sample_walk.bvh + assets/maps/sample.json
 * (what the demo shows). With $SKELCONV_SEED_DIR: ArmyPilot.x +
 * armypilot.json, mannequin.fbx + run.fbx, dwarf.x + avatar_walk.bvh +
 * dwarf.json and dwarf-full.json, and each seed character with
 * avatar_walk.bvh through the map skelconv --suggest-map finds for it, each
 * baked into a temporary directory
 * (packs baked from seed assets are never kept). A missing seed asset prints
 * a SKIP line; the sample always runs.
 *
 * What "looks right" means here, in numbers:
 *   - the clips are there, in order, with their names;
 *   - mapped limbs move: a joint's position relative to the root varies
 *     over the clip by more than a few percent of the character's height;
 *   - feet do not sink: the lowest foot joint over a clip is no lower than
 *     the lowest foot joint of the bind pose, minus 2% of the height;
 *   - a clip that should travel does, the way the character faces (its
 *     foot-to-toe direction in the bind pose) or against it, and a clip
 *     that should not, does not (skr_root_motion_velocity);
 *   - the feet plant: while a foot is the lowest, it slides at less than a
 *     quarter of the clip's speed (so speed and direction fit the steps).
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "skr.h"
#include "skr_pose.h"
#include "test_check.h"
#include "test_spawn.h"

static const char *exe;
static char dir[] = "/tmp/skc-test-e2e-XXXXXX";

static const float UP[3] = {0.0f, 1.0f, 0.0f};

/* ---- baking and dumping -------------------------------------------------- */

/* Run skelconv with args (NULL-terminated); 0 when it exits 0. */
static int bake(const char *label, const char *const *args)
{
    spawn_result r = spawn_run_list(exe, args);
    CHECK(r.status == 0, "%s: skelconv exited %d:\n%s", label, r.status, r.err);
    int rc = r.status == 0 ? 0 : -1;
    spawn_result_free(&r);
    return rc;
}

static cJSON *dump_json(const char *pack)
{
    char *argv[] = {(char *)(uintptr_t)exe, "--dump", (char *)(uintptr_t)pack, "--json", NULL};
    spawn_result r = spawn_run(argv);
    cJSON *doc = r.status == 0 ? cJSON_Parse(r.out) : NULL;
    CHECK(doc != NULL, "%s: --dump --json failed (%d): %s", pack, r.status, r.err);
    spawn_result_free(&r);
    return doc;
}

/* The clip names in the dump are exactly names[] (NULL-terminated), in order. */
static void check_clip_names(const char *label, const cJSON *doc, const char *const *names)
{
    const cJSON *clips = cJSON_GetObjectItemCaseSensitive(doc, "clips");
    int want = 0;
    while (names[want]) {
        ++want;
    }
    CHECK(cJSON_GetArraySize(clips) == want, "%s: %d clips, expected %d", label,
          cJSON_GetArraySize(clips), want);
    for (int i = 0; i < want && i < cJSON_GetArraySize(clips); ++i) {
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(clips, i), "name");
        CHECK(cJSON_IsString(name) && strcmp(name->valuestring, names[i]) == 0,
              "%s: clip %d is \"%s\", expected \"%s\"", label, i,
              cJSON_IsString(name) ? name->valuestring : "?", names[i]);
    }
    printf("%s: %d clips, named as expected\n", label, want);
}

/* META holds key=value (meta is an array of {key, value} in the dump). */
static void check_meta(const char *label, const cJSON *doc, const char *key, const char *value)
{
    const cJSON *meta = cJSON_GetObjectItemCaseSensitive(doc, "meta");
    int found = 0;
    const cJSON *m;
    cJSON_ArrayForEach(m, meta)
    {
        const cJSON *k = cJSON_GetObjectItemCaseSensitive(m, "key");
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(m, "value");
        found |= cJSON_IsString(k) && cJSON_IsString(v) && strcmp(k->valuestring, key) == 0 &&
                 strcmp(v->valuestring, value) == 0;
    }
    CHECK(found, "%s: META has no %s = %s", label, key, value);
}

/* --pose CLIP@T gives the same model-space position for joint as the
 * runtime: the CLI and the library agree on the retargeted motion. */
static void check_pose_cli(const char *label, const char *pack, const skr_pack *p, const char *clip,
                           float t, const char *joint, const float want[3]);

/* ---- poses --------------------------------------------------------------- */

typedef struct poser {
    const skr_pack *pack;
    skr_transform *local;
    float *model;
} poser;

static int poser_init(poser *ps, const skr_pack *pack)
{
    ps->pack = pack;
    ps->local = malloc(pack->joint_count * sizeof(*ps->local));
    ps->model = malloc(pack->joint_count * 16 * sizeof(float));
    return ps->local && ps->model ? 0 : -1;
}

static void poser_free(poser *ps)
{
    free(ps->local);
    free(ps->model);
}

/* Model-space pose of clip at t (clamped, so t = duration is the last
 * sample), or the bind pose when clip is NULL. */
static void poser_pose(poser *ps, const skr_clip *clip, float t)
{
    if (clip) {
        skr_sample_job job = {ps->pack, clip, t, SKR_WRAP_CLAMP, ps->local, ps->pack->joint_count};
        if (skr_sample_job_run(&job) != SKR_OK) {
            CHECK(0, "skr_sample_job_run failed");
        }
    } else {
        skr_pack_bind_pose(ps->pack, ps->local, ps->pack->joint_count);
    }
    skr_model_job mj = {ps->pack, ps->local, ps->pack->joint_count, ps->model,
                        ps->pack->joint_count};
    if (skr_model_job_run(&mj) != SKR_OK) {
        CHECK(0, "skr_model_job_run failed");
    }
}

static void poser_at(const poser *ps, int joint, float out[3])
{
    out[0] = ps->model[joint * 16 + 12];
    out[1] = ps->model[joint * 16 + 13];
    out[2] = ps->model[joint * 16 + 14];
}

static float dot3(const float a[3], const float b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void horizontal(float v[3])
{
    float d = dot3(v, UP);
    for (int k = 0; k < 3; ++k) {
        v[k] -= UP[k] * d;
    }
}

static float len3(const float v[3])
{
    return sqrtf(dot3(v, v));
}

/* Everything the checks need, found by name, reported when missing. */
static int joint_of(const char *label, const skr_pack *p, const char *name)
{
    int j = skr_pack_find_joint(p, name);
    CHECK(j >= 0, "%s: no joint \"%s\"", label, name);
    return j;
}

static const skr_clip *clip_of(const char *label, const skr_pack *p, const char *name)
{
    int c = skr_pack_find_clip(p, name);
    CHECK(c >= 0, "%s: no clip \"%s\"", label, name);
    return c >= 0 ? &p->clips[c] : NULL;
}

#define STEPS 60

/* Height of the skeleton in the bind pose, along UP. */
static float bind_height(poser *ps)
{
    poser_pose(ps, NULL, 0.0f);
    float lo = 0.0f, hi = 0.0f;
    for (uint32_t j = 0; j < ps->pack->joint_count; ++j) {
        float o[3];
        poser_at(ps, (int)j, o);
        float h = dot3(o, UP);
        lo = j == 0 || h < lo ? h : lo;
        hi = j == 0 || h > hi ? h : hi;
    }
    return hi - lo;
}

/* Lowest height of any of feet over the clip (or in the bind pose). */
static float lowest_foot(poser *ps, const skr_clip *clip, const int *feet, int n)
{
    float low = INFINITY;
    int steps = clip ? STEPS : 0;
    for (int s = 0; s <= steps; ++s) {
        poser_pose(ps, clip, clip ? clip->duration * (float)s / STEPS : 0.0f);
        for (int f = 0; f < n; ++f) {
            float o[3];
            poser_at(ps, feet[f], o);
            low = fminf(low, dot3(o, UP));
        }
    }
    return low;
}

/* How far joint moves relative to root over the clip: the largest distance
 * from where it is at time 0. */
static float limb_motion(poser *ps, const skr_clip *clip, int joint, int root)
{
    float first[3] = {0, 0, 0}, most = 0.0f;
    for (int s = 0; s <= STEPS; ++s) {
        poser_pose(ps, clip, clip->duration * (float)s / STEPS);
        float a[3], r[3], d[3];
        poser_at(ps, joint, a);
        poser_at(ps, root, r);
        for (int k = 0; k < 3; ++k) {
            d[k] = a[k] - r[k];
        }
        if (s == 0) {
            memcpy(first, d, sizeof(first));
        }
        for (int k = 0; k < 3; ++k) {
            d[k] -= first[k];
        }
        most = fmaxf(most, len3(d));
    }
    return most;
}

static void sort_floats(float *v, int n)
{
    for (int i = 0; i < n; ++i) {
        for (int k = i + 1; k < n; ++k) {
            if (v[k] < v[i]) {
                float t = v[i];
                v[i] = v[k];
                v[k] = t;
            }
        }
    }
}

/* How fast the foot on the floor slides: over the intervals where the
 * lowest of feet stays within 3% of the height of the lowest any foot
 * gets, the median of each component of its horizontal velocity; the
 * length of that. (A planted foot stands still; heel strike, toe-off and
 * the flight of a run are what the median and the height limit leave out.) */
static float stance_slide(poser *ps, const skr_clip *clip, const int *feet, int n, float height)
{
    float prev[8][3], vel[3][STEPS];
    int count = 0;
    const float ground = lowest_foot(ps, clip, feet, n), limit = ground + 0.03f * height;
    const float dt = clip->duration / STEPS;
    for (int s = 0; s <= STEPS; ++s) {
        poser_pose(ps, clip, dt * (float)s);
        float now[8][3];
        for (int f = 0; f < n; ++f) {
            poser_at(ps, feet[f], now[f]);
        }
        if (s > 0) {
            int low = 0;
            for (int f = 1; f < n; ++f) {
                if (dot3(now[f], UP) + dot3(prev[f], UP) <
                    dot3(now[low], UP) + dot3(prev[low], UP)) {
                    low = f;
                }
            }
            if (dot3(now[low], UP) <= limit && dot3(prev[low], UP) <= limit) {
                float d[3];
                for (int k = 0; k < 3; ++k) {
                    d[k] = now[low][k] - prev[low][k];
                }
                horizontal(d);
                for (int k = 0; k < 3; ++k) {
                    vel[k][count] = d[k] / dt;
                }
                count++;
            }
        }
        memcpy(prev, now, sizeof(now));
    }
    if (!count) {
        return 0.0f;
    }
    float median[3];
    for (int k = 0; k < 3; ++k) {
        sort_floats(vel[k], count);
        median[k] = vel[k][count / 2];
    }
    return len3(median);
}

/* The clip's horizontal root velocity in model space: root motion is in
 * the root joint's parent's space (an FBX armature may turn and scale it),
 * so it goes through the parent's bind matrix first. */
static void velocity(const char *label, const skr_pack *p, const skr_clip *clip, float out[3])
{
    memset(out, 0, sizeof(float) * 3);
    if (clip->root_joint == SKP_NONE) {
        return;
    }
    float v[3];
    skr_result r = skr_root_motion_velocity(p, clip, NULL, v);
    CHECK(r == SKR_OK, "%s: skr_root_motion_velocity: %s", label, skr_result_str(r));
    if (r != SKR_OK) {
        return;
    }
    memcpy(out, v, sizeof(v));
    const int32_t parent = p->joints[clip->root_joint].parent;
    poser ps;
    if (parent >= 0 && poser_init(&ps, p) == 0) {
        poser_pose(&ps, NULL, 0.0f);
        const float *m = ps.model + 16 * (size_t)parent;
        for (int k = 0; k < 3; ++k) {
            out[k] = m[k] * v[0] + m[4 + k] * v[1] + m[8 + k] * v[2];
        }
        poser_free(&ps);
    }
    horizontal(out);
}

/* The way the character faces: from its ankle to its toe, bind pose. */
static void facing(poser *ps, int ankle, int toe, float out[3])
{
    poser_pose(ps, NULL, 0.0f);
    float a[3], t[3];
    poser_at(ps, ankle, a);
    poser_at(ps, toe, t);
    for (int k = 0; k < 3; ++k) {
        out[k] = t[k] - a[k];
    }
    horizontal(out);
    float l = len3(out);
    for (int k = 0; k < 3 && l > 0.0f; ++k) {
        out[k] /= l;
    }
}

/* The same for a pack and the joints' names; +Z when either is missing. */
static void facing_of(const char *label, const skr_pack *p, const char *ankle_name,
                      const char *toe_name, float out[3])
{
    out[0] = out[1] = 0.0f;
    out[2] = 1.0f;
    poser ps;
    if (poser_init(&ps, p) == 0) {
        int ankle = joint_of(label, p, ankle_name), toe = joint_of(label, p, toe_name);
        if (ankle >= 0 && toe >= 0) {
            facing(&ps, ankle, toe, out);
        }
        poser_free(&ps);
    }
}

typedef struct clip_expect {
    const char *name;
    int travel;       /* 1 along facing, -1 against it, 0 none, 2 across (sideways) */
    const char *limb; /* a joint that must move relative to the root, or NULL */
} clip_expect;

/* The checks every character gets, clip by clip. */
/* foot_names: the first contact_count plant on the floor (toes). */
static void check_motion(const char *label, const skr_pack *p, const char *root_name,
                         const char *const *foot_names, int foot_count, int contact_count,
                         const float face[3], const clip_expect *clips, int clip_count)
{
    poser ps;
    if (poser_init(&ps, p) != 0) {
        CHECK(0, "out of memory");
        return;
    }
    int feet[8];
    int ok = 1;
    for (int f = 0; f < foot_count && f < 8; ++f) {
        feet[f] = joint_of(label, p, foot_names[f]);
        ok &= feet[f] >= 0;
    }
    int root = joint_of(label, p, root_name);
    if (!ok || root < 0) {
        poser_free(&ps);
        return;
    }
    const float height = bind_height(&ps);
    const float bind_low = lowest_foot(&ps, NULL, feet, foot_count);
    const float tol = 0.02f * height;
    for (int i = 0; i < clip_count; ++i) {
        const clip_expect *e = &clips[i];
        const skr_clip *clip = clip_of(label, p, e->name);
        if (!clip) {
            continue;
        }
        float low = lowest_foot(&ps, clip, feet, foot_count);
        CHECK(low >= bind_low - tol,
              "%s: %s: feet sink to %.3g, bind pose lowest %.3g (tolerance %.3g)", label, e->name,
              (double)low, (double)bind_low, (double)tol);
        float v[3];
        velocity(label, p, clip, v);
        const float speed = len3(v);
        const float along = dot3(v, face);
        /* Height per second: 0.05 is a crawl, walks are 0.5 and more. */
        const float rel = speed / height;
        if (e->travel == 0) {
            CHECK(rel < 0.01f, "%s: %s: should stay in place, travels %.3g/s (%.3g heights/s)",
                  label, e->name, (double)speed, (double)rel);
        } else if (e->travel == 2) {
            CHECK(rel > 0.2f && fabsf(along) < 0.5f * speed,
                  "%s: %s: should travel sideways: velocity %.3g %.3g %.3g", label, e->name,
                  (double)v[0], (double)v[1], (double)v[2]);
        } else {
            CHECK(rel > 0.2f && along * (float)e->travel > 0.8f * speed,
                  "%s: %s: should travel %s: velocity %.3g %.3g %.3g, facing %.2f %.2f %.2f", label,
                  e->name, e->travel > 0 ? "forwards" : "backwards", (double)v[0], (double)v[1],
                  (double)v[2], (double)face[0], (double)face[1], (double)face[2]);
        }
        if (e->travel != 0) {
            float slide = stance_slide(&ps, clip, feet, contact_count, height);
            CHECK(slide < 0.25f * speed,
                  "%s: %s: the foot on the floor slides at %.3g/s while the body travels %.3g/s",
                  label, e->name, (double)slide, (double)speed);
            printf("%s: %s: travels %.3g units/s (%.2f heights/s) %s, planted foot slides "
                   "%.3g/s, lowest foot %.3g (bind %.3g)\n",
                   label, e->name, (double)speed, (double)rel,
                   e->travel == 2  ? "sideways"
                   : e->travel > 0 ? "forwards"
                                   : "backwards",
                   (double)slide, (double)low, (double)bind_low);
        } else {
            printf("%s: %s: stays in place (%.3g units/s), lowest foot %.3g (bind %.3g)\n", label,
                   e->name, (double)speed, (double)low, (double)bind_low);
        }
        if (e->limb) {
            int j = joint_of(label, p, e->limb);
            if (j >= 0) {
                float moved = limb_motion(&ps, clip, j, root);
                CHECK(moved > 0.05f * height, "%s: %s: %s moves only %.3g (height %.3g)", label,
                      e->name, e->limb, (double)moved, (double)height);
                printf("%s: %s: %s moves %.3g relative to %s\n", label, e->name, e->limb,
                       (double)moved, root_name);
            }
        }
    }
    poser_free(&ps);
}

static void check_pose_cli(const char *label, const char *pack, const skr_pack *p, const char *clip,
                           float t, const char *joint, const float want[3])
{
    (void)p;
    char arg[256];
    snprintf(arg, sizeof(arg), "%s@%g", clip, (double)t);
    char *argv[] = {(char *)(uintptr_t)exe, "--dump", (char *)(uintptr_t)pack, "--pose", arg, NULL};
    spawn_result r = spawn_run(argv);
    cJSON *doc = r.status == 0 ? cJSON_Parse(r.out) : NULL;
    CHECK(doc != NULL, "%s: --pose %s failed (%d): %s", label, arg, r.status, r.err);
    int found = 0;
    const cJSON *j;
    cJSON_ArrayForEach(j, cJSON_GetObjectItemCaseSensitive(doc, "joints"))
    {
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(j, "name");
        const cJSON *pos = cJSON_GetObjectItemCaseSensitive(j, "position");
        if (!cJSON_IsString(name) || strcmp(name->valuestring, joint) != 0 ||
            cJSON_GetArraySize(pos) != 3) {
            continue;
        }
        found = 1;
        float d = 0.0f;
        for (int k = 0; k < 3; ++k) {
            d = fmaxf(d, fabsf((float)cJSON_GetArrayItem(pos, k)->valuedouble - want[k]));
        }
        CHECK(d < 1e-3f * (1.0f + len3(want)), "%s: --pose %s: %s differs from the runtime by %g",
              label, arg, joint, (double)d);
    }
    CHECK(found, "%s: --pose %s has no joint %s", label, arg, joint);
    cJSON_Delete(doc);
    spawn_result_free(&r);
}

static skr_pack *load(const char *path)
{
    skr_pack *p = NULL;
    skr_result r = skr_pack_load_file(path, NULL, &p);
    CHECK(r == SKR_OK, "%s: %s", path, skr_result_str(r));
    return r == SKR_OK ? p : NULL;
}

/* ---- the characters ------------------------------------------------------ */

static void check_sample(const char *src)
{
    const char *label = "sample";
    char model[4096], walk[4096], map[4096], out[4200];
    snprintf(model, sizeof(model), "%s/assets/sample/sample.x", src);
    snprintf(walk, sizeof(walk), "%s/assets/sample/sample_walk.bvh", src);
    snprintf(map, sizeof(map), "%s/assets/maps/sample.json", src);
    snprintf(out, sizeof(out), "%s/sample.pack", dir);
    const char *args[] = {model, "--anim", walk, "--map", map, "-o", out, "-q", NULL};
    if (bake(label, args) != 0) {
        return;
    }
    cJSON *doc = dump_json(out);
    if (doc) {
        const char *names[] = {"wave", "walk", NULL};
        check_clip_names(label, doc, names);
        check_meta(label, doc, "anim", "sample_walk.bvh");
        check_meta(label, doc, "option", "map=sample.json");
        cJSON_Delete(doc);
    }
    skr_pack *p = load(out);
    if (!p) {
        return;
    }
    /* sample.x faces +Z (assets/sample/README.md). */
    const float face[3] = {0.0f, 0.0f, 1.0f};
    const char *feet[] = {"foot_l", "foot_r"};
    const clip_expect clips[] = {{"wave", 0, "hand_r"}, {"walk", 1, "shin_l"}};
    check_motion(label, p, "pelvis", feet, 2, 2, face, clips, 2);
    poser ps;
    if (poser_init(&ps, p) == 0) {
        const skr_clip *c = clip_of(label, p, "walk");
        if (c) {
            float at[3];
            poser_pose(&ps, c, 0.5f);
            poser_at(&ps, skr_pack_find_joint(p, "foot_l"), at);
            check_pose_cli(label, out, p, "walk", 0.5f, "foot_l", at);
        }
        poser_free(&ps);
    }
    skr_pack_free(p);
}

/* Run skelconv expecting exit status want, with every needle in stderr. */
static void expect_error(const char *what, const char *const *args, int want,
                         const char *const *needles)
{
    spawn_result r = spawn_run_list(exe, args);
    CHECK(r.status == want, "%s: exit %d, expected %d; stderr:\n%s", what, r.status, want, r.err);
    for (int i = 0; needles[i]; ++i) {
        CHECK(strstr(r.err, needles[i]) != NULL, "%s: stderr lacks \"%s\":\n%s", what, needles[i],
              r.err);
    }
    printf("%s: exit %d, the message names %s\n", what, r.status, needles[0]);
    spawn_result_free(&r);
}

static void write_text(const char *path, const char *text)
{
    CHECK(spawn_write_file(path, text, strlen(text)) == 0, "cannot write %s", path);
}

/* Bad maps and motion files are errors that name the file and the key. */
static void check_errors(const char *src)
{
    char model[4096], walk[4096], map[4096], out[4200], bad[4200], junk[4200];
    snprintf(model, sizeof(model), "%s/assets/sample/sample.x", src);
    snprintf(walk, sizeof(walk), "%s/assets/sample/sample_walk.bvh", src);
    snprintf(map, sizeof(map), "%s/assets/maps/sample.json", src);
    snprintf(out, sizeof(out), "%s/err.pack", dir);
    snprintf(bad, sizeof(bad), "%s/bad.json", dir);
    snprintf(junk, sizeof(junk), "%s/junk.bvh", dir);

    {
        char missing[4200];
        snprintf(missing, sizeof(missing), "%s/no-such-walk.bvh", dir);
        const char *args[] = {model, "--anim", missing, "-o", out, NULL};
        const char *needles[] = {missing, NULL};
        expect_error("--anim of a missing file", args, 1, needles);
    }
    {
        write_text(junk, "this is not a motion file\n");
        const char *args[] = {model, "--anim", junk, "-o", out, NULL};
        const char *needles[] = {junk, NULL};
        expect_error("--anim of a file assimp cannot read", args, 1, needles);
    }
    {
        /* By name: the BVH's joints are called differently. */
        const char *args[] = {model, "--anim", walk, "-o", out, NULL};
        const char *needles[] = {walk, "--map", NULL};
        expect_error("--anim without a map on another skeleton", args, 1, needles);
    }
    {
        write_text(bad, "{\"bones\": {\"pelvis\": \"Hips\", \"no_such_bone\": \"Spine\"}}\n");
        const char *args[] = {model, "--anim", walk, "--map", bad, "-o", out, NULL};
        const char *needles[] = {bad, "bones.no_such_bone", NULL};
        expect_error("a map naming a bone the model lacks", args, 1, needles);
    }
    {
        write_text(bad, "{\"bones\": {\"pelvis\": \"NoSuchSourceBone\"}}\n");
        const char *args[] = {model, "--anim", walk, "--map", bad, "-o", out, NULL};
        const char *needles[] = {bad, "bones.pelvis", "NoSuchSourceBone", NULL};
        expect_error("a map naming a bone the motion lacks", args, 1, needles);
    }
    {
        write_text(bad, "{\"bones\": {\"pelvis\": \"Hips\",}}\n");
        const char *args[] = {model, "--anim", walk, "--map", bad, "-o", out, NULL};
        const char *needles[] = {bad, "line 1", NULL};
        expect_error("a map that is not JSON", args, 1, needles);
    }
    {
        write_text(bad, "{\"feet\": [\"foot_l\", \"toe_x\"], \"bones\": {\"pelvis\": \"Hips\"},"
                        " \"clips\": [{\"speed\": \"auto\"}]}\n");
        const char *args[] = {model, "--anim", walk, "--map", bad, "-o", out, NULL};
        const char *needles[] = {bad, "feet[1]", "toe_x", NULL};
        expect_error("a map whose feet the model lacks", args, 1, needles);
    }
    {
        write_text(bad, "{\"bones\": {\"pelvis\": \"pelvis\"}}\n");
        const char *args[] = {model, "--map", bad, "-o", out, NULL};
        const char *needles[] = {bad, "bones", "--anim", NULL};
        expect_error("a map for the model's own clips that maps bones", args, 1, needles);
    }
    {
        write_text(bad, "{\"clips\": [{\"anim\": \"dance\", \"speed\": 1}]}\n");
        const char *args[] = {model, "--map", bad, "-o", out, NULL};
        const char *needles[] = {bad, "clips[0].anim", "dance", NULL};
        expect_error("a map for the model's own clips naming a clip it lacks", args, 1, needles);
    }
    {
        write_text(bad,
                   "{\"bones\": {\"pelvis\": \"Hips\"}, \"clips\": [{\"speed\": \"fast\"}]}\n");
        const char *args[] = {model, "--anim", walk, "--map", bad, "-o", out, NULL};
        const char *needles[] = {bad, "clips[0].speed", "\"auto\"", NULL};
        expect_error("a speed that is neither a number nor \"auto\"", args, 1, needles);
    }
    {
        write_text(bad, "{\"bones\": {\"pelvis\": \"Hips\"}, \"clips\": [{\"base_start\": 1}]}\n");
        const char *args[] = {model, "--anim", walk, "--map", bad, "-o", out, NULL};
        const char *needles[] = {bad, "clips[0].base_start", "base", NULL};
        expect_error("base_start without a base", args, 1, needles);
    }
    {
        write_text(bad, "{\"bones\": {\"pelvis\": \"Hips\"}, \"clips\": [{\"base\": \"wave\","
                        " \"base_end\": 9}]}\n");
        const char *args[] = {model, "--anim", walk, "--map", bad, "-o", out, NULL};
        const char *needles[] = {bad, "clips[0].base_end", "wave", NULL};
        expect_error("base_end after the end of the base clip", args, 1, needles);
    }
    {
        const char *args[] = {model, "--anim", walk, "--map", map, "--map", map, "-o", out, NULL};
        const char *needles[] = {"--map given twice", NULL};
        expect_error("two maps for one --anim", args, 2, needles);
    }
    CHECK(!spawn_exists(out), "a failed bake left %s behind", out);

    /* A map before --anim sets the model's own clips: speed, direction. */
    write_text(bad, "{\"clips\": [{\"anim\": \"wave\", \"speed\": 0.5, \"direction\": [1, 0, 0],"
                    " \"loop\": false}]}\n");
    const char *args[] = {model, "--map", bad, "-o", out, "-q", NULL};
    if (bake("own map", args) == 0) {
        skr_pack *p = load(out);
        const skr_clip *wave = p ? clip_of("own map", p, "wave") : NULL;
        if (wave) {
            float v[3];
            velocity("own map", p, wave, v);
            CHECK(fabsf(v[0] - 0.5f) < 1e-3f && fabsf(v[2]) < 1e-3f,
                  "own map: wave travels %g %g %g, expected 0.5 0 0", (double)v[0], (double)v[1],
                  (double)v[2]);
            CHECK(!(wave->flags & SKP_CLIP_LOOP),
                  "own map: \"loop\": false did not clear the flag");
            printf("own map: wave travels %.3g %.3g %.3g units/s and does not loop\n", (double)v[0],
                   (double)v[1], (double)v[2]);
        }
        skr_pack_free(p);
        cJSON *doc = dump_json(out);
        if (doc) {
            check_meta("own map", doc, "option", "map=bad.json");
            check_meta("own map", doc, "clip.wave.speed", "0.5");
            cJSON_Delete(doc);
        }
    }
}

static int seed_path(char *out, size_t size, const char *seed_dir, const char *file)
{
    snprintf(out, size, "%s/%s", seed_dir, file);
    if (!spawn_exists(out)) {
        printf("SKIP: %s not present\n", out);
        return -1;
    }
    return 0;
}

static void check_pilot(const char *src, const char *seed_dir)
{
    const char *label = "ArmyPilot";
    char model[4096], map[4096], out[4200];
    if (seed_path(model, sizeof(model), seed_dir, "armypilot/ArmyPilot.x") != 0) {
        return;
    }
    snprintf(map, sizeof(map), "%s/assets/maps/armypilot.json", src);
    snprintf(out, sizeof(out), "%s/pilot.pack", dir);
    const char *args[] = {model, "--map", map, "-o", out, "-q", NULL};
    if (bake(label, args) != 0) {
        return;
    }
    cJSON *doc = dump_json(out);
    if (doc) {
        const char *names[] = {"Run_Forwards", "Run_backwards",  "Aim_Running",
                               "Run_Firing",   "Walk",           "Walk_Aiming",
                               "Walk_Firing",  "Walk_Backwards", "Jump",
                               "Idle",         "Idle_Firing",    "Idle_Aim",
                               "Idle_Reload",  "Strafe_Left",    "Left_Fire",
                               "Strafe_Right", "Right_FIre",     "Stand_Aim_Down",
                               "Stand_Aim_Up", "Standing_2",     NULL};
        check_clip_names(label, doc, names);
        check_meta(label, doc, "option", "map=armypilot.json");
        cJSON_Delete(doc);
    }
    skr_pack *p = load(out);
    if (!p) {
        return;
    }
    float face[3];
    facing_of(label, p, "LLegAnkle", "LLegToe1", face);
    const char *feet[] = {"LLegToe1", "RLegToe1", "LLegAnkle", "RLegAnkle"};
    const clip_expect clips[] = {
        {"Run_Forwards", 1, "LLegAnkle"},
        {"Run_backwards", -1, NULL},
        {"Walk", 1, "RLegAnkle"},
        {"Walk_Backwards", -1, "LLegAnkle"},
        {"Strafe_Left", 2, NULL},
        {"Strafe_Right", 2, NULL},
        {"Idle", 0, NULL},
        {"Jump", 0, NULL},
    };
    check_motion(label, p, "Pelvis", feet, 4, 2, face, clips,
                 (int)(sizeof(clips) / sizeof(clips[0])));
    /* Opposite ways, and the strafes opposite each other. */
    const skr_clip *fwd = clip_of(label, p, "Run_Forwards"),
                   *back = clip_of(label, p, "Walk_Backwards");
    const skr_clip *left = clip_of(label, p, "Strafe_Left"),
                   *right = clip_of(label, p, "Strafe_Right");
    if (fwd && back && left && right) {
        float a[3], b[3], l[3], r[3];
        velocity(label, p, fwd, a);
        velocity(label, p, back, b);
        velocity(label, p, left, l);
        velocity(label, p, right, r);
        CHECK(dot3(a, b) < -0.8f * len3(a) * len3(b),
              "%s: Run_Forwards (%.3g %.3g %.3g) and Walk_Backwards (%.3g %.3g %.3g) should move "
              "in opposite directions",
              label, (double)a[0], (double)a[1], (double)a[2], (double)b[0], (double)b[1],
              (double)b[2]);
        CHECK(dot3(l, r) < -0.8f * len3(l) * len3(r), "%s: the strafes should be opposite", label);
        printf("%s: Run_Forwards and Walk_Backwards travel opposite ways; so do the strafes\n",
               label);
    }
    skr_pack_free(p);
}

static void check_mannequin(const char *seed_dir)
{
    const char *label = "mannequin";
    char model[4096], run[4096], out[4200];
    if (seed_path(model, sizeof(model), seed_dir, "mannequin/mannequin.fbx") != 0 ||
        seed_path(run, sizeof(run), seed_dir, "mannequin/run.fbx") != 0) {
        return;
    }
    snprintf(out, sizeof(out), "%s/mannequin.pack", dir);
    /* By name: no map. The report of matched joints goes to stdout. */
    char *argv[] = {(char *)(uintptr_t)exe, model, "--anim", run, "-o", out, NULL};
    spawn_result r = spawn_run(argv);
    CHECK(r.status == 0, "%s: skelconv exited %d:\n%s", label, r.status, r.err);
    CHECK(strstr(r.out, "animated joints match the model by name") != NULL,
          "%s: no match report in:\n%s", label, r.out);
    spawn_result_free(&r);
    cJSON *doc = dump_json(out);
    if (doc) {
        const char *names[] = {"mixamo.com", NULL};
        check_clip_names(label, doc, names);
        check_meta(label, doc, "anim", "run.fbx");
        cJSON_Delete(doc);
    }
    skr_pack *p = load(out);
    if (!p) {
        return;
    }
    float face[3];
    facing_of(label, p, "foot.L", "toe.L", face);
    const char *feet[] = {"toe.L", "toe.R", "foot.L", "foot.R"};
    const clip_expect clips[] = {{"mixamo.com", 1, "foot.L"}};
    check_motion(label, p, "hips", feet, 4, 2, face, clips, 1);
    skr_pack_free(p);
}

static void check_dwarf(const char *src, const char *seed_dir, const char *map_name,
                        const char *arm)
{
    char label[64];
    snprintf(label, sizeof(label), "dwarf+%s", map_name);
    char model[4096], walk[4096], map[4096], out[4200];
    if (seed_path(model, sizeof(model), seed_dir, "dwarf/dwarf.x") != 0 ||
        seed_path(walk, sizeof(walk), seed_dir, "dwarf/avatar_walk.bvh") != 0) {
        return;
    }
    snprintf(map, sizeof(map), "%s/assets/maps/%s", src, map_name);
    snprintf(out, sizeof(out), "%s/%s.pack", dir, map_name);
    const char *args[] = {model, "--anim", walk, "--map", map, "-o", out, "-q", NULL};
    if (bake(label, args) != 0) {
        return;
    }
    cJSON *doc = dump_json(out);
    if (doc) {
        const char *names[] = {"AnimationSet0", "walk", NULL};
        check_clip_names(label, doc, names);
        check_meta(label, doc, "anim", "avatar_walk.bvh");
        char option[128];
        snprintf(option, sizeof(option), "map=%s", map_name);
        check_meta(label, doc, "option", option);
        cJSON_Delete(doc);
    }
    skr_pack *p = load(out);
    if (!p) {
        return;
    }
    float face[3];
    facing_of(label, p, "lankle", "ltoe", face);
    const char *feet[] = {"ltoe", "rtoe", "lankle", "rankle"};
    /* The embedded clip kneels and swings the axe, without going anywhere. */
    const clip_expect clips[] = {{"AnimationSet0", 0, NULL}, {"walk", 1, "lknee"}};
    check_motion(label, p, "middle", feet, 4, 2, face, clips, 2);
    if (arm) {
        const clip_expect arms[] = {{"walk", 1, arm}};
        check_motion(label, p, "middle", feet, 4, 2, face, arms, 1);
        /* Mapped, the arm must do something else than dwarf.json's, which
         * leaves it to the idle. */
        char plain[4200];
        snprintf(plain, sizeof(plain), "%s/dwarf.json.pack", dir);
        skr_pack *q = spawn_exists(plain) ? load(plain) : NULL;
        poser a, b;
        const int have_a = q && poser_init(&a, p) == 0;
        const int have_b = have_a && poser_init(&b, q) == 0;
        if (have_b) {
            const skr_clip *ca = clip_of(label, p, "walk"), *cb = clip_of(label, q, "walk");
            int ja = skr_pack_find_joint(p, arm), jb = skr_pack_find_joint(q, arm);
            int ra = skr_pack_find_joint(p, "middle"), rb = skr_pack_find_joint(q, "middle");
            float most = 0.0f, height = bind_height(&a);
            for (int s = 0; ca && cb && ja >= 0 && jb >= 0 && s <= STEPS; ++s) {
                poser_pose(&a, ca, ca->duration * (float)s / STEPS);
                poser_pose(&b, cb, cb->duration * (float)s / STEPS);
                float pa[3], pb[3], oa[3], ob[3], d[3];
                poser_at(&a, ja, pa);
                poser_at(&a, ra, oa);
                poser_at(&b, jb, pb);
                poser_at(&b, rb, ob);
                for (int k = 0; k < 3; ++k) {
                    d[k] = (pa[k] - oa[k]) - (pb[k] - ob[k]);
                }
                most = fmaxf(most, len3(d));
            }
            CHECK(most > 0.05f * height, "%s: %s moves as with dwarf.json (differs by %.3g)", label,
                  arm, (double)most);
            printf("%s: walk: %s differs from dwarf.json's (idle) arm by up to %.3g\n", label, arm,
                   (double)most);
        }
        if (have_a) {
            poser_free(&a);
        }
        if (have_b) {
            poser_free(&b);
        }
        skr_pack_free(q);
    }
    skr_pack_free(p);
}

/* skelconv --suggest-map MODEL avatar_walk.bvh -o MAP, then the bake with
 * that map: the walk (named after the motion file) must pass the same
 * checks as the hand-written maps' walks. The map lives in the temporary
 * directory only. */
static void check_suggested(const char *seed_dir, const char *model_file, const char *root,
                            const char *const feet[4], const char *limb)
{
    char label[128], model[4096], walk[4096], map[4200], out[4200];
    snprintf(label, sizeof(label), "%s+suggested map", model_file);
    if (seed_path(model, sizeof(model), seed_dir, model_file) != 0 ||
        seed_path(walk, sizeof(walk), seed_dir, "dwarf/avatar_walk.bvh") != 0) {
        return;
    }
    snprintf(map, sizeof(map), "%s/suggested.json", dir);
    snprintf(out, sizeof(out), "%s/suggested.pack", dir);
    const char *suggest[] = {"--suggest-map", model, walk, "-o", map, "-q", NULL};
    const char *args[] = {model, "--anim", walk, "--map", map, "-o", out, "-q", NULL};
    if (bake(label, suggest) != 0 || bake(label, args) != 0) {
        return;
    }
    skr_pack *p = load(out);
    if (!p) {
        return;
    }
    float face[3];
    facing_of(label, p, feet[2], feet[0], face);
    const clip_expect clips[] = {{"avatar_walk", 1, limb}};
    check_motion(label, p, root, feet, 4, 2, face, clips, 1);
    skr_pack_free(p);
    unlink(out);
    unlink(map);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_seed_e2e PATH/TO/skelconv\n");
        return 1;
    }
    exe = argv[1];
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    if (!src || !*src) {
        src = ".";
    }
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    check_sample(src);
    check_errors(src);
    const char *seed_dir = getenv("SKELCONV_SEED_DIR");
    if (!seed_dir || !*seed_dir) {
        printf("SKIP: SKELCONV_SEED_DIR is not set; only the sample was checked\n");
    } else {
        check_pilot(src, seed_dir);
        check_mannequin(seed_dir);
        check_dwarf(src, seed_dir, "dwarf.json", NULL);
        check_dwarf(src, seed_dir, "dwarf-full.json", "lelbo");
        const char *dwarf_feet[4] = {"ltoe", "rtoe", "lankle", "rankle"};
        check_suggested(seed_dir, "dwarf/dwarf.x", "middle", dwarf_feet, "lelbo");
        const char *mannequin_feet[4] = {"toe.L", "toe.R", "foot.L", "foot.R"};
        check_suggested(seed_dir, "mannequin/mannequin.fbx", "hips", mannequin_feet, "forearm.L");
        const char *pilot_feet[4] = {"LLegToe1", "RLegToe1", "LLegAnkle", "RLegAnkle"};
        check_suggested(seed_dir, "armypilot/ArmyPilot.x", "Pelvis", pilot_feet, "LArmForearm1");
    }
    spawn_remove_tree(dir);
    return tc_summary("test_seed_e2e");
}
