/*
 * fuzz_replay.c - a plain main() for a fuzz target, so the corpus and every
 * regression input run through the same entry point in every ctest run,
 * with gcc and without libFuzzer.
 *
 *   fuzz_replay_X [--mutate N] PATH...
 *
 * Each PATH is a file or a directory (its regular files, sorted, not
 * recursive). With --mutate N every input is also replayed N times with a
 * deterministic mutation (byte flips, small overwrites, truncation,
 * duplication of a chunk), a cheap stand-in for a short fuzz pass where no
 * clang is installed. A broken contract aborts (fuzz_check.h); exit status
 * 0 means every input ran, 1 that no input was found or one was unreadable.
 */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fuzz_check.h"

/* The input being run, so a crash leaves it behind as
 * crash-replay-TARGET in the working directory (for regressions/). */
static const uint8_t *volatile g_current;
static volatile size_t g_current_size;

static void on_crash(int sig)
{
    char name[128];
    int fd;
    size_t n = 0;
    const char *prefix = "crash-replay-";

    while (prefix[n] && n < sizeof name - 1) {
        name[n] = prefix[n];
        ++n;
    }
    for (size_t i = 0; fuzz_target_name[i] && n < sizeof name - 1; ++i)
        name[n++] = fuzz_target_name[i];
    name[n] = '\0';
    fd = open(name, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0 && g_current) {
        if (write(fd, (const void *)g_current, g_current_size) < 0) {
            /* nothing more can be done inside a signal handler */
        }
        close(fd);
    }
    signal(sig, SIG_DFL);
    raise(sig);
}

static void run_one(const uint8_t *data, size_t size)
{
    g_current = data;
    g_current_size = size;
    LLVMFuzzerTestOneInput(data, size);
    g_current = NULL;
}

static uint8_t *read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    uint8_t *data = NULL;
    size_t cap = 0, n = 0;

    if (!f)
        return NULL;
    for (;;) {
        size_t got;
        if (n == cap) {
            uint8_t *grown;
            cap = cap ? cap * 2 : 65536;
            grown = (uint8_t *)realloc(data, cap);
            if (!grown) {
                free(data);
                fclose(f);
                return NULL;
            }
            data = grown;
        }
        got = fread(data + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    fclose(f);
    *size = n;
    return data;
}

static uint64_t next_random(uint64_t *state)
{
    /* xorshift64*: deterministic, so a failing run repeats exactly. */
    uint64_t x = *state;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *state = x;
    return x * 0x2545F4914F6CDD1DULL;
}

/* One mutation of data into out (capacity size + 64); returns its size. */
static size_t mutate(const uint8_t *data, size_t size, uint8_t *out, uint64_t *rng)
{
    const unsigned kind = (unsigned)(next_random(rng) % 5);
    size_t n = size, i, at, len;

    memcpy(out, data, size);
    if (size == 0) {
        out[0] = (uint8_t)next_random(rng);
        return 1;
    }
    switch (kind) {
    case 0: /* flip bits in a few bytes */
        for (i = 0; i < 1 + next_random(rng) % 4; ++i)
            out[next_random(rng) % size] ^= (uint8_t)(1u << (next_random(rng) % 8));
        break;
    case 1: /* an interesting 32-bit value somewhere */
    {
        static const uint32_t values[] = {0u,          1u,          0xFFFFFFFFu, 0x7FFFFFFFu,
                                          0x80000000u, 0x7FC00000u, 0x7F800000u, 4096u,
                                          4097u,       16u,         0x3F800000u, 0xFFFFu};
        const uint32_t v = values[next_random(rng) % (sizeof values / sizeof values[0])];
        if (size >= 4) {
            at = (size_t)(next_random(rng) % (size - 3)) & ~(size_t)3;
            memcpy(out + at, &v, 4);
        }
        break;
    }
    case 2: /* truncate */
        n = (size_t)(next_random(rng) % size);
        break;
    case 3: /* duplicate a chunk at the end (grows by up to 64 bytes) */
        len = 1 + (size_t)(next_random(rng) % 64);
        at = (size_t)(next_random(rng) % size);
        if (len > size - at)
            len = size - at;
        memcpy(out + size, data + at, len);
        n = size + len;
        break;
    default: /* random bytes over a short run */
        at = (size_t)(next_random(rng) % size);
        len = 1 + (size_t)(next_random(rng) % 16);
        for (i = at; i < at + len && i < size; ++i)
            out[i] = (uint8_t)next_random(rng);
        break;
    }
    return n;
}

static int compare_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

typedef struct replay_stats {
    long inputs, mutations;
    int failed;
} replay_stats;

static void replay_file(const char *path, long mutations, replay_stats *st)
{
    size_t size = 0;
    uint8_t *data = read_file(path, &size);
    uint8_t *scratch;
    uint64_t rng;
    long m;
    size_t i;

    if (!data) {
        fprintf(stderr, "%s: cannot read %s\n", fuzz_target_name, path);
        st->failed = 1;
        return;
    }
    run_one(data, size);
    ++st->inputs;
    if (mutations > 0) {
        scratch = (uint8_t *)malloc(size + 64);
        if (!scratch) {
            free(data);
            st->failed = 1;
            return;
        }
        rng = 0x9E3779B97F4A7C15ULL ^ size;
        for (i = 0; path[i]; ++i)
            rng = (rng ^ (uint8_t)path[i]) * 0x100000001B3ULL;
        if (rng == 0)
            rng = 1;
        for (m = 0; m < mutations; ++m) {
            const size_t n = mutate(data, size, scratch, &rng);
            /* An exactly sized copy so ASan catches overreads. */
            uint8_t *exact = (uint8_t *)malloc(n ? n : 1);
            if (!exact)
                break;
            memcpy(exact, scratch, n);
            run_one(exact, n);
            free(exact);
            ++st->mutations;
        }
        free(scratch);
    }
    free(data);
}

static void replay_path(const char *path, long mutations, replay_stats *st)
{
    struct stat sb;
    DIR *d;
    struct dirent *e;
    char **names = NULL;
    size_t count = 0, cap = 0, i;

    if (stat(path, &sb) != 0) {
        fprintf(stderr, "%s: no such file or directory: %s\n", fuzz_target_name, path);
        st->failed = 1;
        return;
    }
    if (!S_ISDIR(sb.st_mode)) {
        replay_file(path, mutations, st);
        return;
    }
    d = opendir(path);
    if (!d) {
        st->failed = 1;
        return;
    }
    while ((e = readdir(d)) != NULL) {
        char full[4096];
        struct stat fs;
        if (e->d_name[0] == '.')
            continue; /* ., .. and hidden notes such as .gitkeep */
        if (snprintf(full, sizeof full, "%s/%s", path, e->d_name) >= (int)sizeof full)
            continue;
        if (stat(full, &fs) != 0 || !S_ISREG(fs.st_mode))
            continue;
        if (count == cap) {
            char **grown;
            cap = cap ? cap * 2 : 64;
            grown = (char **)realloc(names, cap * sizeof *names);
            if (!grown)
                break;
            names = grown;
        }
        names[count] = (char *)malloc(strlen(full) + 1);
        if (!names[count])
            break;
        strcpy(names[count++], full);
    }
    closedir(d);
    if (count)
        qsort(names, count, sizeof *names, compare_names);
    for (i = 0; i < count; ++i) {
        replay_file(names[i], mutations, st);
        free(names[i]);
    }
    free(names);
}

int main(int argc, char **argv)
{
    replay_stats st = {0, 0, 0};
    long mutations = 0;
    int i;

    signal(SIGABRT, on_crash);
    signal(SIGSEGV, on_crash);
    signal(SIGBUS, on_crash);
    signal(SIGFPE, on_crash);
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--mutate") == 0 && i + 1 < argc) {
            mutations = strtol(argv[++i], NULL, 10);
            continue;
        }
        replay_path(argv[i], mutations, &st);
    }
    printf("%s: replayed %ld inputs and %ld mutations of them; no contract broken\n",
           fuzz_target_name, st.inputs, st.mutations);
    if (st.inputs == 0) {
        printf("%s: FAIL: no input found\n", fuzz_target_name);
        return 1;
    }
    return st.failed ? 1 : 0;
}
