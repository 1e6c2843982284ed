/*
 * skc_import_guard.c - files that crash assimp 5.2, or make it allocate for
 * what they do not hold, refused before assimp reads them.
 *
 * assimp 5.2's CSM (Character Studio motion) reader sizes each marker's key
 * array from $FirstFrame and $LastFrame (one and a quarter times their
 * difference, or 100 frames when $LastFrame is missing) and, when a
 * marker's keys fill it, grows it in a way that writes past the new array:
 * a file whose $Points section holds more frames than that corrupts the
 * heap (a 10-line file with $LastFrame one frame short aborts the process).
 * The check counts the frame lines as that reader does and refuses such a
 * file with an error that says how to fix it.
 *
 * assimp's BVH reader allocates every channel's keys for the frame count
 * its "Frames:" line claims before it reads the first frame: 300,000,000
 * frames of a two-joint skeleton ask for 7 GB, and the reader only then
 * finds the file ends after three. A file that holds fewer frame lines than
 * it claims is refused first (assimp would refuse it too, at the end of the
 * file), so no allocation is made for frames that are not there.
 */
#include "skc_import_internal.h"

#include <ctype.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "skc_file.h"

static int ends_with_ci(const char *s, const char *suffix)
{
    const size_t a = strlen(s), b = strlen(suffix);
    return a >= b && strcasecmp(s + a - b, suffix) == 0;
}

/* Is the token at p (after '$') name, ignoring case? */
static int section_is(const char *p, const char *name)
{
    const size_t n = strlen(name);
    return strncasecmp(p, name, n) == 0 && !isalnum((unsigned char)p[n]);
}

static int check_csm(skc_imp_ctx *c, const char *text)
{
    long first = 0, last = 0x00ffffff;
    unsigned long frames = 0;
    int in_points = 0;
    for (const char *p = text; *p;) {
        const char *eol = strchr(p, '\n');
        const char *next = eol ? eol + 1 : p + strlen(p);
        while (p < next && (*p == ' ' || *p == '\t' || *p == '\r')) {
            ++p;
        }
        if (*p == '$') {
            in_points = section_is(p + 1, "points");
            if (section_is(p + 1, "firstframe")) {
                first = strtol(p + 11, NULL, 10);
            } else if (section_is(p + 1, "lastframe")) {
                last = strtol(p + 10, NULL, 10);
            }
        } else if (in_points && isdigit((unsigned char)*p)) {
            ++frames;
        }
        p = next;
    }
    unsigned long room = 100;
    if (last != 0x00ffffff) {
        room = (unsigned long)(unsigned)(last - first);
        room += room >> 2;
    }
    if (frames > room) {
        /* The smallest $LastFrame that would leave room for every frame. */
        unsigned long d = frames;
        while (d > 0 && (d - 1) + ((d - 1) >> 2) >= frames) {
            --d;
        }
        const long base = last == 0x00ffffff ? 0 : first;
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNSUPPORTED, c->path,
                "its $Points section holds %lu frames, more than assimp 5.2's CSM reader makes "
                "room for (%lu, from %s), and that reader then writes past its buffers; the "
                "file is not read (with $FirstFrame %ld and $LastFrame %ld or more it would be)",
                frames, room,
                last == 0x00ffffff ? "no $LastFrame" : "$LastFrame minus $FirstFrame, plus 25%",
                base, base + (long)d);
        return -1;
    }
    return 0;
}

/* "Frames: N" against the values after "Frame Time:": N frames of C
 * channels (the CHANNELS counts of the hierarchy) need N x C of them, as
 * assimp reads them, token by token. */
static int check_bvh(skc_imp_ctx *c, const char *text)
{
    const char *motion = strstr(text, "\nMOTION");
    const char *frames = motion ? strstr(motion, "Frames:") : NULL;
    const char *time = frames ? strstr(frames, "Frame Time:") : NULL;
    if (!frames || !time) {
        return 0; /* assimp says what is wrong */
    }
    unsigned long long channels = 0;
    for (const char *p = strstr(text, "CHANNELS"); p && p < motion; p = strstr(p + 8, "CHANNELS")) {
        channels += strtoull(p + 8, NULL, 10);
    }
    const unsigned long long claimed = strtoull(frames + 7, NULL, 10);
    if (channels == 0) {
        return 0;
    }
    /* The values present, counted up to what the claim needs. */
    const unsigned long long need = claimed > ~0ull / channels ? ~0ull : claimed * channels;
    unsigned long long values = 0;
    const char *p = strchr(time, '\n');
    while (p && *p && values < need) {
        while (*p && isspace((unsigned char)*p)) {
            ++p;
        }
        if (!*p) {
            break;
        }
        ++values;
        while (*p && !isspace((unsigned char)*p)) {
            ++p;
        }
    }
    if (values < need) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNSUPPORTED, c->path,
                "its MOTION section says 'Frames: %llu' but holds %llu frame%s (%llu values; "
                "%llu channels a frame); the file ends too soon",
                claimed, values / channels, values / channels == 1 ? "" : "s", values, channels);
        return -1;
    }
    return 0;
}

int skc_imp_guard(skc_imp_ctx *c)
{
    size_t size = 0;
    /* assimp picks its CSM reader by the extension, or by a "$Filename"
     * token near the start of a file no other reader claims. */
    FILE *f = fopen(c->path, "rb");
    char head[256] = "";
    if (f) {
        head[fread(head, 1, sizeof(head) - 1, f)] = '\0';
        fclose(f);
    }
    const int csm =
        ends_with_ci(c->path, ".csm") || strstr(head, "$Filename") || strstr(head, "$filename");
    const int bvh = ends_with_ci(c->path, ".bvh") || strncmp(head, "HIERARCHY", 9) == 0;
    if (!csm && !bvh) {
        return 0;
    }
    char *text = NULL;
    if (skc_file_read(c->path, SIZE_MAX, &text, &size) != SKC_READ_OK) {
        return 0; /* assimp will say why it cannot read it */
    }
    const int rc = csm ? check_csm(c, text) : check_bvh(c, text);
    free(text);
    return rc;
}
