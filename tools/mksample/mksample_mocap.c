/*
 * mksample_mocap.c - a long, fast motion-capture clip for measuring the
 * clip codec where codecs are judged: 120 Hz capture of a whole body in fast
 * motion, with the jitter a capture system leaves.
 *
 * The skeleton is the common 31-joint capture layout (CMU's joint names and
 * hierarchy, proportions of our own, centimetres, T-pose rest). The motion
 * runs through four sections of six seconds, blended over half a second:
 * a run around a circle, jumping jacks, a dance with kicks and twists, and
 * a sprint with arm swings; every rotation is a sum of a few sinusoids of
 * the section's tempo, and every rotation channel of every frame gets
 * independent noise of about 0.1-0.3 degrees (uniform in +-0.35 degrees,
 * 0.2 degrees RMS), as a marker solve jitters. Fingers barely move, as in
 * most captures.
 *
 * Everything comes from the tables and a fixed random sequence, so two runs
 * write the same bytes. */
#include "mksample_mocap.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#define MOCAP_PI 3.14159265358979323846

typedef struct mocap_joint {
    const char *name;
    int parent;
    double offset[3]; /* centimetres, from the parent, T-pose */
    int end_site;     /* leaf: write an End Site */
} mocap_joint;

enum { MOCAP_JOINTS = 31 };

static const mocap_joint k_mocap[MOCAP_JOINTS] = {
    {"Hips", -1, {0, 0, 0}, 0},
    {"LHipJoint", 0, {0, 0, 0}, 0},
    {"LeftUpLeg", 1, {9.2, -6.5, 2.1}, 0},
    {"LeftLeg", 2, {0, -43.5, 0}, 0},
    {"LeftFoot", 3, {0, -42.0, 0}, 0},
    {"LeftToeBase", 4, {0, -5.5, 13.0}, 1},
    {"RHipJoint", 0, {0, 0, 0}, 0},
    {"RightUpLeg", 6, {-9.2, -6.5, 2.1}, 0},
    {"RightLeg", 7, {0, -43.5, 0}, 0},
    {"RightFoot", 8, {0, -42.0, 0}, 0},
    {"RightToeBase", 9, {0, -5.5, 13.0}, 1},
    {"LowerBack", 0, {0, 2.0, -1.0}, 0},
    {"Spine", 11, {0, 11.5, 0.3}, 0},
    {"Spine1", 12, {0, 11.8, 0}, 0},
    {"Neck", 13, {0, 11.0, -0.2}, 0},
    {"Neck1", 14, {0, 4.8, 0.5}, 0},
    {"Head", 15, {0, 5.2, 0.6}, 1},
    {"LeftShoulder", 13, {3.0, 8.8, -0.4}, 0},
    {"LeftArm", 17, {15.5, 0, 0}, 0},
    {"LeftForeArm", 18, {27.5, 0, 0}, 0},
    {"LeftHand", 19, {25.0, 0, 0}, 0},
    {"LeftFingerBase", 20, {3.5, 0, 0}, 0},
    {"LeftHandIndex1", 21, {3.0, 0, 0}, 1},
    {"LThumb", 20, {2.5, 0, 2.5}, 1},
    {"RightShoulder", 13, {-3.0, 8.8, -0.4}, 0},
    {"RightArm", 24, {-15.5, 0, 0}, 0},
    {"RightForeArm", 25, {-27.5, 0, 0}, 0},
    {"RightHand", 26, {-25.0, 0, 0}, 0},
    {"RightFingerBase", 27, {-3.5, 0, 0}, 0},
    {"RightHandIndex1", 28, {-3.0, 0, 0}, 1},
    {"RThumb", 27, {-2.5, 0, 2.5}, 1},
};

/* One rotation channel in a section: degrees = bias + a1 sin(w t + p1) +
 * a2 sin(2 w t + p2), w the section's tempo. */
typedef struct wave {
    double bias, a1, p1, a2, p2;
} wave;

/* Per section, per joint, Z X Y channels (the order the BVH stores them). */
typedef struct section {
    double tempo_hz;
    wave w[MOCAP_JOINTS][3];
} section;

enum { MOCAP_SECTIONS = 4 };

static section k_sections[MOCAP_SECTIONS];

static uint32_t mocap_rng = 0x2545F491u;

/* Uniform in [-1, 1), a fixed sequence. */
static double mocap_rand(void)
{
    mocap_rng ^= mocap_rng << 13;
    mocap_rng ^= mocap_rng >> 17;
    mocap_rng ^= mocap_rng << 5;
    return (double)(mocap_rng >> 8) / 8388608.0 - 1.0;
}

static void set(section *s, int joint, int axis, double bias, double a1, double p1, double a2,
                double p2)
{
    s->w[joint][axis] = (wave){bias, a1, p1, a2, p2};
}

/* Axes: 0 Z, 1 X, 2 Y. Legs swing about X, arms (along X in the T-pose)
 * swing about Y and raise about Z. */
static void sections_build(void)
{
    memset(k_sections, 0, sizeof k_sections);
    /* 0: a run, 2.8 steps a second */
    section *s = &k_sections[0];
    s->tempo_hz = 1.4;
    set(s, 2, 1, -20, 45, 0, 6, 0.5);            /* left thigh */
    set(s, 3, 1, 40, 40, -1.2, 10, 0.3);         /* left knee */
    set(s, 4, 1, -5, 20, -2.0, 5, 0);            /* left ankle */
    set(s, 7, 1, -20, 45, MOCAP_PI, 6, 0.5);     /* right thigh */
    set(s, 8, 1, 40, 40, MOCAP_PI - 1.2, 10, 0); /* right knee */
    set(s, 9, 1, -5, 20, MOCAP_PI - 2.0, 5, 0);
    set(s, 11, 1, 8, 4, 0.3, 2, 0);       /* lean */
    set(s, 12, 2, 0, 10, MOCAP_PI, 0, 0); /* counter twist */
    set(s, 13, 2, 0, 6, MOCAP_PI, 0, 0);
    set(s, 18, 0, -70, 5, 0, 0, 0); /* arms down */
    set(s, 18, 2, 0, 50, MOCAP_PI, 0, 0);
    set(s, 19, 2, -80, 20, MOCAP_PI + 0.8, 0, 0);
    set(s, 25, 0, 70, 5, 0, 0, 0);
    set(s, 25, 2, 0, 50, 0, 0, 0);
    set(s, 26, 2, 80, 20, 0.8, 0, 0);
    set(s, 16, 1, -5, 3, 0, 0, 0);
    /* 1: jumping jacks, 1.6 a second */
    s = &k_sections[1];
    s->tempo_hz = 1.6;
    set(s, 2, 0, -15, 15, 0, 0, 0);
    set(s, 7, 0, 15, 15, MOCAP_PI, 0, 0);
    set(s, 3, 1, 15, 15, 0.5, 0, 0);
    set(s, 8, 1, 15, 15, 0.5, 0, 0);
    set(s, 18, 0, 10, 75, 0, 0, 0);
    set(s, 25, 0, -10, 75, MOCAP_PI, 0, 0);
    set(s, 19, 0, 0, 15, 0.4, 0, 0);
    set(s, 26, 0, 0, 15, MOCAP_PI + 0.4, 0, 0);
    set(s, 17, 0, 5, 10, 0, 0, 0);
    set(s, 24, 0, -5, 10, MOCAP_PI, 0, 0);
    set(s, 16, 1, 0, 8, 1.0, 0, 0);
    /* 2: a dance: kicks, hip twists, arms overhead */
    s = &k_sections[2];
    s->tempo_hz = 1.1;
    set(s, 2, 1, -30, 60, 0, 20, 1.0);
    set(s, 3, 1, 50, 50, 1.5, 0, 0);
    set(s, 7, 1, -10, 30, 2.0, 10, 0);
    set(s, 8, 1, 30, 30, 3.0, 0, 0);
    set(s, 11, 2, 0, 35, 0, 10, 0.5);
    set(s, 12, 0, 0, 15, 1.0, 0, 0);
    set(s, 13, 2, 0, 20, 0.5, 0, 0);
    set(s, 18, 0, 30, 60, 0, 20, 0);
    set(s, 18, 2, 0, 40, 1.0, 0, 0);
    set(s, 19, 2, -60, 50, 2.0, 0, 0);
    set(s, 25, 0, -30, 60, 0.7, 20, 0);
    set(s, 25, 2, 0, 40, 1.7, 0, 0);
    set(s, 26, 2, 60, 50, 2.7, 0, 0);
    set(s, 20, 0, 0, 30, 0.3, 0, 0);
    set(s, 27, 0, 0, 30, 1.3, 0, 0);
    set(s, 16, 2, 0, 30, 0.2, 0, 0);
    /* 3: a sprint, 3.4 steps a second */
    s = &k_sections[3];
    s->tempo_hz = 1.7;
    set(s, 2, 1, -30, 55, 0, 8, 0.5);
    set(s, 3, 1, 55, 55, -1.2, 15, 0.3);
    set(s, 4, 1, -10, 25, -2.0, 5, 0);
    set(s, 7, 1, -30, 55, MOCAP_PI, 8, 0.5);
    set(s, 8, 1, 55, 55, MOCAP_PI - 1.2, 15, 0);
    set(s, 9, 1, -10, 25, MOCAP_PI - 2.0, 5, 0);
    set(s, 11, 1, 20, 5, 0.3, 2, 0);
    set(s, 12, 2, 0, 14, MOCAP_PI, 0, 0);
    set(s, 18, 0, -60, 10, 0, 0, 0);
    set(s, 18, 2, 0, 70, MOCAP_PI, 0, 0);
    set(s, 19, 2, -95, 25, MOCAP_PI + 0.8, 0, 0);
    set(s, 25, 0, 60, 10, 0, 0, 0);
    set(s, 25, 2, 0, 70, 0, 0, 0);
    set(s, 26, 2, 95, 25, 0.8, 0, 0);
    /* The fingers curl a little in every section. */
    for (int k = 0; k < MOCAP_SECTIONS; ++k) {
        set(&k_sections[k], 21, 0, 10, 4, 0.2 * k, 0, 0);
        set(&k_sections[k], 28, 0, -10, 4, 0.2 * k, 0, 0);
        set(&k_sections[k], 23, 2, 15, 3, 0.1 * k, 0, 0);
        set(&k_sections[k], 30, 2, -15, 3, 0.1 * k, 0, 0);
    }
}

static double smooth(double x)
{
    x = x < 0 ? 0 : (x > 1 ? 1 : x);
    return x * x * (3 - 2 * x);
}

/* Weights of the four sections at time t (each six seconds, blended over
 * the half second around each boundary). */
static void section_weights(double t, double w[MOCAP_SECTIONS])
{
    for (int k = 0; k < MOCAP_SECTIONS; ++k) {
        const double start = 6.0 * k, end = start + 6.0;
        const double in = k == 0 ? 1.0 : smooth((t - (start - 0.25)) / 0.5);
        const double out = k == MOCAP_SECTIONS - 1 ? 1.0 : 1.0 - smooth((t - (end - 0.25)) / 0.5);
        w[k] = in * out;
    }
}

static void write_hierarchy(FILE *f, int joint, int depth)
{
    const mocap_joint *j = &k_mocap[joint];
    char pad[64];
    const int n = depth * 2 < 60 ? depth * 2 : 60;
    memset(pad, ' ', (size_t)n);
    pad[n] = '\0';
    fprintf(f, "%s%s %s\n%s{\n", pad, joint == 0 ? "ROOT" : "JOINT", j->name, pad);
    fprintf(f, "%s  OFFSET %.4f %.4f %.4f\n", pad, j->offset[0], j->offset[1], j->offset[2]);
    if (joint == 0)
        fprintf(f, "%s  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
                pad);
    else
        fprintf(f, "%s  CHANNELS 3 Zrotation Xrotation Yrotation\n", pad);
    for (int c = 0; c < MOCAP_JOINTS; ++c) {
        if (k_mocap[c].parent == joint)
            write_hierarchy(f, c, depth + 1);
    }
    if (j->end_site) {
        /* The leaf bone continues the way its own offset points. */
        double e[3];
        for (int k = 0; k < 3; ++k)
            e[k] = j->offset[k] * 0.4;
        if (e[0] == 0 && e[1] == 0 && e[2] == 0)
            e[1] = 8.0;
        fprintf(f, "%s  End Site\n%s  {\n%s    OFFSET %.4f %.4f %.4f\n%s  }\n", pad, pad, pad, e[0],
                e[1], e[2], pad);
    }
    fprintf(f, "%s}\n", pad);
}

int mocap_write(FILE *f, double seconds, int rate)
{
    const int frames = (int)lround(seconds * rate) + 1;
    sections_build();
    mocap_rng = 0x2545F491u;
    fprintf(f, "HIERARCHY\n");
    write_hierarchy(f, 0, 0);
    fprintf(f, "MOTION\nFrames: %d\nFrame Time: %.7f\n", frames, 1.0 / rate);
    /* Root: around a circle of 3.5 m at 1 rad/s, facing along it, bobbing
     * with the steps (higher bounces in the jumping jacks). */
    for (int i = 0; i < frames; ++i) {
        const double t = (double)i / rate;
        double w[MOCAP_SECTIONS];
        section_weights(t, w);
        const double angle = 0.9 * t;
        const double bob_hz = 2.0 * (w[0] * 1.4 + w[1] * 1.6 + w[2] * 1.1 + w[3] * 1.7);
        const double bob = (3.0 + 9.0 * w[1]) * fabs(sin(MOCAP_PI * bob_hz * t));
        const double root[3] = {350.0 * sin(angle), 92.0 + bob, 350.0 * cos(angle)};
        fprintf(f, "%.4f %.4f %.4f", root[0], root[1], root[2]);
        for (int j = 0; j < MOCAP_JOINTS; ++j) {
            for (int axis = 0; axis < 3; ++axis) {
                double deg = 0.0;
                for (int k = 0; k < MOCAP_SECTIONS; ++k) {
                    if (w[k] <= 0.0)
                        continue;
                    const wave *v = &k_sections[k].w[j][axis];
                    const double om = 2.0 * MOCAP_PI * k_sections[k].tempo_hz * t;
                    deg += w[k] * (v->bias + v->a1 * sin(om + v->p1) + v->a2 * sin(2 * om + v->p2));
                }
                if (j == 0 && axis == 2)
                    deg += angle * 180.0 / MOCAP_PI + 90.0; /* face along the circle */
                deg += 0.35 * mocap_rand();                 /* capture jitter */
                fprintf(f, " %.4f", deg);
            }
        }
        fputc('\n', f);
    }
    return frames;
}
