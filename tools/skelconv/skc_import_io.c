/*
 * skc_import_io.c - the files assimp reads, through an aiFileIO of our own:
 * plain stdio, with every file assimp opens (the model, an OBJ's .mtl, a
 * glTF's .bin, ...) or looks for and does not find recorded in the
 * import's file list (skc_file_list.h), so a build system knows what a pack
 * depends on.
 */
/* fileno: POSIX. */
#define _POSIX_C_SOURCE 200809L

#include "skc_import_internal.h"

#include <assimp/cfileio.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static FILE *file_of(struct aiFile *f)
{
    return (FILE *)(void *)f->UserData;
}

static size_t io_read(struct aiFile *f, char *buf, size_t size, size_t count)
{
    return fread(buf, size, count, file_of(f));
}

static size_t io_write(struct aiFile *f, const char *buf, size_t size, size_t count)
{
    (void)f;
    (void)buf;
    (void)size;
    (void)count;
    return 0; /* importing never writes */
}

static size_t io_tell(struct aiFile *f)
{
    const long at = ftell(file_of(f));
    return at < 0 ? 0 : (size_t)at;
}

static size_t io_size(struct aiFile *f)
{
    struct stat st;
    return fstat(fileno(file_of(f)), &st) == 0 && st.st_size > 0 ? (size_t)st.st_size : 0;
}

static enum aiReturn io_seek(struct aiFile *f, size_t offset, enum aiOrigin origin)
{
    const int whence = origin == aiOrigin_CUR   ? SEEK_CUR
                       : origin == aiOrigin_END ? SEEK_END
                                                : SEEK_SET;
    return fseek(file_of(f), (long)offset, whence) == 0 ? aiReturn_SUCCESS : aiReturn_FAILURE;
}

static void io_flush(struct aiFile *f)
{
    fflush(file_of(f));
}

static struct aiFile *io_open(struct aiFileIO *io, const char *path, const char *mode)
{
    skc_file_list *files = (skc_file_list *)(void *)io->UserData;
    /* Read only: "rb", "rt", "r". */
    if (!path || !mode || mode[0] != 'r') {
        return NULL;
    }
    struct stat st;
    FILE *f = stat(path, &st) == 0 && S_ISREG(st.st_mode) ? fopen(path, "rb") : NULL;
    skc_file_list_add(files, path, f != NULL);
    if (!f) {
        return NULL;
    }
    struct aiFile *af = calloc(1, sizeof(*af));
    if (!af) {
        fclose(f);
        return NULL;
    }
    af->ReadProc = io_read;
    af->WriteProc = io_write;
    af->TellProc = io_tell;
    af->FileSizeProc = io_size;
    af->SeekProc = io_seek;
    af->FlushProc = io_flush;
    af->UserData = (char *)(void *)f;
    return af;
}

static void io_close(struct aiFileIO *io, struct aiFile *f)
{
    (void)io;
    if (f) {
        fclose(file_of(f));
        free(f);
    }
}

void skc_imp_io_init(struct aiFileIO *io, skc_file_list *files)
{
    memset(io, 0, sizeof(*io));
    io->OpenProc = io_open;
    io->CloseProc = io_close;
    io->UserData = (char *)(void *)files;
}
