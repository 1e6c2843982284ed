/* test_output_safety.c - skelconv never loses or half-writes a file: every
 * -o that cannot be written fails with "skelconv: error: OUTPUT: ..." and
 * exit status 1, leaves whatever was at -o byte for byte as it was, and
 * leaves no temporary file behind; an -o that names one of the bake's own
 * inputs (the model, an --anim file or a --map), also through a symbolic or
 * hard link, is refused before anything is read.
 *
 * Unwritable places: a directory that does not exist; a path under a regular
 * file (ENOTDIR); an existing directory as the output; /proc, where file
 * creation fails even for root; and, when the test does not run as root, a
 * read-only directory (root ignores directory permissions, so as root that
 * case is replaced by the /proc one and a note is printed).
 *
 * Usage: test_output_safety SKELCONV   (SKELCONV_SOURCE_DIR names the tree) */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "skr.h"
#include "test_check.h"
#include "test_spawn.h"

#define TIMEOUT_S 20.0

static const char *g_skelconv;
static char g_work[256];

/* argv wants char *; the strings are never written through. */
static char *unconst(const char *s)
{
    char *p;
    memcpy(&p, &s, sizeof p);
    return p;
}

/* A file's bytes, or NULL if it cannot be read. */
typedef struct snapshot {
    char *data;
    size_t size;
} snapshot;

static snapshot take(const char *path)
{
    snapshot s = {NULL, 0};
    s.data = spawn_slurp(path, &s.size);
    return s;
}

static int same(const snapshot *a, const char *path)
{
    snapshot b = take(path);
    const int eq = a->data && b.data && a->size == b.size && memcmp(a->data, b.data, a->size) == 0;
    free(b.data);
    return eq;
}

static int copy_file(const char *from, const char *to)
{
    snapshot s = take(from);
    const int rc = s.data ? spawn_write_file(to, s.data, s.size) : -1;
    free(s.data);
    return rc;
}

/* Entries of dir whose name contains ".tmp-" (the writer's temporary). */
static int temporaries(const char *dir)
{
    return spawn_count_entries(dir, ".tmp-");
}

/* Run skelconv args...; expect exit 1 with an error that names blame and,
 * when must_say is set, contains it. */
static void expect_refusal(const char *what, const char *blame, const char *must_say,
                           const char *const *args)
{
    char *argv[16];
    char how[96], line[400], prefix[1024];
    int argc = 0, i;
    spawn_result r;

    argv[argc++] = unconst(g_skelconv);
    for (i = 0; args[i] && argc < 15; ++i)
        argv[argc++] = unconst(args[i]);
    argv[argc] = NULL;
    r = spawn_run_timeout(argv, TIMEOUT_S);
    printf("  %-46s -> %s: %s\n", what, spawn_describe(&r, how, sizeof how),
           spawn_first_line(r.err, line, sizeof line));
    CHECK(!r.timed_out && r.signal == 0, "%s", how);
    CHECK(r.status == 1, "want exit 1, got %s", how);
    snprintf(prefix, sizeof prefix, "skelconv: error: %s", blame);
    CHECK(strstr(r.err, prefix) != NULL, "no '%s' in: %s", prefix, r.err);
    if (must_say)
        CHECK(strstr(r.err, must_say) != NULL, "no '%s' in: %s", must_say, r.err);
    spawn_result_free(&r);
}

static void test_unwritable(const char *input, const snapshot *good)
{
    char out[1024], file[512], dir[512];
    struct stat st;

    printf("outputs that cannot be written\n");
    snprintf(out, sizeof out, "%s/no/such/dir/out.pack", g_work);
    {
        const char *args[] = {input, "-o", out, NULL};
        expect_refusal("-o in a directory that does not exist", out, "the directory '", args);
        char missing[1024];
        snprintf(missing, sizeof missing, "the directory '%s/no/such/dir' does not exist", g_work);
        const char *named[] = {input, "-o", out, NULL};
        expect_refusal("... names the directory that is missing", out, missing, named);
    }
    snprintf(dir, sizeof dir, "%s/no", g_work);
    CHECK(!spawn_exists(dir), "skelconv created %s", dir);

    snprintf(file, sizeof file, "%s/plain_file", g_work);
    CHECK(spawn_write_file(file, good->data, good->size) == 0, "cannot write %s", file);
    snprintf(out, sizeof out, "%s/out.pack", file);
    {
        const char *args[] = {input, "-o", out, NULL};
        expect_refusal("-o under a regular file (ENOTDIR)", out, "is not a directory", args);
    }
    CHECK(same(good, file), "the regular file was changed");

    snprintf(dir, sizeof dir, "%s/a_directory", g_work);
    mkdir(dir, 0755);
    {
        const char *args[] = {input, "-o", dir, NULL};
        expect_refusal("-o an existing directory", dir, "is a directory; -o wants the name", args);
    }
    {
        char with_slash[600];
        snprintf(with_slash, sizeof with_slash, "%s/", dir);
        const char *args[] = {input, "-o", with_slash, NULL};
        expect_refusal("-o an existing directory, written DIR/", with_slash,
                       "names a directory (it ends in '/')", args);
        snprintf(with_slash, sizeof with_slash, "%s/not_there/", g_work);
        const char *args2[] = {input, "-o", with_slash, NULL};
        expect_refusal("-o a missing directory, written DIR/", with_slash,
                       "names a directory (it ends in '/')", args2);
        CHECK(!spawn_exists(with_slash), "skelconv created %s", with_slash);
    }
    {
        /* The output is checked before anything is read: a missing input
         * is not even looked at. */
        char missing_input[600];
        snprintf(missing_input, sizeof missing_input, "%s/no_such_model.x", g_work);
        const char *args[] = {missing_input, "-o", dir, NULL};
        expect_refusal("-o a directory, before the input is read", dir, "is a directory", args);
    }
    {
        const char *args[] = {input, "-o", "/dev/null", NULL};
        expect_refusal("-o /dev/null (not a regular file)", "/dev/null", "is not a regular file",
                       args);
    }
    CHECK(stat(dir, &st) == 0 && S_ISDIR(st.st_mode), "the directory is gone");
    CHECK(spawn_count_entries(dir, "") == 0, "something was left in %s", dir);
    CHECK(temporaries(g_work) == 0, "a temporary file was left next to %s", dir);

    {
        const char *args[] = {input, "-o", "/proc/skelconv-test-output.pack", NULL};
        expect_refusal("-o in /proc (creation fails, even as root)",
                       "/proc/skelconv-test-output.pack", NULL, args);
    }
    CHECK(!spawn_exists("/proc/skelconv-test-output.pack"), "a file appeared in /proc");

    if (geteuid() == 0) {
        printf("  note: running as root, which ignores directory permissions: the read-only "
               "directory case is covered by /proc above\n");
    } else {
        snprintf(dir, sizeof dir, "%s/read_only", g_work);
        mkdir(dir, 0755);
        snprintf(out, sizeof out, "%s/out.pack", dir);
        CHECK(spawn_write_file(out, good->data, good->size) == 0, "cannot write %s", out);
        chmod(dir, 0555);
        {
            const char *args[] = {input, "-o", out, NULL};
            expect_refusal("-o in a read-only directory", out, NULL, args);
        }
        CHECK(same(good, out), "the existing pack in the read-only directory was changed");
        CHECK(temporaries(dir) == 0, "a temporary file was left in %s", dir);
        chmod(dir, 0755);
    }
}

static void test_inputs_as_output(const char *src_x, const char *src_bvh, const char *src_map,
                                  const char *malformed)
{
    char x[1024], bvh[1024], map[1024], link_path[1024], hard[1024], dotted[1024];
    snapshot sx, sbvh, smap;

    printf("-o naming one of the bake's inputs\n");
    snprintf(x, sizeof x, "%s/model.x", g_work);
    snprintf(bvh, sizeof bvh, "%s/motion.bvh", g_work);
    snprintf(map, sizeof map, "%s/map.json", g_work);
    CHECK(copy_file(src_x, x) == 0 && copy_file(src_bvh, bvh) == 0, "cannot copy the sample");
    CHECK(copy_file(src_map, map) == 0, "cannot copy %s", src_map);
    sx = take(x);
    sbvh = take(bvh);
    smap = take(map);

    {
        const char *args[] = {x, "-o", x, NULL};
        expect_refusal("skelconv model.x -o model.x", x, "input", args);
    }
    CHECK(same(&sx, x), "the input model was changed");
    snprintf(dotted, sizeof dotted, "%s/./sub/../model.x", g_work);
    {
        char sub[1024];
        snprintf(sub, sizeof sub, "%s/sub", g_work);
        mkdir(sub, 0755);
    }
    {
        const char *args[] = {x, "-o", dotted, NULL};
        expect_refusal("-o the model through ./sub/../", dotted, "input", args);
    }
    CHECK(same(&sx, x), "the input model was changed");
    snprintf(link_path, sizeof link_path, "%s/link.pack", g_work);
    CHECK(symlink(x, link_path) == 0, "cannot make a symbolic link");
    {
        const char *args[] = {x, "-o", link_path, NULL};
        expect_refusal("-o a symbolic link to the model", link_path, "input", args);
    }
    CHECK(same(&sx, x), "the input model was changed");
    snprintf(hard, sizeof hard, "%s/hard.pack", g_work);
    CHECK(link(x, hard) == 0, "cannot make a hard link");
    {
        const char *args[] = {x, "-o", hard, NULL};
        expect_refusal("-o a hard link to the model", hard, "input", args);
    }
    CHECK(same(&sx, x), "the input model was changed");
    {
        const char *args[] = {x, "--anim", bvh, "--map", map, "-o", bvh, NULL};
        expect_refusal("-o the --anim file", bvh, "refusing to overwrite", args);
    }
    CHECK(same(&sbvh, bvh), "the --anim file was changed");
    {
        const char *args[] = {x, "--anim", bvh, "--map", map, "-o", map, NULL};
        expect_refusal("-o the --map file", map, "refusing to overwrite", args);
    }
    CHECK(same(&smap, map), "the map was changed");
    CHECK(temporaries(g_work) == 0, "a temporary file was left in %s", g_work);
    free(sx.data);
    free(sbvh.data);
    free(smap.data);
    (void)malformed;
}

static void test_failed_bake_keeps_old(const char *good_input, const char *motion,
                                       const snapshot *good, const char *malformed)
{
    char out[1024], bad[1024], how[96];
    spawn_result r;

    printf("a failed bake over an existing good pack\n");
    snprintf(out, sizeof out, "%s/keep.pack", g_work);
    CHECK(spawn_write_file(out, good->data, good->size) == 0, "cannot write %s", out);
    snprintf(bad, sizeof bad, "%s/nan_key.x", malformed);
    {
        const char *args[] = {bad, "-o", out, NULL};
        expect_refusal("bad model -o existing.pack", bad, NULL, args);
    }
    CHECK(same(good, out), "the existing pack was changed");
    snprintf(bad, sizeof bad, "%s/truncated.json", malformed);
    {
        const char *args[] = {good_input, "--anim", motion, "--map", bad, "-o", out, NULL};
        expect_refusal("bad --map -o existing.pack", bad, NULL, args);
    }
    CHECK(same(good, out), "the existing pack was changed");
    CHECK(temporaries(g_work) == 0, "a temporary file was left in %s", g_work);

    /* And a bake that succeeds replaces it whole, again with nothing left. */
    {
        char *argv[] = {
            unconst(g_skelconv), unconst(good_input), (char *)"-q", (char *)"-o", out, NULL};
        skr_pack *pack = NULL;
        r = spawn_run_timeout(argv, TIMEOUT_S);
        printf("  %-46s -> %s\n", "good model -o existing.pack",
               spawn_describe(&r, how, sizeof how));
        CHECK(r.status == 0, "the good bake failed: %s", r.err);
        CHECK(skr_pack_load_file(out, NULL, &pack) == SKR_OK, "the new pack does not load");
        skr_pack_free(pack);
        CHECK(temporaries(g_work) == 0, "a temporary file was left in %s", g_work);
        spawn_result_free(&r);
    }
}

int main(int argc, char **argv)
{
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    const char *tmp = getenv("TMPDIR");
    char baked[512], sample_x[512], sample_bvh[512], map[512], malformed[512];
    snapshot good;

    setvbuf(stdout, NULL, _IONBF, 0);
    if (argc < 2 || !src) {
        printf("usage: SKELCONV_SOURCE_DIR=TREE test_output_safety SKELCONV\n");
        return 1;
    }
    g_skelconv = argv[1];
    snprintf(baked, sizeof baked, "%s/baked/sample.pack", src);
    snprintf(sample_x, sizeof sample_x, "%s/assets/sample/sample.x", src);
    snprintf(sample_bvh, sizeof sample_bvh, "%s/assets/sample/sample_walk.bvh", src);
    snprintf(map, sizeof map, "%s/assets/maps/sample.json", src);
    snprintf(malformed, sizeof malformed, "%s/tests/malformed", src);
    snprintf(g_work, sizeof g_work, "%s/skc-output-safety-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(g_work)) {
        perror("mkdtemp");
        return 1;
    }
    good = take(baked);
    if (!good.data) {
        printf("cannot read %s\n", baked);
        return 1;
    }

    test_unwritable(sample_x, &good);
    test_inputs_as_output(sample_x, sample_bvh, map, malformed);
    test_failed_bake_keeps_old(sample_x, sample_bvh, &good, malformed);

    free(good.data);
    spawn_remove_tree(g_work);
    return tc_summary("test_output_safety");
}
