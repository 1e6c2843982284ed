/*
 * test_utf8.c - skc_utf8.c: names from source files made valid UTF-8.
 */
#include <stdlib.h>
#include <string.h>

#include "skc_utf8.h"
#include "test_check.h"

static void expect(const char *in, const char *out, skc_name_fix fix, const char *what)
{
    skc_name_fix how = (skc_name_fix)-1;
    char *got = skc_name_utf8(in, &how);
    CHECK(got && strcmp(got, out) == 0 && how == fix, "%s: got '%s' (%d), want '%s' (%d)", what,
          got ? got : "(null)", (int)how, out, (int)fix);
    CHECK(got && skc_utf8_valid(got), "%s: the result is UTF-8", what);
    free(got);
}

int main(void)
{
    /* Valid UTF-8 (and ASCII) comes back unchanged. */
    expect("", "", SKC_NAME_UTF8, "empty");
    expect("Hips", "Hips", SKC_NAME_UTF8, "ASCII");
    expect("Caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80", "Caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80",
           SKC_NAME_UTF8, "two-, three- and four-byte sequences");

    /* No valid multi-byte sequence: Windows-1252 / Latin-1. */
    expect("Caf\xe9", "Caf\xc3\xa9", SKC_NAME_CP1252, "Latin-1 e acute");
    expect("\xff\xa0", "\xc3\xbf\xc2\xa0", SKC_NAME_CP1252, "Latin-1 0xFF and 0xA0");
    expect("\x80\x99\x9f", "\xe2\x82\xac\xe2\x84\xa2\xc5\xb8", SKC_NAME_CP1252,
           "Windows-1252's euro, trade mark and Y diaeresis");
    expect("a\x81z", "a\xef\xbf\xbdz", SKC_NAME_CP1252,
           "a byte Windows-1252 leaves undefined becomes U+FFFD");

    /* Some valid multi-byte sequences: UTF-8 with damage. */
    expect("\xc3\xa9\xe9", "\xc3\xa9\xef\xbf\xbd", SKC_NAME_REPLACED, "a stray byte after UTF-8");
    expect("\xe2\x82\xac\xe2\x82", "\xe2\x82\xac\xef\xbf\xbd\xef\xbf\xbd", SKC_NAME_REPLACED,
           "a cut three-byte sequence: each byte replaced");

    /* What skc_utf8_valid refuses. */
    CHECK(!skc_utf8_valid("\xc0\xaf"), "an overlong '/' is not UTF-8");
    CHECK(!skc_utf8_valid("\xed\xa0\x80"), "a surrogate is not UTF-8");
    CHECK(!skc_utf8_valid("\xf4\x90\x80\x80"), "above U+10FFFF is not UTF-8");
    CHECK(!skc_utf8_valid("\xc3"), "a sequence cut by the end is not UTF-8");
    CHECK(skc_utf8_valid("\xf4\x8f\xbf\xbf"), "U+10FFFF is UTF-8");

    /* Messages escape what is not UTF-8, and control characters. */
    char buf[64];
    CHECK(strcmp(skc_name_escaped("Caf\xe9\t\xc3\xa9", buf, sizeof(buf)),
                 "Caf\\xE9\\x09\xc3\xa9") == 0,
          "escaped: %s", buf);
    CHECK(strcmp(skc_name_escaped("\xe9\xe9\xe9", buf, 9), "\\xE9\\xE9") == 0,
          "escaped names are cut at whole characters: %s", buf);
    return tc_summary("test_utf8");
}
