/*
 * mksample_mocap.h - the long, fast motion-capture clip of mksample
 * (mksample_mocap.c): a 31-joint skeleton at `rate` samples per second for
 * `seconds` seconds, as BVH text.
 */
#ifndef MKSAMPLE_MOCAP_H
#define MKSAMPLE_MOCAP_H

#include <stdio.h>

/* Writes the BVH to f; returns the number of frames. */
int mocap_write(FILE *f, double seconds, int rate);

#endif /* MKSAMPLE_MOCAP_H */
