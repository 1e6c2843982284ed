/*
 * skv_headless.h - the player's modes without a window: --screenshot,
 * --contact-sheet, --gif, smoke mode (--frames alone) and --bench-frames.
 *
 * They draw into a multisampled framebuffer object of the requested size
 * (the invisible window exists only for its GL context), so the output
 * does not depend on a window manager or screen size. They still need an X
 * display; under CI use xvfb-run (Mesa's llvmpipe). Pictures are written
 * under a temporary name and renamed, so a failure leaves no file.
 */
#ifndef SKV_HEADLESS_H
#define SKV_HEADLESS_H

#include "skv_app.h"
#include "skv_gl.h"
#include "skv_render.h"
#include "skv_text.h"

/* Run the mode app->opt asks for. Returns the exit status (0 or 1), after
 * printing "player: error: ..." on failure. */
int skv_run_headless(skv_app *app, skv_renderer *r, skv_text *text, const skv_gl *gl);

/* Write w x h RGB rows (top first) as a PNG at path, through a temporary
 * name and a rename. Returns 0, or -1 after printing "player: error: ...". */
int skv_write_png(const char *path, int w, int h, const unsigned char *rgb);

#endif /* SKV_HEADLESS_H */
