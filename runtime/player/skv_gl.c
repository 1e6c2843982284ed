/* skv_gl.c - fills the GL function table; see skv_gl.h. */
#include "skv_gl.h"

#include <string.h>

int skv_gl_load(skv_gl *gl, skv_gl_getproc getproc, const char **missing)
{
    memset(gl, 0, sizeof(*gl));
    /* Any function pointer converts to any other in ISO C; the call goes
     * through the right type again. */
#define SKV_GL_LOAD(type, name)                                                                    \
    {                                                                                              \
        void (*proc)(void) = getproc("gl" #name);                                                  \
        if (!proc) {                                                                               \
            *missing = "gl" #name;                                                                 \
            return -1;                                                                             \
        }                                                                                          \
        gl->name = (type)proc;                                                                     \
    }
    SKV_GL_FUNCTIONS(SKV_GL_LOAD)
#undef SKV_GL_LOAD
    return 0;
}
