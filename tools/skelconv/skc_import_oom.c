/*
 * skc_import_oom.c - explaining an import that ran out of memory.
 *
 * A file that claims more than it holds makes assimp allocate for the
 * claim (a 309-byte OFF file claiming 353,535,235,358 vertices asks for
 * 16 GB). skelconv's CLI sets a ceiling first (--max-memory), so the
 * allocation fails instead of taking the machine, and assimp reports
 * std::bad_alloc. This says what happened in the user's terms: the
 * ceiling, the file's size and, where the format's header gives them (OFF,
 * PLY), the counts it claims.
 */
#include "skc_import_internal.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define HEADER_BYTES 4096

/* The first line of text that is not blank or a '#' comment, from *p on;
 * *p moves past it. */
static const char *next_line(const char **p, char *line, size_t size)
{
    while (**p) {
        const char *start = *p;
        const char *end = strchr(start, '\n');
        *p = end ? end + 1 : start + strlen(start);
        size_t len = (size_t)((end ? end : *p) - start);
        while (len && isspace((unsigned char)start[0])) {
            ++start;
            --len;
        }
        if (len == 0 || start[0] == '#') {
            continue;
        }
        if (len >= size) {
            len = size - 1;
        }
        memcpy(line, start, len);
        line[len] = '\0';
        return line;
    }
    return NULL;
}

/* n with thousands separators: 353,535,235,358. */
static const char *grouped(unsigned long long n, char *buf, size_t size)
{
    char digits[32];
    const int len = snprintf(digits, sizeof(digits), "%llu", n);
    size_t o = 0;
    for (int i = 0; i < len && o + 2 < size; ++i) {
        if (i > 0 && (len - i) % 3 == 0) {
            buf[o++] = ',';
        }
        buf[o++] = digits[i];
    }
    buf[o] = '\0';
    return buf;
}

/* "; its header claims N vertices and M faces" from an OFF or PLY header,
 * or "" when the header says nothing this can read. */
static void header_claims(const char *header, char *out, size_t size)
{
    out[0] = '\0';
    const char *p = header;
    char line[256];
    if (!next_line(&p, line, sizeof(line))) {
        return;
    }
    unsigned long long vertices = 0, faces = 0;
    int have_v = 0, have_f = 0;
    const size_t prefix = strspn(line, "STCN4");
    if (strncmp(line + prefix, "OFF", 3) == 0) {
        /* OFF: "[ST][C][N][4]OFF", then "vertices faces edges" (maybe on the same line). */
        const char *counts = line + prefix + 3;
        if (sscanf(counts, "%llu %llu", &vertices, &faces) != 2 &&
            (!next_line(&p, line, sizeof(line)) ||
             sscanf(line, "%llu %llu", &vertices, &faces) != 2)) {
            return;
        }
        have_v = have_f = 1;
    } else if (strcmp(line, "ply") == 0 || strncmp(line, "ply\r", 4) == 0) {
        while (next_line(&p, line, sizeof(line)) && strncmp(line, "end_header", 10) != 0) {
            unsigned long long n = 0;
            if (sscanf(line, "element vertex %llu", &n) == 1) {
                vertices = n;
                have_v = 1;
            } else if (sscanf(line, "element face %llu", &n) == 1) {
                faces = n;
                have_f = 1;
            }
        }
    }
    char v[40], f[40];
    if (have_v && have_f) {
        snprintf(out, size, "; its header claims %s vert%s and %s face%s", grouped(vertices, v, 40),
                 vertices == 1 ? "ex" : "ices", grouped(faces, f, 40), faces == 1 ? "" : "s");
    } else if (have_v) {
        snprintf(out, size, "; its header claims %s vert%s", grouped(vertices, v, 40),
                 vertices == 1 ? "ex" : "ices");
    }
}

void skc_imp_report_out_of_memory(skc_imp_ctx *c)
{
    char claims[160] = "";
    long long size = -1;
    FILE *f = fopen(c->path, "rb");
    if (f) {
        char header[HEADER_BYTES + 1];
        const size_t n = fread(header, 1, HEADER_BYTES, f);
        header[n] = '\0';
        fclose(f);
        header_claims(header, claims, sizeof(claims));
    }
    struct stat st;
    if (stat(c->path, &st) == 0) {
        size = (long long)st.st_size;
    }
    char bytes[40];
    grouped(size >= 0 ? (unsigned long long)size : 0, bytes, sizeof(bytes));
    if (c->max_memory == 0) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, c->path,
                "cannot import: out of memory reading this %s-byte file%s", bytes, claims);
        return;
    }
    const double mib = (double)c->max_memory / (1024.0 * 1024.0);
    skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, c->path,
            "cannot import: reading it needs more than the %.3g %s skelconv allows itself "
            "(--max-memory), yet the file is only %s bytes%s",
            mib >= 1024.0 ? mib / 1024.0 : mib, mib >= 1024.0 ? "GiB" : "MiB", bytes, claims);
}
