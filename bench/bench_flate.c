/* SPDX-License-Identifier: MIT */
/*
 * The PDF image's deflaters side by side, on one thread: the rows of a job's image (inflated
 * from a PDF that `glossprint separate` wrote) are cut into the pieces src/press/sep_flate.c
 * makes (whole rows, at least 512 KiB), and each way of deflating them is timed in process
 * CPU time, with the bytes it makes:
 *   - zlib level 1, raw, each piece ended by a sync flush, zlib's adler32 (the PDF until
 *     igzip);
 *   - libdeflate level 1, each piece a whole zlib stream (one image XObject a piece, the
 *     TIFF's deflater);
 *   - igzip (ISA-L) levels 0 to 3, raw, each piece ended by a sync flush, isal_adler32 (level
 *     1 is the PDF now);
 *   - the Adler-32 alone: zlib's, libdeflate's and ISA-L's.
 *
 * usage: bench_flate JOB.pdf [ROUNDS]   (8-bit job; ROUNDS of each, default 3)
 */
#include <isa-l/igzip_lib.h>
#include <libdeflate.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <zlib.h>

#define PIECE_BYTES (512u * 1024u)

static double
cpu_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

/* The file's bytes (malloc'd), or NULL. */
static uint8_t *
slurp(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    if (!fp || fseek(fp, 0, SEEK_END) != 0)
        return NULL;
    long size = ftell(fp);
    uint8_t *d = size > 0 ? malloc((size_t)size) : NULL;
    rewind(fp);
    if (!d || fread(d, 1, (size_t)size, fp) != (size_t)size) {
        free(d);
        d = NULL;
    }
    fclose(fp);
    *n = (size_t)size;
    return d;
}

/* The first "/Key N" number after `at` in the image's dictionary, or -1. */
static long
dict_number(const char *dict, const char *key)
{
    const char *p = strstr(dict, key);
    return p ? strtol(p + strlen(key), NULL, 10) : -1;
}

/* The image's rows (malloc'd) and their width in bytes, inflated from the PDF. */
static uint8_t *
image_rows(const uint8_t *file, size_t n, size_t *len, size_t *row_bytes)
{
    const char *dict = NULL;
    for (size_t i = 0; i + 15 < n && !dict; i++)
        if (memcmp(file + i, "/Subtype /Image", 15) == 0)
            dict = (const char *)file + i;
    if (!dict)
        return NULL;
    long w = dict_number(dict, "/Width "), h = dict_number(dict, "/Height ");
    const char *start = strstr(dict, "stream\n");
    if (w <= 0 || h <= 0 || !start)
        return NULL;
    start += 7;
    *row_bytes = (size_t)w * 5;
    *len = *row_bytes * (size_t)h;
    uint8_t *rows = malloc(*len);
    if (!rows)
        return NULL;
    z_stream z;
    memset(&z, 0, sizeof z);
    inflateInit(&z);
    z.next_in = (Bytef *)(uintptr_t)start;
    z.avail_in = (uInt)(n - (size_t)(start - (const char *)file));
    z.next_out = rows;
    z.avail_out = (uInt)*len;
    int rc = inflate(&z, Z_FINISH);
    inflateEnd(&z);
    if (rc != Z_STREAM_END || z.avail_out != 0) {
        free(rows);
        return NULL;
    }
    return rows;
}

enum {
    ZLIB_1,
    LIBDEFLATE_1,
    IGZIP_0,
    IGZIP_1,
    IGZIP_2,
    IGZIP_3,
    ADLER_ZLIB,
    ADLER_LIBDEFLATE,
    ADLER_ISAL,
    WAYS
};

static const char *const names[WAYS] = {
    "zlib level 1, sync-flushed pieces (+ zlib adler32)",
    "libdeflate level 1, a zlib stream a piece",
    "igzip level 0, sync-flushed pieces (+ isal_adler32)",
    "igzip level 1, sync-flushed pieces (+ isal_adler32)",
    "igzip level 2, sync-flushed pieces (+ isal_adler32)",
    "igzip level 3, sync-flushed pieces (+ isal_adler32)",
    "adler32 alone: zlib",
    "adler32 alone: libdeflate",
    "adler32 alone: ISA-L",
};

static const uint32_t igzip_buf[4] = {ISAL_DEF_LVL0_DEFAULT, ISAL_DEF_LVL1_DEFAULT,
                                      ISAL_DEF_LVL2_DEFAULT, ISAL_DEF_LVL3_DEFAULT};

/* One way over all the pieces: the bytes made (0 for the checksums alone), or -1. */
static long long
run(int way, const uint8_t *rows, size_t len, size_t piece, uint8_t *out, size_t cap,
    uint8_t *level_buf, struct libdeflate_compressor *ld, uint32_t *adler)
{
    long long total = 0;
    z_stream z;
    memset(&z, 0, sizeof z);
    if (way == ZLIB_1 && deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        return -1;
    uint32_t a = 1;
    for (size_t at = 0; at < len; at += piece) {
        size_t n = len - at < piece ? len - at : piece;
        const uint8_t *in = rows + at;
        if (way == ZLIB_1) {
            deflateReset(&z);
            z.next_in = (Bytef *)(uintptr_t)in;
            z.avail_in = (uInt)n;
            z.next_out = out;
            z.avail_out = (uInt)cap;
            if (deflate(&z, Z_SYNC_FLUSH) != Z_OK || z.avail_in)
                return -1;
            total += (long long)(cap - z.avail_out);
            a = (uint32_t)adler32(a, in, (uInt)n);
        } else if (way == LIBDEFLATE_1) {
            size_t made = libdeflate_zlib_compress(ld, in, n, out, cap);
            if (!made)
                return -1;
            total += (long long)made;
        } else if (way >= IGZIP_0 && way <= IGZIP_3) {
            struct isal_zstream s;
            isal_deflate_init(&s);
            s.level = (uint32_t)(way - IGZIP_0);
            s.level_buf = level_buf;
            s.level_buf_size = igzip_buf[s.level];
            s.gzip_flag = IGZIP_DEFLATE;
            s.flush = SYNC_FLUSH;
            s.next_in = (uint8_t *)(uintptr_t)in;
            s.avail_in = (uint32_t)n;
            s.next_out = out;
            s.avail_out = (uint32_t)cap;
            if (isal_deflate(&s) != COMP_OK || s.avail_in)
                return -1;
            total += (long long)(cap - s.avail_out);
            a = isal_adler32(a, in, n);
        } else if (way == ADLER_ZLIB) {
            a = (uint32_t)adler32(a, in, (uInt)n);
        } else if (way == ADLER_LIBDEFLATE) {
            a = libdeflate_adler32(a, in, n);
        } else {
            a = isal_adler32(a, in, n);
        }
    }
    if (way == ZLIB_1)
        deflateEnd(&z);
    *adler = a;
    return total;
}

int
main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_flate JOB.pdf [ROUNDS]\n");
        return 2;
    }
    int rounds = argc > 2 ? atoi(argv[2]) : 3;
    size_t n = 0, len = 0, row_bytes = 0;
    uint8_t *file = slurp(argv[1], &n);
    uint8_t *rows = file ? image_rows(file, n, &len, &row_bytes) : NULL;
    if (!rows) {
        fprintf(stderr, "bench_flate: %s: no 8-bit image stream read\n", argv[1]);
        return 1;
    }
    free(file);
    size_t piece = (PIECE_BYTES + row_bytes - 1) / row_bytes * row_bytes;
    size_t cap = piece + piece / 8 + 1024;
    uint8_t *out = malloc(cap);
    uint8_t *level_buf = malloc(ISAL_DEF_LVL3_DEFAULT);
    struct libdeflate_compressor *ld = libdeflate_alloc_compressor(1);
    if (!out || !level_buf || !ld)
        return 1;
    printf("%s: %zu bytes of rows, pieces of %zu bytes (%zu rows), %d rounds\n\n", argv[1], len,
           piece, piece / row_bytes, rounds);
    printf("| deflater | CPU, each round | bytes |\n|---|---|---|\n");
    for (int way = 0; way < WAYS; way++) {
        printf("| %s |", names[way]);
        long long bytes = 0;
        uint32_t adler = 0;
        for (int r = 0; r < rounds; r++) {
            double t0 = cpu_seconds();
            bytes = run(way, rows, len, piece, out, cap, level_buf, ld, &adler);
            printf(" %.3f s", cpu_seconds() - t0);
            if (bytes < 0)
                return 1;
        }
        printf(" | %lld |\n", bytes);
        fflush(stdout);
    }
    libdeflate_free_compressor(ld);
    free(level_buf);
    free(out);
    free(rows);
    return 0;
}
