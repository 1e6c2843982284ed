/* skc_buf.c - the writer's growable byte buffer and its string table. */
#include "skc_buf.h"

#include <stdlib.h>
#include <string.h>

#include "skelpack.h"

/* Append n zero bytes; returns their offset. */
size_t skc_buf_zeros(skc_buf *b, size_t n)
{
    size_t at = b->size;
    if (b->failed) {
        return at;
    }
    if (n > (size_t)SKP_MAX_SECTION_BYTES - b->size) {
        b->failed = 1;
        return at;
    }
    if (b->size + n > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->size + n) {
            cap *= 2;
        }
        uint8_t *grown = realloc(b->data, cap);
        if (!grown) {
            b->failed = 1;
            return at;
        }
        b->data = grown;
        b->cap = cap;
    }
    memset(b->data + b->size, 0, n);
    b->size += n;
    return at;
}

void skc_buf_align(skc_buf *b)
{
    size_t pad = (SKP_ALIGN - b->size % SKP_ALIGN) % SKP_ALIGN;
    skc_buf_zeros(b, pad);
}

size_t skc_buf_append(skc_buf *b, const void *data, size_t n)
{
    size_t at = skc_buf_zeros(b, n);
    if (!b->failed && n) {
        memcpy(b->data + at, data, n);
    }
    return at;
}

/* A 16-aligned blob; returns its offset as a record stores it. */
uint32_t skc_buf_blob(skc_buf *b, const void *data, size_t n)
{
    skc_buf_align(b);
    return (uint32_t)skc_buf_append(b, data, n);
}

void skc_buf_put(skc_buf *b, size_t at, const void *data, size_t n)
{
    if (!b->failed) {
        memcpy(b->data + at, data, n);
    }
}

/* ---- string table with dedupe ------------------------------------------- */

static uint32_t str_hash(const char *s)
{
    uint32_t h = 2166136261u;
    for (; *s; ++s) {
        h = (h ^ (uint8_t)*s) * 16777619u;
    }
    return h;
}

static int strtab_rehash(skc_strtab *t, size_t slot_count)
{
    uint32_t *slots = calloc(slot_count, sizeof(*slots));
    if (!slots) {
        return -1;
    }
    for (size_t i = 0; i < t->slot_count; ++i) {
        if (t->slots[i]) {
            const char *s = (const char *)t->bytes.data + (t->slots[i] - 1);
            size_t j = str_hash(s) & (slot_count - 1);
            while (slots[j]) {
                j = (j + 1) & (slot_count - 1);
            }
            slots[j] = t->slots[i];
        }
    }
    free(t->slots);
    t->slots = slots;
    t->slot_count = slot_count;
    return 0;
}

int skc_strtab_init(skc_strtab *t)
{
    memset(t, 0, sizeof(*t));
    skc_buf_zeros(&t->bytes, 1); /* offset 0 is the empty string */
    if (t->bytes.failed || strtab_rehash(t, 64) != 0) {
        t->bytes.failed = 1;
        return -1;
    }
    return 0;
}

void skc_strtab_free(skc_strtab *t)
{
    free(t->bytes.data);
    free(t->slots);
}

/* Offset of s in the table, adding it the first time. */
uint32_t skc_strtab_add(skc_strtab *t, const char *s)
{
    if (!s || !*s || t->bytes.failed) {
        return 0;
    }
    uint32_t h = str_hash(s);
    size_t j = h & (t->slot_count - 1);
    while (t->slots[j]) {
        const char *have = (const char *)t->bytes.data + (t->slots[j] - 1);
        if (strcmp(have, s) == 0) {
            return t->slots[j] - 1;
        }
        j = (j + 1) & (t->slot_count - 1);
    }
    size_t at = skc_buf_append(&t->bytes, s, strlen(s) + 1);
    if (t->bytes.failed || at >= UINT32_MAX) {
        t->bytes.failed = 1;
        return 0;
    }
    t->slots[j] = (uint32_t)at + 1;
    if (++t->used * 2 > t->slot_count && strtab_rehash(t, t->slot_count * 2) != 0) {
        t->bytes.failed = 1;
    }
    return (uint32_t)at;
}
