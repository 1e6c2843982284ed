/*
 * test_automap.c - suggested retarget maps (tools/skelconv/skc_names.c,
 * skc_body.c, skc_automap.c, skc_automap_write.c).
 *
 * The skeletons are built here, one body with the naming schemes of the
 * common tools (Poser BVH, mixamo, Blender/Rigify, 3ds Max Biped, Unreal,
 * CMU mocap, the course's .x files, no names at all), in T- or A-pose, Y- or
 * Z-up, facing +Z or -Z, mirrored, with helper and twist bones. Every test
 * knows which joint is which part, so each suggested pair is checked
 * against the truth, and the suggested map is applied (skc_retarget) to see
 * that every mapped bone then points where its source bone points. Then,
 * where they exist, the sample and the seed characters: the suggested map
 * must hold the pairs of the hand-written maps in assets/maps, and the walk
 * it makes must walk (feet taking turns in front, knees bending, travel).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_automap.h"
#include "skc_log.h"
#include "skc_map.h"
#include "skc_model.h"
#include "skc_names.h"
#include "skc_pipeline.h"
#include "skc_pose.h"
#include "skc_retarget.h"
#include "skr_math.h"
#include "test_check.h"
#include "test_model_build.h"
#include "test_log_capture.h"

#define PI 3.14159265358979323846

static capture cap;
static skc_logger logger;

static void reset_log(void)
{
    memset(&cap, 0, sizeof(cap));
    cap.quiet = 1;
    memset(&logger, 0, sizeof(logger));
    logger.fn = capture_fn;
    logger.user = &cap;
}

/* ---- names -------------------------------------------------------------------- */

static void test_names(void)
{
    printf("-- names: tokens, sides, prefixes, synonyms\n");
    static const struct {
        const char *name;
        skc_part part;
        skc_side side;
        unsigned flags;
    } cases[] = {
        {"lThigh", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"LeftUpLeg", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"thigh.L", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"LLegUpper", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"lhip", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"LeftHip", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"mixamorig:LeftUpLeg", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"L_Thigh", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"Bip01 L Thigh", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"leftupleg", SKC_PART_THIGH, SKC_SIDE_LEFT, 0},
        {"DEF-thigh.R", SKC_PART_THIGH, SKC_SIDE_RIGHT, 0},
        {"RightLeg", SKC_PART_SHIN, SKC_SIDE_RIGHT, 0}, /* one of thigh and shin */
        {"calf_r", SKC_PART_SHIN, SKC_SIDE_RIGHT, 0},
        {"rknee", SKC_PART_SHIN, SKC_SIDE_RIGHT, 0},
        {"LLegAnkle", SKC_PART_FOOT, SKC_SIDE_LEFT, 0},
        {"LeftToeBase", SKC_PART_TOE, SKC_SIDE_LEFT, 0},
        {"ball_l", SKC_PART_TOE, SKC_SIDE_LEFT, 0},
        {"LeftToe_End", SKC_PART_TOE, SKC_SIDE_LEFT, SKC_NAME_END},
        {"RArmCollarbone", SKC_PART_CLAVICLE, SKC_SIDE_RIGHT, 0},
        {"LeftShoulder", SKC_PART_CLAVICLE, SKC_SIDE_LEFT, 0}, /* or the upper arm */
        {"LeftShoulder", SKC_PART_UPPERARM, SKC_SIDE_LEFT, 0},
        {"lsholda", SKC_PART_UPPERARM, SKC_SIDE_LEFT, 0},
        {"mixamorig:LeftArm", SKC_PART_UPPERARM, SKC_SIDE_LEFT, 0},
        {"RArmUpper2", SKC_PART_UPPERARM, SKC_SIDE_RIGHT, 0},
        {"upperarm_twist_01_l", SKC_PART_UPPERARM, SKC_SIDE_LEFT, SKC_NAME_TWIST},
        {"lForeArm", SKC_PART_FOREARM, SKC_SIDE_LEFT, 0},
        {"relbo", SKC_PART_FOREARM, SKC_SIDE_RIGHT, 0},
        {"lowerarm_r", SKC_PART_FOREARM, SKC_SIDE_RIGHT, 0},
        {"LeftWrist", SKC_PART_HAND, SKC_SIDE_LEFT, 0},
        {"mixamorig:LeftHandIndex1", SKC_PART_INDEX, SKC_SIDE_LEFT, 0},
        {"Bip01 R Finger0", SKC_PART_THUMB, SKC_SIDE_RIGHT, 0},
        {"Bip01 R Finger12", SKC_PART_INDEX, SKC_SIDE_RIGHT, 0},
        {"f_pinky.02.L", SKC_PART_PINKY, SKC_SIDE_LEFT, 0},
        {"Hips", SKC_PART_ROOT, SKC_SIDE_NONE, 0},
        {"Bip01 Pelvis", SKC_PART_ROOT, SKC_SIDE_NONE, 0},
        {"hip", SKC_PART_ROOT, SKC_SIDE_NONE, 0},
        {"LowerBack", SKC_PART_SPINE, SKC_SIDE_NONE, 0},
        {"spine_03", SKC_PART_CHEST, SKC_SIDE_NONE, 0}, /* spine or chest */
        {"NeckHead", SKC_PART_HEAD, SKC_SIDE_NONE, 0},
        {"HeadTop_End", SKC_PART_HEAD, SKC_SIDE_NONE, SKC_NAME_END},
        {"neckDummy", SKC_PART_NECK, SKC_SIDE_NONE, SKC_NAME_HELPER},
        {"Leyelid", SKC_PART_NONE, SKC_SIDE_LEFT, SKC_NAME_FACE},
        {"weapon", SKC_PART_NONE, SKC_SIDE_NONE, SKC_NAME_PROP},
        {"Joint76", SKC_PART_NONE, SKC_SIDE_NONE, 0},
        {"Bone.001", SKC_PART_NONE, SKC_SIDE_NONE, 0},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        skc_name_info n;
        skc_name_read(cases[i].name, &n);
        int part_ok = cases[i].part == SKC_PART_NONE ? (n.parts & ~SKC_PART_FINGERS) == 0
                                                     : (n.parts & SKC_PART_BIT(cases[i].part)) != 0;
        CHECK(part_ok && n.side == cases[i].side && (n.flags & cases[i].flags) == cases[i].flags,
              "'%s' reads as %s %s (got side %s, words '%s', flags %u)", cases[i].name,
              skc_side_name(cases[i].side), skc_part_name(cases[i].part), skc_side_name(n.side),
              n.words, n.flags);
    }
    skc_name_info n;
    skc_name_read("Bip01 L Thigh", &n);
    CHECK(n.number == -1, "Bip01's digits are the prefix's, not a number of the bone");
    skc_name_read("RArmForearm2", &n);
    CHECK(n.number == 2, "RArmForearm2 has number 2");
    skc_name_read(NULL, &n);
    CHECK(n.parts == 0 && n.side == SKC_SIDE_NONE, "no name says nothing");
    /* Any bytes at all, short and long: read without going out of bounds
     * (the sanitizer runs of scripts/test.sh watch this). */
    unsigned seed = 12345u;
    char junk[300];
    int odd = 0;
    for (int i = 0; i < 20000; ++i) {
        size_t len = (size_t)(i % 290);
        for (size_t k = 0; k < len; ++k) {
            seed = seed * 1103515245u + 12345u;
            unsigned c = (seed >> 16) & 0xffu;
            /* Mostly letters, so that the word splitter gets work. */
            static const char letters[] = "lrLRabcdeghiklmnoprstuwLeftRight_.:0123";
            junk[k] = c < 200 ? letters[c % (sizeof(letters) - 1)] : (char)(c ? c : 1u);
        }
        junk[len] = '\0';
        skc_name_read(junk, &n);
        odd += n.side > SKC_SIDE_RIGHT || strlen(n.words) >= sizeof(n.words);
    }
    CHECK(odd == 0, "20000 random names read into well-formed results");
}

/* ---- building bodies -------------------------------------------------------------- */

/* Where each joint of the test body is, on the midline or per side. */
enum {
    S_ARMATURE,
    S_HIPS,
    S_SPINE_A,
    S_SPINE_B,
    S_CHEST,
    S_NECK,
    S_HEAD,
    S_HEAD_END,
    S_CLAV, /* sided from here */
    S_UPPER,
    S_UPPER_TWIST,
    S_FORE,
    S_FORE_TWIST,
    S_HAND,
    S_INDEX1,
    S_INDEX2,
    S_THUMB1,
    S_THUMB2,
    S_HIP_HELPER,
    S_THIGH,
    S_SHIN,
    S_FOOT,
    S_TOE,
    S_TOE_END,
    S_COUNT
};
#define FIRST_SIDED S_CLAV

/* The default parent of each slot; the nearest present one is used. */
static const int slot_parent[S_COUNT] = {
    [S_ARMATURE] = -1,       [S_HIPS] = S_ARMATURE,     [S_SPINE_A] = S_HIPS,
    [S_SPINE_B] = S_SPINE_A, [S_CHEST] = S_SPINE_B,     [S_NECK] = S_CHEST,
    [S_HEAD] = S_NECK,       [S_HEAD_END] = S_HEAD,     [S_CLAV] = S_CHEST,
    [S_UPPER] = S_CLAV,      [S_UPPER_TWIST] = S_UPPER, [S_FORE] = S_UPPER_TWIST,
    [S_FORE_TWIST] = S_FORE, [S_HAND] = S_FORE_TWIST,   [S_INDEX1] = S_HAND,
    [S_INDEX2] = S_INDEX1,   [S_THUMB1] = S_HAND,       [S_THUMB2] = S_THUMB1,
    [S_HIP_HELPER] = S_HIPS, [S_THIGH] = S_HIP_HELPER,  [S_SHIN] = S_THIGH,
    [S_FOOT] = S_SHIN,       [S_TOE] = S_FOOT,          [S_TOE_END] = S_TOE,
};

typedef struct scheme {
    const char *label;
    const char *side[2];        /* the side words: the body's left, then right */
    const char *names[S_COUNT]; /* sided ones take the side word for %s; NULL: absent */
    int twist_siblings;         /* Unreal: twist bones beside the next bone, not above it */
    int biped; /* 3ds Max Biped: thighs under the spine, clavicles under the neck */
} scheme;

static const scheme schemes[] = {
    {"Poser BVH (lThigh)",
     {"l", "r"},
     {[S_HIPS] = "hip",
      [S_SPINE_A] = "abdomen",
      [S_CHEST] = "chest",
      [S_NECK] = "neck",
      [S_HEAD] = "head",
      [S_CLAV] = "%sCollar",
      [S_UPPER] = "%sShldr",
      [S_FORE] = "%sForeArm",
      [S_HAND] = "%sHand",
      [S_THIGH] = "%sThigh",
      [S_SHIN] = "%sShin",
      [S_FOOT] = "%sFoot"}},
    {"mixamo (mixamorig:LeftUpLeg)",
     {"Left", "Right"},
     {[S_HIPS] = "mixamorig:Hips",
      [S_SPINE_A] = "mixamorig:Spine",
      [S_SPINE_B] = "mixamorig:Spine1",
      [S_CHEST] = "mixamorig:Spine2",
      [S_NECK] = "mixamorig:Neck",
      [S_HEAD] = "mixamorig:Head",
      [S_HEAD_END] = "mixamorig:HeadTop_End",
      [S_CLAV] = "mixamorig:%sShoulder",
      [S_UPPER] = "mixamorig:%sArm",
      [S_FORE] = "mixamorig:%sForeArm",
      [S_HAND] = "mixamorig:%sHand",
      [S_INDEX1] = "mixamorig:%sHandIndex1",
      [S_INDEX2] = "mixamorig:%sHandIndex2",
      [S_THUMB1] = "mixamorig:%sHandThumb1",
      [S_THUMB2] = "mixamorig:%sHandThumb2",
      [S_THIGH] = "mixamorig:%sUpLeg",
      [S_SHIN] = "mixamorig:%sLeg",
      [S_FOOT] = "mixamorig:%sFoot",
      [S_TOE] = "mixamorig:%sToeBase",
      [S_TOE_END] = "mixamorig:%sToe_End"}},
    {"Blender (thigh.L)",
     {"L", "R"},
     {[S_ARMATURE] = "Armature",
      [S_HIPS] = "hips",
      [S_SPINE_A] = "spine",
      [S_CHEST] = "chest",
      [S_NECK] = "neck",
      [S_HEAD] = "head",
      [S_CLAV] = "shoulder.%s",
      [S_UPPER] = "upper_arm.%s",
      [S_FORE] = "forearm.%s",
      [S_HAND] = "hand.%s",
      [S_INDEX1] = "f_index.01.%s",
      [S_INDEX2] = "f_index.02.%s",
      [S_THUMB1] = "thumb.01.%s",
      [S_THUMB2] = "thumb.02.%s",
      [S_THIGH] = "thigh.%s",
      [S_SHIN] = "shin.%s",
      [S_FOOT] = "foot.%s",
      [S_TOE] = "toe.%s"}},
    {"course .x (LLegUpper, twist bones)",
     {"L", "R"},
     {[S_ARMATURE] = "RootFrame", [S_HIPS] = "Pelvis",
      [S_SPINE_A] = "Spine1",     [S_SPINE_B] = "Spine2",
      [S_CHEST] = "Spine3",       [S_NECK] = "Neck1",
      [S_HEAD] = "NeckHead",      [S_CLAV] = "%sArmCollarbone",
      [S_UPPER] = "%sArmUpper1",  [S_UPPER_TWIST] = "%sArmUpper2",
      [S_FORE] = "%sArmForearm1", [S_FORE_TWIST] = "%sArmForearm2",
      [S_HAND] = "%sArmHand",     [S_INDEX1] = "%sArmIndex1",
      [S_INDEX2] = "%sArmIndex2", [S_THUMB1] = "%sArmThumb1",
      [S_THUMB2] = "%sArmThumb2", [S_THIGH] = "%sLegUpper",
      [S_SHIN] = "%sLegCalf",     [S_FOOT] = "%sLegAnkle",
      [S_TOE] = "%sLegToe1"}},
    {"dwarf .x (lhip, no clavicle, silent spine)",
     {"l", "r"},
     {[S_ARMATURE] = "base",
      [S_HIPS] = "middle",
      [S_SPINE_A] = "spine2",
      [S_SPINE_B] = "Joint75",
      [S_CHEST] = "Joint76",
      [S_HEAD] = "head",
      [S_HEAD_END] = "top",
      [S_UPPER] = "%ssholda",
      [S_FORE] = "%selbo",
      [S_HAND] = "%swrist",
      [S_THIGH] = "%ship",
      [S_SHIN] = "%sknee",
      [S_FOOT] = "%sankle",
      [S_TOE] = "%stoe"}},
    {"BVH (LeftHip, LeftShoulder below LeftCollar)",
     {"Left", "Right"},
     {[S_HIPS] = "Hips",
      [S_SPINE_A] = "Spine",
      [S_CHEST] = "Chest",
      [S_NECK] = "Neck",
      [S_HEAD] = "Head",
      [S_CLAV] = "%sCollar",
      [S_UPPER] = "%sShoulder",
      [S_FORE] = "%sElbow",
      [S_HAND] = "%sWrist",
      [S_THIGH] = "%sHip",
      [S_SHIN] = "%sKnee",
      [S_FOOT] = "%sAnkle"}},
    {"underscores (L_Thigh)",
     {"L", "R"},
     {[S_HIPS] = "Pelvis",
      [S_SPINE_A] = "Spine",
      [S_CHEST] = "Chest",
      [S_NECK] = "Neck",
      [S_HEAD] = "Head",
      [S_CLAV] = "%s_Clavicle",
      [S_UPPER] = "%s_UpperArm",
      [S_FORE] = "%s_Forearm",
      [S_HAND] = "%s_Hand",
      [S_THIGH] = "%s_Thigh",
      [S_SHIN] = "%s_Calf",
      [S_FOOT] = "%s_Foot",
      [S_TOE] = "%s_Toe"}},
    {"3ds Max Biped (Bip01 L Thigh)",
     {"L", "R"},
     {[S_ARMATURE] = "Bip01",          [S_HIPS] = "Bip01 Pelvis",
      [S_SPINE_A] = "Bip01 Spine",     [S_SPINE_B] = "Bip01 Spine1",
      [S_CHEST] = "Bip01 Spine2",      [S_NECK] = "Bip01 Neck",
      [S_HEAD] = "Bip01 Head",         [S_HEAD_END] = "Bip01 HeadNub",
      [S_CLAV] = "Bip01 %s Clavicle",  [S_UPPER] = "Bip01 %s UpperArm",
      [S_FORE] = "Bip01 %s Forearm",   [S_HAND] = "Bip01 %s Hand",
      [S_INDEX1] = "Bip01 %s Finger1", [S_INDEX2] = "Bip01 %s Finger11",
      [S_THUMB1] = "Bip01 %s Finger0", [S_THUMB2] = "Bip01 %s Finger01",
      [S_THIGH] = "Bip01 %s Thigh",    [S_SHIN] = "Bip01 %s Calf",
      [S_FOOT] = "Bip01 %s Foot",      [S_TOE] = "Bip01 %s Toe0",
      [S_TOE_END] = "Bip01 %s Toe0Nub"},
     0,
     1},
    {"Unreal (thigh_l, twist bones beside)",
     {"l", "r"},
     {[S_ARMATURE] = "root",      [S_HIPS] = "pelvis",
      [S_SPINE_A] = "spine_01",   [S_SPINE_B] = "spine_02",
      [S_CHEST] = "spine_03",     [S_NECK] = "neck_01",
      [S_HEAD] = "head",          [S_CLAV] = "clavicle_%s",
      [S_UPPER] = "upperarm_%s",  [S_UPPER_TWIST] = "upperarm_twist_01_%s",
      [S_FORE] = "lowerarm_%s",   [S_FORE_TWIST] = "lowerarm_twist_01_%s",
      [S_HAND] = "hand_%s",       [S_INDEX1] = "index_01_%s",
      [S_INDEX2] = "index_02_%s", [S_THUMB1] = "thumb_01_%s",
      [S_THUMB2] = "thumb_02_%s", [S_THIGH] = "thigh_%s",
      [S_SHIN] = "calf_%s",       [S_FOOT] = "foot_%s",
      [S_TOE] = "ball_%s"},
     1},
    {"CMU mocap (LHipJoint helpers)",
     {"Left", "Right"},
     {[S_HIPS] = "Hips",
      [S_SPINE_A] = "LowerBack",
      [S_SPINE_B] = "Spine",
      [S_CHEST] = "Spine1",
      [S_NECK] = "Neck",
      [S_HEAD] = "Head",
      [S_CLAV] = "%sShoulder",
      [S_UPPER] = "%sArm",
      [S_FORE] = "%sForeArm",
      [S_HAND] = "%sHand",
      [S_HIP_HELPER] = "%.1sHipJoint",
      [S_THIGH] = "%sUpLeg",
      [S_SHIN] = "%sLeg",
      [S_FOOT] = "%sFoot",
      [S_TOE] = "%sToeBase"}},
    {"no names (Joint1, Joint2, ...)",
     {"", ""},
     {[S_HIPS] = "#",
      [S_SPINE_A] = "#",
      [S_CHEST] = "#",
      [S_NECK] = "#",
      [S_HEAD] = "#",
      [S_CLAV] = "#",
      [S_UPPER] = "#",
      [S_FORE] = "#",
      [S_HAND] = "#",
      [S_THIGH] = "#",
      [S_SHIN] = "#",
      [S_FOOT] = "#",
      [S_TOE] = "#"}},
};
#define SCHEME_COUNT (sizeof(schemes) / sizeof(schemes[0]))

typedef struct build_opts {
    int apose;      /* arms 45 degrees down (else a T-pose) */
    int mirrored;   /* the body's left carries the right names (a mirrored file) */
    int zup;        /* an armature turns the body to stand along +Z (facing -Y) */
    int face_back;  /* an armature turns the body to face -Z */
    float scale;    /* units per metre; 0: 1 */
    int anim;       /* a walk in place, 1 s */
    int travel;     /* the walk travels 1.2 m/s forwards */
    int wrong_name; /* the left forearm is called what the scheme calls the hand */
} build_opts;

typedef struct body {
    skc_model m;
    int slot[256]; /* per joint: its slot, and side in bit 8 (0 left, 1 right) */
    int joint[S_COUNT][2];
} body;

static void slot_position(int s, int side, int apose, float out[3])
{
    const float x = side == 0 ? 1.0f : -1.0f;
    float arm_dir[3] = {x, 0.0f, 0.0f};
    if (apose) {
        arm_dir[0] = x * 0.7071f;
        arm_dir[1] = -0.7071f;
    }
    const float shoulder[3] = {0.18f * x, 1.45f, 0.0f};
    float along = 0.0f;
    out[0] = out[1] = out[2] = 0.0f;
    switch (s) {
    case S_ARMATURE:
        return;
    case S_HIPS:
        out[1] = 1.0f;
        return;
    case S_SPINE_A:
        out[1] = 1.1f;
        return;
    case S_SPINE_B:
        out[1] = 1.22f;
        return;
    case S_CHEST:
        out[1] = 1.34f;
        return;
    case S_NECK:
        out[1] = 1.5f;
        return;
    case S_HEAD:
        out[1] = 1.6f;
        return;
    case S_HEAD_END:
        out[1] = 1.8f;
        return;
    case S_CLAV:
        out[0] = 0.03f * x;
        out[1] = 1.45f;
        return;
    case S_UPPER:
        along = 0.0f;
        break;
    case S_UPPER_TWIST:
        along = 0.14f;
        break;
    case S_FORE:
        along = 0.28f;
        break;
    case S_FORE_TWIST:
        along = 0.41f;
        break;
    case S_HAND:
        along = 0.54f;
        break;
    case S_INDEX1:
        along = 0.62f;
        break;
    case S_INDEX2:
        along = 0.66f;
        break;
    case S_THUMB1:
    case S_THUMB2:
        along = s == S_THUMB1 ? 0.57f : 0.60f;
        out[2] = 0.03f;
        break;
    case S_HIP_HELPER:
        out[1] = 1.0f;
        return;
    case S_THIGH:
        out[0] = 0.1f * x;
        out[1] = 0.95f;
        return;
    case S_SHIN:
        out[0] = 0.1f * x;
        out[1] = 0.52f;
        out[2] = 0.02f;
        return;
    case S_FOOT:
        out[0] = 0.1f * x;
        out[1] = 0.08f;
        return;
    case S_TOE:
        out[0] = 0.1f * x;
        out[1] = 0.01f;
        out[2] = 0.13f;
        return;
    case S_TOE_END:
        out[0] = 0.1f * x;
        out[1] = 0.01f;
        out[2] = 0.2f;
        return;
    default:
        return;
    }
    for (int k = 0; k < 3; ++k) {
        out[k] += shoulder[k] + arm_dir[k] * along;
    }
}

static int parent_slot(const scheme *sc, int s)
{
    if (sc->biped && s == S_THIGH) {
        return S_SPINE_A;
    }
    if (sc->biped && s == S_CLAV) {
        return S_NECK;
    }
    if (sc->twist_siblings && (s == S_FORE || s == S_HAND)) {
        return s == S_FORE ? S_UPPER : S_FORE;
    }
    return slot_parent[s];
}

#define KEYS 21

/* A walk in place of 1 s: thighs swing, knees bend, arms swing against
 * the legs, the hips bob. Angles about the body's own left-right axis. */
static void add_walk(body *b, const build_opts *o, float scale)
{
    skc_model *m = &b->m;
    m->anims = calloc(1, sizeof(*m->anims));
    m->anim_count = 1;
    skc_anim *a = &m->anims[0];
    a->name = skc_strdup("walk");
    a->duration = 1.0;
    a->ticks_per_second = a->source_ticks_per_second = 30.0;
    static const struct {
        int slot;
        double amp, base; /* degrees about +X: amp * sin(phase) + base */
        int bend;         /* amp * (1 - cos) / 2 instead */
    } moves[] = {{S_THIGH, -25.0, 0.0, 0},
                 {S_SHIN, 35.0, 5.0, 1},
                 {S_UPPER, 20.0, 0.0, 0},
                 {S_FORE, -20.0, -5.0, 1},
                 {S_FOOT, 10.0, 0.0, 0}};
    for (size_t k = 0; k < sizeof(moves) / sizeof(moves[0]); ++k) {
        for (int side = 0; side < 2; ++side) {
            int j = b->joint[moves[k].slot][side];
            if (j < 0) {
                continue;
            }
            skc_channel *ch = channel_for(a, j);
            ch->rotation = malloc(KEYS * sizeof(*ch->rotation));
            ch->rotation_count = KEYS;
            for (int i = 0; i < KEYS; ++i) {
                double t = (double)i / (KEYS - 1);
                double ph = 2.0 * PI * t + (side ? PI : 0.0);
                if (moves[k].slot == S_UPPER) {
                    ph += PI; /* arms swing against the legs */
                }
                double deg = moves[k].bend ? moves[k].amp * (1.0 - cos(ph)) / 2.0 + moves[k].base
                                           : moves[k].amp * sin(ph) + moves[k].base;
                ch->rotation[i].time = t;
                quat_axis(ch->rotation[i].value, 1.0f, 0.0f, 0.0f, deg);
            }
        }
    }
    int hips = b->joint[S_HIPS][0];
    skc_channel *ch = channel_for(a, hips);
    ch->translation = malloc(KEYS * sizeof(*ch->translation));
    ch->translation_count = KEYS;
    for (int i = 0; i < KEYS; ++i) {
        double t = (double)i / (KEYS - 1);
        memcpy(ch->translation[i].value, m->joints[hips].translation, sizeof(float) * 3);
        ch->translation[i].value[1] += (float)(0.02 * cos(4.0 * PI * t)) * scale;
        if (o->travel) {
            ch->translation[i].value[2] += (float)(1.2 * t) * scale;
        }
        ch->translation[i].time = t;
    }
}

static void build(body *b, const scheme *sc, const build_opts *o)
{
    memset(b, 0, sizeof(*b));
    for (int s = 0; s < S_COUNT; ++s) {
        b->joint[s][0] = b->joint[s][1] = -1;
    }
    const float scale = o->scale > 0.0f ? o->scale : 1.0f;
    int anonymous = 0;
    const int want_armature = o->zup || o->face_back;
    for (int s = 0; s < S_COUNT; ++s) {
        const char *pattern = sc->names[s];
        if (s == S_ARMATURE && !pattern && want_armature) {
            pattern = "Armature";
        }
        if (!pattern) {
            continue;
        }
        for (int side = 0; side < (s >= FIRST_SIDED ? 2 : 1); ++side) {
            char name[96];
            const int named_side = o->mirrored ? 1 - side : side;
            const char *p = pattern;
            if (o->wrong_name && s == S_FORE && side == 0 && sc->names[S_HAND]) {
                p = sc->names[S_HAND];
            } else if (o->wrong_name && s == S_HAND && side == 0) {
                p = "%sFinger";
            }
            if (strcmp(p, "#") == 0) {
                snprintf(name, sizeof(name), "Joint%d", ++anonymous);
            } else {
                snprintf(name, sizeof(name), p, sc->side[named_side]);
            }
            int ps = parent_slot(sc, s);
            while (ps >= 0 && b->joint[ps][ps >= FIRST_SIDED ? side : 0] < 0) {
                ps = slot_parent[ps];
            }
            int parent = ps >= 0 ? b->joint[ps][ps >= FIRST_SIDED ? side : 0] : -1;
            float here[3], there[3] = {0, 0, 0};
            slot_position(s, side, o->apose, here);
            if (ps >= 0) {
                slot_position(ps, side, o->apose, there);
            }
            skc_model *m = &b->m;
            m->joints = realloc(m->joints, (m->joint_count + 1) * sizeof(*m->joints));
            skc_joint *j = &m->joints[m->joint_count];
            memset(j, 0, sizeof(*j));
            j->name = skc_strdup(name);
            j->parent = parent;
            for (int k = 0; k < 3; ++k) {
                j->translation[k] =
                    (ps >= 0 && ps != S_ARMATURE ? here[k] - there[k] : here[k]) * scale;
                j->scale[k] = 1.0f;
            }
            j->rotation[3] = 1.0f;
            if (s == S_ARMATURE) {
                memset(j->translation, 0, sizeof(j->translation));
                float q[4] = {0, 0, 0, 1}, r[4];
                if (o->zup) {
                    quat_axis(r, 1.0f, 0.0f, 0.0f, 90.0); /* +Y up -> +Z up, +Z front -> -Y */
                    skr_quat_mul(q, r, q);
                }
                if (o->face_back) {
                    quat_axis(r, 0.0f, 1.0f, 0.0f, 180.0);
                    skr_quat_mul(q, q, r);
                }
                memcpy(j->rotation, q, sizeof(q));
            }
            b->slot[m->joint_count] = s | (side << 8);
            b->joint[s][side] = (int)m->joint_count;
            m->joint_count++;
        }
    }
    if (o->anim) {
        add_walk(b, o, scale);
    }
}

/* ---- checking a suggestion against the truth ------------------------------------------- */

static int is_spine(int s)
{
    return s == S_SPINE_A || s == S_SPINE_B;
}

/* The parts every test body has on both sides: these must be paired. */
static const int must_pair[] = {S_HIPS, S_THIGH, S_SHIN, S_FOOT, S_UPPER, S_FORE, S_HAND, S_HEAD};

static int pair_of_target(const skc_automap *map, int j)
{
    for (size_t i = 0; i < map->pair_count; ++i) {
        if (map->pairs[i].target == j) {
            return map->pairs[i].source;
        }
    }
    return -1;
}

/* Every pair joins the same slot and side; every must_pair slot that both
 * bodies have is paired; so are clavicles, toes, chests and fingers that
 * both have. Returns the number of wrong pairs. */
static int check_pairs(const skc_automap *map, const body *t, const body *s, const char *what,
                       int may_miss)
{
    int wrong = 0;
    for (size_t i = 0; i < map->pair_count; ++i) {
        const skc_automap_pair *p = &map->pairs[i];
        int ts = t->slot[p->target], ss = s->slot[p->source];
        int same = ts == ss || (is_spine(ts & 0xff) && is_spine(ss & 0xff));
        if (!same) {
            printf("      wrong pair %s <- %s\n", t->m.joints[p->target].name,
                   s->m.joints[p->source].name);
            wrong++;
        }
    }
    CHECK(wrong == 0, "%s: all %zu pairs join the same part on the same side", what,
          map->pair_count);
    int missing = 0;
    static const int also[] = {S_CLAV, S_TOE, S_CHEST, S_INDEX1, S_INDEX2, S_THUMB1, S_THUMB2};
    for (int k = 0;
         k < (int)(sizeof(must_pair) / sizeof(must_pair[0]) + sizeof(also) / sizeof(also[0]));
         ++k) {
        int slot = k < (int)(sizeof(must_pair) / sizeof(must_pair[0]))
                       ? must_pair[k]
                       : also[k - (int)(sizeof(must_pair) / sizeof(must_pair[0]))];
        for (int side = 0; side < (slot >= FIRST_SIDED ? 2 : 1); ++side) {
            int tj = t->joint[slot][side], sj = s->joint[slot][side];
            if (tj >= 0 && sj >= 0 && tj != may_miss && pair_of_target(map, tj) != sj) {
                printf("      missing pair %s <- %s\n", t->m.joints[tj].name, s->m.joints[sj].name);
                missing++;
            }
        }
    }
    CHECK(missing == 0, "%s: every part both have is paired", what);
    return wrong + missing;
}

/* Apply the map and compare, at several times, the model-space direction
 * of each mapped limb bone (to the next mapped one below) with its source
 * bone's, turned by source_rotation. Returns the worst angle (degrees). */
static double check_motion(const skc_automap *map, const char *text, size_t size, body *t,
                           const body *s)
{
    skc_map *parsed = skc_map_parse(text, size, "suggested", &logger);
    double worst = 1e9;
    if (!parsed || skc_map_validate(parsed, &t->m, &s->m, &logger) != 0) {
        skc_map_free(parsed);
        return worst;
    }
    skc_retarget_result res = {0};
    size_t before = t->m.anim_count;
    if (skc_retarget(&t->m, &s->m, parsed, "motion", &res, &logger) != 0) {
        skc_map_free(parsed);
        return worst;
    }
    worst = 0.0;
    const skc_anim *ta = &t->m.anims[before], *sa = &s->m.anims[0];
    skc_pose pt, ps;
    skc_pose_alloc(&pt, t->m.joint_count);
    skc_pose_alloc(&ps, s->m.joint_count);
    int *ct = skc_pose_channel_table(ta, t->m.joint_count);
    int *cs = skc_pose_channel_table(sa, s->m.joint_count);
    static const int bones[][2] = {
        {S_THIGH, S_SHIN}, {S_SHIN, S_FOOT}, {S_UPPER, S_FORE}, {S_FORE, S_HAND}};
    for (int i = 0; i <= 8; ++i) {
        double time = ta->duration * i / 8.0;
        skc_pose_sample(&pt, &t->m, ta, ct, time);
        skc_pose_sample(&ps, &s->m, sa, cs, time);
        for (size_t k = 0; k < sizeof(bones) / sizeof(bones[0]); ++k) {
            for (int side = 0; side < 2; ++side) {
                int a = t->joint[bones[k][0]][side], b = t->joint[bones[k][1]][side];
                int sa0 = pair_of_target(map, a), sb0 = pair_of_target(map, b);
                if (a < 0 || b < 0 || sa0 < 0 || sb0 < 0) {
                    continue;
                }
                float p0[3], p1[3], q0[3], q1[3], dt[3], ds[3], dsr[3];
                skc_mat_origin(p0, pt.gm[a]);
                skc_mat_origin(p1, pt.gm[b]);
                skc_mat_origin(q0, ps.gm[sa0]);
                skc_mat_origin(q1, ps.gm[sb0]);
                skc_v3_sub(dt, p1, p0);
                skc_v3_sub(ds, q1, q0);
                skr_quat_rotate(dsr, map->source_rotation, ds);
                float c = skc_v3_dot(dt, dsr) / (skc_v3_len(dt) * skc_v3_len(dsr));
                c = c > 1.0f ? 1.0f : c < -1.0f ? -1.0f : c;
                double deg = acos(c) * 180.0 / PI;
                worst = deg > worst ? deg : worst;
            }
        }
    }
    free(ct);
    free(cs);
    skc_pose_free(&pt);
    skc_pose_free(&ps);
    skc_retarget_result_free(&res);
    skc_map_free(parsed);
    return worst;
}

/* Suggest target <- source, check pairs and motion; returns the map text
 * (caller frees) in *text when asked. */
static int run_case(const char *what, body *t, body *s, skc_automap *map, char **text_out)
{
    reset_log();
    skc_automap_desc desc = {"target.x", "motion.bvh"};
    int rc = skc_automap_suggest(&t->m, &s->m, &desc, map, &logger);
    CHECK(rc == 0, "%s: a map is suggested (%s)", what, cap.last_error);
    if (rc != 0) {
        return -1;
    }
    char *text = NULL;
    size_t size = 0;
    CHECK(skc_automap_write(map, &text, &size) == 0 && text, "%s: written", what);
    CHECK(skc_automap_check(map, text, size, &logger) == 0, "%s: reads back as a valid map", what);
    if (check_pairs(map, t, s, what, -1) != 0 || getenv("TEST_AUTOMAP_REPORT")) {
        skc_automap_report(map, stdout);
    }
    double worst = check_motion(map, text, size, t, s);
    CHECK(worst < 3.0, "%s: retargeted limbs point as the source's do (worst %.2f degrees)", what,
          worst);
    if (text_out) {
        *text_out = text;
    } else {
        free(text);
    }
    return 0;
}

static void free_body(body *b)
{
    skc_model_free(&b->m);
}

/* Each scheme as the target, driven by the Poser-named BVH body (T-pose,
 * cm); and as the source, driving a Blender-named body in A-pose. */
static void test_schemes(void)
{
    printf("-- naming schemes, both ways\n");
    for (size_t i = 0; i < SCHEME_COUNT; ++i) {
        body t, s;
        build_opts to = {0}, so = {0};
        to.apose = 1;
        so.anim = 1;
        so.scale = 100.0f;
        build(&t, &schemes[i], &to);
        build(&s, &schemes[0], &so);
        char what[160];
        snprintf(what, sizeof(what), "%s <- Poser BVH", schemes[i].label);
        skc_automap map;
        run_case(what, &t, &s, &map, NULL);
        skc_automap_free(&map);
        free_body(&t);
        free_body(&s);

        build_opts to2 = {0}, so2 = {0};
        so2.anim = 1;
        to2.apose = 1;
        build(&t, &schemes[2], &to2);
        build(&s, &schemes[i], &so2);
        snprintf(what, sizeof(what), "Blender <- %s", schemes[i].label);
        run_case(what, &t, &s, &map, NULL);
        skc_automap_free(&map);
        free_body(&t);
        free_body(&s);
    }
}

static int count_pairs_sure(const skc_automap *map, skc_automap_sure sure)
{
    int n = 0;
    for (size_t i = 0; i < map->pair_count; ++i) {
        n += map->pairs[i].sure == sure;
    }
    return n;
}

static void test_mirrored(void)
{
    printf("-- a mirrored file: its left names on the body's right\n");
    body t, s;
    build_opts to = {0}, so = {0};
    to.mirrored = 1;
    to.anim = 1; /* its own motion shows which way its knees bend */
    so.anim = 1;
    so.scale = 100.0f;
    build(&t, &schemes[4], &to); /* the dwarf's names */
    build(&s, &schemes[0], &so);
    skc_automap map;
    char *text = NULL;
    if (run_case("mirrored dwarf <- Poser BVH", &t, &s, &map, &text) == 0) {
        CHECK(map.target.mirrored && !map.source.mirrored, "the target is found mirrored");
        CHECK(cap.count[SKC_MSG_SUGGEST_MIRRORED] == 1, "a note says so (914)");
        int lhip = skc_model_find_joint(&t.m, "lhip"),
            rthigh = skc_model_find_joint(&s.m, "rThigh");
        CHECK(lhip >= 0 && pair_of_target(&map, lhip) == rthigh,
              "lhip (on the body's right) takes rThigh");
        CHECK(text && strstr(text, "mirrored") != NULL, "the map's comment says mirrored");
    }
    free(text);
    skc_automap_free(&map);
    free_body(&t);
    free_body(&s);

    /* Both mirrored: left still pairs with left. */
    build(&t, &schemes[4], &to);
    so.mirrored = 1;
    build(&s, &schemes[0], &so);
    if (run_case("mirrored <- mirrored", &t, &s, &map, NULL) == 0) {
        int lhip = skc_model_find_joint(&t.m, "lhip"),
            lthigh = skc_model_find_joint(&s.m, "lThigh");
        CHECK(pair_of_target(&map, lhip) == lthigh, "both mirrored: lhip takes lThigh");
    }
    skc_automap_free(&map);
    free_body(&t);
    free_body(&s);
}

static void test_helpers_and_twists(void)
{
    printf("-- helper and twist bones are skipped for the bones that carry the limb\n");
    /* A body with everything: hip helpers on the hips' spot (CMU), twist
     * bones inside the arm (the course's .x) and beside it (Unreal). */
    scheme all = schemes[1];
    all.label = "mixamo with helpers and twists";
    all.names[S_HIP_HELPER] = "mixamorig:%sHipHelper";
    all.names[S_UPPER_TWIST] = "mixamorig:%sArmTwist";
    all.names[S_FORE_TWIST] = "mixamorig:%sForeArmRoll";
    const int cases[3] = {0, 1, 2}; /* plain, sibling twists, twists without twist names */
    for (int c = 0; c < 3; ++c) {
        scheme sc = all;
        sc.twist_siblings = c == 1;
        if (c == 2) {
            sc.names[S_UPPER_TWIST] = "mixamorig:%sArm2";
            sc.names[S_FORE_TWIST] = "mixamorig:%sForeArm2";
        }
        body t, s;
        build_opts to = {0}, so = {0};
        so.anim = 1;
        build(&t, &sc, &to);
        build(&s, &schemes[9], &so); /* CMU: LHipJoint helpers in the source too */
        skc_automap map;
        char what[96];
        snprintf(what, sizeof(what), "%s (case %d) <- CMU", sc.label, cases[c]);
        if (run_case(what, &t, &s, &map, NULL) == 0) {
            int helpers = 0;
            for (int side = 0; side < 2; ++side) {
                const int slots[3] = {S_HIP_HELPER, S_UPPER_TWIST, S_FORE_TWIST};
                for (int k = 0; k < 3; ++k) {
                    int j = t.joint[slots[k]][side];
                    helpers += j >= 0 && pair_of_target(&map, j) >= 0;
                    helpers += j >= 0 && map.target.joints[j].part != SKC_PART_NONE;
                }
                int j = s.joint[S_HIP_HELPER][side];
                helpers += j >= 0 && map.source.joints[j].part != SKC_PART_NONE;
            }
            CHECK(helpers == 0, "%s: no helper or twist bone is paired or labelled", what);
        }
        skc_automap_free(&map);
        free_body(&t);
        free_body(&s);
    }
}

static void test_axes(void)
{
    printf("-- axes: Z-up and backwards-facing files\n");
    const struct {
        int zup, back;
        float euler[3];
    } cases[] = {{1, 0, {-90, 0, 0}}, {0, 1, {0, 180, 0}}, {1, 1, {90, 0, 180}}};
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); ++c) {
        body t, s;
        build_opts to = {0}, so = {0};
        to.apose = 1;
        so.anim = 1;
        so.zup = cases[c].zup;
        so.face_back = cases[c].back;
        build(&t, &schemes[0], &to);
        build(&s, &schemes[2], &so);
        skc_automap map;
        char what[96];
        snprintf(what, sizeof(what), "Y-up target <- source zup=%d back=%d", cases[c].zup,
                 cases[c].back);
        if (run_case(what, &t, &s, &map, NULL) == 0) {
            float want[4];
            skc_map_euler_to_quat(want, cases[c].euler);
            CHECK(map.has_rotation && skr_quat_angle(map.source_rotation, want) < 1e-3f,
                  "%s: source_rotation [%g, %g, %g] is the armature's inverse", what,
                  (double)map.euler[0], (double)map.euler[1], (double)map.euler[2]);
        }
        skc_automap_free(&map);
        free_body(&t);
        free_body(&s);
    }
}

static void test_disagreement(void)
{
    printf("-- a name that says another part: the pair is left out, never wrong\n");
    body t, s;
    build_opts to = {0}, so = {0};
    to.wrong_name = 1; /* the left forearm named LeftHand, the left hand LeftFinger */
    so.anim = 1;
    build(&t, &schemes[1], &to);
    build(&s, &schemes[0], &so);
    reset_log();
    skc_automap map;
    skc_automap_desc desc = {"target.fbx", "motion.bvh"};
    int rc = skc_automap_suggest(&t.m, &s.m, &desc, &map, &logger);
    CHECK(rc == 0, "a map is still suggested");
    if (rc == 0) {
        int fore = t.joint[S_FORE][0], hand = t.joint[S_HAND][0];
        CHECK(pair_of_target(&map, fore) < 0, "the forearm named like a hand is not paired");
        CHECK(cap.count[SKC_MSG_SUGGEST_LEFT_OUT] >= 1, "a warning says why (913)");
        int listed = 0;
        for (size_t i = 0; i < map.left_out_count; ++i) {
            listed |= map.left_out[i].target == fore;
        }
        CHECK(listed, "it is listed as left out");
        CHECK(pair_of_target(&map, hand) < 0 || s.slot[pair_of_target(&map, hand)] == (S_HAND | 0),
              "the hand, if paired, is paired with the hand");
        check_pairs(&map, &t, &s, "with a wrong name", fore);
    }
    skc_automap_free(&map);
    free_body(&t);
    free_body(&s);
}

static void test_no_names(void)
{
    printf("-- no names at all: structure and geometry alone\n");
    body t, s;
    build_opts to = {0}, so = {0};
    so.anim = 1;
    build(&t, &schemes[10], &to); /* Joint1 ... : facing from its toes */
    build(&s, &schemes[0], &so);
    skc_automap map;
    if (run_case("Joint1.. <- Poser BVH", &t, &s, &map, NULL) == 0) {
        CHECK(count_pairs_sure(&map, SKC_AUTOMAP_SURE_HIGH) == 0 &&
                  count_pairs_sure(&map, SKC_AUTOMAP_SURE_MEDIUM) == (int)map.pair_count,
              "every pair is 'likely', none 'sure' (%zu pairs)", map.pair_count);
        CHECK(!map.target.facing_from_names && !map.target.facing_assumed,
              "the facing comes from the toes");
    }
    skc_automap_free(&map);
    free_body(&t);
    free_body(&s);
}

static void test_awkward_names(void)
{
    printf("-- joint names that JSON must escape\n");
    body t, s;
    build_opts to = {0}, so = {0};
    so.anim = 1;
    build(&t, &schemes[2], &to);
    build(&s, &schemes[0], &so);
    free(t.m.joints[t.joint[S_HIPS][0]].name);
    t.m.joints[t.joint[S_HIPS][0]].name = skc_strdup("hips \"main\"\\\n\t");
    free(s.m.joints[s.joint[S_THIGH][0]].name);
    s.m.joints[s.joint[S_THIGH][0]].name = skc_strdup("lThigh/\u00e9\"");
    skc_automap map;
    char *text = NULL;
    if (run_case("quotes, backslashes, control characters", &t, &s, &map, &text) == 0) {
        CHECK(text && strstr(text, "\"hips \\\"main\\\"\\\\\\u000a\\u0009\"") != NULL,
              "the name is escaped in the JSON");
    }
    free(text);
    skc_automap_free(&map);
    free_body(&t);
    free_body(&s);
}

static void test_travel_and_clip(void)
{
    printf("-- the clip: named after the motion file; speed from the feet when in place\n");
    body t, s;
    build_opts to = {0}, so = {0};
    so.anim = 1;
    build(&t, &schemes[2], &to);
    build(&s, &schemes[1], &so);
    /* A target clip already named like the file: the suggestion takes the next name. */
    t.m.anims = calloc(1, sizeof(*t.m.anims));
    t.m.anim_count = 1;
    t.m.anims[0].name = skc_strdup("motion");
    skc_automap map;
    char *text = NULL;
    if (run_case("in place", &t, &s, &map, &text) == 0) {
        CHECK(map.in_place && text && strstr(text, "\"speed\": \"auto\""),
              "in place: \"speed\": \"auto\"");
        CHECK(map.clip_count == 1 && strcmp(map.clip_names[0], "motion_2") == 0,
              "the clip is named after motion.bvh, past the taken name (%s)",
              map.clip_count ? map.clip_names[0] : "");
        CHECK(map.foot_count == 2 && strcmp(t.m.joints[map.feet[0]].name, "toe.L") == 0,
              "feet: the toes");
        CHECK(fabs(map.height_ratio - 1.0) < 1e-3, "height ratio 1 for the same body");
    }
    free(text);
    skc_automap_free(&map);
    free_body(&t);
    free_body(&s);

    so.travel = 1;
    so.scale = 100.0f;
    build(&t, &schemes[2], &to);
    build(&s, &schemes[1], &so);
    if (run_case("travelling", &t, &s, &map, &text) == 0) {
        CHECK(!map.in_place && text && !strstr(text, "\"speed\""), "travelling: no speed");
        CHECK(fabs(map.height_ratio - 0.01) < 1e-4, "height ratio 0.01 for cm onto m (%g)",
              map.height_ratio);
    }
    free(text);
    skc_automap_free(&map);
    free_body(&t);
    free_body(&s);
}

static void test_errors(void)
{
    printf("-- errors\n");
    body t, s;
    build_opts o = {0};
    build(&t, &schemes[1], &o);
    build(&s, &schemes[1], &o); /* no anim */
    skc_automap map;
    skc_automap_desc desc = {"target.fbx", "still.bvh"};
    reset_log();
    CHECK(skc_automap_suggest(&t.m, &s.m, &desc, &map, &logger) != 0 &&
              cap.count[SKC_MSG_FILE_EMPTY] == 1,
          "a motion file without motion: FILE_EMPTY (103)");
    skc_automap_free(&map);
    free_body(&s);

    /* A snake: one chain, no legs. */
    skc_model snake = {0};
    snake.joints = calloc(6, sizeof(*snake.joints));
    snake.joint_count = 6;
    for (int j = 0; j < 6; ++j) {
        snake.joints[j].name = malloc(16);
        snprintf(snake.joints[j].name, 16, "seg%d", j);
        snake.joints[j].parent = j - 1;
        snake.joints[j].translation[2] = j ? 0.3f : 0.0f;
        snake.joints[j].rotation[3] = 1.0f;
        snake.joints[j].scale[0] = snake.joints[j].scale[1] = snake.joints[j].scale[2] = 1.0f;
    }
    build_opts so = {0};
    so.anim = 1;
    build(&s, &schemes[1], &so);
    reset_log();
    desc.source_file = "walk.bvh";
    desc.target_file = "snake.x";
    CHECK(skc_automap_suggest(&snake, &s.m, &desc, &map, &logger) != 0 &&
              cap.count[SKC_MSG_SUGGEST_NO_BODY] == 1 && strstr(cap.last_error, "no legs"),
          "a skeleton without legs: SUGGEST_NO_BODY (912), '%s'", cap.last_error);
    skc_automap_free(&map);
    reset_log();
    CHECK(skc_automap_suggest(&t.m, &snake, &desc, &map, &logger) != 0,
          "a motion without legs is refused too");
    skc_automap_free(&map);
    skc_model_free(&snake);

    /* 4000 joints in a star, and 4000 in one chain: refused (no legs),
     * in no more work than a body takes. */
    for (int shape = 0; shape < 2; ++shape) {
        skc_model big = {0};
        big.joint_count = 4000;
        big.joints = calloc(big.joint_count, sizeof(*big.joints));
        for (size_t j = 0; j < big.joint_count; ++j) {
            skc_joint *jt = &big.joints[j];
            jt->name = malloc(32);
            snprintf(jt->name, 32, "j%u", (unsigned)j);
            jt->parent = j == 0 ? -1 : shape == 0 ? 0 : (int32_t)j - 1;
            float a = (float)j * 0.01f;
            jt->translation[0] = j ? cosf(a) : 0.0f;
            jt->translation[1] = j ? (shape ? 0.01f : -1.0f) : 0.0f;
            jt->translation[2] = j ? sinf(a) : 0.0f;
            jt->rotation[3] = 1.0f;
            jt->scale[0] = jt->scale[1] = jt->scale[2] = 1.0f;
        }
        reset_log();
        desc.target_file = shape ? "chain.x" : "star.x";
        CHECK(skc_automap_suggest(&big, &s.m, &desc, &map, &logger) != 0 &&
                  cap.count[SKC_MSG_SUGGEST_NO_BODY] == 1,
              "%s of 4000 joints: no body found", shape ? "a chain" : "a star");
        skc_automap_free(&map);
        skc_model_free(&big);
    }

    /* A rest pose that does not stand: legs out sideways along the hips'
     * axis, standing only through the motion (some BVH files do this). */
    body flat;
    build(&flat, &schemes[1], &so);
    for (int side = 0; side < 2; ++side) {
        const int slots[3] = {S_SHIN, S_FOOT, S_TOE};
        for (int k = 0; k < 3; ++k) {
            skc_joint *j = &flat.m.joints[flat.joint[slots[k]][side]];
            float len = sqrtf(j->translation[0] * j->translation[0] +
                              j->translation[1] * j->translation[1] +
                              j->translation[2] * j->translation[2]);
            j->translation[0] = side == 0 ? len : -len;
            j->translation[1] = j->translation[2] = 0.0f;
        }
    }
    reset_log();
    desc.target_file = "target.x";
    desc.source_file = "flat.bvh";
    CHECK(skc_automap_suggest(&t.m, &flat.m, &desc, &map, &logger) != 0 &&
              cap.count[SKC_MSG_SUGGEST_NO_BODY] == 1 && strstr(cap.last_error, "does not stand"),
          "a rest pose with the legs out sideways is refused, not half mapped: '%s'",
          cap.last_error);
    skc_automap_free(&map);
    free_body(&flat);
    free_body(&t);
    free_body(&s);
}

/* ---- the sample and the seed characters ----------------------------------------------- */

static const char *env_dir(const char *name)
{
    const char *v = getenv(name);
    return v && v[0] ? v : NULL;
}

/* The made walk walks: the feet take turns in front (along the target's
 * forward), the knees bend, and the clip travels. */
static void check_walks(const char *what, skc_model *target, const skc_automap *map, size_t anim,
                        const skc_retarget_result *res)
{
    const skc_anim *a = &target->anims[anim];
    const skc_body *b = &map->target;
    skc_pose p;
    skc_pose_alloc(&p, target->joint_count);
    int *chan = skc_pose_channel_table(a, target->joint_count);
    int lead_changes = 0, last = 0;
    float bend_min = 1e9f, bend_max = -1e9f;
    for (int i = 0; i <= 40; ++i) {
        skc_pose_sample(&p, target, a, chan, a->duration * i / 40.0);
        float fl[3], fr[3], root[3], d[3];
        skc_mat_origin(fl, p.gm[b->legs[0][SKC_LEG_FOOT]]);
        skc_mat_origin(fr, p.gm[b->legs[1][SKC_LEG_FOOT]]);
        skc_mat_origin(root, p.gm[b->root]);
        skc_v3_sub(d, fl, fr);
        float ahead = skc_v3_dot(d, b->forward);
        int lead = ahead > 0.02f * b->leg_length ? 1 : ahead < -0.02f * b->leg_length ? -1 : 0;
        if (lead && last && lead != last) {
            lead_changes++;
        }
        last = lead ? lead : last;
        float th[3], sh[3], an[3], u[3], v[3];
        skc_mat_origin(th, p.gm[b->legs[0][SKC_LEG_THIGH]]);
        skc_mat_origin(sh, p.gm[b->legs[0][SKC_LEG_SHIN]]);
        skc_mat_origin(an, p.gm[b->legs[0][SKC_LEG_FOOT]]);
        skc_v3_sub(u, sh, th);
        skc_v3_sub(v, an, sh);
        float c = skc_v3_dot(u, v) / (skc_v3_len(u) * skc_v3_len(v));
        float bend = acosf(c > 1.0f ? 1.0f : c) * 57.3f;
        bend_min = fminf(bend_min, bend);
        bend_max = fmaxf(bend_max, bend);
    }
    CHECK(lead_changes >= 1, "%s: the feet take turns in front (%d changes)", what, lead_changes);
    CHECK(bend_max - bend_min > 20.0f, "%s: the knee bends and straightens (%.0f..%.0f deg)", what,
          (double)bend_min, (double)bend_max);
    const skc_retarget_clip *info = res->clip_count ? &res->clips[res->clip_count - 1] : NULL;
    if (map->in_place) {
        CHECK(info && info->has_speed && info->speed > 0.3f * b->leg_length &&
                  skc_v3_dot(info->direction, b->forward) > 0.9f,
              "%s: walks forwards at %.3g units/s (legs %.3g)", what,
              info ? (double)info->speed : 0.0, (double)b->leg_length);
    }
    free(chan);
    skc_pose_free(&p);
}

typedef struct expect {
    const char *target, *source;
} expect;

/* Suggest, check the expected pairs, apply, and check that it walks. */
static void seed_case(const char *what, const char *model_path, const char *motion_path,
                      const expect *expected, size_t expected_count, double ticks)
{
    FILE *fm = fopen(model_path, "rb"), *fa = fopen(motion_path, "rb");
    const int present = fm && fa;
    if (fm) {
        fclose(fm);
    }
    if (fa) {
        fclose(fa);
    }
    if (!present) {
        printf("SKIP: (this part only) %s or %s is missing\n", model_path, motion_path);
        return;
    }
    skc_model tgt = {0}, src = {0};
    reset_log();
    skc_import_desc id = {ticks};
    int rc = skc_import_file(model_path, &id, &tgt, &logger);
    rc |= skc_import_file(motion_path, NULL, &src, &logger);
    CHECK(rc == 0, "%s: both import", what);
    skc_automap map;
    memset(&map, 0, sizeof(map));
    skc_automap_desc desc = {model_path, motion_path};
    rc = rc ? rc : skc_automap_suggest(&tgt, &src, &desc, &map, &logger);
    CHECK(rc == 0, "%s: suggested (%s)", what, cap.last_error);
    if (rc == 0) {
        int missing = 0;
        for (size_t i = 0; i < expected_count; ++i) {
            int tj = skc_model_find_joint(&tgt, expected[i].target);
            int sj = skc_model_find_joint(&src, expected[i].source);
            if (tj < 0 || sj < 0 || pair_of_target(&map, tj) != sj) {
                printf("      expected %s <- %s\n", expected[i].target, expected[i].source);
                missing++;
            }
        }
        CHECK(missing == 0, "%s: holds all %zu pairs of the hand-written map", what,
              expected_count);
        char *text = NULL;
        size_t size = 0;
        CHECK(skc_automap_write(&map, &text, &size) == 0 &&
                  skc_automap_check(&map, text, size, &logger) == 0,
              "%s: written and read back", what);
        skc_map *parsed = text ? skc_map_parse(text, size, "suggested", &logger) : NULL;
        skc_retarget_result res = {0};
        size_t before = tgt.anim_count;
        rc = parsed && skc_map_validate(parsed, &tgt, &src, &logger) == 0
                 ? skc_retarget(&tgt, &src, parsed, motion_path, &res, &logger)
                 : -1;
        CHECK(rc == 0, "%s: the map applies", what);
        if (rc == 0) {
            check_walks(what, &tgt, &map, before, &res);
        }
        skc_retarget_result_free(&res);
        skc_map_free(parsed);
        free(text);
    }
    skc_automap_free(&map);
    skc_model_free(&tgt);
    skc_model_free(&src);
}

static void test_sample(void)
{
    printf("-- the sample: as assets/maps/sample.json\n");
    const char *root = env_dir("SKELCONV_SOURCE_DIR");
    char model[1024], motion[1024];
    snprintf(model, sizeof(model), "%s/assets/sample/sample.x", root ? root : ".");
    snprintf(motion, sizeof(motion), "%s/assets/sample/sample_walk.bvh", root ? root : ".");
    static const expect sample[] = {{"pelvis", "Hips"},
                                    {"spine", "Spine"},
                                    {"chest", "Chest"},
                                    {"neck", "Neck"},
                                    {"head", "Head"},
                                    {"clavicle_l", "LeftCollar"},
                                    {"upperarm_l", "LeftShoulder"},
                                    {"forearm_l", "LeftElbow"},
                                    {"hand_l", "LeftWrist"},
                                    {"clavicle_r", "RightCollar"},
                                    {"upperarm_r", "RightShoulder"},
                                    {"forearm_r", "RightElbow"},
                                    {"hand_r", "RightWrist"},
                                    {"thigh_l", "LeftHip"},
                                    {"shin_l", "LeftKnee"},
                                    {"foot_l", "LeftAnkle"},
                                    {"thigh_r", "RightHip"},
                                    {"shin_r", "RightKnee"},
                                    {"foot_r", "RightAnkle"}};
    seed_case("sample", model, motion, sample, sizeof(sample) / sizeof(sample[0]), 0.0);
}

static void test_seeds(void)
{
    printf("-- the seed characters with avatar_walk.bvh\n");
    const char *seed = env_dir("SKELCONV_SEED_DIR");
    if (!seed) {
        printf("SKIP: (this part only) SKELCONV_SEED_DIR is not set\n");
        return;
    }
    char model[1024], motion[1024];
    snprintf(motion, sizeof(motion), "%s/dwarf/avatar_walk.bvh", seed);
    /* assets/maps/dwarf.json (legs, torso) and dwarf-full.json (arms). */
    static const expect dwarf[] = {
        {"middle", "hip"},    {"spine2", "abdomen"}, {"Joint76", "chest"},  {"lhip", "rThigh"},
        {"lknee", "rShin"},   {"lankle", "rFoot"},   {"rhip", "lThigh"},    {"rknee", "lShin"},
        {"rankle", "lFoot"},  {"lsholda", "rShldr"}, {"lelbo", "rForeArm"}, {"rsholda", "lShldr"},
        {"relbo", "lForeArm"}};
    snprintf(model, sizeof(model), "%s/dwarf/dwarf.x", seed);
    seed_case("dwarf", model, motion, dwarf, sizeof(dwarf) / sizeof(dwarf[0]), 0.0);
    /* The mannequin faces +Z like the BVH and is not mirrored. */
    static const expect mannequin[] = {
        {"hips", "hip"},           {"chest", "chest"},        {"thigh.L", "lThigh"},
        {"shin.L", "lShin"},       {"foot.L", "lFoot"},       {"thigh.R", "rThigh"},
        {"shin.R", "rShin"},       {"foot.R", "rFoot"},       {"shoulder.L", "lCollar"},
        {"upper_arm.L", "lShldr"}, {"forearm.L", "lForeArm"}, {"hand.L", "lHand"},
        {"upper_arm.R", "rShldr"}, {"forearm.R", "rForeArm"}, {"head", "head"}};
    snprintf(model, sizeof(model), "%s/mannequin/mannequin.fbx", seed);
    seed_case("mannequin", model, motion, mannequin, sizeof(mannequin) / sizeof(mannequin[0]), 0.0);
    /* The pilot faces -Z and is mirrored (.x, left-handed): its L bones
     * are on its right. */
    static const expect pilot[] = {{"Pelvis", "hip"},        {"Spine3", "chest"},
                                   {"LLegUpper", "rThigh"},  {"LLegCalf", "rShin"},
                                   {"LLegAnkle", "rFoot"},   {"RLegUpper", "lThigh"},
                                   {"RLegCalf", "lShin"},    {"RLegAnkle", "lFoot"},
                                   {"LArmUpper1", "rShldr"}, {"LArmForearm1", "rForeArm"},
                                   {"RArmUpper1", "lShldr"}, {"RArmForearm1", "lForeArm"},
                                   {"NeckHead", "head"}};
    snprintf(model, sizeof(model), "%s/armypilot/ArmyPilot.x", seed);
    seed_case("ArmyPilot", model, motion, pilot, sizeof(pilot) / sizeof(pilot[0]), 0.0);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    test_names();
    test_schemes();
    test_mirrored();
    test_helpers_and_twists();
    test_axes();
    test_disagreement();
    test_no_names();
    test_awkward_names();
    test_travel_and_clip();
    test_errors();
    test_sample();
    test_seeds();
    return tc_summary("test_automap");
}
