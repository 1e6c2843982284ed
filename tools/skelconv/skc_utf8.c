/*
 * skc_utf8.c - names from source files made valid UTF-8 (skc_utf8.h).
 */
#include "skc_utf8.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The length of the valid UTF-8 sequence at p, or 0 when there is none. */
static size_t sequence_length(const unsigned char *p)
{
    uint32_t c = p[0];
    size_t extra;
    uint32_t min;
    if (c < 0x80) {
        return 1;
    } else if ((c & 0xE0) == 0xC0) {
        extra = 1;
        min = 0x80;
        c &= 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
        extra = 2;
        min = 0x800;
        c &= 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
        extra = 3;
        min = 0x10000;
        c &= 0x07;
    } else {
        return 0;
    }
    for (size_t i = 1; i <= extra; ++i) {
        if ((p[i] & 0xC0) != 0x80) {
            return 0;
        }
        c = (c << 6) | (p[i] & 0x3F);
    }
    if (c < min || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) {
        return 0;
    }
    return extra + 1;
}

int skc_utf8_valid(const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        const size_t n = sequence_length(p);
        if (n == 0) {
            return 0;
        }
        p += n;
    }
    return 1;
}

/* Windows-1252's 0x80-0x9F; 0 where it has no character. */
static const uint16_t cp1252_high[32] = {
    0x20AC, 0,      0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
    0x2039, 0x0152, 0,      0x017D, 0,      0,      0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
    0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0,      0x017E, 0x0178,
};

static size_t put_utf8(char *out, uint32_t c)
{
    if (c < 0x80) {
        out[0] = (char)c;
        return 1;
    }
    if (c < 0x800) {
        out[0] = (char)(0xC0 | (c >> 6));
        out[1] = (char)(0x80 | (c & 0x3F));
        return 2;
    }
    out[0] = (char)(0xE0 | (c >> 12));
    out[1] = (char)(0x80 | ((c >> 6) & 0x3F));
    out[2] = (char)(0x80 | (c & 0x3F));
    return 3;
}

char *skc_name_utf8(const char *name, skc_name_fix *how)
{
    const unsigned char *p = (const unsigned char *)name;
    int valid = 1, multibyte = 0;
    while (*p) {
        const size_t n = sequence_length(p);
        valid &= n != 0;
        multibyte |= n > 1;
        p += n ? n : 1;
    }
    const size_t len = (size_t)(p - (const unsigned char *)name);
    /* Each byte becomes at most 3 (U+FFFD and Windows-1252's characters). */
    char *out = malloc(valid ? len + 1 : len * 3 + 1);
    if (!out) {
        return NULL;
    }
    if (valid) {
        memcpy(out, name, len + 1);
        if (how) {
            *how = SKC_NAME_UTF8;
        }
        return out;
    }
    size_t o = 0;
    for (p = (const unsigned char *)name; *p;) {
        const size_t n = multibyte ? sequence_length(p) : (*p < 0x80);
        if (n > 0) {
            memcpy(out + o, p, n);
            o += n;
            p += n;
            continue;
        }
        uint32_t c = 0xFFFD;
        if (!multibyte) {
            c = *p >= 0xA0 ? *p : cp1252_high[*p - 0x80];
            c = c ? c : 0xFFFD;
        }
        o += put_utf8(out + o, c);
        ++p;
    }
    out[o] = '\0';
    if (how) {
        *how = multibyte ? SKC_NAME_REPLACED : SKC_NAME_CP1252;
    }
    return out;
}

const char *skc_name_escaped(const char *name, char *out, size_t size)
{
    const unsigned char *p = (const unsigned char *)name;
    size_t o = 0;
    while (*p) {
        const size_t n = sequence_length(p);
        char tmp[8];
        size_t len;
        if (n == 0 || (n == 1 && (*p < 0x20 || *p == 0x7F))) {
            len = (size_t)snprintf(tmp, sizeof(tmp), "\\x%02X", *p);
            p += 1;
        } else {
            memcpy(tmp, p, n);
            len = n;
            p += n;
        }
        if (o + len + 1 > size) {
            break;
        }
        memcpy(out + o, tmp, len);
        o += len;
    }
    out[o] = '\0';
    return out;
}
