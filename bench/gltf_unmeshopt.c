/* gltf_unmeshopt.c - decodes a glTF binary's EXT_meshopt_compression buffer
 * views (what gltfpack -c and -cc write) into a plain glb, so that
 * bench/gltf_anim_error.py can measure gltfpack's animation in skelconv's
 * metric (docs/compression.md). A measuring tool of the benchmarks, not part
 * of skelconv.
 *
 * Usage: gltf_unmeshopt IN.glb OUT.glb
 * Every compressed view is decoded (meshopt vertex or index codec, then the
 * view's filter: octahedral, quaternion or exponential) into one buffer with
 * the glb's own binary chunk; the views point at the decoded bytes and lose
 * their extension. Assumes one buffer, as gltfpack writes. */
#include <cjson/cJSON.h>
#include <meshoptimizer.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void die(const char *what)
{
    fprintf(stderr, "gltf_unmeshopt: %s\n", what);
    exit(1);
}

static unsigned char *read_all(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    long n;
    unsigned char *d;
    if (!f || fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 12 || fseek(f, 0, SEEK_SET) != 0)
        die("cannot read the input");
    d = malloc((size_t)n);
    if (!d || fread(d, 1, (size_t)n, f) != (size_t)n)
        die("cannot read the input");
    fclose(f);
    *size = (size_t)n;
    return d;
}

static int number(const cJSON *o, const char *key, int fallback)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valueint : fallback;
}

static void set_number(cJSON *o, const char *key, double value)
{
    if (cJSON_GetObjectItemCaseSensitive(o, key))
        cJSON_ReplaceItemInObjectCaseSensitive(o, key, cJSON_CreateNumber(value));
    else
        cJSON_AddNumberToObject(o, key, value);
}

int main(int argc, char **argv)
{
    size_t size, off = 12, out_size, cap;
    unsigned char *d, *bin = NULL, *out;
    char *json = NULL;
    uint32_t bin_size = 0;
    cJSON *js, *view;

    if (argc != 3) {
        fprintf(stderr, "usage: gltf_unmeshopt IN.glb OUT.glb\n");
        return 2;
    }
    d = read_all(argv[1], &size);
    while (off + 8 <= size) {
        uint32_t len, type;
        memcpy(&len, d + off, 4);
        memcpy(&type, d + off + 4, 4);
        if (len > size - off - 8)
            die("a chunk runs past the file");
        if (type == 0x4E4F534Au) {
            if (json)
                die("two JSON chunks");
            json = malloc((size_t)len + 1);
            if (!json)
                die("out of memory");
            memcpy(json, d + off + 8, len);
            json[len] = '\0';
        } else if (type == 0x004E4942u) {
            bin = d + off + 8;
            bin_size = len;
        }
        off += 8 + (size_t)len;
    }
    if (!json || !(js = cJSON_Parse(json)))
        die("no JSON chunk");
    cap = (size_t)bin_size * 8 + 1024;
    out = malloc(cap);
    if (!out)
        die("out of memory");
    if (bin_size)
        memcpy(out, bin, bin_size);
    out_size = bin_size;
    cJSON_ArrayForEach(view, cJSON_GetObjectItemCaseSensitive(js, "bufferViews"))
    {
        cJSON *ext = cJSON_GetObjectItemCaseSensitive(
            cJSON_GetObjectItemCaseSensitive(view, "extensions"), "EXT_meshopt_compression");
        const cJSON *mode_item, *filter_item;
        const char *mode, *filter;
        int at, length, stride, count, rc;
        size_t need;
        unsigned char *dst;

        if (!ext)
            continue;
        at = number(ext, "byteOffset", 0);
        length = number(ext, "byteLength", -1);
        stride = number(ext, "byteStride", -1);
        count = number(ext, "count", -1);
        mode_item = cJSON_GetObjectItemCaseSensitive(ext, "mode");
        filter_item = cJSON_GetObjectItemCaseSensitive(ext, "filter");
        mode = cJSON_IsString(mode_item) ? mode_item->valuestring : "";
        filter = cJSON_IsString(filter_item) ? filter_item->valuestring : "NONE";
        if (at < 0 || length < 0 || stride <= 0 || count < 0 ||
            (size_t)at + (size_t)length > bin_size)
            die("a compressed view does not fit the binary chunk");
        need = (size_t)stride * (size_t)count;
        while (out_size + need + 16 > cap) {
            cap *= 2;
            out = realloc(out, cap);
            if (!out)
                die("out of memory");
        }
        out_size = (out_size + 15) & ~(size_t)15;
        dst = out + out_size;
        if (strcmp(mode, "ATTRIBUTES") == 0)
            rc = meshopt_decodeVertexBuffer(dst, (size_t)count, (size_t)stride, bin + at,
                                            (size_t)length);
        else if (strcmp(mode, "TRIANGLES") == 0)
            rc = meshopt_decodeIndexBuffer(dst, (size_t)count, (size_t)stride, bin + at,
                                           (size_t)length);
        else
            rc = meshopt_decodeIndexSequence(dst, (size_t)count, (size_t)stride, bin + at,
                                             (size_t)length);
        if (rc != 0)
            die("meshopt refused a view");
        if (strcmp(filter, "QUATERNION") == 0)
            meshopt_decodeFilterQuat(dst, (size_t)count, (size_t)stride);
        else if (strcmp(filter, "EXPONENTIAL") == 0)
            meshopt_decodeFilterExp(dst, (size_t)count, (size_t)stride);
        else if (strcmp(filter, "OCTAHEDRAL") == 0)
            meshopt_decodeFilterOct(dst, (size_t)count, (size_t)stride);
        set_number(view, "buffer", 0);
        set_number(view, "byteOffset", (double)out_size);
        set_number(view, "byteLength", (double)need);
        cJSON_DeleteItemFromObjectCaseSensitive(view, "extensions");
        out_size += need;
    }
    {
        char *text = cJSON_PrintUnformatted(js);
        const uint32_t tl = (uint32_t)strlen(text), tlp = (tl + 3u) & ~3u;
        const uint32_t bl = (uint32_t)((out_size + 3) & ~(size_t)3);
        const uint32_t header[3] = {0x46546C67u, 2u, 12u + 8u + tlp + 8u + bl};
        const uint32_t jchunk[2] = {tlp, 0x4E4F534Au}, bchunk[2] = {bl, 0x004E4942u};
        FILE *o = fopen(argv[2], "wb");
        uint32_t i;
        int ok;
        if (!o)
            die("cannot write the output");
        ok = fwrite(header, 4, 3, o) == 3 && fwrite(jchunk, 4, 2, o) == 2 &&
             fwrite(text, 1, tl, o) == tl;
        for (i = tl; i < tlp; ++i)
            ok = ok && fputc(' ', o) != EOF;
        ok = ok && fwrite(bchunk, 4, 2, o) == 2 && fwrite(out, 1, out_size, o) == out_size;
        for (i = (uint32_t)out_size; i < bl; ++i)
            ok = ok && fputc(0, o) != EOF;
        if (fclose(o) != 0 || !ok)
            die("cannot write the output");
        free(text);
    }
    cJSON_Delete(js);
    free(json);
    free(out);
    free(d);
    return 0;
}
