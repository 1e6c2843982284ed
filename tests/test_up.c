/*
 * test_up.c - skc_up.c: axis names, and the up-axis guess for files that say
 * nothing, on characters built here: a biped and a four-legged animal (longer
 * than it is tall), as skeletons with and without telling names and as
 * meshes modelled on the origin or centred on it, standing along each axis;
 * a cube (no better clue than its box); an empty model. Then the guess on the
 * sample and, when present, the seed characters, which all stand +y.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_pipeline.h"
#include "skc_up.h"
#include "test_check.h"

/* A joint placed in model space, Y up, facing +z. */
typedef struct placed {
    const char *name;
    int parent;
    float pos[3];
} placed;

/* 1.8 units tall, T-posed arms, feet 0.24 apart with toes in front. */
static const placed biped[] = {
    {"hips", -1, {0, 1.0f, 0}},         {"spine", 0, {0, 1.3f, 0}},
    {"neck", 1, {0, 1.55f, 0}},         {"head", 2, {0, 1.7f, 0.02f}},
    {"upperarm_l", 1, {0.2f, 1.5f, 0}}, {"forearm_l", 4, {0.5f, 1.5f, 0}},
    {"hand_l", 5, {0.8f, 1.5f, 0}},     {"upperarm_r", 1, {-0.2f, 1.5f, 0}},
    {"forearm_r", 7, {-0.5f, 1.5f, 0}}, {"hand_r", 8, {-0.8f, 1.5f, 0}},
    {"thigh_l", 0, {0.12f, 0.95f, 0}},  {"shin_l", 10, {0.12f, 0.5f, 0}},
    {"foot_l", 11, {0.12f, 0.08f, 0}},  {"toe_l", 12, {0.12f, 0.0f, 0.15f}},
    {"thigh_r", 0, {-0.12f, 0.95f, 0}}, {"shin_r", 14, {-0.12f, 0.5f, 0}},
    {"foot_r", 15, {-0.12f, 0.08f, 0}}, {"toe_r", 16, {-0.12f, 0.0f, 0.15f}},
};

/* A dog: 1.0 long along z, 0.6 tall, legs 0.3 apart side to side. */
static const placed quadruped[] = {
    {"pelvis", -1, {0, 0.45f, -0.35f}},
    {"spine", 0, {0, 0.47f, 0.0f}},
    {"chest", 1, {0, 0.48f, 0.3f}},
    {"neck", 2, {0, 0.55f, 0.42f}},
    {"head", 3, {0, 0.6f, 0.55f}},
    {"tail", 0, {0, 0.4f, -0.45f}},
    {"front_leg_l", 2, {0.15f, 0.35f, 0.3f}},
    {"front_paw_l", 6, {0.15f, 0.0f, 0.32f}},
    {"front_leg_r", 2, {-0.15f, 0.35f, 0.3f}},
    {"front_paw_r", 8, {-0.15f, 0.0f, 0.32f}},
    {"hind_leg_l", 0, {0.15f, 0.35f, -0.35f}},
    {"hind_paw_l", 10, {0.15f, 0.0f, -0.33f}},
    {"hind_leg_r", 0, {-0.15f, 0.35f, -0.35f}},
    {"hind_paw_r", 12, {-0.15f, 0.0f, -0.33f}},
};

/* Y up -> the axis up: a rotation taking +y to it (and z to something). */
static void orient(const float in[3], skc_axis up, float out[3])
{
    const float x = in[0], y = in[1], z = in[2];
    switch (up) {
    case SKC_AXIS_NEG_Y:
        out[0] = x;
        out[1] = -y;
        out[2] = -z;
        break;
    case SKC_AXIS_POS_Z:
        out[0] = x;
        out[1] = -z;
        out[2] = y;
        break;
    case SKC_AXIS_NEG_Z:
        out[0] = x;
        out[1] = z;
        out[2] = -y;
        break;
    case SKC_AXIS_POS_X:
        out[0] = y;
        out[1] = -x;
        out[2] = z;
        break;
    case SKC_AXIS_NEG_X:
        out[0] = -y;
        out[1] = x;
        out[2] = z;
        break;
    default:
        out[0] = x;
        out[1] = y;
        out[2] = z;
        break;
    }
}

/* A model with joints (named or "j<N>") placed along up. */
static void make_skeleton(skc_model *m, const placed *p, size_t n, skc_axis up, int named)
{
    memset(m, 0, sizeof(*m));
    m->joints = calloc(n, sizeof(*m->joints));
    m->joint_count = n;
    for (size_t i = 0; i < n; ++i) {
        skc_joint *j = &m->joints[i];
        char name[32];
        snprintf(name, sizeof(name), "j%zu", i);
        j->name = skc_strdup(named ? p[i].name : name);
        j->parent = p[i].parent;
        float here[3], there[3] = {0, 0, 0};
        orient(p[i].pos, up, here);
        if (p[i].parent >= 0) {
            orient(p[p[i].parent].pos, up, there);
        }
        for (int d = 0; d < 3; ++d) {
            j->translation[d] = here[d] - there[d];
        }
        j->rotation[3] = 1.0f;
        j->scale[0] = j->scale[1] = j->scale[2] = 1.0f;
    }
}

/* A mesh of boxes (min, max in Y-up space), moved by shift, placed along
 * up: 8 corners and 12 triangles each. */
static void add_boxes(skc_model *m, const float (*boxes)[6], size_t n, const float shift[3],
                      skc_axis up)
{
    static const uint32_t faces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5},
                                          {0, 4, 5}, {0, 5, 1}, {2, 3, 7}, {2, 7, 6},
                                          {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
    m->meshes = calloc(1, sizeof(*m->meshes));
    m->mesh_count = 1;
    skc_mesh *mesh = &m->meshes[0];
    mesh->name = skc_strdup("boxes");
    mesh->vertex_count = (uint32_t)(n * 8);
    mesh->index_count = (uint32_t)(n * 36);
    mesh->positions = malloc(n * 8 * 3 * sizeof(float));
    mesh->indices = malloc(n * 36 * sizeof(uint32_t));
    for (size_t b = 0; b < n; ++b) {
        for (int c = 0; c < 8; ++c) {
            const float corner[3] = {boxes[b][c & 1 ? 3 : 0] + shift[0],
                                     boxes[b][c & 2 ? 4 : 1] + shift[1],
                                     boxes[b][c & 4 ? 5 : 2] + shift[2]};
            orient(corner, up, &mesh->positions[(b * 8 + (size_t)c) * 3]);
        }
        for (int f = 0; f < 12; ++f) {
            for (int k = 0; k < 3; ++k) {
                mesh->indices[b * 36 + (size_t)f * 3 + (size_t)k] = (uint32_t)(b * 8) + faces[f][k];
            }
        }
    }
}

static const char *basis_name(skc_up_basis b)
{
    static const char *const names[] = {"none", "names", "floor", "extent"};
    return names[b];
}

static void expect(const char *what, const skc_model *m, skc_axis want, skc_up_basis want_basis)
{
    skc_up_basis basis = SKC_UP_BASIS_NONE;
    const skc_axis got = skc_up_guess(m, &basis);
    CHECK(got == want && basis == want_basis, "%s: %s by %s (want %s by %s)", what,
          got ? skc_axis_name(got) : "none", basis_name(basis), want ? skc_axis_name(want) : "none",
          basis_name(want_basis));
}

static void test_names(void)
{
    static const char *const good[] = {"+x", "-x", "+y", "-y", "+z", "-z", "y", "Z", "+X"};
    static const skc_axis want[] = {SKC_AXIS_POS_X, SKC_AXIS_NEG_X, SKC_AXIS_POS_Y,
                                    SKC_AXIS_NEG_Y, SKC_AXIS_POS_Z, SKC_AXIS_NEG_Z,
                                    SKC_AXIS_POS_Y, SKC_AXIS_POS_Z, SKC_AXIS_POS_X};
    for (size_t i = 0; i < sizeof(good) / sizeof(good[0]); ++i) {
        skc_axis a = SKC_AXIS_NONE;
        CHECK(skc_axis_parse(good[i], &a) == 0 && a == want[i], "'%s' parses to %s", good[i],
              skc_axis_name(want[i]));
    }
    static const char *const bad[] = {"", "+", "w", "yy", "up", "+-y", "1"};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        skc_axis a = SKC_AXIS_POS_Y;
        CHECK(skc_axis_parse(bad[i], &a) != 0 && a == SKC_AXIS_POS_Y, "'%s' is refused", bad[i]);
    }
    CHECK(skc_axis_name(SKC_AXIS_NONE) == NULL && strcmp(skc_axis_name(SKC_AXIS_NEG_Z), "-z") == 0,
          "axis names");
    CHECK(strcmp(skc_up_source_name(SKC_UP_SOURCE_FILE), "file") == 0 &&
              strcmp(skc_up_source_name(SKC_UP_SOURCE_FORMAT), "format") == 0 &&
              strcmp(skc_up_source_name(SKC_UP_SOURCE_GUESS), "guess") == 0 &&
              strcmp(skc_up_source_name(SKC_UP_SOURCE_OPTION), "option") == 0 &&
              skc_up_source_name(SKC_UP_SOURCE_NONE) == NULL,
          "source names");
}

static void test_guesses(void)
{
    static const skc_axis axes[] = {SKC_AXIS_POS_Y, SKC_AXIS_NEG_Y, SKC_AXIS_POS_Z,
                                    SKC_AXIS_NEG_Z, SKC_AXIS_POS_X, SKC_AXIS_NEG_X};
    const size_t nb = sizeof(biped) / sizeof(biped[0]);
    const size_t nq = sizeof(quadruped) / sizeof(quadruped[0]);
    /* Boxes: a dog's body, head and four legs; a standing figure's. */
    static const float dog[][6] = {
        {-0.15f, 0.35f, -0.4f, 0.15f, 0.6f, 0.4f}, {-0.1f, 0.45f, 0.4f, 0.1f, 0.65f, 0.6f},
        {0.1f, 0.0f, 0.25f, 0.2f, 0.35f, 0.35f},   {-0.2f, 0.0f, 0.25f, -0.1f, 0.35f, 0.35f},
        {0.1f, 0.0f, -0.38f, 0.2f, 0.35f, -0.28f}, {-0.2f, 0.0f, -0.38f, -0.1f, 0.35f, -0.28f},
    };
    static const float figure[][6] = {
        {-0.2f, 0.9f, -0.12f, 0.2f, 1.5f, 0.12f},   {-0.1f, 1.55f, -0.1f, 0.1f, 1.8f, 0.12f},
        {-0.85f, 1.4f, -0.05f, -0.2f, 1.5f, 0.05f}, {0.2f, 1.4f, -0.05f, 0.85f, 1.5f, 0.05f},
        {0.05f, 0.0f, -0.05f, 0.2f, 0.9f, 0.2f},    {-0.2f, 0.0f, -0.05f, -0.05f, 0.9f, 0.2f},
    };
    static const float cube[][6] = {{-1, -1, -1, 1, 1, 1}};
    char what[96];
    for (size_t a = 0; a < sizeof(axes) / sizeof(axes[0]); ++a) {
        const char *up = skc_axis_name(axes[a]);
        skc_model m;
        make_skeleton(&m, biped, nb, axes[a], 1);
        snprintf(what, sizeof(what), "biped skeleton standing %s, named", up);
        expect(what, &m, axes[a], SKC_UP_BASIS_NAMES);
        skc_model_free(&m);

        /* Without telling names, only the longest side is left: it is
         * right for the biped standing + (taller than its arm span), and
         * says + for the one standing on its head. */
        const skc_axis plus = (skc_axis)(((axes[a] - 1) & ~1) + 1);
        make_skeleton(&m, biped, nb, axes[a], 0);
        snprintf(what, sizeof(what), "biped skeleton standing %s, joints j0..j17", up);
        expect(what, &m, plus, SKC_UP_BASIS_EXTENT);
        skc_model_free(&m);

        make_skeleton(&m, quadruped, nq, axes[a], 1);
        snprintf(what, sizeof(what), "four-legged skeleton standing %s, named", up);
        expect(what, &m, axes[a], SKC_UP_BASIS_NAMES);
        skc_model_free(&m);

        /* Meshes modelled standing on the origin: the floor says. */
        static const float on_floor[3] = {0, 0, 0};
        memset(&m, 0, sizeof(m));
        add_boxes(&m, dog, sizeof(dog) / sizeof(dog[0]), on_floor, axes[a]);
        snprintf(what, sizeof(what), "four-legged mesh on the origin, standing %s", up);
        expect(what, &m, axes[a], SKC_UP_BASIS_FLOOR);
        skc_model_free(&m);
        memset(&m, 0, sizeof(m));
        add_boxes(&m, figure, sizeof(figure) / sizeof(figure[0]), on_floor, axes[a]);
        snprintf(what, sizeof(what), "standing figure's mesh on the origin, standing %s", up);
        expect(what, &m, axes[a], SKC_UP_BASIS_FLOOR);
        skc_model_free(&m);

        /* Centred on the origin instead: the longest side, + (right for the
         * figure, which is taller than it is wide). */
        static const float figure_centred[3] = {0, -0.9f, -0.05f};
        memset(&m, 0, sizeof(m));
        add_boxes(&m, figure, sizeof(figure) / sizeof(figure[0]), figure_centred, axes[a]);
        snprintf(what, sizeof(what), "standing figure's mesh, centred, standing %s", up);
        expect(what, &m, plus, SKC_UP_BASIS_EXTENT);
        skc_model_free(&m);

        /* A named skeleton decides over the meshes' box: the dog on its
         * side, meshes centred, still stands on its paws. */
        make_skeleton(&m, quadruped, nq, axes[a], 1);
        static const float dog_centred[3] = {0, -0.325f, 0};
        add_boxes(&m, dog, sizeof(dog) / sizeof(dog[0]), dog_centred, axes[a]);
        snprintf(what, sizeof(what), "four-legged mesh and named skeleton, standing %s", up);
        expect(what, &m, axes[a], SKC_UP_BASIS_NAMES);
        skc_model_free(&m);
    }
    skc_model m;
    memset(&m, 0, sizeof(m));
    static const float none[3] = {0, 0, 0};
    add_boxes(&m, cube, 1, none, SKC_AXIS_POS_Y);
    expect("a cube: its box, +", &m, SKC_AXIS_POS_X, SKC_UP_BASIS_EXTENT);
    skc_model_free(&m);
    memset(&m, 0, sizeof(m));
    expect("an empty model", &m, SKC_AXIS_NONE, SKC_UP_BASIS_NONE);
}

/* The sample and the seed characters, imported: all stand +y, and their
 * feet are named. */
static void test_files(void)
{
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    const char *seed = getenv("SKELCONV_SEED_DIR");
    char paths[5][600];
    snprintf(paths[0], sizeof(paths[0]), "%s/assets/sample/sample.x", src ? src : ".");
    snprintf(paths[1], sizeof(paths[1]), "%s/armypilot/ArmyPilot.x", seed ? seed : "");
    snprintf(paths[2], sizeof(paths[2]), "%s/dwarf/dwarf.x", seed ? seed : "");
    snprintf(paths[3], sizeof(paths[3]), "%s/mannequin/mannequin.fbx", seed ? seed : "");
    snprintf(paths[4], sizeof(paths[4]), "%s/dwarf/avatar_walk.bvh", seed ? seed : "");
    for (int i = 0; i < 5; ++i) {
        FILE *f = fopen(paths[i], "rb");
        if (!f) {
            printf("SKIP: %s not found\n", paths[i]);
            continue;
        }
        fclose(f);
        skc_logger log = {0};
        skc_model m;
        memset(&m, 0, sizeof(m));
        if (skc_import_file(paths[i], NULL, &m, &log) != 0) {
            CHECK(0, "%s imports", paths[i]);
            continue;
        }
        expect(paths[i], &m, SKC_AXIS_POS_Y, SKC_UP_BASIS_NAMES);
        skc_model_free(&m);
    }
}

int main(void)
{
    test_names();
    test_guesses();
    test_files();
    return tc_summary("test_up");
}
