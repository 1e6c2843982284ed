/*
 * bench_import: assimp's own import of the files a bake reads, the
 * baseline bench/bake_time.sh measures skelconv against.
 *
 * Usage: bench_import [--post skelconv|none] FILE...
 *
 * Each FILE is read with aiImportFile and released, in order, as a bake
 * reads its model and its --anim files. --post skelconv (the default) asks
 * for the post-processing steps skelconv's importer asks for; --post none
 * for none. Prints nothing on success; a file assimp cannot read is an
 * error (exit 1), so a baseline that did no work cannot go unnoticed.
 */
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <stdio.h>
#include <string.h>

/* The steps tools/skelconv/skc_import.c requests for a model (it finds
 * degenerate triangles itself, relative to each mesh's size). */
static const unsigned skelconv_post = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                      aiProcess_GenSmoothNormals | aiProcess_SortByPType |
                                      aiProcess_FlipUVs | aiProcess_ValidateDataStructure;

int main(int argc, char **argv)
{
    unsigned post = skelconv_post;
    int first = 1;
    if (argc > 2 && strcmp(argv[1], "--post") == 0) {
        if (strcmp(argv[2], "none") == 0) {
            post = 0;
        } else if (strcmp(argv[2], "skelconv") != 0) {
            fprintf(stderr, "bench_import: --post takes skelconv or none, not '%s'\n", argv[2]);
            return 2;
        }
        first = 3;
    }
    if (first >= argc) {
        fprintf(stderr, "usage: bench_import [--post skelconv|none] FILE...\n");
        return 2;
    }
    for (int i = first; i < argc; i++) {
        const struct aiScene *scene = aiImportFile(argv[i], post);
        if (!scene) {
            fprintf(stderr, "bench_import: %s: %s\n", argv[i], aiGetErrorString());
            return 1;
        }
        aiReleaseImport(scene);
    }
    return 0;
}
