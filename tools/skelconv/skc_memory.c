/*
 * skc_memory.c - the converter's memory ceiling (skc_memory.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_memory.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/resource.h>
#include <unistd.h>

#define GIB (1024.0 * 1024.0 * 1024.0)

uint64_t skc_memory_default_ceiling(void)
{
    const uint64_t four = 4ull * 1024 * 1024 * 1024;
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0) {
        return four;
    }
    const uint64_t half = (uint64_t)pages * (uint64_t)page / 2;
    return half < four ? half : four;
}

int skc_memory_parse(const char *text, uint64_t *out)
{
    if (!text) {
        return -1;
    }
    if (strcasecmp(text, "none") == 0) {
        *out = 0;
        return 0;
    }
    char *end = NULL;
    errno = 0;
    const double v = strtod(text, &end);
    if (end == text || errno == ERANGE || !isfinite(v) || v <= 0.0 ||
        isspace((unsigned char)*text)) {
        return -1;
    }
    double scale = 1.0;
    switch (toupper((unsigned char)*end)) {
    case '\0':
        break;
    case 'K':
        scale = 1024.0;
        ++end;
        break;
    case 'M':
        scale = 1024.0 * 1024.0;
        ++end;
        break;
    case 'G':
        scale = GIB;
        ++end;
        break;
    case 'T':
        scale = GIB * 1024.0;
        ++end;
        break;
    default:
        return -1;
    }
    if (scale > 1.0 && (strcasecmp(end, "iB") == 0 || strcasecmp(end, "B") == 0)) {
        end += strlen(end);
    }
    if (*end != '\0') {
        return -1;
    }
    const double bytes = v * scale;
    if (bytes < (double)SKC_MEMORY_MIN_CEILING || bytes >= 18446744073709551615.0) {
        return -1;
    }
    *out = (uint64_t)bytes;
    return 0;
}

/* The process's address space now, in bytes (Linux: /proc/self/statm's
 * first field); 0 when it cannot be read. */
static uint64_t address_space_now(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f) {
        return 0;
    }
    unsigned long long pages = 0;
    const int got = fscanf(f, "%llu", &pages);
    fclose(f);
    const long page = sysconf(_SC_PAGESIZE);
    return got == 1 && page > 0 ? (uint64_t)pages * (uint64_t)page : 0;
}

/* AddressSanitizer's operator new reports a failed allocation and stops the
 * process instead of throwing std::bad_alloc, so under it a ceiling would
 * turn a file's impossible claim into an abort: a sanitized build runs
 * without one (as it did before there was a ceiling). */
#if defined(__SANITIZE_ADDRESS__)
#define SKC_MEMORY_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SKC_MEMORY_SANITIZED 1
#endif
#endif

int skc_memory_set_ceiling(uint64_t bytes, char *error, size_t error_size)
{
#ifdef SKC_MEMORY_SANITIZED
    (void)error;
    (void)error_size;
    bytes = 0;
#endif
    if (bytes == 0) {
        return 0;
    }
    struct rlimit lim;
    if (getrlimit(RLIMIT_AS, &lim) != 0) {
        snprintf(error, error_size, "cannot read the address space limit: %s", strerror(errno));
        return -1;
    }
    const uint64_t now = address_space_now();
    uint64_t want = now + bytes;
    if (want < now) {
        want = UINT64_MAX;
    }
    if (lim.rlim_max != RLIM_INFINITY && want > (uint64_t)lim.rlim_max) {
        want = (uint64_t)lim.rlim_max;
    }
    if (lim.rlim_cur != RLIM_INFINITY && (uint64_t)lim.rlim_cur <= want) {
        return 0; /* a lower limit is already in force */
    }
    lim.rlim_cur = (rlim_t)want;
    if (setrlimit(RLIMIT_AS, &lim) != 0) {
        snprintf(error, error_size, "cannot set an address space limit of %.3g GiB: %s",
                 (double)want / GIB, strerror(errno));
        return -1;
    }
    return 0;
}
