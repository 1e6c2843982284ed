/*
 * skc_memory.h - the converter's memory ceiling (skelconv --max-memory).
 *
 * assimp trusts the counts a file's header claims and allocates for them
 * before reading a single vertex: a 309-byte file claiming 353,535,235,358
 * vertices made it take 16 GB for 53 s. The CLI therefore sets the process
 * a ceiling before it imports anything; past it an allocation fails, assimp
 * turns that into std::bad_alloc, and the importer reports the file
 * (skc_import_desc.max_memory, skc_import_oom.c).
 *
 * The ceiling is a limit on the address space the process may add to what
 * it has mapped when the ceiling is set (RLIMIT_AS, raised by that much), so
 * a program's own start-up mappings do not count against it. It is
 * process-wide: a library caller that wants one sets it itself.
 */
#ifndef SKC_MEMORY_H
#define SKC_MEMORY_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The default ceiling: 4 GiB or half the machine's memory, whichever is
 * smaller (4 GiB when the machine's memory cannot be read). */
uint64_t skc_memory_default_ceiling(void);

/* The smallest ceiling skc_memory_parse accepts (16 MiB). */
#define SKC_MEMORY_MIN_CEILING (16ull * 1024 * 1024)

/* Parse a size: a number with an optional unit K, M, G or T (powers of
 * 1024; "KiB", "MB", ... are read the same), or "none" for no ceiling
 * (*out = 0). Returns 0, or -1 when text is not such a size or is below
 * SKC_MEMORY_MIN_CEILING. */
int skc_memory_parse(const char *text, uint64_t *out);

/* Let the process map at most bytes more than it has now (0: no ceiling,
 * nothing changes). Returns 0, or -1 when the system refuses; error then
 * says why. A build with AddressSanitizer sets none: its operator new stops
 * the process on a failed allocation instead of throwing std::bad_alloc. */
int skc_memory_set_ceiling(uint64_t bytes, char *error, size_t error_size);

#ifdef __cplusplus
}
#endif

#endif /* SKC_MEMORY_H */
