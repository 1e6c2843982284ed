/* skr_crc32.c - CRC-32 (ISO-HDLC), byte-wise table lookup.
 *
 * The table is a const array written out by these macros at compile time,
 * so there is no lazily initialised state to race on. */
#include "skr.h"

#define SKR_CRC_STEP(c) (((c)&1u) ? 0xEDB88320u ^ ((c) >> 1) : ((c) >> 1))
#define SKR_CRC_ENTRY(n)                                                                           \
    SKR_CRC_STEP(SKR_CRC_STEP(SKR_CRC_STEP(                                                        \
        SKR_CRC_STEP(SKR_CRC_STEP(SKR_CRC_STEP(SKR_CRC_STEP(SKR_CRC_STEP((uint32_t)(n)))))))))
#define SKR_CRC_ROW4(n)                                                                            \
    SKR_CRC_ENTRY(n), SKR_CRC_ENTRY((n) + 1), SKR_CRC_ENTRY((n) + 2), SKR_CRC_ENTRY((n) + 3)
#define SKR_CRC_ROW16(n)                                                                           \
    SKR_CRC_ROW4(n), SKR_CRC_ROW4((n) + 4), SKR_CRC_ROW4((n) + 8), SKR_CRC_ROW4((n) + 12)
#define SKR_CRC_ROW64(n)                                                                           \
    SKR_CRC_ROW16(n), SKR_CRC_ROW16((n) + 16), SKR_CRC_ROW16((n) + 32), SKR_CRC_ROW16((n) + 48)

static const uint32_t skr_crc_table[256] = {SKR_CRC_ROW64(0), SKR_CRC_ROW64(64), SKR_CRC_ROW64(128),
                                            SKR_CRC_ROW64(192)};

uint32_t skr_crc32(uint32_t crc, const void *data, size_t size)
{
    const uint8_t *p = (const uint8_t *)data;
    uint32_t c = ~crc;
    size_t i;

    for (i = 0; i < size; ++i)
        c = skr_crc_table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
    return ~c;
}
