/* SPDX-License-Identifier: MIT */
/* The test harness (see gptest.h). Test code may keep globals; the library may not. */
#include "gptest.h"
#include "image/image.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static int failures;
static long live_blocks;
static long allocations;
static long fail_at;
static char last_message[2048];
static char last_warning[2048];
static char tmpdir[512];
static char *cli_out;
static char *cli_err;
static char small_disk[600];

void
gpt_fail_at(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "%s:%d: ", file, line);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    failures++;
}

static void
remove_tree(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    char path[1024];
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat sb;
        if (lstat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
            remove_tree(path);
        else
            unlink(path);
    }
    closedir(d);
    rmdir(dir);
}

static void
cleanup(void)
{
    if (small_disk[0])
        umount(small_disk);
    if (tmpdir[0] && !getenv("GPT_KEEP")) {
        char side[600];
        remove_tree(tmpdir);
        snprintf(side, sizeof side, "%s.stdout", tmpdir);
        unlink(side);
        snprintf(side, sizeof side, "%s.stderr", tmpdir);
        unlink(side);
    }
    free(cli_out);
    free(cli_err);
}

_Noreturn void
gpt_abort(void)
{
    cleanup();
    exit(1);
}

_Noreturn void
gpt_skip(const char *why)
{
    const char *ci = getenv("CI");
    if (ci && strcmp(ci, "true") == 0) {
        fprintf(stderr, "FAIL (CI=true, cannot skip): %s\n", why);
        cleanup();
        exit(1);
    }
    fprintf(stderr, "SKIP: %s\n", why);
    cleanup();
    exit(77);
}

int
gpt_main(const gpt_case *cases, size_t count, int argc, char **argv)
{
    int ran = 0;
    for (size_t i = 0; i < count; i++) {
        if (argc > 1 && strcmp(argv[1], cases[i].name) != 0)
            continue;
        fprintf(stderr, "-- %s\n", cases[i].name);
        cases[i].fn();
        ran++;
    }
    cleanup();
    if (ran == 0) {
        fprintf(stderr, "no case named %s\n", argc > 1 ? argv[1] : "(none)");
        return 1;
    }
    fprintf(stderr, "%d case(s), %d failure(s)\n", ran, failures);
    return failures ? 1 : 0;
}

/* Each block carries its size in front so that the count of live blocks is exact. */
static void *
counting_alloc(void *user, size_t size)
{
    (void)user;
    allocations++;
    if (fail_at > 0 && --fail_at == 0)
        return NULL;
    void *p = malloc(size);
    if (p)
        live_blocks++;
    return p;
}

static void
counting_free(void *user, void *ptr)
{
    (void)user;
    live_blocks--;
    free(ptr);
}

static void
record_message(void *user, gp_log_level level, gp_status status, const char *message)
{
    (void)user;
    (void)status;
    if (level == GP_LOG_ERROR)
        snprintf(last_message, sizeof last_message, "%s", message);
    else if (level == GP_LOG_WARNING)
        snprintf(last_warning, sizeof last_warning, "%s", message);
    if (strchr(message, '\n'))
        gpt_fail_at(__FILE__, __LINE__, "message has a newline: %s", message);
}

gp_ctx *
gpt_ctx(void)
{
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    return gpt_ctx_from(&config);
}

gp_ctx *
gpt_ctx_from(const gp_ctx_config *base)
{
    gp_ctx_config config = *base;
    config.alloc = counting_alloc;
    config.free = counting_free;
    config.message = record_message;
    gp_ctx *ctx = NULL;
    if (gp_ctx_create(&config, &ctx) != GP_OK) {
        gpt_fail_at(__FILE__, __LINE__, "gp_ctx_create failed");
        gpt_abort();
    }
    last_message[0] = last_warning[0] = '\0';
    return ctx;
}

void
gpt_ctx_destroy(gp_ctx *ctx)
{
    gp_ctx_destroy(ctx);
    if (live_blocks != 0)
        gpt_fail_at(__FILE__, __LINE__, "%ld block(s) leaked", live_blocks);
    live_blocks = 0;
}

void
gpt_fail_allocation(long n)
{
    fail_at = n;
}

long
gpt_allocation_count(void)
{
    return allocations;
}

const char *
gpt_last_message(void)
{
    return last_message;
}

const char *
gpt_last_warning(void)
{
    return last_warning;
}

const char *
gpt_data(const char *relative)
{
    static char path[1024];
    struct stat sb;
    if (stat(GP_DATA_DIR, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        char why[1200];
        snprintf(why, sizeof why, "shared data folder %s is missing", GP_DATA_DIR);
        gpt_skip(why);
    }
    snprintf(path, sizeof path, "%s/%s", GP_DATA_DIR, relative);
    return path;
}

const char *
gpt_tmpdir(void)
{
    if (!tmpdir[0]) {
        const char *base = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
        snprintf(tmpdir, sizeof tmpdir, "%s/gptest-XXXXXX", base);
        if (!mkdtemp(tmpdir)) {
            gpt_fail_at(__FILE__, __LINE__, "mkdtemp: %s", strerror(errno));
            gpt_abort();
        }
    }
    return tmpdir;
}

const char *
gpt_tmp(const char *name)
{
    static char paths[8][1024];
    static int next;
    char *p = paths[next++ % 8];
    snprintf(p, 1024, "%s/%s", gpt_tmpdir(), name);
    return p;
}

static char *
slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return calloc(1, 1);
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *buf = malloc((size_t)(n > 0 ? n : 0) + 1);
    size_t got = buf ? fread(buf, 1, (size_t)(n > 0 ? n : 0), fp) : 0;
    if (buf)
        buf[got] = '\0';
    fclose(fp);
    return buf;
}

int
gpt_cli(const char *args)
{
    return gpt_cli_timed(0, args);
}

int
gpt_clif(const char *fmt, ...)
{
    static char args[16384];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof args) {
        fprintf(stderr, "gpt_clif: the command is longer than %zu bytes\n", sizeof args);
        abort();
    }
    return gpt_cli(args);
}

int
gpt_cli_timed(int seconds, const char *args)
{
    char out_path[1100], err_path[1100];
    snprintf(out_path, sizeof out_path, "%s.stdout", gpt_tmpdir());
    snprintf(err_path, sizeof err_path, "%s.stderr", gpt_tmpdir());
    size_t n = strlen(args) + 2 * sizeof out_path + strlen(GP_CLI_PATH) + 64;
    char *cmd = malloc(n);
    if (!cmd)
        gpt_abort();
    /* Standard input is closed off unless the arguments redirect it themselves. */
    char limit[32] = "";
    if (seconds > 0)
        snprintf(limit, sizeof limit, "timeout -s KILL %d ", seconds);
    n += sizeof limit;
    cmd = realloc(cmd, n);
    if (!cmd)
        gpt_abort();
    snprintf(cmd, n, "%s%s %s >'%s' 2>'%s' %s", limit, GP_CLI_PATH, args, out_path, err_path,
             strchr(args, '<') ? "" : "</dev/null");
    int rc = system(cmd);
    free(cmd);
    free(cli_out);
    free(cli_err);
    cli_out = slurp(out_path);
    cli_err = slurp(err_path);
    if (rc == -1 || !WIFEXITED(rc))
        return -1;
    return WEXITSTATUS(rc);
}

const char *
gpt_cli_stdout(void)
{
    return cli_out ? cli_out : "";
}

const char *
gpt_cli_stderr(void)
{
    return cli_err ? cli_err : "";
}

void
gpt_write_file(const char *path, const void *data, size_t size)
{
    FILE *fp = fopen(path, "wb");
    if (!fp || fwrite(data, 1, size, fp) != size) {
        gpt_fail_at(__FILE__, __LINE__, "cannot write %s", path);
        gpt_abort();
    }
    fclose(fp);
}

/* The whole file at `path` (malloc'd, *n bytes); fails the case if it cannot be read. */
static unsigned char *
file_bytes(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp != NULL);
    GPT_REQUIRE(fseek(fp, 0, SEEK_END) == 0);
    long size = ftell(fp);
    GPT_REQUIRE(size >= 0 && fseek(fp, 0, SEEK_SET) == 0);
    unsigned char *data = malloc((size_t)size + 1);
    GPT_REQUIRE(data != NULL);
    *n = fread(data, 1, (size_t)size, fp);
    fclose(fp);
    return data;
}

bool
gpt_same_file(const char *a, const char *b)
{
    size_t na, nb;
    unsigned char *x = file_bytes(a, &na), *y = file_bytes(b, &nb);
    bool same = na == nb && memcmp(x, y, na) == 0;
    if (!same)
        fprintf(stderr, "%s (%zu bytes) and %s (%zu bytes) differ\n", a, na, b, nb);
    free(x);
    free(y);
    return same;
}

bool
gpt_file_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

int
gpt_dir_count(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    closedir(d);
    return n;
}

gp_image *
gpt_real_image(gp_ctx *ctx, const char *name, int width, int height)
{
    char rel[256];
    snprintf(rel, sizeof rel, "hdri/%s.exr", name);
    gp_image *full, *small;
    GPT_OK(gp_image_read(ctx, gpt_data(rel), &full));
    GPT_OK(gp_image_resize(ctx, full, width, height, &small));
    gp_image_destroy(full);
    return small;
}

void
gpt_realize(const gp_gamut *g, const gp_appearance *app, const uint8_t q[4], double *out)
{
    int dims = 3 * gp_appearance_frames(app);
    float ink[4] = {q[0], q[1], q[2], q[3]};
    gp_blend b;
    gp_gamut_blend(g, ink, &b);
    const float *tab = gp_appearance_table(app);
    for (int d = 0; d < dims; d++)
        out[d] = 0;
    for (int j = 0; j < b.count; j++)
        for (int d = 0; d < dims; d++)
            out[d] += (double)b.weight[j] * tab[(size_t)b.index[j] * (size_t)dims + (size_t)d];
    /* as displayed: clipped at the normalizer's white (glare) */
    for (int d = 0; d < dims; d++)
        out[d] = out[d] < 1 ? out[d] : 1;
}

void
gpt_put(gpt_buf *b, const void *p, size_t n)
{
    GPT_REQUIRE(b->len + n <= sizeof b->data);
    memcpy(b->data + b->len, p, n);
    b->len += n;
}

void
gpt_put_str(gpt_buf *b, const char *s)
{
    gpt_put(b, s, strlen(s));
}

const char *
gpt_small_disk(int kib)
{
    if (small_disk[0])
        return small_disk;
    char dir[600], opts[64];
    snprintf(dir, sizeof dir, "%s/disk", gpt_tmpdir());
    snprintf(opts, sizeof opts, "size=%dk,mode=0755", kib);
    if (mkdir(dir, 0755) != 0 || mount("tmpfs", dir, "tmpfs", 0, opts) != 0) {
        fprintf(stderr, "note: no tmpfs could be mounted (%s): RLIMIT_FSIZE instead\n",
                strerror(errno));
        return NULL;
    }
    snprintf(small_disk, sizeof small_disk, "%s", dir);
    return small_disk;
}

int
gpt_dir_count_matching(const char *dir, const char *part)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL)
        if (strstr(e->d_name, part))
            n++;
    if (d)
        closedir(d);
    return n;
}
