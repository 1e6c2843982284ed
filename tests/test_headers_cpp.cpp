// test_headers_cpp.cpp - every public header compiles as C++ and links
// from C++ (extern "C" is right), with the record sizes the format pins.
#include "skelpack.h"
#include "skr.h"
#include "skr_math.h"
#include "skr_pose.h"

#include <cstdio>

int main()
{
    float q[4];
    skr_quat_identity(q);
    const char *msg = skr_result_str(SKR_ERR_TRUNCATED);
    const bool ok = q[3] == 1.0f && msg != nullptr && sizeof(skp_joint) == 112 &&
                    skr_crc32(0, "123456789", 9) == 0xCBF43926u;
    std::printf("public headers compile as C++: %s\n%d passed, %d failed\n", ok ? "ok" : "FAIL",
                ok ? 1 : 0, ok ? 0 : 1);
    return ok ? 0 : 1;
}
