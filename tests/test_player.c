/*
 * test_player.c - the player, headless, on the project's sample character.
 *
 * Bakes the sample (and its motion-only walk, when given) with skelconv,
 * then checks the player's screenshots against each other and against the
 * runtime's own view of the pack:
 *   - the character covers a plausible share of the image (versus a
 *     floor-only render from the same camera);
 *   - frames at different times differ;
 *   - CPU skinning (skr_skin_job) and GPU skinning give the same picture;
 *   - textured materials show their texture's colours;
 *   - the shadow darkens floor pixels, each only once (stencil), and only
 *     when on;
 *   - joints the mesh is skinned to project (--print-joints) onto the
 *     character's silhouette, and their printed world positions keep the
 *     distances the runtime's model job gives;
 *   - root motion (or --speed for clips in place) moves the character by
 *     the distance the runtime's root-motion API gives;
 *   - skeleton overlay, wireframe, contact sheet and smoke mode work;
 *   - a motion-only pack draws as bones.
 *
 * usage: test_player PLAYER SKELCONV WORKDIR SAMPLE.x [SAMPLE_WALK.bvh]
 * (run under xvfb-run; SKIPs without a display or without skelconv)
 */
#include "test_player_common.h"

#include "skr_pose.h"

typedef struct joint_line {
    float world[3];
    float pixel[2];
    int valid;
} joint_line;

/* Parse --print-joints output into joints[count]; returns lines parsed. */
static uint32_t parse_joints(const char *out, joint_line *joints, uint32_t count)
{
    uint32_t parsed = 0;
    for (const char *line = out; line && *line;
         line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
        unsigned j = 0;
        char name[256];
        float w[3], p[2];
        if (sscanf(line, "joint %u %255s world %f %f %f pixel %f %f", &j, name, &w[0], &w[1], &w[2],
                   &p[0], &p[1]) == 7 &&
            j < count) {
            memcpy(joints[j].world, w, sizeof(w));
            memcpy(joints[j].pixel, p, sizeof(p));
            joints[j].valid = 1;
            ++parsed;
        }
    }
    return parsed;
}

static double dist3(const float a[3], const float b[3])
{
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Model-space up as the player guesses it: Z when the bounds are much
 * deeper in Z than tall in Y. */
static int pack_z_up(const skr_pack *pack)
{
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t m = 0; m < pack->mesh_count; ++m)
        for (int i = 0; i < 3; ++i) {
            lo[i] = fminf(lo[i], pack->meshes[m].bounds_min[i]);
            hi[i] = fmaxf(hi[i], pack->meshes[m].bounds_max[i]);
        }
    return (hi[2] - lo[2]) > 1.5f * (hi[1] - lo[1]);
}

static float pack_height(const skr_pack *pack)
{
    const int up = pack_z_up(pack) ? 2 : 1;
    float lo = INFINITY, hi = -INFINITY;
    for (uint32_t m = 0; m < pack->mesh_count; ++m) {
        lo = fminf(lo, pack->meshes[m].bounds_min[up]);
        hi = fmaxf(hi, pack->meshes[m].bounds_max[up]);
    }
    return hi - lo;
}

/* Travel over exactly one cycle: the pose repeats, so the root joint's
 * world displacement is the character's own movement: the clip's root
 * motion (runtime API) when it travels, else --speed 0.9 m/s against the
 * player's assumed 1.8 m height. height 0 (motion-only packs, whose height
 * the player takes from joints) checks travelling clips only. */
static void check_travel(const tp_context *ctx, const skr_pack *pack, const char *pack_path,
                         float height)
{
    const float up_y[3] = {0, 1, 0}, up_z[3] = {0, 0, 1};
    const float *up = pack_z_up(pack) ? up_z : up_y;
    skr_transform *bind = calloc(pack->joint_count, sizeof(skr_transform));
    float *bind_model = calloc((size_t)pack->joint_count * 16, sizeof(float));
    skr_pack_bind_pose(pack, bind, pack->joint_count);
    const skr_model_job bj = {.pack = pack,
                              .local = bind,
                              .local_count = pack->joint_count,
                              .output = bind_model,
                              .output_count = pack->joint_count};
    skr_model_job_run(&bj);
    for (uint32_t c = 0; c < pack->clip_count && c < 4; ++c) {
        const skr_clip *cl = &pack->clips[c];
        if (cl->root_joint == SKP_NONE || !(cl->duration > 0.0f))
            continue;
        /* Root motion lives in the root's parent space; the bind pose of
         * the parent takes it to model space. */
        float d[3], m[3];
        if (skr_root_motion_delta(pack, cl, 0.0f, cl->duration, SKR_WRAP_LOOP, d) != SKR_OK)
            continue;
        const int32_t parent = pack->joints[cl->root_joint].parent;
        if (parent >= 0) {
            const float *pm = bind_model + 16 * (size_t)parent;
            for (int i = 0; i < 3; ++i)
                m[i] = pm[i] * d[0] + pm[4 + i] * d[1] + pm[8 + i] * d[2];
        } else {
            memcpy(m, d, sizeof(m));
        }
        const float along = m[0] * up[0] + m[1] * up[1] + m[2] * up[2];
        for (int i = 0; i < 3; ++i)
            m[i] -= along * up[i];
        const double travel = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
        const int travels = height > 0.0f ? travel > 0.1 * height : travel > 0.0;
        if (!travels && height <= 0.0f)
            continue;
        /* In place: --speed 0.9 m/s against the assumed 1.8 m height. */
        const double expect = travels ? travel : 0.5 * height * cl->duration;
        char index[16], dur[32];
        snprintf(index, sizeof(index), "%u", c);
        snprintf(dur, sizeof(dur), "%.6f", cl->duration);
        const char *a0[] = {"--clip",  index, "--time",         "0",
                            "--speed", "0.9", "--print-joints", NULL};
        const char *a1[] = {"--clip",  index, "--time",         dur,
                            "--speed", "0.9", "--print-joints", NULL};
        spawn_result r0, r1;
        char *shot = tp_path(ctx->work, "travel.png");
        const int s0 = tp_shot(ctx, pack_path, shot, a0, &r0);
        const int s1 = tp_shot(ctx, pack_path, shot, a1, &r1);
        joint_line *j0 = calloc(pack->joint_count, sizeof(joint_line));
        joint_line *j1 = calloc(pack->joint_count, sizeof(joint_line));
        parse_joints(r0.out, j0, pack->joint_count);
        parse_joints(r1.out, j1, pack->joint_count);
        const uint32_t root = cl->root_joint;
        const double dx = j1[root].world[0] - j0[root].world[0];
        const double dz = j1[root].world[2] - j0[root].world[2];
        const double moved = sqrt(dx * dx + dz * dz);
        TP_CHECK(s0 == 0 && s1 == 0 && j0[root].valid && j1[root].valid &&
                     (fabs(moved - expect) < 0.02 * expect + 1e-4),
                 "clip %u '%s' (%s) moves the character %.4g over one cycle; expected %.4g", c,
                 cl->name, travels ? "root motion" : "in place, --speed 0.9", moved, expect);
        free(j0);
        free(j1);
        free(shot);
        spawn_result_free(&r0);
        spawn_result_free(&r1);
    }
    free(bind);
    free(bind_model);
}

static void check_character(const tp_context *ctx, const char *pack_path)
{
    skr_pack *pack = NULL;
    const skr_result lr = skr_pack_load_file(pack_path, NULL, &pack);
    TP_CHECK(lr == SKR_OK, "sample pack loads (%s)", skr_result_str(lr));
    if (!pack)
        return;
    TP_CHECK(pack->mesh_count > 0 && pack->joint_count > 0 && pack->clip_count > 0,
             "sample has meshes (%u), joints (%u) and clips (%u)", pack->mesh_count,
             pack->joint_count, pack->clip_count);
    if (pack->clip_count == 0 || pack->mesh_count == 0) {
        skr_pack_free(pack);
        return;
    }
    const skr_clip *clip = &pack->clips[0];
    const float height = pack_height(pack);
    char t1[32], t2[32];
    snprintf(t1, sizeof(t1), "%.4f", 0.25 * clip->duration);
    snprintf(t2, sizeof(t2), "%.4f", 0.75 * clip->duration);

    char *base = tp_path(ctx->work, "base.png");
    char *empty = tp_path(ctx->work, "empty.png");
    char *later = tp_path(ctx->work, "later.png");
    char *cpu = tp_path(ctx->work, "cpu.png");
    char *noshadow = tp_path(ctx->work, "noshadow.png");
    char *skeleton = tp_path(ctx->work, "skeleton.png");
    char *wire = tp_path(ctx->work, "wire.png");

    spawn_result joints_out;
    const char *a_base[] = {"--clip", "0", "--time", t1, "--print-joints", NULL};
    const char *a_empty[] = {"--clip", "0", "--time", t1, "--no-model", NULL};
    const char *a_later[] = {"--clip", "0", "--time", t2, NULL};
    const char *a_cpu[] = {"--clip", "0", "--time", t1, "--cpu-skinning", NULL};
    const char *a_noshadow[] = {"--clip", "0", "--time", t1, "--no-shadow", NULL};
    const char *a_skeleton[] = {"--clip", "0", "--time", t1, "--skeleton", NULL};
    const char *a_wire[] = {"--clip", "0", "--time", t1, "--wireframe", NULL};
    int ok = tp_shot(ctx, pack_path, base, a_base, &joints_out) == 0;
    TP_CHECK(ok && joints_out.err[0] == '\0', "screenshot at %s s, nothing on stderr", t1);
    ok &= tp_shot(ctx, pack_path, empty, a_empty, NULL) == 0;
    ok &= tp_shot(ctx, pack_path, later, a_later, NULL) == 0;
    ok &= tp_shot(ctx, pack_path, cpu, a_cpu, NULL) == 0;
    ok &= tp_shot(ctx, pack_path, noshadow, a_noshadow, NULL) == 0;
    ok &= tp_shot(ctx, pack_path, skeleton, a_skeleton, NULL) == 0;
    ok &= tp_shot(ctx, pack_path, wire, a_wire, NULL) == 0;
    TP_CHECK(ok, "floor-only, later, CPU-skinned, shadowless, skeleton, wireframe renders");

    tp_image im = tp_load(base), em = tp_load(empty), lt = tp_load(later), cp = tp_load(cpu),
             ns = tp_load(noshadow), sk = tp_load(skeleton), wf = tp_load(wire);
    const int sized = tp_same_size(&im, &em) && tp_same_size(&im, &lt) && tp_same_size(&im, &cp) &&
                      tp_same_size(&im, &ns) && tp_same_size(&im, &sk) && tp_same_size(&im, &wf);
    TP_CHECK(sized && im.w == 640 && im.h == 480, "images are 640x480 PNGs");
    if (sized) {
        const size_t n = (size_t)im.w * im.h;
        unsigned char *mask = malloc(n), *core = malloc(n);

        const size_t covered = tp_diff_mask(&ns, &em, 24, mask);
        const double share = (double)covered / (double)n;
        TP_CHECK(share > 0.03 && share < 0.6, "character covers %.1f%% of the image (3..60%%)",
                 100.0 * share);

        const size_t moved = tp_diff_mask(&im, &lt, 24, NULL);
        TP_CHECK(moved > n / 200, "frames at %s s and %s s differ in %zu pixels", t1, t2, moved);

        size_t big = 0;
        double sum = 0.0;
        for (size_t i = 0; i < n; ++i) {
            const int d = tp_pixel_diff(&im, &cp, i);
            sum += d;
            big += d > 40;
        }
        TP_CHECK(big <= n / 2000 && sum / (double)n < 0.5,
                 "CPU and GPU skinning agree: %zu pixels off by > 40, mean difference %.3f", big,
                 sum / (double)n);

        /* Texture colours on the character's interior pixels. */
        int textured = 0;
        for (uint32_t m = 0; m < pack->mesh_count; ++m) {
            const uint32_t mat = pack->meshes[m].material;
            textured |=
                mat < pack->material_count && pack->materials[mat].texture < pack->texture_count;
        }
        tp_erode(mask, core, im.w, im.h);
        if (textured) {
            tp_palette pal;
            memset(&pal, 0, sizeof(pal));
            tp_palette_add_textures(&pal, pack);
            size_t judged = 0, distinct = 0;
            const double in = tp_palette_share(&pal, &ns, core, &judged, &distinct);
            const double fill = tp_palette_fill(&pal);
            TP_CHECK(judged > 300 && in > 0.9 && distinct >= 4 && fill < 0.5,
                     "%.1f%% of %zu character pixels have colours of the texture (which "
                     "spans %.0f%% of all hues), %zu distinct (want > 90%%, >= 4)",
                     100.0 * in, judged, 100.0 * fill, distinct);
            size_t main_count = 0, shown = 0;
            tp_main_colours(pack, &ns, core, &main_count, &shown);
            TP_CHECK(main_count >= 2 && shown + 1 >= main_count,
                     "%zu of the texture's %zu main colours show on the character", shown,
                     main_count);
        } else {
            printf("note: sample has no textured material; texture colours not checked\n");
        }

        /* Shadow: outside the character, shadow-on pixels that differ from
         * shadow-off ones are darker, by one shadow's worth (0.55) at most
         * once. Antialiased edges lie between 0.55 and 1. */
        size_t darker = 0, lighter = 0, doubled = 0;
        for (size_t i = 0; i < n; ++i) {
            if (mask[i] || tp_pixel_diff(&im, &ns, i) <= 8)
                continue;
            const double on = im.rgb[3 * i] + im.rgb[3 * i + 1] + im.rgb[3 * i + 2];
            const double off = ns.rgb[3 * i] + ns.rgb[3 * i + 1] + ns.rgb[3 * i + 2];
            if (on < off)
                ++darker;
            else
                ++lighter;
            doubled += on < 0.45 * off;
        }
        TP_CHECK(darker > n / 500 && lighter == 0,
                 "shadow darkens %zu floor pixels and lightens %zu", darker, lighter);
        TP_CHECK(doubled == 0, "no floor pixel is darkened twice (%zu below 45%%)", doubled);
        const size_t off_vs_floor = tp_diff_mask(&ns, &em, 8, NULL);
        const size_t on_vs_floor = tp_diff_mask(&im, &em, 8, NULL);
        TP_CHECK(on_vs_floor > off_vs_floor + darker / 2,
                 "with the shadow off fewer pixels leave the floor colour (%zu vs %zu)",
                 off_vs_floor, on_vs_floor);

        /* Joints the skin follows project onto the silhouette. */
        joint_line *jl = calloc(pack->joint_count, sizeof(joint_line));
        uint32_t *influence = calloc(pack->joint_count, sizeof(uint32_t));
        const uint32_t parsed = parse_joints(joints_out.out, jl, pack->joint_count);
        TP_CHECK(parsed == pack->joint_count, "--print-joints lists %u of %u joints", parsed,
                 pack->joint_count);
        for (uint32_t m = 0; m < pack->mesh_count; ++m) {
            const skr_mesh *mesh = &pack->meshes[m];
            for (uint32_t v = 0; v < mesh->vertex_count; ++v)
                for (int k = 0; k < 4; ++k)
                    if (mesh->weights[4 * v + k] > 0.25f)
                        ++influence[mesh->joints[4 * v + k]];
        }
        uint32_t tested = 0, inside = 0;
        for (uint32_t j = 0; j < pack->joint_count; ++j) {
            if (!jl[j].valid || influence[j] < 8)
                continue;
            ++tested;
            const int px = (int)floorf(jl[j].pixel[0]), py = (int)floorf(jl[j].pixel[1]);
            int hit = 0;
            for (int dy = -2; dy <= 2 && !hit; ++dy)
                for (int dx = -2; dx <= 2 && !hit; ++dx) {
                    const int x = px + dx, y = py + dy;
                    hit = x >= 0 && y >= 0 && x < im.w && y < im.h && mask[(size_t)y * im.w + x];
                }
            inside += (uint32_t)hit;
            if (!hit)
                printf("  joint %u '%s' at pixel %.1f %.1f is off the silhouette\n", j,
                       pack->joints[j].name, jl[j].pixel[0], jl[j].pixel[1]);
        }
        TP_CHECK(tested >= 2 && inside >= tested * 9 / 10,
                 "%u of %u skinning joints project onto the character's silhouette", inside,
                 tested);

        /* The printed pose is the runtime's pose: same joint distances. */
        skr_transform *local = calloc(pack->joint_count, sizeof(skr_transform));
        float *model = calloc((size_t)pack->joint_count * 16, sizeof(float));
        const skr_sample_job sj = {.pack = pack,
                                   .clip = clip,
                                   .time = (float)atof(t1),
                                   .wrap = SKR_WRAP_LOOP,
                                   .output = local,
                                   .output_count = pack->joint_count};
        const skr_model_job mj = {.pack = pack,
                                  .local = local,
                                  .local_count = pack->joint_count,
                                  .output = model,
                                  .output_count = pack->joint_count};
        double worst = 0.0;
        if (skr_sample_job_run(&sj) == SKR_OK && skr_model_job_run(&mj) == SKR_OK) {
            for (uint32_t a = 0; a < pack->joint_count; ++a) {
                const uint32_t b = (a * 7 + 3) % pack->joint_count;
                if (!jl[a].valid || !jl[b].valid)
                    continue;
                const double dw = dist3(jl[a].world, jl[b].world);
                const double dm = dist3(model + 16 * (size_t)a + 12, model + 16 * (size_t)b + 12);
                if (fabs(dw - dm) > worst)
                    worst = fabs(dw - dm);
            }
        }
        TP_CHECK(worst < 1e-3 * height,
                 "printed joint positions keep the runtime pose's distances (worst %.3g)", worst);
        free(local);
        free(model);
        free(jl);
        free(influence);

        const size_t overlay = tp_diff_mask(&sk, &im, 40, NULL);
        size_t yellow = 0;
        for (size_t i = 0; i < n; ++i) {
            const unsigned char *p = sk.rgb + 3 * i;
            yellow += p[0] > 200 && p[1] > 170 && p[2] < 90;
        }
        TP_CHECK(overlay > 100 && yellow > 50,
                 "--skeleton draws bone lines (%zu pixels changed, %zu yellow)", overlay, yellow);
        const size_t wired = tp_diff_mask(&wf, &im, 40, NULL);
        TP_CHECK(wired > covered / 10, "--wireframe changes %zu pixels", wired);
        free(mask);
        free(core);
    }
    tp_free(&im);
    tp_free(&em);
    tp_free(&lt);
    tp_free(&cp);
    tp_free(&ns);
    tp_free(&sk);
    tp_free(&wf);
    spawn_result_free(&joints_out);

    check_travel(ctx, pack, pack_path, height);

    /* Contact sheet: a 2x2 grid of 160x120 cells that are not all alike. */
    char *sheet = tp_path(ctx->work, "sheet.png");
    const char *a_sheet[] = {ctx->player, pack_path, "--contact-sheet", sheet, "--frames",
                             "4",         "--size",  "160x120",         NULL};
    spawn_result rs = tp_run(a_sheet);
    tp_image sh = tp_load(sheet);
    TP_CHECK(rs.status == 0 && sh.rgb && sh.w == 320 && sh.h == 240,
             "--contact-sheet --frames 4 --size 160x120 writes a 320x240 grid");
    if (sh.rgb && sh.w == 320 && sh.h == 240) {
        size_t differ = 0;
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 160; ++x) {
                const unsigned char *a = sh.rgb + 3 * ((size_t)y * 320 + x);
                const unsigned char *b = sh.rgb + 3 * ((size_t)(y + 120) * 320 + x + 160);
                differ += abs(a[0] - b[0]) + abs(a[1] - b[1]) + abs(a[2] - b[2]) > 40;
            }
        TP_CHECK(differ > 50, "first and last cells differ in %zu pixels", differ);
    }
    tp_free(&sh);
    spawn_result_free(&rs);
    free(sheet);

    const char *a_smoke[] = {ctx->player,      pack_path,    "--frames", "12",
                             "--cpu-skinning", "--skeleton", NULL};
    spawn_result sm = tp_run(a_smoke);
    TP_CHECK(sm.status == 0 && strstr(sm.out, "12 frames drawn"),
             "smoke mode draws 12 frames (CPU skinning, skeleton)");
    spawn_result_free(&sm);

    /* --bench-frames (the bench target's player figures): times frames and
     * prints them, in both skinning modes */
    for (int cpu_mode = 0; cpu_mode < 2; ++cpu_mode) {
        const char *a_bench[] = {ctx->player,
                                 pack_path,
                                 "--bench-frames",
                                 "5",
                                 "--size",
                                 "160x120",
                                 cpu_mode ? "--cpu-skinning" : NULL,
                                 NULL};
        spawn_result bm = tp_run(a_bench);
        TP_CHECK(
            bm.status == 0 && strstr(bm.out, "5 frames") && strstr(bm.out, "frame time:  mean ") &&
                strstr(bm.out, "start-up to first frame: ") && strstr(bm.out, "GL renderer: ") &&
                strstr(bm.out, cpu_mode ? "CPU (skr_skin_job) skinning" : "GPU skinning"),
            "--bench-frames 5%s prints the frame time and start-up time",
            cpu_mode ? " --cpu-skinning" : "");
        spawn_result_free(&bm);
    }

    free(base);
    free(empty);
    free(later);
    free(cpu);
    free(noshadow);
    free(skeleton);
    free(wire);
    skr_pack_free(pack);
}

static void check_motion_only(const tp_context *ctx, const char *pack_path)
{
    skr_pack *pack = NULL;
    TP_CHECK(skr_pack_load_file(pack_path, NULL, &pack) == SKR_OK && pack->mesh_count == 0 &&
                 pack->joint_count > 1,
             "walk pack loads, motion only");
    char *bones = tp_path(ctx->work, "bones.png");
    char *empty = tp_path(ctx->work, "bones_empty.png");
    const char *a_none[] = {NULL};
    const char *a_empty[] = {"--no-model", NULL};
    spawn_result r;
    const int s = tp_shot(ctx, pack_path, bones, a_none, &r);
    TP_CHECK(s == 0 && r.err[0] == '\0', "motion-only pack renders, nothing on stderr");
    spawn_result_free(&r);
    TP_CHECK(tp_shot(ctx, pack_path, empty, a_empty, NULL) == 0, "its floor-only render");
    tp_image a = tp_load(bones), b = tp_load(empty);
    if (tp_same_size(&a, &b)) {
        const size_t n = (size_t)a.w * a.h;
        const size_t covered = tp_diff_mask(&a, &b, 24, NULL);
        TP_CHECK(covered > n / 200 && covered < n / 2,
                 "bones cover %.1f%% of the image (0.5..50%%)", 100.0 * covered / n);
    } else {
        TP_CHECK(0, "bone images load with the same size");
    }
    tp_free(&a);
    tp_free(&b);
    if (pack)
        check_travel(ctx, pack, pack_path, 0.0f);
    free(bones);
    free(empty);
    skr_pack_free(pack);
}

int main(int argc, char **argv)
{
    if (argc != 5 && argc != 6) {
        fprintf(stderr, "usage: test_player PLAYER SKELCONV WORKDIR SAMPLE.x [WALK.bvh]\n");
        return 1;
    }
    if (!spawn_exists(argv[2])) {
        printf("SKIP: skelconv not built (%s); the sample cannot be baked\n", argv[2]);
        return 77;
    }
    tp_require_display();
    const tp_context ctx = {argv[1], argv[2], argv[3]};
    tp_mkdirs(ctx.work);

    char *pack = tp_path(ctx.work, "sample.pack");
    const int baked = tp_bake(&ctx, argv[4], pack);
    TP_CHECK(baked == 0, "%s bakes", argv[4]);
    if (baked == 0)
        check_character(&ctx, pack);
    free(pack);

    if (argc == 6) {
        char *walk = tp_path(ctx.work, "sample_walk.pack");
        const int wb = tp_bake(&ctx, argv[5], walk);
        TP_CHECK(wb == 0, "%s bakes", argv[5]);
        if (wb == 0)
            check_motion_only(&ctx, walk);
        free(walk);
    }
    printf("%s: %d failure(s)\n", argv[0], tp_failures);
    return tp_failures ? 1 : 0;
}
