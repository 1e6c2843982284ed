/*
 * test_process.c - skc_process (tools/skelconv/skc_process.c): 4 influences
 * per vertex, renormalisation, zero weights, rigid binding, inverse bind
 * cleanup, normals, dropped meshes, determinism.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_pipeline.h"
#include "skelpack.h"
#include "skr_math.h"
#define TEST_CHECK_VERBOSE
#include "test_check.h"
#include "test_log_capture.h"

#define JOINTS 8

static void add_joints(skc_model *m)
{
    m->joint_count = JOINTS;
    m->joints = calloc(JOINTS, sizeof(skc_joint));
    for (int i = 0; i < JOINTS; ++i) {
        char name[16];
        snprintf(name, sizeof(name), "j%d", i);
        m->joints[i].name = skc_strdup(name);
        m->joints[i].parent = i - 1;
        m->joints[i].rotation[3] = 1.0f;
        m->joints[i].scale[0] = m->joints[i].scale[1] = m->joints[i].scale[2] = 1.0f;
        skr_mat4_identity(m->joints[i].inverse_bind);
    }
}

/* A mesh of vertex_count vertices in a fan of triangles, normals +Z. */
static skc_mesh *add_mesh(skc_model *m, const char *name, uint32_t vertex_count, int32_t node_joint)
{
    m->meshes = realloc(m->meshes, (m->mesh_count + 1) * sizeof(skc_mesh));
    skc_mesh *mesh = &m->meshes[m->mesh_count++];
    memset(mesh, 0, sizeof(*mesh));
    mesh->name = skc_strdup(name);
    mesh->material = SKP_NONE;
    mesh->vertex_count = vertex_count;
    mesh->node_joint = node_joint;
    mesh->positions = calloc(vertex_count * 3, sizeof(float));
    mesh->normals = calloc(vertex_count * 3, sizeof(float));
    for (uint32_t v = 0; v < vertex_count; ++v) {
        mesh->positions[v * 3 + 0] = cosf((float)v);
        mesh->positions[v * 3 + 1] = sinf((float)v);
        mesh->normals[v * 3 + 2] = 1.0f;
    }
    mesh->index_count = vertex_count >= 3 ? (vertex_count - 2) * 3 : 0;
    mesh->indices = calloc(mesh->index_count ? mesh->index_count : 1, sizeof(uint32_t));
    for (uint32_t t = 0; t + 2 < vertex_count; ++t) {
        mesh->indices[t * 3 + 0] = 0;
        mesh->indices[t * 3 + 1] = t + 1;
        mesh->indices[t * 3 + 2] = t + 2;
    }
    return mesh;
}

static void add_influence(skc_mesh *mesh, uint32_t vertex, uint32_t joint, float weight)
{
    mesh->influences =
        realloc(mesh->influences, (mesh->influence_count + 1) * sizeof(skc_influence));
    skc_influence *in = &mesh->influences[mesh->influence_count++];
    in->vertex = vertex;
    in->joint = joint;
    in->weight = weight;
}

static float weight_sum(const skc_mesh *m, uint32_t v)
{
    return m->weights[v * 4] + m->weights[v * 4 + 1] + m->weights[v * 4 + 2] +
           m->weights[v * 4 + 3];
}

/* The skinned mesh used by several tests; order flips the influence order. */
static void build_skinned(skc_model *m, int reversed)
{
    memset(m, 0, sizeof(*m));
    add_joints(m);
    skc_mesh *mesh = add_mesh(m, "skin", 6, 7);
    /* vertex 0: six influences; ties at 0.1 between joints 0 and 5 */
    const float w0[6] = {0.1f, 0.3f, 0.05f, 0.2f, 0.25f, 0.1f};
    /* vertex 1: sums to 0.82, vertex 2 to 1.38 (FBX through assimp) */
    const float w1[2] = {0.5f, 0.32f};
    const float w2[3] = {0.8f, 0.38f, 0.2f};
    /* vertex 3: only zero weights; vertex 4: none; vertex 5: joint 2 given
     * twice (0.25 + 0.25) and joint 3 once (0.5) */
    skc_influence list[32];
    size_t n = 0;
    for (uint32_t j = 0; j < 6; ++j) {
        list[n++] = (skc_influence){0, j, w0[j]};
    }
    list[n++] = (skc_influence){1, 1, w1[0]};
    list[n++] = (skc_influence){1, 2, w1[1]};
    for (uint32_t j = 0; j < 3; ++j) {
        list[n++] = (skc_influence){2, j + 3, w2[j]};
    }
    list[n++] = (skc_influence){3, 1, 0.0f};
    list[n++] = (skc_influence){3, 2, -0.5f};
    list[n++] = (skc_influence){5, 2, 0.25f};
    list[n++] = (skc_influence){5, 3, 0.5f};
    list[n++] = (skc_influence){5, 2, 0.25f};
    for (size_t i = 0; i < n; ++i) {
        const skc_influence *in = &list[reversed ? n - 1 - i : i];
        add_influence(mesh, in->vertex, in->joint, in->weight);
    }
}

static void test_weights(void)
{
    skc_model m;
    build_skinned(&m, 0);
    capture cap = {{0}};
    skc_logger log = {capture_fn, &cap};
    int rc = skc_process(&m, NULL, "test", &log);
    CHECK(rc == 0, "process: skinned mesh processed (rc %d)", rc);
    const skc_mesh *s = &m.meshes[0];
    CHECK(s->joints && s->weights, "process: joints and weights arrays filled");

    const uint16_t *j0 = &s->joints[0];
    const float *w0 = &s->weights[0];
    CHECK(j0[0] == 1 && j0[1] == 4 && j0[2] == 3 && j0[3] == 0,
          "process: >4 influences keep the 4 largest, tie 0.1 goes to the lower joint "
          "(joints %u %u %u %u)",
          j0[0], j0[1], j0[2], j0[3]);
    CHECK(fabsf(w0[0] - 0.3f / 0.85f) < 1e-6f && fabsf(w0[3] - 0.1f / 0.85f) < 1e-6f,
          "process: the kept 4 are scaled by 1/0.85 (%g ... %g)", w0[0], w0[3]);
    CHECK(fabsf(weight_sum(s, 0) - 1.0f) < 1e-6f, "process: vertex 0 weights sum to 1");
    CHECK(cap.count[SKC_MSG_WEIGHTS_DROPPED] == 1,
          "process: one SKC_MSG_WEIGHTS_DROPPED warning for the mesh");

    CHECK(fabsf(weight_sum(s, 1) - 1.0f) < 1e-6f && fabsf(s->weights[4] - 0.5f / 0.82f) < 1e-6f,
          "process: a 0.82 sum is renormalised to 1 (%.7f)", weight_sum(s, 1));
    CHECK(fabsf(weight_sum(s, 2) - 1.0f) < 1e-6f && fabsf(s->weights[8] - 0.8f / 1.38f) < 1e-6f,
          "process: a 1.38 sum is renormalised to 1 (%.7f)", weight_sum(s, 2));
    CHECK(s->joints[12] == 7 && s->weights[12] == 1.0f && s->weights[13] == 0.0f,
          "process: a vertex with only zero/negative weights is bound to the node joint 7");
    CHECK(s->joints[16] == 7 && s->weights[16] == 1.0f,
          "process: a vertex without influences in a skinned mesh is bound to joint 7");
    CHECK(cap.count[SKC_MSG_WEIGHTS_ZERO] == 1,
          "process: one SKC_MSG_WEIGHTS_ZERO warning for the mesh's 2 such vertices");
    CHECK(s->joints[20] == 2 && s->joints[21] == 3 && fabsf(s->weights[20] - 0.5f) < 1e-6f &&
              fabsf(s->weights[21] - 0.5f) < 1e-6f,
          "process: two influences of one joint are summed (j2 0.25+0.25, j3 0.5)");
    int all = 1;
    for (uint32_t v = 0; v < s->vertex_count; ++v) {
        all &= fabsf(weight_sum(s, v) - 1.0f) <= 1e-6f;
        for (int k = 0; k < 4; ++k) {
            all &= s->weights[v * 4 + k] >= 0.0f && s->joints[v * 4 + k] < JOINTS;
        }
    }
    CHECK(all, "process: every vertex has 4 weights >= 0 summing to 1 within 1e-6");
    CHECK(cap.count[SKC_MSG_RIGID_MESH] == 0, "process: a skinned mesh is not called rigid");

    /* Determinism: the same influences in reverse order give the same bytes;
     * running twice changes nothing. */
    skc_model r;
    build_skinned(&r, 1);
    skc_logger quiet = {0};
    rc = skc_process(&r, NULL, "test", &quiet);
    const size_t nv = s->vertex_count;
    CHECK(rc == 0 && memcmp(r.meshes[0].joints, s->joints, nv * 4 * sizeof(uint16_t)) == 0 &&
              memcmp(r.meshes[0].weights, s->weights, nv * 4 * sizeof(float)) == 0,
          "process: influence order does not change the result (byte-identical)");
    rc = skc_process(&r, NULL, "test", &quiet);
    CHECK(rc == 0 && memcmp(r.meshes[0].joints, s->joints, nv * 4 * sizeof(uint16_t)) == 0 &&
              memcmp(r.meshes[0].weights, s->weights, nv * 4 * sizeof(float)) == 0,
          "process: processing twice gives the same result");
    skc_model_free(&r);
    skc_model_free(&m);
}

static void test_rigid_and_cleanup(void)
{
    skc_model m = {0};
    add_joints(&m);
    capture cap = {{0}};
    skc_logger log = {capture_fn, &cap};
    skc_mesh *rigid = add_mesh(&m, "prop", 4, 3);
    rigid->normals[0 * 3 + 2] = 0.0f; /* zero normal */
    rigid->normals[1 * 3 + 2] = 5.0f; /* not unit */
    add_mesh(&m, "nothing", 2, 3);    /* no triangle */
    add_mesh(&m, "prop2", 3, -1);     /* rigid, node unknown */
    float *ib = m.joints[2].inverse_bind;
    ib[3] = 1e-7f;
    ib[7] = -2e-8f;
    ib[11] = 3e-9f;
    ib[15] = 0.9999999f;
    ib[12] = 4.0f;
    int rc = skc_process(&m, NULL, "test", &log);
    CHECK(rc == 0, "process: rigid model processed (rc %d)", rc);
    CHECK(m.mesh_count == 2 && strcmp(m.meshes[0].name, "prop") == 0 &&
              strcmp(m.meshes[1].name, "prop2") == 0,
          "process: the mesh without triangles is dropped, order kept (%zu left)", m.mesh_count);
    CHECK(cap.count[SKC_MSG_MESH_EMPTY] == 1, "process: SKC_MSG_MESH_EMPTY warned once");
    CHECK(cap.count[SKC_MSG_RIGID_MESH] == 2, "process: SKC_MSG_RIGID_MESH per rigid mesh");
    const skc_mesh *p = &m.meshes[0];
    int bound = 1;
    for (uint32_t v = 0; v < p->vertex_count; ++v) {
        bound &= p->joints[v * 4] == 3 && p->weights[v * 4] == 1.0f &&
                 p->weights[v * 4 + 1] == 0.0f && p->weights[v * 4 + 2] == 0.0f &&
                 p->weights[v * 4 + 3] == 0.0f;
    }
    CHECK(bound, "process: every vertex of a bone-less mesh is bound to its node joint 3, "
                 "weight 1");
    CHECK(m.meshes[1].joints[0] == 0 && m.meshes[1].weights[0] == 1.0f,
          "process: a rigid mesh with no node joint is bound to joint 0");
    const float *n0 = &p->normals[0];
    CHECK(fabsf(n0[2]) > 0.99f &&
              fabsf(sqrtf(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]) - 1.0f) < 1e-6f,
          "process: a zero normal is rebuilt from the faces (%g %g %g)", n0[0], n0[1], n0[2]);
    CHECK(p->normals[3 * 1 + 2] == 1.0f, "process: a normal of length 5 is renormalised");
    CHECK(ib[3] == 0.0f && ib[7] == 0.0f && ib[11] == 0.0f && ib[15] == 1.0f && ib[12] == 4.0f,
          "process: inverse bind last row is exactly 0 0 0 1, translation kept");
    skc_model_free(&m);
}

static void test_errors(void)
{
    capture cap = {{0}};
    skc_logger log = {capture_fn, &cap};
    skc_model m = {0};
    add_joints(&m);
    skc_mesh *mesh = add_mesh(&m, "bad", 3, 0);
    mesh->positions[4] = NAN;
    int rc = skc_process(&m, NULL, "test", &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_BAD_NUMBER] == 1,
          "process: a NaN position is an error (SKC_MSG_BAD_NUMBER)");
    skc_model_free(&m);

    memset(&cap, 0, sizeof(cap));
    memset(&m, 0, sizeof(m));
    add_joints(&m);
    m.joints[5].inverse_bind[0] = INFINITY;
    add_mesh(&m, "ok", 3, 0);
    rc = skc_process(&m, NULL, "test", &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_BAD_NUMBER] == 1,
          "process: an infinite inverse bind is an error");
    skc_model_free(&m);

    memset(&cap, 0, sizeof(cap));
    memset(&m, 0, sizeof(m));
    add_joints(&m);
    mesh = add_mesh(&m, "far", 3, 0);
    add_influence(mesh, 1, JOINTS + 3, 1.0f);
    rc = skc_process(&m, NULL, "test", &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_BAD_NUMBER] == 1,
          "process: an influence naming a joint past the skeleton is an error");
    skc_model_free(&m);

    memset(&cap, 0, sizeof(cap));
    memset(&m, 0, sizeof(m));
    add_mesh(&m, "orphan", 3, -1);
    rc = skc_process(&m, NULL, "test", &log);
    CHECK(rc == -1 && cap.count[SKC_MSG_RIGID_MESH] == 1,
          "process: a mesh in a model without joints cannot be bound (error)");
    skc_model_free(&m);
}

int main(void)
{
    test_weights();
    test_rigid_and_cleanup();
    test_errors();
    return tc_summary("test_process");
}
