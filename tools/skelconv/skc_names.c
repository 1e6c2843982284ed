/*
 * skc_names.c - body parts from bone names (skc_names.h).
 *
 * Three steps: split the name into tokens; turn each token into known
 * words (exactly, as a run of words such as "leftupleg" or "lknee", or
 * loosely: "elbo" is a prefix of "elbow", "sholda" has the consonants of
 * "shoulder"); read the words in order of how specific they are ("LLegAnkle"
 * is a foot, not a leg; "LeftHandIndex1" a finger, not a hand).
 */
#include "skc_names.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

/* ---- the vocabulary ------------------------------------------------------- */

typedef enum word_kind {
    W_NONE = 0,
    W_LEFT,
    W_RIGHT,
    W_PREFIX, /* a rig's or tool's prefix: says nothing */
    W_UP,     /* up, upper */
    W_LOW,    /* low, lower, fore */
    W_PART,   /* mask holds the parts */
    W_ARM,    /* "arm": upper arm alone, else qualified */
    W_LEG,    /* "leg": thigh or shin alone, else qualified */
    W_HIP,    /* "hip": a thigh with a side, the hips without */
    W_BACK,   /* "back": spine; "upper back" the chest */
    W_FINGER, /* "finger": which one from its digits (Biped) */
    W_FLAG    /* mask holds name flags */
} word_kind;

typedef struct word {
    const char *text;
    word_kind kind;
    unsigned mask;
} word;

#define P(part) SKC_PART_BIT(SKC_PART_##part)

static const word vocabulary[] = {
    {"l", W_LEFT, 0},
    {"left", W_LEFT, 0},
    {"lft", W_LEFT, 0},
    {"lt", W_LEFT, 0},
    {"r", W_RIGHT, 0},
    {"right", W_RIGHT, 0},
    {"rgt", W_RIGHT, 0},
    {"rt", W_RIGHT, 0},

    {"bip", W_PREFIX, 0},
    {"biped", W_PREFIX, 0},
    {"def", W_PREFIX, 0},
    {"org", W_PREFIX, 0},
    {"mch", W_PREFIX, 0},
    {"mixamorig", W_PREFIX, 0},
    {"jnt", W_PREFIX, 0},
    {"joint", W_PREFIX, 0},
    {"bn", W_PREFIX, 0},
    {"bone", W_PREFIX, 0},
    {"sk", W_PREFIX, 0},
    {"skel", W_PREFIX, 0},
    {"rig", W_PREFIX, 0},
    {"cc", W_PREFIX, 0},
    {"base", W_PREFIX, 0},
    {"valvebiped", W_PREFIX, 0},

    {"up", W_UP, 0},
    {"upper", W_UP, 0},
    {"low", W_LOW, 0},
    {"lower", W_LOW, 0},
    {"fore", W_LOW, 0},

    {"thumb", W_PART, P(THUMB)},
    {"index", W_PART, P(INDEX)},
    {"pointer", W_PART, P(INDEX)},
    {"middle", W_PART, P(MIDDLE)},
    {"mid", W_PART, P(MIDDLE)},
    {"ring", W_PART, P(RING)},
    {"pinky", W_PART, P(PINKY)},
    {"pinkie", W_PART, P(PINKY)},
    {"little", W_PART, P(PINKY)},
    {"finger", W_FINGER, 0},
    {"fingers", W_FINGER, 0},
    {"toe", W_PART, P(TOE)},
    {"toes", W_PART, P(TOE)},
    {"ball", W_PART, P(TOE)},
    {"hand", W_PART, P(HAND)},
    {"wrist", W_PART, P(HAND)},
    {"palm", W_PART, P(HAND)},
    {"foot", W_PART, P(FOOT)},
    {"feet", W_PART, P(FOOT)},
    {"ankle", W_PART, P(FOOT)},
    {"heel", W_PART, P(FOOT)},
    {"forearm", W_PART, P(FOREARM)},
    {"lowerarm", W_PART, P(FOREARM)},
    {"elbow", W_PART, P(FOREARM)},
    {"radius", W_PART, P(FOREARM)},
    {"ulna", W_PART, P(FOREARM)},
    {"upperarm", W_PART, P(UPPERARM)},
    {"uparm", W_PART, P(UPPERARM)},
    {"humerus", W_PART, P(UPPERARM)},
    {"bicep", W_PART, P(UPPERARM)},
    {"clavicle", W_PART, P(CLAVICLE)},
    {"clav", W_PART, P(CLAVICLE)},
    {"collar", W_PART, P(CLAVICLE)},
    {"collarbone", W_PART, P(CLAVICLE)},
    {"shoulder", W_PART, P(CLAVICLE) | P(UPPERARM)},
    {"shldr", W_PART, P(CLAVICLE) | P(UPPERARM)},
    {"arm", W_ARM, 0},
    {"shin", W_PART, P(SHIN)},
    {"calf", W_PART, P(SHIN)},
    {"knee", W_PART, P(SHIN)},
    {"crus", W_PART, P(SHIN)},
    {"tibia", W_PART, P(SHIN)},
    {"shank", W_PART, P(SHIN)},
    {"lowerleg", W_PART, P(SHIN)},
    {"thigh", W_PART, P(THIGH)},
    {"upleg", W_PART, P(THIGH)},
    {"upperleg", W_PART, P(THIGH)},
    {"femur", W_PART, P(THIGH)},
    {"hip", W_HIP, 0},
    {"hips", W_PART, P(ROOT)},
    {"pelvis", W_PART, P(ROOT)},
    {"leg", W_LEG, 0},
    {"head", W_PART, P(HEAD)},
    {"skull", W_PART, P(HEAD)},
    {"neck", W_PART, P(NECK)},
    {"chest", W_PART, P(CHEST) | P(SPINE)},
    {"thorax", W_PART, P(CHEST)},
    {"ribcage", W_PART, P(CHEST)},
    {"ribs", W_PART, P(CHEST)},
    {"upperchest", W_PART, P(CHEST)},
    {"spine", W_PART, P(SPINE) | P(CHEST)},
    {"back", W_BACK, 0},
    {"lowerback", W_PART, P(SPINE)},
    {"abdomen", W_PART, P(SPINE)},
    {"abs", W_PART, P(SPINE)},
    {"waist", W_PART, P(SPINE)},
    {"lumbar", W_PART, P(SPINE)},
    {"belly", W_PART, P(SPINE)},
    {"stomach", W_PART, P(SPINE)},
    {"torso", W_PART, P(SPINE)},

    {"twist", W_FLAG, SKC_NAME_TWIST},
    {"roll", W_FLAG, SKC_NAME_TWIST},
    {"end", W_FLAG, SKC_NAME_END},
    {"nub", W_FLAG, SKC_NAME_END},
    {"tip", W_FLAG, SKC_NAME_END},
    {"site", W_FLAG, SKC_NAME_END},
    {"top", W_FLAG, SKC_NAME_END},
    {"dummy", W_FLAG, SKC_NAME_HELPER},
    {"helper", W_FLAG, SKC_NAME_HELPER},
    {"offset", W_FLAG, SKC_NAME_HELPER},
    {"null", W_FLAG, SKC_NAME_HELPER},
    {"adjust", W_FLAG, SKC_NAME_HELPER},
    {"aux", W_FLAG, SKC_NAME_HELPER},
    {"eye", W_FLAG, SKC_NAME_FACE},
    {"eyes", W_FLAG, SKC_NAME_FACE},
    {"eyeball", W_FLAG, SKC_NAME_FACE},
    {"eyelid", W_FLAG, SKC_NAME_FACE},
    {"lid", W_FLAG, SKC_NAME_FACE},
    {"brow", W_FLAG, SKC_NAME_FACE},
    {"eyebrow", W_FLAG, SKC_NAME_FACE},
    {"lash", W_FLAG, SKC_NAME_FACE},
    {"jaw", W_FLAG, SKC_NAME_FACE},
    {"chin", W_FLAG, SKC_NAME_FACE},
    {"mouth", W_FLAG, SKC_NAME_FACE},
    {"lip", W_FLAG, SKC_NAME_FACE},
    {"lips", W_FLAG, SKC_NAME_FACE},
    {"tongue", W_FLAG, SKC_NAME_FACE},
    {"teeth", W_FLAG, SKC_NAME_FACE},
    {"tooth", W_FLAG, SKC_NAME_FACE},
    {"cheek", W_FLAG, SKC_NAME_FACE},
    {"nose", W_FLAG, SKC_NAME_FACE},
    {"ear", W_FLAG, SKC_NAME_FACE},
    {"ears", W_FLAG, SKC_NAME_FACE},
    {"face", W_FLAG, SKC_NAME_FACE},
    {"hair", W_FLAG, SKC_NAME_FACE},
    {"ponytail", W_FLAG, SKC_NAME_FACE},
    {"braid", W_FLAG, SKC_NAME_FACE},
    {"beard", W_FLAG, SKC_NAME_FACE},
    {"weapon", W_FLAG, SKC_NAME_PROP},
    {"gun", W_FLAG, SKC_NAME_PROP},
    {"rifle", W_FLAG, SKC_NAME_PROP},
    {"sword", W_FLAG, SKC_NAME_PROP},
    {"axe", W_FLAG, SKC_NAME_PROP},
    {"shield", W_FLAG, SKC_NAME_PROP},
    {"prop", W_FLAG, SKC_NAME_PROP},
    {"hit", W_FLAG, SKC_NAME_PROP},
    {"attach", W_FLAG, SKC_NAME_PROP},
    {"socket", W_FLAG, SKC_NAME_PROP},
    {"holster", W_FLAG, SKC_NAME_PROP},
    {"ik", W_FLAG, SKC_NAME_PROP},
    {"pole", W_FLAG, SKC_NAME_PROP},
    {"target", W_FLAG, SKC_NAME_PROP},
    {"ctrl", W_FLAG, SKC_NAME_PROP},
    {"control", W_FLAG, SKC_NAME_PROP},
    {"goal", W_FLAG, SKC_NAME_PROP},
    {"effector", W_FLAG, SKC_NAME_PROP},
    {"camera", W_FLAG, SKC_NAME_PROP},
    {"root", W_FLAG, SKC_NAME_ROOT},
};

#undef P

static const word *lookup(const char *text, size_t len)
{
    for (size_t i = 0; i < sizeof(vocabulary) / sizeof(vocabulary[0]); ++i) {
        if (strlen(vocabulary[i].text) == len && memcmp(vocabulary[i].text, text, len) == 0) {
            return &vocabulary[i];
        }
    }
    return NULL;
}

static int is_body_word(const word *w)
{
    return w->kind == W_PART || w->kind == W_ARM || w->kind == W_LEG || w->kind == W_HIP ||
           w->kind == W_BACK || w->kind == W_FINGER;
}

/* The letters of s after the first, without vowels: "shoulder" -> "shldr",
 * "sholda" -> "shld". */
static size_t consonants(const char *s, size_t len, char *out, size_t size)
{
    size_t n = 0;
    for (size_t i = 0; i < len && n + 1 < size; ++i) {
        if (i == 0 || !strchr("aeiouy", s[i])) {
            out[n++] = s[i];
        }
    }
    out[n] = '\0';
    return n;
}

/* A loose match for a token the vocabulary does not have: a body word it
 * is a prefix of ("elbo"), or one whose consonants start with its own
 * ("sholda", "shldr"). Only tokens of four letters and more. */
static const word *lookup_loose(const char *text, size_t len)
{
    if (len < 4) {
        return NULL;
    }
    char mine[64], theirs[64];
    size_t n = consonants(text, len < 63 ? len : 63, mine, sizeof(mine));
    for (size_t i = 0; i < sizeof(vocabulary) / sizeof(vocabulary[0]); ++i) {
        const word *w = &vocabulary[i];
        size_t wl = strlen(w->text);
        if (!is_body_word(w) || wl < 4) {
            continue;
        }
        if (wl > len && memcmp(w->text, text, len) == 0) {
            return w;
        }
        size_t m = consonants(w->text, wl, theirs, sizeof(theirs));
        if (n >= 3 && n <= m && memcmp(mine, theirs, n) == 0) {
            return w;
        }
    }
    return NULL;
}

/* ---- reading a name ---------------------------------------------------------- */

#define MAX_WORDS 16

typedef struct reading {
    const word *words[MAX_WORDS];
    size_t count;
    int number;
    int digits;
    int after_prefix; /* the last token was a prefix word: its digits are its own ("Bip01") */
} reading;

static void add_word(reading *r, const word *w)
{
    if (w && r->count < MAX_WORDS) {
        r->words[r->count++] = w;
    }
}

/* Split an all-letter, lowercase token into vocabulary words, covering it
 * whole with as few words as possible; a side letter only at the start
 * ("lknee"). Returns how many words went to out (0: no split). */
static size_t split_run(const char *t, size_t len, const word **out, size_t max)
{
    enum { MAX_RUN = 48 };
    if (len == 0 || len > MAX_RUN) {
        return 0;
    }
    /* best[i]: fewest words covering t[0..i); from[i]: where the last starts */
    int best[MAX_RUN + 1];
    size_t from[MAX_RUN + 1];
    const word *last[MAX_RUN + 1];
    best[0] = 0;
    for (size_t i = 1; i <= len; ++i) {
        best[i] = -1;
        for (size_t j = 0; j < i; ++j) {
            if (best[j] < 0) {
                continue;
            }
            const word *w = lookup(t + j, i - j);
            if (!w && j == 0 && i < len) {
                continue;
            }
            if (!w) {
                /* The last piece may be loose ("lsholda", "relbo"). */
                if (i == len && j > 0) {
                    w = lookup_loose(t + j, i - j);
                }
                if (!w) {
                    continue;
                }
            }
            if (i - j == 1 && !(j == 0 && (w->kind == W_LEFT || w->kind == W_RIGHT))) {
                continue;
            }
            if (best[i] < 0 || best[j] + 1 < best[i]) {
                best[i] = best[j] + 1;
                from[i] = j;
                last[i] = w;
            }
        }
    }
    if (best[len] < 2 || (size_t)best[len] > max) {
        return 0;
    }
    size_t n = (size_t)best[len];
    for (size_t i = len, k = n; i > 0; i = from[i]) {
        out[--k] = last[i];
    }
    return n;
}

static void read_token(reading *r, const char *t, size_t len)
{
    if (len == 0) {
        return;
    }
    if (isdigit((unsigned char)t[0])) {
        if (r->after_prefix) {
            r->after_prefix = 0;
            return;
        }
        int v = 0;
        for (size_t i = 0; i < len && i < 9; ++i) {
            v = v * 10 + (t[i] - '0');
        }
        r->number = v;
        r->digits = (int)len;
        return;
    }
    const word *w = lookup(t, len);
    r->after_prefix = w && w->kind == W_PREFIX;
    if (w) {
        add_word(r, w);
        return;
    }
    const word *parts[MAX_WORDS];
    size_t n = split_run(t, len, parts, MAX_WORDS);
    if (n) {
        for (size_t i = 0; i < n; ++i) {
            add_word(r, parts[i]);
        }
        return;
    }
    add_word(r, lookup_loose(t, len));
}

/* Tokens end at anything but a letter or digit, between a letter and a
 * digit, before an upper-case letter that follows a lower-case one
 * ("lThigh"), and before the last capital of a run that a lower-case
 * letter follows ("LLegUpper" -> L Leg Upper). */
static void tokenize(reading *r, const char *name)
{
    const char *s = name;
    for (const char *p = name; *p; ++p) {
        if (*p == ':' || *p == '|') {
            s = p + 1; /* namespaces: "mixamorig:Hips", "Character1|Hips" */
        }
    }
    char token[64];
    size_t len = 0;
    for (size_t i = 0;; ++i) {
        unsigned char c = (unsigned char)s[i];
        int boundary = 0;
        if (!isalnum(c)) {
            boundary = 1;
        } else if (len > 0) {
            unsigned char prev = (unsigned char)s[i - 1];
            unsigned char next = (unsigned char)s[i + 1];
            boundary = (isdigit(c) != 0) != (isdigit(prev) != 0) || (isupper(c) && islower(prev)) ||
                       (isupper(c) && isupper(prev) && islower(next));
        }
        if (boundary && len) {
            read_token(r, token, len);
            len = 0;
        }
        if (!c) {
            break;
        }
        if (isalnum(c) && len + 1 < sizeof(token)) {
            token[len++] = (char)tolower(c);
        }
    }
}

static int has(const reading *r, word_kind kind)
{
    for (size_t i = 0; i < r->count; ++i) {
        if (r->words[i]->kind == kind) {
            return 1;
        }
    }
    return 0;
}

static unsigned part_words(const reading *r)
{
    unsigned mask = 0;
    for (size_t i = 0; i < r->count; ++i) {
        if (r->words[i]->kind == W_PART) {
            mask |= r->words[i]->mask;
        }
    }
    return mask;
}

/* The parts, most specific word first. */
static unsigned interpret(const reading *r, skc_side side)
{
    const unsigned words = part_words(r);
    const unsigned fingers = words & SKC_PART_FINGERS;
    if (fingers) {
        return fingers;
    }
    if (has(r, W_FINGER)) {
        /* Biped numbers its fingers: Finger0 is the thumb, Finger01 its
         * second segment, Finger1 the index finger, ... */
        if (r->number >= 0) {
            int first = r->number;
            for (int d = r->digits; d > 1; --d) {
                first /= 10;
            }
            if (first >= 0 && first <= 4) {
                return SKC_PART_BIT(SKC_PART_THUMB + first);
            }
        }
        return SKC_PART_FINGERS;
    }
    static const skc_part order[] = {
        SKC_PART_TOE,      SKC_PART_HAND,  SKC_PART_FOOT,  SKC_PART_FOREARM, SKC_PART_UPPERARM,
        SKC_PART_CLAVICLE, SKC_PART_SHIN,  SKC_PART_THIGH, SKC_PART_HEAD,    SKC_PART_NECK,
        SKC_PART_CHEST,    SKC_PART_SPINE, SKC_PART_ROOT};
    const int arm = has(r, W_ARM), leg = has(r, W_LEG), up = has(r, W_UP), low = has(r, W_LOW);
    const int hip = has(r, W_HIP), back = has(r, W_BACK);
    /* "Shoulder" may be either arm part, "Spine3" the chest: such words
     * keep all they can mean. */
    const unsigned ambiguous = SKC_PART_BIT(SKC_PART_CLAVICLE) | SKC_PART_BIT(SKC_PART_UPPERARM) |
                               SKC_PART_BIT(SKC_PART_SPINE) | SKC_PART_BIT(SKC_PART_CHEST);
    for (size_t i = 0; i < sizeof(order) / sizeof(order[0]); ++i) {
        const skc_part p = order[i];
        const unsigned bit = SKC_PART_BIT(p);
        if (words & bit) {
            return bit & ambiguous ? words & ambiguous : bit;
        }
        int qualified = 0;
        switch (p) {
        case SKC_PART_FOREARM:
            qualified = arm && low;
            break;
        case SKC_PART_UPPERARM:
            /* "Arm" alone (mixamo's LeftArm) is the upper arm, unless a
             * more specific word says what part of it ("RArmCollarbone"). */
            qualified = arm && (up || !(words & SKC_PART_BIT(SKC_PART_CLAVICLE)));
            break;
        case SKC_PART_SHIN:
            qualified = leg && low;
            break;
        case SKC_PART_THIGH:
            qualified = (leg && up) || (hip && side != SKC_SIDE_NONE);
            break;
        case SKC_PART_CHEST:
            qualified = back && up;
            break;
        case SKC_PART_SPINE:
            qualified = back && !up;
            break;
        case SKC_PART_ROOT:
            qualified = hip && side == SKC_SIDE_NONE;
            break;
        default:
            break;
        }
        if (qualified) {
            return bit;
        }
    }
    if (leg) {
        /* "Leg" alone: mixamo's LeftLeg is the shin, other rigs' the thigh. */
        return SKC_PART_BIT(SKC_PART_THIGH) | SKC_PART_BIT(SKC_PART_SHIN);
    }
    return 0;
}

void skc_name_read(const char *name, skc_name_info *out)
{
    memset(out, 0, sizeof(*out));
    out->number = -1;
    reading r;
    memset(&r, 0, sizeof(r));
    r.number = -1;
    tokenize(&r, name ? name : "");
    for (size_t i = 0; i < r.count; ++i) {
        const word *w = r.words[i];
        if (w->kind == W_LEFT) {
            out->side = SKC_SIDE_LEFT;
        } else if (w->kind == W_RIGHT) {
            out->side = SKC_SIDE_RIGHT;
        } else if (w->kind == W_FLAG) {
            out->flags |= w->mask;
        }
    }
    out->number = r.number;
    out->digits = r.digits;
    out->parts = interpret(&r, out->side);

    size_t used = 0;
    for (size_t i = 0; i < r.count; ++i) {
        const word *w = r.words[i];
        const char *text = w->kind == W_LEFT     ? "left"
                           : w->kind == W_RIGHT  ? "right"
                           : w->kind == W_PREFIX ? NULL
                                                 : w->text;
        if (!text) {
            continue;
        }
        int n =
            snprintf(out->words + used, sizeof(out->words) - used, "%s%s", used ? " " : "", text);
        if (n < 0 || (size_t)n >= sizeof(out->words) - used) {
            break;
        }
        used += (size_t)n;
    }
    if (r.number >= 0 && used + 12 < sizeof(out->words)) {
        snprintf(out->words + used, sizeof(out->words) - used, "%s%d", used ? " " : "", r.number);
    }
}

const char *skc_part_name(skc_part part)
{
    static const char *const names[SKC_PART_COUNT] = {
        "none",         "hips",          "spine",       "chest",        "neck",
        "head",         "clavicle",      "upper arm",   "forearm",      "hand",
        "thigh",        "shin",          "foot",        "toe",          "thumb",
        "index finger", "middle finger", "ring finger", "little finger"};
    return part > SKC_PART_NONE && part < SKC_PART_COUNT ? names[part] : "none";
}

const char *skc_side_name(skc_side side)
{
    return side == SKC_SIDE_LEFT ? "left" : side == SKC_SIDE_RIGHT ? "right" : "";
}

int skc_part_is_sided(skc_part part)
{
    return part >= SKC_PART_CLAVICLE && part < SKC_PART_COUNT;
}
