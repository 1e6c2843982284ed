/*
 * skc_depfile.h - a Make-syntax depfile: what a pack depends on, for Make,
 * Ninja and CMake's add_custom_command(DEPFILE).
 *
 *   /abs/out.pack: /abs/model.x /abs/skin.png \
 *    /abs/missing\ texture.png
 *   /abs/model.x:
 *   /abs/skin.png:
 *   /abs/missing\ texture.png:
 *
 * Every file read, then every file looked for and not found: Ninja re-runs
 * the bake when one of those appears. Each dependency also gets a rule of
 * its own with nothing in it (as gcc -MP writes), so Make does not stop
 * when an input is deleted or was never there; a missing one then makes
 * Make re-bake every time, until it exists. In a path, ' ' and '#' are
 * escaped with a backslash and '$' doubled, as both tools read them; a path
 * with a newline cannot be written and is left out with a warning.
 */
#ifndef SKC_DEPFILE_H
#define SKC_DEPFILE_H

#include <stddef.h>

#include "skc_file_list.h"
#include "skc_log.h"

#ifdef __cplusplus
extern "C" {
#endif

/* path escaped for a depfile (malloc); NULL when out of memory or when path
 * holds a newline (*unwritable set). */
char *skc_depfile_escape(const char *path, int *unwritable);

/* The depfile text for target and files (malloc), or NULL (after an error)
 * when out of memory. */
char *skc_depfile_text(const char *target, const skc_file_list *files, skc_logger *log);

/* Write that text to path atomically (skc_file_write_atomic). Returns 0 or -1
 * after an error. */
int skc_depfile_write(const char *path, const char *target, const skc_file_list *files,
                      skc_logger *log);

#ifdef __cplusplus
}
#endif

#endif /* SKC_DEPFILE_H */
