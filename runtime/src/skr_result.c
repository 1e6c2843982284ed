/* skr_result.c - one fixed message per result code. */
#include "skr.h"

/* Indexed by code; the static assertion keeps it in step with the enum. */
static const char *const skr_result_messages[] = {
    "ok",
    "invalid argument",
    "out of memory",
    "file could not be opened or read",
    "data ends before the header, section table or a section",
    "not a skelconv pack (bad magic)",
    "pack version too old (major version 0)",
    "pack version too new for this reader",
    "header or section table checksum mismatch",
    "section checksum mismatch",
    "section could not be decompressed, or its decoded size differs",
    "section contents break the format rules",
    "offset, index or size out of range",
    "count above a format limit",
    "bytes after the end of the pack",
    "required section missing, or a section appears twice",
    "sections overlap, are misaligned, or padding is not zero",
    "buffer too small for the pack",
};

_Static_assert(sizeof(skr_result_messages) / sizeof(skr_result_messages[0]) == SKR_RESULT_COUNT,
               "one message per skr_result");

const char *skr_result_str(skr_result result)
{
    if ((unsigned)result >= (unsigned)SKR_RESULT_COUNT)
        return "unknown result code";
    return skr_result_messages[result];
}
