/*
 * skv_camera.h - the player's orbit camera and the matrices it produces.
 *
 * World space in the player is Y-up (the scene turns Z-up models upright).
 * The camera orbits a target point: yaw turns around the world Y axis
 * (0 puts the eye on +Z looking towards -Z), pitch lifts the eye above the
 * target's horizontal plane, distance is the eye's distance from the target.
 * Matrices are column-major, as in skr_math.h.
 */
#ifndef SKV_CAMERA_H
#define SKV_CAMERA_H

typedef struct skv_camera {
    float yaw;       /* degrees */
    float pitch;     /* degrees, clamped to (-89, 89) */
    float distance;  /* world units, > 0 */
    float target[3]; /* world point looked at */
    float fov_y;     /* vertical field of view, degrees */
    float near_z;    /* clip planes, world units */
    float far_z;
} skv_camera;

/* The eye position in world space. */
void skv_camera_eye(const skv_camera *camera, float out[3]);
/* World -> view (right-handed, looking down -Z). */
void skv_camera_view(const skv_camera *camera, float out[16]);
/* View -> clip for a viewport of the given width/height ratio. */
void skv_camera_projection(const skv_camera *camera, float aspect, float out[16]);
/* projection * view. */
void skv_camera_view_projection(const skv_camera *camera, float aspect, float out[16]);
/* Distance at which a sphere of this radius fills the vertical field of view
 * with a small margin. */
float skv_camera_fit_distance(float radius, float fov_y);
/* Project a world point with view_proj into pixel coordinates of a
 * width x height image, origin top-left, y down. Returns 1 and writes out
 * (x, y, depth in 0..1) when the point is in front of the eye, else 0. */
int skv_camera_project(const float view_proj[16], const float p[3], int width, int height,
                       float out[3]);

#endif /* SKV_CAMERA_H */
