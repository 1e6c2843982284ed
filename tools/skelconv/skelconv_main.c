/*
 * skelconv_main.c - the command line: it parses the arguments and hands
 * them to the library (skc_bake, skc_dump_*, skc_verify); nothing here
 * knows how a bake is done.
 *
 * Messages follow compilers: "skelconv: error: FILE: what is wrong" on
 * stderr. Exit status 0 is success, 1 a failed bake or dump, 2 bad usage.
 *
 * Options are described by one table (cli_options[]) and parsed into one
 * struct (skc_cli); a new option is one table row, one field and one use.
 * A mode (bake, dump, verify, ...) is one skc_mode, one check of the
 * options it takes (check_args) and one row of modes[] with its run
 * function.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_automap.h"
#include "skc_bake.h"
#include "skc_dump.h"
#include "skc_file.h"
#include "skc_memory.h"
#include "skc_pipeline.h"
#include "skc_up.h"
#include "skc_verify.h"
#include "skelpack.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

#define RATE_MAX 1000.0
#define TICKS_MAX 1.0e6
/* Each --anim adds a META entry; SKP_MAX_META (256) bounds them all. */
#define MAX_ANIM_FILES 64

typedef enum skc_mode {
    SKC_MODE_BAKE = 0,
    SKC_MODE_DUMP = 1,
    SKC_MODE_HELP = 2,
    SKC_MODE_VERSION = 3,
    SKC_MODE_VERIFY = 4,
    SKC_MODE_SUGGEST = 5
} skc_mode;

/* One --anim FILE and the --map after it (NULL: apply by joint name). */
typedef struct skc_cli_anim {
    const char *path;
    const char *map;
} skc_cli_anim;

/* Everything the command line said. Pointers point into argv. */
typedef struct skc_cli {
    skc_mode mode;
    const char *input;
    const char *output;
    const char *depfile; /* --depfile: NULL when not given */
    double rate;         /* 0: not given */
    const char *rate_text;
    double ticks_per_second; /* 0: not given */
    const char *ticks_text;
    int strict;
    int quiet;
    int verbose;
    int dump; /* --dump: input is the pack to describe */
    int json;
    const char *pose; /* CLIP@SECONDS as given */
    /* --anim FILE, in order, each with the --map that follows it (before
     * the next --anim). */
    skc_cli_anim anims[MAX_ANIM_FILES];
    size_t anim_count;
    const char *own_map; /* a --map before any --anim: the model's own clips */
    /* --verify (skc_verify.h): after the bake, or of PACK INPUT given as
     * two files without -o. */
    int verify;
    const char *second_input;                            /* skelconv --verify PACK INPUT: INPUT */
    skc_verify_limits tolerance_keys, tolerance_between; /* 0: default */
    int tolerance_given;
    double units_per_metre; /* 0: guessed from the height */
    double max_error;       /* --max-error: fraction of the height; 0: the default */
    const char *max_error_text;
    int lossless;
    int suggest;         /* --suggest-map MODEL MOTION: input and second_input */
    skc_axis up;         /* --up; SKC_AXIS_NONE: as the file says, else guessed */
    uint64_t max_memory; /* --max-memory; 0 with max_memory_given: no ceiling */
    int max_memory_given;
} skc_cli;

/* ---- messages ------------------------------------------------------------ */

static void print_message(const char *level, const char *file, const char *message)
{
    if (file && *file) {
        fprintf(stderr, "skelconv: %s: %s: %s\n", level, file, message);
    } else {
        fprintf(stderr, "skelconv: %s: %s\n", level, message);
    }
}

typedef struct skc_cli_log {
    int quiet;
    int verbose;
} skc_cli_log;

static void cli_log_fn(void *user, skc_level level, skc_msg id, const char *file,
                       const char *message)
{
    const skc_cli_log *cfg = user;
    const char *name = level == SKC_LEVEL_ERROR     ? "error"
                       : level == SKC_LEVEL_WARNING ? "warning"
                                                    : "note";
    if ((level == SKC_LEVEL_WARNING && cfg->quiet) || (level == SKC_LEVEL_INFO && !cfg->verbose)) {
        return;
    }
    if (cfg->verbose) {
        char tagged[1200];
        snprintf(tagged, sizeof(tagged), "%s [%d]", message, (int)id);
        print_message(name, file, tagged);
    } else {
        print_message(name, file, message);
    }
}

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
static int
usage_error(const char *fmt, ...)
{
    char message[512];
    va_list args;
    va_start(args, fmt);
    vsnprintf(message, sizeof(message), fmt, args);
    va_end(args);
    print_message("error", NULL, message);
    fprintf(stderr, "skelconv: try 'skelconv --help' for more information\n");
    return EXIT_USAGE;
}

static void print_usage(FILE *out)
{
    fprintf(out,
            "usage: skelconv INPUT [--map MAP.json] [--anim FILE [--map MAP.json]]...\n"
            "                -o OUTPUT.pack [options]\n"
            "       skelconv --verify PACK INPUT [--map MAP.json]\n"
            "                [--anim FILE [--map MAP.json]]... [verify options]\n"
            "       skelconv --dump [--json] [--pose CLIP@SECONDS] PACK\n"
            "       skelconv --suggest-map MODEL MOTION [-o MAP.json] [-v]\n"
            "       skelconv --help | --version\n"
            "\n"
            "Convert a rigged, skinned, animated character (.x, .fbx, .bvh or\n"
            "anything else assimp reads) into a skelconv pack, or describe a pack.\n"
            "\n"
            "Bake options:\n"
            "  -o, --output FILE          write the pack to FILE (required); the file\n"
            "                             is replaced only once the bake succeeded\n"
            "      --anim FILE            add the clips of motion file FILE (repeatable);\n"
            "                             its channels drive the joints of the same\n"
            "                             name, unmatched ones are reported\n"
            "      --map MAP.json         retarget map (docs/retarget-maps.md) for the\n"
            "                             --anim just before it; one map per --anim.\n"
            "                             Before any --anim, it sets speed, direction\n"
            "                             and loop of INPUT's own clips (no bones)\n"
            "      --rate HZ              resample every clip at HZ samples per second,\n"
            "                             0 < HZ <= 1000 (default: keep the source's\n"
            "                             key timing accuracy)\n"
            "      --ticks-per-second N   read INPUT's animation key times at N ticks\n"
            "                             per second, 0 < N <= 1000000 (default: the\n"
            "                             file's, or %g when it gives none); --anim\n"
            "                             files keep their own timing\n"
            "      --max-error F          the largest error a compressed clip may have,\n"
            "                             as a fraction of the skeleton's height\n"
            "                             (default 5.6e-5: 0.1 mm on a 1.8 m character,\n"
            "                             at virtual vertices height / 60 from each\n"
            "                             joint; tools/skelconv/README.md)\n"
            "      --lossless             keep every clip's float samples\n"
            "      --up AXIS              the model's up axis, one of +y -y +z -z +x -x,\n"
            "                             recorded in the pack's META (default: what\n"
            "                             the file or its format says, else guessed\n"
            "                             from the skeleton and the shape)\n"
            "      --max-memory SIZE      the most memory reading the files may take, as\n"
            "                             bytes or with K, M, G, T (powers of 1024), or\n"
            "                             'none' (default: 4G or half the machine's\n"
            "                             memory, whichever is smaller); a file whose\n"
            "                             header claims more than that is refused\n"
            "      --depfile FILE         also write FILE, a Make-syntax depfile naming\n"
            "                             every file the bake read (and the textures it\n"
            "                             looked for and did not find), for Make, Ninja\n"
            "                             and CMake's add_custom_command(DEPFILE)\n"
            "      --strict               treat warnings as errors\n"
            "  -q, --quiet                print errors only, no summary\n"
            "  -v, --verbose              also print notes, and message ids\n"
            "\n"
            "Dump options:\n"
            "      --dump PACK            describe PACK (the options below go before or\n"
            "                             after it): format version, sections,\n"
            "                             skeleton tree, meshes, materials, textures,\n"
            "                             clips and meta\n"
            "      --json                 print the description as one JSON document\n"
            "      --pose CLIP@SECONDS    print the model-space pose of CLIP at SECONDS\n"
            "                             as JSON (joint positions and rotations)\n"
            "\n"
            "Suggest a map (docs/retarget-maps.md, \"Suggested maps\"):\n"
            "      --suggest-map          write a retarget map for MOTION's motion on\n"
            "                             MODEL, found from both skeletons' names,\n"
            "                             topology and rest poses, to -o MAP.json (or\n"
            "                             standard output); -v also prints the two\n"
            "                             skeletons side by side with the pairs\n"
            "\n"
            "Verify options (docs/verify.md):\n"
            "      --verify               with -o: verify the pack after the bake;\n"
            "                             without: verify PACK against INPUT and the\n"
            "                             --map/--anim it was baked with. Samples every\n"
            "                             clip at the source's key times and between\n"
            "                             them and reports max / p99 errors of joint\n"
            "                             positions, rotations, virtual vertices 3 cm\n"
            "                             from each joint and skinned vertices; exit\n"
            "                             status 1 when one exceeds its tolerance\n"
            "      --json                 print the verification as one JSON document\n"
            "      --tolerance LIST       override tolerances: NAME=VALUE[,...], NAME one\n"
            "                             of position, vertex, skin (%% of the model's\n"
            "                             height), rotation (degrees), alone or as\n"
            "                             keys.NAME / between.NAME\n"
            "      --units-per-metre N    model units in a metre (default: guessed\n"
            "                             from the model's height)\n"
            "\n"
            "  -h, --help                 show this help and exit\n"
            "      --version              show the version and exit\n"
            "\n"
            "Exit status: 0 success, 1 the bake or dump failed, 2 bad usage.\n",
            SKC_DEFAULT_TICKS_PER_SECOND);
}

/* ---- parsing --------------------------------------------------------------- */

/* A whole-string, finite number in (min, max]. */
static int parse_number(const char *text, double min, double max, double *out)
{
    if (!text || !*text) {
        return -1;
    }
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v) || !(v > min) || v > max) {
        return -1;
    }
    *out = v;
    return 0;
}

typedef int (*cli_handler)(skc_cli *cli, const char *flag, const char *value);

typedef struct cli_option {
    const char *long_name;
    const char *short_name; /* NULL if none */
    int takes_value;        /* 0 no, 1 yes, 2 only as --name=value */
    cli_handler handler;
} cli_option;

static int opt_output(skc_cli *cli, const char *flag, const char *value)
{
    if (cli->output) {
        return usage_error("%s given twice", flag);
    }
    cli->output = value;
    return EXIT_OK;
}

static int opt_rate(skc_cli *cli, const char *flag, const char *value)
{
    if (parse_number(value, 0.0, RATE_MAX, &cli->rate) != 0) {
        return usage_error("%s: '%s' is not a number of samples per second in "
                           "(0, %g]",
                           flag, value, RATE_MAX);
    }
    cli->rate_text = value;
    return EXIT_OK;
}

static int opt_ticks(skc_cli *cli, const char *flag, const char *value)
{
    if (parse_number(value, 0.0, TICKS_MAX, &cli->ticks_per_second) != 0) {
        return usage_error("%s: '%s' is not a number of ticks per second in "
                           "(0, %g]",
                           flag, value, TICKS_MAX);
    }
    cli->ticks_text = value;
    return EXIT_OK;
}

static int opt_strict(skc_cli *cli, const char *flag, const char *value)
{
    (void)flag;
    (void)value;
    cli->strict = 1;
    return EXIT_OK;
}

static int opt_quiet(skc_cli *cli, const char *flag, const char *value)
{
    (void)flag;
    (void)value;
    cli->quiet = 1;
    return EXIT_OK;
}

static int opt_verbose(skc_cli *cli, const char *flag, const char *value)
{
    (void)flag;
    (void)value;
    cli->verbose = 1;
    return EXIT_OK;
}

static int opt_dump(skc_cli *cli, const char *flag, const char *value)
{
    if (cli->dump) {
        return usage_error("%s given twice", flag);
    }
    cli->dump = 1;
    /* --dump=PACK names the pack; --dump PACK and --dump --json PACK take
     * it as the input (any order, as compilers take their options). */
    if (value) {
        if (cli->input) {
            return usage_error("--dump takes one pack; '%s' is extra", value);
        }
        cli->input = value;
    }
    return EXIT_OK;
}

static int opt_depfile(skc_cli *cli, const char *flag, const char *value)
{
    if (cli->depfile) {
        return usage_error("%s given twice", flag);
    }
    if (!*value) {
        return usage_error("%s: the depfile path is empty", flag);
    }
    cli->depfile = value;
    return EXIT_OK;
}

static int opt_json(skc_cli *cli, const char *flag, const char *value)
{
    (void)flag;
    (void)value;
    cli->json = 1;
    return EXIT_OK;
}

static int opt_pose(skc_cli *cli, const char *flag, const char *value)
{
    if (cli->pose) {
        return usage_error("%s given twice", flag);
    }
    cli->pose = value;
    return EXIT_OK;
}

static int opt_anim(skc_cli *cli, const char *flag, const char *value)
{
    if (!*value) {
        return usage_error("%s: the motion file path is empty", flag);
    }
    if (cli->anim_count == MAX_ANIM_FILES) {
        return usage_error("%s: more than %d motion files", flag, MAX_ANIM_FILES);
    }
    cli->anims[cli->anim_count].path = value;
    cli->anims[cli->anim_count].map = NULL;
    cli->anim_count++;
    return EXIT_OK;
}

/* A map belongs to the --anim before it; before any --anim, to the model's
 * own clips. One map each: a map holds one set of bones. */
static int opt_map(skc_cli *cli, const char *flag, const char *value)
{
    if (!*value) {
        return usage_error("%s: the map path is empty", flag);
    }
    const char **slot = cli->anim_count ? &cli->anims[cli->anim_count - 1].map : &cli->own_map;
    if (*slot) {
        if (cli->anim_count) {
            return usage_error("%s given twice for --anim %s ('%s' and '%s'); "
                               "give the motion file again for a second map",
                               flag, cli->anims[cli->anim_count - 1].path, *slot, value);
        }
        return usage_error("%s given twice for the model's own clips ('%s' and '%s')", flag, *slot,
                           value);
    }
    *slot = value;
    return EXIT_OK;
}

static int opt_verify(skc_cli *cli, const char *flag, const char *value)
{
    (void)flag;
    (void)value;
    cli->verify = 1;
    return EXIT_OK;
}

static int opt_tolerance(skc_cli *cli, const char *flag, const char *value)
{
    char error[256];
    if (skc_verify_parse_tolerance(value, &cli->tolerance_keys, &cli->tolerance_between, error,
                                   sizeof(error)) != 0) {
        return usage_error("%s: %s", flag, error);
    }
    cli->tolerance_given = 1;
    return EXIT_OK;
}

static int opt_units(skc_cli *cli, const char *flag, const char *value)
{
    if (parse_number(value, 0.0, 1.0e9, &cli->units_per_metre) != 0) {
        return usage_error("%s: '%s' is not a number of model units per metre > 0", flag, value);
    }
    return EXIT_OK;
}

static int opt_max_error(skc_cli *cli, const char *flag, const char *value)
{
    if (parse_number(value, 0.0, 0.1, &cli->max_error) != 0) {
        return usage_error("%s: '%s' is not a fraction of the model's height in (0, 0.1]", flag,
                           value);
    }
    cli->max_error_text = value;
    return EXIT_OK;
}

static int opt_lossless(skc_cli *cli, const char *flag, const char *value)
{
    (void)flag;
    (void)value;
    cli->lossless = 1;
    return EXIT_OK;
}

static int opt_suggest(skc_cli *cli, const char *flag, const char *value)
{
    (void)flag;
    (void)value;
    cli->suggest = 1;
    return EXIT_OK;
}

static int opt_up(skc_cli *cli, const char *flag, const char *value)
{
    if (cli->up != SKC_AXIS_NONE) {
        return usage_error("%s given twice", flag);
    }
    if (skc_axis_parse(value, &cli->up) != 0) {
        return usage_error("%s: '%s' is not an axis; use one of +y -y +z -z +x -x", flag, value);
    }
    return EXIT_OK;
}

static int opt_max_memory(skc_cli *cli, const char *flag, const char *value)
{
    if (skc_memory_parse(value, &cli->max_memory) != 0) {
        return usage_error("%s: '%s' is not a size of at least 16M (a number with K, M, G or T, "
                           "or 'none')",
                           flag, value);
    }
    cli->max_memory_given = 1;
    return EXIT_OK;
}

static int opt_help(skc_cli *cli, const char *flag, const char *value)
{
    (void)flag;
    (void)value;
    cli->mode = SKC_MODE_HELP;
    return EXIT_OK;
}

static int opt_version(skc_cli *cli, const char *flag, const char *value)
{
    (void)flag;
    (void)value;
    if (cli->mode != SKC_MODE_HELP) {
        cli->mode = SKC_MODE_VERSION;
    }
    return EXIT_OK;
}

static const cli_option cli_options[] = {
    {"--output", "-o", 1, opt_output},
    {"--rate", NULL, 1, opt_rate},
    {"--ticks-per-second", NULL, 1, opt_ticks},
    {"--anim", NULL, 1, opt_anim},
    {"--map", NULL, 1, opt_map},
    {"--strict", NULL, 0, opt_strict},
    {"--quiet", "-q", 0, opt_quiet},
    {"--verbose", "-v", 0, opt_verbose},
    {"--dump", NULL, 2, opt_dump},
    {"--depfile", NULL, 1, opt_depfile},
    {"--json", NULL, 0, opt_json},
    {"--pose", NULL, 1, opt_pose},
    {"--verify", NULL, 0, opt_verify},
    {"--tolerance", NULL, 1, opt_tolerance},
    {"--units-per-metre", NULL, 1, opt_units},
    {"--max-error", NULL, 1, opt_max_error},
    {"--lossless", NULL, 0, opt_lossless},
    {"--suggest-map", NULL, 0, opt_suggest},
    {"--up", NULL, 1, opt_up},
    {"--max-memory", NULL, 1, opt_max_memory},
    {"--help", "-h", 0, opt_help},
    {"--version", NULL, 0, opt_version},
};

static int check_args(skc_cli *cli);

/* Fill cli from argv; returns EXIT_OK or EXIT_USAGE (already reported). */
static int parse_args(int argc, char **argv, skc_cli *cli)
{
    memset(cli, 0, sizeof(*cli));
    int options_done = 0;
    for (int i = 1; i < argc; ++i) {
        const char *arg = argv[i];
        if (options_done || arg[0] != '-' || arg[1] == '\0') {
            if (cli->input && cli->second_input) {
                return usage_error("more than one input file ('%s' and '%s')", cli->input, arg);
            }
            /* A second file is only right for --verify PACK INPUT (checked below). */
            *(cli->input ? &cli->second_input : &cli->input) = arg;
            continue;
        }
        if (strcmp(arg, "--") == 0) {
            options_done = 1;
            continue;
        }
        /* --name=value is accepted for long options. */
        const char *eq = strncmp(arg, "--", 2) == 0 ? strchr(arg, '=') : NULL;
        size_t name_len = eq ? (size_t)(eq - arg) : strlen(arg);
        const cli_option *opt = NULL;
        for (size_t k = 0; k < sizeof(cli_options) / sizeof(cli_options[0]); ++k) {
            const cli_option *o = &cli_options[k];
            if ((strlen(o->long_name) == name_len && strncmp(o->long_name, arg, name_len) == 0) ||
                (!eq && o->short_name && strcmp(o->short_name, arg) == 0)) {
                opt = o;
                break;
            }
        }
        if (!opt) {
            return usage_error("unknown option '%.*s'", (int)name_len, arg);
        }
        const char *value = NULL;
        if (opt->takes_value == 2) {
            value = eq ? eq + 1 : NULL;
        } else if (opt->takes_value) {
            if (eq) {
                value = eq + 1;
            } else if (i + 1 < argc) {
                value = argv[++i];
            } else {
                return usage_error("%s needs an argument", opt->long_name);
            }
        } else if (eq) {
            return usage_error("%s takes no argument", opt->long_name);
        }
        int rc = opt->handler(cli, opt->long_name, value);
        if (rc != EXIT_OK) {
            return rc;
        }
    }

    if (cli->mode == SKC_MODE_HELP || cli->mode == SKC_MODE_VERSION) {
        return EXIT_OK;
    }
    return check_args(cli);
}

/* Which mode the options ask for, and whether they belong to it. */
static int check_args(skc_cli *cli)
{
    if (cli->dump) {
        cli->mode = SKC_MODE_DUMP;
        if (!cli->input) {
            return usage_error("--dump needs a pack: skelconv --dump PACK [--json] "
                               "[--pose CLIP@SECONDS]");
        }
        if (cli->second_input) {
            return usage_error("--dump takes one pack; '%s' is extra", cli->second_input);
        }
        if (cli->verify) {
            return usage_error("--dump and --verify cannot be combined");
        }
        if (cli->output || cli->rate_text || cli->ticks_text || cli->strict || cli->anim_count ||
            cli->own_map || cli->up || cli->depfile) {
            return usage_error("--dump cannot be combined with bake options (-o, --anim, --map, "
                               "--rate, --ticks-per-second, --up, --depfile, --strict)");
        }
        return EXIT_OK;
    }
    if (cli->suggest) {
        cli->mode = SKC_MODE_SUGGEST;
        if (!cli->input || !cli->second_input) {
            return usage_error("--suggest-map needs two files: skelconv --suggest-map MODEL "
                               "MOTION [-o MAP.json]");
        }
        if (cli->verify || cli->json || cli->pose || cli->rate_text || cli->anim_count ||
            cli->own_map || cli->tolerance_given || cli->units_per_metre > 0.0 ||
            cli->max_error_text || cli->lossless || cli->up || cli->depfile) {
            return usage_error("--suggest-map takes only -o, --ticks-per-second, --max-memory, "
                               "--strict, --quiet and --verbose");
        }
        if (cli->output && !*cli->output) {
            return usage_error("-o: the output path is empty");
        }
        return EXIT_OK;
    }
    if ((cli->json && !cli->verify) || cli->pose) {
        return usage_error("%s needs --dump PACK%s", cli->json ? "--json" : "--pose",
                           cli->json ? " or --verify" : "");
    }
    if (!cli->verify && (cli->tolerance_given || cli->units_per_metre > 0.0)) {
        return usage_error("%s needs --verify",
                           cli->tolerance_given ? "--tolerance" : "--units-per-metre");
    }
    if (cli->second_input && (!cli->verify || cli->output)) {
        return usage_error("more than one input file ('%s' and '%s')", cli->input,
                           cli->second_input);
    }
    if (cli->verify && !cli->output) {
        if (!cli->second_input) {
            return usage_error("--verify without -o checks an existing pack: skelconv --verify "
                               "PACK INPUT [--map MAP.json] [--anim FILE [--map MAP.json]]...");
        }
        if (cli->rate_text || cli->depfile || cli->up) {
            return usage_error("%s is a bake option; --verify PACK INPUT checks a pack baked "
                               "before",
                               cli->rate_text ? "--rate"
                               : cli->depfile ? "--depfile"
                                              : "--up");
        }
        cli->mode = SKC_MODE_VERIFY;
        return EXIT_OK;
    }
    if (!cli->input) {
        return usage_error("no input file");
    }
    if (!cli->output) {
        return usage_error("no output file; use -o OUTPUT.pack");
    }
    if (!*cli->output) {
        return usage_error("-o: the output path is empty");
    }
    return EXIT_OK;
}

/* ---- bake ------------------------------------------------------------------- */

/* The memory ceiling in force for imports (skc_memory.h), 0 for none. */
static uint64_t memory_ceiling(const skc_cli *cli)
{
    return cli->max_memory_given ? cli->max_memory : skc_memory_default_ceiling();
}

static int run_verify(const skc_cli *cli, skc_logger *log);

/* skc_bake with the command line's settings; then the summary, and --verify. */
static int run_bake(const skc_cli *cli, skc_logger *log)
{
    skc_bake_anim anims[MAX_ANIM_FILES];
    for (size_t i = 0; i < cli->anim_count; ++i) {
        anims[i].path = cli->anims[i].path;
        anims[i].map = cli->anims[i].map;
    }
    skc_bake_result result;
    memset(&result, 0, sizeof(result));
    skc_bake_desc desc;
    memset(&desc, 0, sizeof(desc));
    desc.input = cli->input;
    desc.output = cli->output;
    desc.own_map = cli->own_map;
    desc.anims = anims;
    desc.anim_count = cli->anim_count;
    desc.rate = cli->rate;
    desc.ticks_per_second = cli->ticks_per_second;
    desc.up = cli->up;
    desc.max_memory = memory_ceiling(cli);
    desc.depfile = cli->depfile;
    desc.max_error = cli->max_error;
    desc.lossless = cli->lossless;
    desc.result = &result;
    const int baked = skc_bake(&desc, log);
    for (size_t m = 0; !cli->quiet && m < result.motion_count; ++m) {
        const skc_bake_motion *mo = &result.motions[m];
        if (!mo->map) {
            printf("skelconv: %s: %zu of %zu animated joints match the model by name\n", mo->path,
                   mo->matched, mo->total);
        }
        for (size_t c = 0; c < mo->clip_count; ++c) {
            printf("skelconv: %s: clip \"%s\"%s%s\n", mo->path,
                   result.clip_names[mo->first_clip + c], mo->map ? " through " : "",
                   mo->map ? mo->map : "");
        }
    }
    if (baked == 0 && !cli->quiet) {
        printf("skelconv: wrote %s: %zu joint%s, %zu mesh%s, %zu texture%s, %zu clip%s, "
               "%llu byte%s\n",
               cli->output, result.joint_count, result.joint_count == 1 ? "" : "s",
               result.mesh_count, result.mesh_count == 1 ? "" : "es", result.texture_count,
               result.texture_count == 1 ? "" : "s", result.clip_count,
               result.clip_count == 1 ? "" : "s", (unsigned long long)result.bytes,
               result.bytes == 1 ? "" : "s");
    }
    skc_bake_result_free(&result);
    if (baked != 0) {
        return EXIT_FAIL;
    }
    return cli->verify ? run_verify(cli, log) : EXIT_OK;
}

/* ---- suggest a map ------------------------------------------------------------ */

/* Import MODEL and MOTION, suggest a map (skc_automap.h), check that it
 * reads back, and write it to -o or standard output. */
static int run_suggest(const skc_cli *cli, skc_logger *log)
{
    const char *files[2] = {cli->input, cli->second_input};
    /* Before anything is read: a wrong -o must not wait for the imports. */
    if (cli->output && skc_file_check(cli->output, "-o", "MAP.json", log) != 0) {
        return EXIT_FAIL;
    }
    for (int k = 0; cli->output && k < 2; ++k) {
        if (skc_file_same(files[k], cli->output)) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, cli->output,
                    "is an input file; refusing to overwrite it");
            return EXIT_FAIL;
        }
    }
    skc_model models[2];
    memset(models, 0, sizeof(models));
    skc_automap map;
    memset(&map, 0, sizeof(map));
    char *text = NULL;
    size_t size = 0;
    int rc = EXIT_FAIL;
    for (int k = 0; k < 2; ++k) {
        skc_import_desc desc;
        memset(&desc, 0, sizeof(desc));
        desc.ticks_per_second = k == 0 ? cli->ticks_per_second : 0.0;
        desc.max_memory = memory_ceiling(cli);
        if (skc_import_file(files[k], &desc, &models[k], log) != 0 || log->error_count) {
            goto done;
        }
    }
    skc_automap_desc desc = {files[0], files[1]};
    if (skc_automap_suggest(&models[0], &models[1], &desc, &map, log) != 0 || log->error_count) {
        goto done;
    }
    if (skc_automap_write(&map, &text, &size) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, files[0], "out of memory");
        goto done;
    }
    if (skc_automap_check(&map, text, size, log) != 0) {
        goto done;
    }
    if (cli->verbose) {
        skc_automap_report(&map, cli->output ? stdout : stderr);
    }
    if (cli->output) {
        if (skc_file_write_atomic(cli->output, text, size, log) != 0) {
            goto done;
        }
        if (!cli->quiet) {
            printf("skelconv: wrote %s: %zu bone pair%s, %zu left out\n", cli->output,
                   map.pair_count, map.pair_count == 1 ? "" : "s", map.left_out_count);
        }
    } else if (fwrite(text, 1, size, stdout) != size) {
        print_message("error", NULL, "cannot write to standard output");
        goto done;
    }
    rc = EXIT_OK;

done:
    free(text);
    skc_automap_free(&map);
    skc_model_free(&models[0]);
    skc_model_free(&models[1]);
    return rc;
}

/* ---- dump ------------------------------------------------------------------- */

static int run_dump(const skc_cli *cli, skc_logger *log)
{
    if (!cli->pose) {
        return skc_dump_pack(cli->input, stdout, cli->json, log) == 0 ? EXIT_OK : EXIT_FAIL;
    }
    /* The last '@' splits, so clip names may contain '@'. */
    const char *at = strrchr(cli->pose, '@');
    double seconds = 0.0;
    if (!at || at == cli->pose) {
        return usage_error("--pose: '%s' is not CLIP@SECONDS", cli->pose);
    }
    if (parse_number(at + 1, -1.0e9, 1.0e9, &seconds) != 0) {
        return usage_error("--pose: '%s' is not a number of seconds", at + 1);
    }
    size_t name_len = (size_t)(at - cli->pose);
    char *clip = malloc(name_len + 1);
    if (!clip) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, cli->input, "out of memory");
        return EXIT_FAIL;
    }
    memcpy(clip, cli->pose, name_len);
    clip[name_len] = '\0';
    int rc = skc_dump_pose(cli->input, clip, seconds, stdout, log);
    free(clip);
    return rc == 0 ? EXIT_OK : EXIT_FAIL;
}

/* ---- verify ----------------------------------------------------------------- */

/* Check pack against the command line's sources (skc_verify.h); a
 * tolerance exceeded is exit status 1. */
static int verify(const skc_cli *cli, const char *pack, const char *model, skc_logger *log)
{
    /* (skelconv --verify PACK INPUT, or after a bake: OUTPUT INPUT) */
    skc_verify_anim anims[MAX_ANIM_FILES];
    for (size_t i = 0; i < cli->anim_count; ++i) {
        anims[i].path = cli->anims[i].path;
        anims[i].map = cli->anims[i].map;
    }
    skc_verify_desc desc;
    memset(&desc, 0, sizeof(desc));
    desc.pack = pack;
    desc.model = model;
    desc.own_map = cli->own_map;
    desc.anims = anims;
    desc.anim_count = cli->anim_count;
    desc.ticks_per_second = cli->ticks_per_second;
    desc.units_per_metre = cli->units_per_metre;
    desc.keys = cli->tolerance_keys;
    desc.between = cli->tolerance_between;
    skc_verify_report report;
    if (skc_verify(&desc, &report, log) != 0 || log->error_count) {
        skc_verify_report_free(&report);
        return EXIT_FAIL;
    }
    skc_verify_print(&report, stdout, cli->json);
    const int pass = report.pass;
    if (!pass) {
        int tolerance = 0, travel = 0;
        for (size_t i = 0; i < report.clip_count; ++i) {
            tolerance |= !report.clips[i].within_tolerance;
            travel |= report.clips[i].travel_meta_mismatch;
        }
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_VERIFY_FAILED, pack,
                "verification failed: %s%s%s%s%s",
                tolerance ? "an error exceeds its tolerance" : "",
                tolerance && (travel || report.unverified_count) ? "; " : "",
                travel ? "the travel in the pack's META is not the --map's (see the warnings)" : "",
                travel && report.unverified_count ? "; " : "",
                report.unverified_count ? "clips without a source (see the warnings)" : "");
    }
    skc_verify_report_free(&report);
    return pass ? EXIT_OK : EXIT_FAIL;
}

/* skelconv --verify PACK INPUT [--map ...] [--anim ...]. */
static int run_verify(const skc_cli *cli, skc_logger *log)
{
    return cli->mode == SKC_MODE_VERIFY ? verify(cli, cli->input, cli->second_input, log)
                                        : verify(cli, cli->output, cli->input, log);
}

/* What each mode runs; help and version need no logger and run first. */
typedef int (*mode_fn)(const skc_cli *cli, skc_logger *log);
static const struct {
    skc_mode mode;
    mode_fn run;
} modes[] = {
    {SKC_MODE_BAKE, run_bake},
    {SKC_MODE_DUMP, run_dump},
    {SKC_MODE_VERIFY, run_verify},
    {SKC_MODE_SUGGEST, run_suggest},
};

int main(int argc, char **argv)
{
    skc_cli cli;
    int rc = parse_args(argc, argv, &cli);
    if (rc != EXIT_OK) {
        return rc;
    }
    if (cli.mode == SKC_MODE_HELP) {
        print_usage(stdout);
        return EXIT_OK;
    }
    if (cli.mode == SKC_MODE_VERSION) {
        printf("skelconv %s (pack format %d.%d)\n", SKC_VERSION, SKP_VERSION_MAJOR,
               SKP_VERSION_MINOR);
        return EXIT_OK;
    }

    skc_cli_log log_cfg = {cli.quiet, cli.verbose};
    skc_logger log;
    memset(&log, 0, sizeof(log));
    log.fn = cli_log_fn;
    log.user = &log_cfg;
    log.strict = cli.strict;

    /* Before any file is read: a file whose header claims more than it
     * holds must not take the machine (skc_memory.h). */
    char ceiling_error[256];
    if (skc_memory_set_ceiling(memory_ceiling(&cli), ceiling_error, sizeof(ceiling_error)) != 0) {
        skc_log(&log, SKC_LEVEL_WARNING, SKC_MSG_USAGE, NULL, "--max-memory: %s; going on without",
                ceiling_error);
    }

    rc = EXIT_USAGE;
    for (size_t i = 0; i < sizeof(modes) / sizeof(modes[0]); ++i) {
        if (modes[i].mode == cli.mode) {
            rc = modes[i].run(&cli, &log);
        }
    }
    if (fflush(stdout) != 0 && rc == EXIT_OK) {
        print_message("error", NULL, "cannot write to standard output");
        rc = EXIT_FAIL;
    }
    return rc;
}
