/*
 * skc_json_scan.c - where a JSON text first goes wrong (skc_json_scan.h).
 *
 * A strict recursive scanner of RFC 8259 JSON that builds nothing: it only
 * walks the text to the first offending byte and says what is wrong there.
 */
#include "skc_json_scan.h"

#include <ctype.h>
#include <string.h>

#include <cjson/cJSON.h>

typedef struct json_scan {
    const char *s;
    size_t n;
    size_t i;
    const char *why;
} json_scan;

static void scan_ws(json_scan *j)
{
    while (j->i < j->n &&
           (j->s[j->i] == ' ' || j->s[j->i] == '\t' || j->s[j->i] == '\n' || j->s[j->i] == '\r')) {
        j->i++;
    }
}

static int scan_fail(json_scan *j, const char *why)
{
    j->why = j->i >= j->n ? "unexpected end of file" : why;
    return -1;
}

static int scan_string(json_scan *j)
{
    if (j->i >= j->n || j->s[j->i] != '"') {
        return scan_fail(j, "expected a string in double quotes");
    }
    j->i++;
    while (j->i < j->n) {
        unsigned char c = (unsigned char)j->s[j->i];
        if (c == '"') {
            j->i++;
            return 0;
        }
        if (c < 0x20) {
            return scan_fail(j, "control character inside a string");
        }
        if (c == '\\') {
            j->i++;
            if (j->i >= j->n) {
                break;
            }
            c = (unsigned char)j->s[j->i];
            if (c == 'u') {
                for (int k = 0; k < 4; ++k) {
                    j->i++;
                    if (j->i >= j->n || !isxdigit((unsigned char)j->s[j->i])) {
                        return scan_fail(j, "bad \\u escape");
                    }
                }
            } else if (!strchr("\"\\/bfnrt", c)) {
                return scan_fail(j, "unknown escape in a string");
            }
        }
        j->i++;
    }
    return scan_fail(j, "unterminated string");
}

static int scan_digits(json_scan *j)
{
    size_t start = j->i;
    while (j->i < j->n && isdigit((unsigned char)j->s[j->i])) {
        j->i++;
    }
    return j->i > start ? 0 : scan_fail(j, "expected a digit");
}

static int scan_value(json_scan *j, int depth);

static int scan_container(json_scan *j, int depth, char close)
{
    j->i++;
    scan_ws(j);
    if (j->i < j->n && j->s[j->i] == close) {
        j->i++;
        return 0;
    }
    for (;;) {
        if (close == '}') {
            if (scan_string(j) != 0) {
                return -1;
            }
            scan_ws(j);
            if (j->i >= j->n || j->s[j->i] != ':') {
                return scan_fail(j, "expected ':' after the key");
            }
            j->i++;
        }
        if (scan_value(j, depth + 1) != 0) {
            return -1;
        }
        scan_ws(j);
        if (j->i < j->n && j->s[j->i] == ',') {
            j->i++;
            scan_ws(j);
            continue;
        }
        if (j->i < j->n && j->s[j->i] == close) {
            j->i++;
            return 0;
        }
        return scan_fail(j, close == '}' ? "expected ',' or '}'" : "expected ',' or ']'");
    }
}

static int scan_value(json_scan *j, int depth)
{
    if (depth > CJSON_NESTING_LIMIT) {
        return scan_fail(j, "nested too deeply");
    }
    scan_ws(j);
    if (j->i >= j->n) {
        return scan_fail(j, "expected a value");
    }
    char c = j->s[j->i];
    if (c == '{') {
        return scan_container(j, depth, '}');
    }
    if (c == '[') {
        return scan_container(j, depth, ']');
    }
    if (c == '"') {
        return scan_string(j);
    }
    static const char *const words[] = {"true", "false", "null"};
    for (int k = 0; k < 3; ++k) {
        size_t len = strlen(words[k]);
        if (c == words[k][0]) {
            for (size_t m = 0; m < len; ++m, ++j->i) {
                if (j->i >= j->n || j->s[j->i] != words[k][m]) {
                    return scan_fail(j, "unknown word (true, false and null are)");
                }
            }
            return 0;
        }
    }
    if (c == '-' || isdigit((unsigned char)c)) {
        if (c == '-') {
            j->i++;
        }
        if (j->i < j->n && j->s[j->i] == '0') {
            j->i++;
        } else if (scan_digits(j) != 0) {
            return -1;
        }
        if (j->i < j->n && j->s[j->i] == '.') {
            j->i++;
            if (scan_digits(j) != 0) {
                return -1;
            }
        }
        if (j->i < j->n && (j->s[j->i] == 'e' || j->s[j->i] == 'E')) {
            j->i++;
            if (j->i < j->n && (j->s[j->i] == '+' || j->s[j->i] == '-')) {
                j->i++;
            }
            if (scan_digits(j) != 0) {
                return -1;
            }
        }
        return 0;
    }
    return scan_fail(j, c == '\'' ? "strings take double quotes" : "expected a value");
}

int skc_json_scan(const char *text, size_t size, size_t *at, const char **why)
{
    json_scan j = {text, size, 0, NULL};
    /* cJSON stops at a NUL; so does the scan. */
    const char *nul = memchr(text, '\0', size);
    if (nul) {
        j.n = (size_t)(nul - text);
    }
    if (scan_value(&j, 0) == 0) {
        scan_ws(&j);
        if (j.i >= j.n) {
            return 0;
        }
        j.why = "text after the end of the JSON value";
    }
    *at = j.i;
    *why = j.why;
    return 1;
}

void skc_json_line_column(const char *text, size_t size, size_t offset, int *line, int *column)
{
    size_t end = offset;
    if (end > size) {
        end = size;
    }
    *line = 1;
    *column = 1;
    for (size_t i = 0; i < end; ++i) {
        if (text[i] == '\n') {
            (*line)++;
            *column = 1;
        } else {
            (*column)++;
        }
    }
}
