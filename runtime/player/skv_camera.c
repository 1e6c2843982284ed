/* skv_camera.c - orbit camera matrices; see skv_camera.h. */
#include "skv_camera.h"

#include <math.h>
#include <string.h>

#include "skr_math.h"

static const float skv_pi = 3.14159265358979f;

void skv_camera_eye(const skv_camera *camera, float out[3])
{
    const float yaw = camera->yaw * skv_pi / 180.0f;
    float pitch = camera->pitch;
    if (pitch > 89.0f)
        pitch = 89.0f;
    if (pitch < -89.0f)
        pitch = -89.0f;
    pitch *= skv_pi / 180.0f;
    out[0] = camera->target[0] + camera->distance * cosf(pitch) * sinf(yaw);
    out[1] = camera->target[1] + camera->distance * sinf(pitch);
    out[2] = camera->target[2] + camera->distance * cosf(pitch) * cosf(yaw);
}

static void skv_normalize3(float v[3])
{
    const float len = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (len > 0.0f) {
        v[0] /= len;
        v[1] /= len;
        v[2] /= len;
    }
}

static void skv_cross3(float out[3], const float a[3], const float b[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

void skv_camera_view(const skv_camera *camera, float out[16])
{
    float eye[3], f[3], s[3], u[3];
    const float up[3] = {0.0f, 1.0f, 0.0f};
    skv_camera_eye(camera, eye);
    for (int i = 0; i < 3; ++i)
        f[i] = camera->target[i] - eye[i];
    skv_normalize3(f);
    skv_cross3(s, f, up);
    skv_normalize3(s);
    skv_cross3(u, s, f);
    skr_mat4_identity(out);
    for (int i = 0; i < 3; ++i) {
        out[i * 4 + 0] = s[i];
        out[i * 4 + 1] = u[i];
        out[i * 4 + 2] = -f[i];
    }
    out[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
    out[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
    out[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
}

void skv_camera_projection(const skv_camera *camera, float aspect, float out[16])
{
    const float t = 1.0f / tanf(camera->fov_y * skv_pi / 360.0f);
    const float n = camera->near_z, f = camera->far_z;
    memset(out, 0, 16 * sizeof(float));
    out[0] = t / aspect;
    out[5] = t;
    out[10] = (f + n) / (n - f);
    out[11] = -1.0f;
    out[14] = 2.0f * f * n / (n - f);
}

void skv_camera_view_projection(const skv_camera *camera, float aspect, float out[16])
{
    float view[16], proj[16];
    skv_camera_view(camera, view);
    skv_camera_projection(camera, aspect, proj);
    skr_mat4_mul(out, proj, view);
}

float skv_camera_fit_distance(float radius, float fov_y)
{
    return 1.05f * radius / sinf(fov_y * skv_pi / 360.0f);
}

int skv_camera_project(const float view_proj[16], const float p[3], int width, int height,
                       float out[3])
{
    float clip[4];
    for (int r = 0; r < 4; ++r)
        clip[r] = view_proj[r] * p[0] + view_proj[4 + r] * p[1] + view_proj[8 + r] * p[2] +
                  view_proj[12 + r];
    if (clip[3] <= 1e-6f)
        return 0;
    out[0] = (clip[0] / clip[3] * 0.5f + 0.5f) * (float)width;
    out[1] = (0.5f - clip[1] / clip[3] * 0.5f) * (float)height;
    out[2] = clip[2] / clip[3] * 0.5f + 0.5f;
    return 1;
}
