/* SPDX-License-Identifier: MIT */
/* glossprint info: what an HDR file holds and how its luminance is spread. */
#include "cli.h"
#include "arg_loop.h"
#include "context.h"
#include "json_string.h"
#include "messages.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
    "usage: glossprint info [--json] [--quiet] FILE...\n\n"
    "Describes each HDR image (OpenEXR, Radiance RGBE, PFM; '-' reads standard\n"
    "input): format, size, channels, pixel type, compression, chromaticities,\n"
    "repaired pixels, and its luminance (Rec.709 Y after conversion to linear\n"
    "Rec.709): smallest non-zero, largest, key exp(mean(log(1e-5 + Y))) and the\n"
    "dynamic range in stops.\n\n"
    "  --json     one JSON object per file, one per line\n"
    "  --quiet    no warnings\n"
    "  --adapt-white  adapt a file's white point to D65 (Bradford) instead of\n"
    "             converting through XYZ as OpenEXR does\n"
    "  --help     this text\n\n"
    "Exit codes: 0 all read, 1 usage error, 2 a file is bad, 3 I/O failure (the\n"
    "worst over all files; every file is still tried).\n";

static const cli_help help = {usage_text, false};

static void
print_text(const char *path, const gp_image *img, const gp_image_stats *s)
{
    const gp_image_info *info = gp_image_get_info(img);
    printf("%s:\n", path);
    printf("  format:         %s\n", gp_format_name(info->format));
    printf("  size:           %d x %d\n", (int)gp_image_width(img), (int)gp_image_height(img));
    printf("  channels:       %s\n", info->channels);
    printf("  pixel type:     %s\n", info->pixel_type);
    printf("  compression:    %s\n", info->compression);
    if (info->has_chromaticities) {
        const float *c = info->chromaticities;
        printf("  chromaticities: R %.4f,%.4f G %.4f,%.4f B %.4f,%.4f W %.4f,%.4f\n", c[0], c[1],
               c[2], c[3], c[4], c[5], c[6], c[7]);
    } else {
        printf("  chromaticities: none (Rec.709 assumed)\n");
    }
    printf("  repaired:       %llu NaN, %llu +Inf, %llu negative\n",
           (unsigned long long)info->repaired_nan, (unsigned long long)info->repaired_posinf,
           (unsigned long long)info->repaired_negative);
    if (info->note[0])
        printf("  note:           %s\n", info->note);
    printf("  luminance:      min non-zero %.6g, max %.6g, key %.6g\n", s->y_min_nonzero, s->y_max,
           s->key);
    printf("  dynamic range:  %.2f stops\n", s->range_stops);
    printf("  mean RGB:       %.6g %.6g %.6g\n", s->mean_rgb[0], s->mean_rgb[1], s->mean_rgb[2]);
}

static void
print_json(const char *path, const gp_image *img, const gp_image_stats *s)
{
    const gp_image_info *info = gp_image_get_info(img);
    printf("{\"path\":");
    cli_json_string(stdout, path);
    printf(",\"format\":\"%s\",\"width\":%d,\"height\":%d,\"channels\":",
           gp_format_name(info->format), (int)gp_image_width(img), (int)gp_image_height(img));
    cli_json_string(stdout, info->channels);
    printf(",\"pixel_type\":");
    cli_json_string(stdout, info->pixel_type);
    printf(",\"compression\":");
    cli_json_string(stdout, info->compression);
    printf(",\"chromaticities\":");
    if (info->has_chromaticities) {
        printf("[");
        for (int i = 0; i < 8; i++)
            printf("%s%.9g", i ? "," : "", (double)info->chromaticities[i]);
        printf("]");
    } else {
        printf("null");
    }
    printf(",\"key\":%.9g,\"y_max\":%.9g,\"y_min_nonzero\":%.9g,\"range_stops\":%.9g", s->key,
           s->y_max, s->y_min_nonzero, s->range_stops);
    printf(",\"mean_rgb\":[%.9g,%.9g,%.9g]", s->mean_rgb[0], s->mean_rgb[1], s->mean_rgb[2]);
    printf(",\"repaired\":{\"nan\":%llu,\"posinf\":%llu,\"negative\":%llu}",
           (unsigned long long)info->repaired_nan, (unsigned long long)info->repaired_posinf,
           (unsigned long long)info->repaired_negative);
    printf(",\"note\":");
    cli_json_string(stdout, info->note);
    printf("}\n");
}

int
cmd_info(int argc, char **argv)
{
    cli_common common = {false, 0, false};
    bool json = false;
    /* every argument that is not an option is a file: they are read in turn */
    const char **files = calloc((size_t)argc, sizeof *files);
    if (!files)
        return cli_error(CLI_IO, "out of memory");
    int nfiles = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (strcmp(arg, "-j") == 0 || strcmp(arg, "--json") == 0) {
            json = true;
        } else {
            const char *file = NULL;
            int rc = cli_shared_arg("info", argc, argv, &i, &common, &help, &file, 1);
            if (rc >= 0) {
                free(files);
                return rc;
            }
            if (file)
                files[nfiles++] = file;
        }
    }
    gp_ctx *ctx = nfiles ? cli_ctx_create(&common) : NULL;
    if (!ctx) {
        free(files);
        return nfiles ? CLI_IO : cli_usage_error("info", "no file given");
    }
    int worst = CLI_OK;
    for (int i = 0; i < nfiles; i++) {
        gp_image *img;
        gp_image_stats stats = GP_IMAGE_STATS_INIT;
        gp_status st = gp_image_read(ctx, files[i], &img);
        if (st != GP_OK) {
            cli_error(cli_exit_code(st), "%s", gp_ctx_last_error(ctx));
            int code = cli_exit_code(st);
            worst = code > worst ? code : worst;
            continue;
        }
        gp_image_compute_stats(img, &stats);
        if (json)
            print_json(files[i], img, &stats);
        else
            print_text(files[i], img, &stats);
        gp_image_destroy(img);
    }
    if (fflush(stdout) != 0)
        worst = cli_error(CLI_IO, "-: cannot write to standard output");
    gp_ctx_destroy(ctx);
    free(files);
    return worst;
}
