/*
 * test_file.c - skc_file.c: output paths checked before a bake, the same
 * file through another name, atomic writes, and whole files read with a
 * limit (from their size where they have one, by reading where they do
 * not).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "skc_file.h"
#include "test_check.h"
#include "test_log_capture.h"

static char g_dir[] = "/tmp/skc-test-file-XXXXXX";

static const char *at(const char *name)
{
    static char paths[8][512];
    static int next;
    char *p = paths[next++ % 8];
    snprintf(p, sizeof(paths[0]), "%s/%s", g_dir, name);
    return p;
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static void test_read(void)
{
    char *data = NULL;
    size_t size = 0;
    put(at("empty"), "");
    CHECK(skc_file_read(at("empty"), 100, &data, &size) == SKC_READ_OK && size == 0 && data &&
              data[0] == '\0',
          "an empty file reads as an empty string");
    free(data);
    data = NULL;
    put(at("ten"), "0123456789");
    CHECK(skc_file_read(at("ten"), 10, &data, &size) == SKC_READ_OK && size == 10 &&
              strcmp(data, "0123456789") == 0,
          "a file of exactly the limit reads whole, NUL-terminated");
    free(data);
    data = NULL;
    errno = 0;
    CHECK(skc_file_read(at("ten"), 9, &data, &size) == SKC_READ_TOO_LARGE && !data &&
              errno == EFBIG,
          "one byte over the limit is refused (EFBIG)");
    CHECK(skc_file_read(at("ten"), SIZE_MAX, &data, &size) == SKC_READ_OK && size == 10,
          "SIZE_MAX: no limit");
    free(data);
    data = NULL;
    CHECK(skc_file_read(at("missing"), 100, &data, &size) == SKC_READ_CANNOT_OPEN && !data &&
              errno == ENOENT,
          "a missing file cannot be opened (ENOENT)");
    CHECK(skc_file_read(g_dir, 100, &data, &size) == SKC_READ_ERROR && !data,
          "a directory opens but cannot be read");
    /* /proc files say they are empty: read until the end, growing. */
    char *maps = NULL;
    size_t maps_size = 0;
    CHECK(skc_file_read("/proc/self/maps", SIZE_MAX, &maps, &maps_size) == SKC_READ_OK &&
              maps_size > 100 && strlen(maps) == maps_size,
          "/proc/self/maps (size 0 on stat) reads whole: %zu bytes", maps_size);
    free(maps);
    CHECK(skc_file_read("/proc/self/maps", 100, &data, &size) == SKC_READ_TOO_LARGE && !data,
          "/proc/self/maps over a 100-byte limit is refused after reading past it");
}

static void test_check(void)
{
    capture cap = {{0}};
    skc_logger log = {capture_fn, &cap};
    CHECK(skc_file_check(at("out.pack"), "-o", "NAME.pack", &log) == 0,
          "a new file in an existing directory: %s", cap.last_error);
    CHECK(skc_file_check(g_dir, "-o", "NAME.pack", &log) != 0 &&
              strstr(cap.last_error, "is a directory") && strstr(cap.last_error, "NAME.pack"),
          "a directory is refused, suggesting DIR/NAME.pack: %s", cap.last_error);
    char slash[600];
    snprintf(slash, sizeof(slash), "%s/sub/", g_dir);
    CHECK(skc_file_check(slash, "--depfile", "NAME.d", &log) != 0 &&
              strstr(cap.last_error, "ends in '/'") && strstr(cap.last_error, "NAME.d"),
          "a path ending in '/' is refused: %s", cap.last_error);
    CHECK(skc_file_check(at("no-dir/out.pack"), "-o", "NAME.pack", &log) != 0 &&
              strstr(cap.last_error, "does not exist") && strstr(cap.last_error, "no-dir"),
          "a missing directory is named: %s", cap.last_error);
    CHECK(skc_file_check(at("ten/out.pack"), "-o", "NAME.pack", &log) != 0 &&
              strstr(cap.last_error, "is not a directory"),
          "a path under a regular file: %s", cap.last_error);
    CHECK(skc_file_check("/dev/null", "-o", "NAME.pack", &log) != 0 &&
              strstr(cap.last_error, "not a regular file"),
          "a device is refused: %s", cap.last_error);
    CHECK(skc_file_check("", "-o", "NAME.pack", &log) != 0, "an empty path is refused");
}

static void test_same_and_write(void)
{
    capture cap = {{0}};
    skc_logger log = {capture_fn, &cap};
    CHECK(link(at("ten"), at("ten-link")) == 0, "a hard link");
    CHECK(skc_file_same(at("ten"), at("ten-link")), "a hard link is the same file");
    CHECK(!skc_file_same(at("ten"), at("empty")), "two files are not");
    CHECK(!skc_file_same(at("ten"), at("missing")), "a missing file is no file");
    CHECK(skc_file_write_atomic(at("ten"), "new", 3, &log) == 0, "replaced: %s", cap.last_error);
    char *data = NULL;
    size_t size = 0;
    CHECK(skc_file_read(at("ten"), 100, &data, &size) == SKC_READ_OK && size == 3 &&
              strcmp(data, "new") == 0,
          "the new bytes are there");
    free(data);
    CHECK(skc_file_same(at("ten"), at("ten")) && !skc_file_same(at("ten"), at("ten-link")),
          "renamed over: the link keeps the old file");
    CHECK(skc_file_write_atomic(at("no-dir/x"), "x", 1, &log) != 0, "a missing directory fails");
}

int main(void)
{
    if (!mkdtemp(g_dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_read();
    test_check();
    test_same_and_write();
    const char *names[] = {"empty", "ten", "ten-link"};
    for (size_t i = 0; i < sizeof(names) / sizeof(names[0]); ++i) {
        unlink(at(names[i]));
    }
    rmdir(g_dir);
    return tc_summary("test_file");
}
