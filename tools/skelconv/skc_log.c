/*
 * skc_log.c - formatting and counting of converter diagnostics.
 */
#include "skc_log.h"

#include <stdio.h>

void skc_log(skc_logger *log, skc_level level, skc_msg id, const char *file, const char *fmt, ...)
{
    if (!log) {
        return;
    }
    if (level == SKC_LEVEL_WARNING && log->strict) {
        level = SKC_LEVEL_ERROR;
    }
    if (level == SKC_LEVEL_ERROR) {
        log->error_count++;
    } else if (level == SKC_LEVEL_WARNING) {
        log->warning_count++;
    }
    if (!log->fn) {
        return;
    }
    /* Messages are one line naming a field; longer ones are cut, not lost. */
    char message[1024];
    message[0] = '\0';
    if (fmt) {
        va_list args;
        va_start(args, fmt);
        if (vsnprintf(message, sizeof(message), fmt, args) < 0) {
            message[0] = '\0';
        }
        va_end(args);
    }
    log->fn(log->user, level, id, file, message);
}

void skc_log_errors_only(void *user, skc_level level, skc_msg id, const char *file,
                         const char *message)
{
    if (level == SKC_LEVEL_ERROR) {
        skc_log(user, level, id, file, "%s", message);
    }
}
