/* SPDX-License-Identifier: MIT */
/* glossprint info: what an HDR file holds and how its luminance is spread. */
#include "cli.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

static void
usage(FILE *fp)
{
    fprintf(fp, "usage: glossprint info [--json] [--quiet] FILE...\n\n"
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
                "worst over all files; every file is still tried).\n");
}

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
    static const struct option options[] = {{"json", no_argument, NULL, 'j'},
                                            {"quiet", no_argument, NULL, 'q'},
                                            {"adapt-white", no_argument, NULL, 'A'},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    cli_common common = {false, 0, false};
    bool json = false;
    int opt;
    optind = 1;
    opterr = 0;
    while ((opt = getopt_long(argc, argv, "jqh", options, NULL)) != -1) {
        switch (opt) {
        case 'j':
            json = true;
            break;
        case 'q':
            common.quiet = true;
            break;
        case 'A':
            common.adapt_white = true;
            break;
        case 'h':
            usage(stdout);
            return CLI_OK;
        default:
            return cli_usage_error("info", "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (optind >= argc)
        return cli_usage_error("info", "no file given");
    gp_ctx *ctx = cli_ctx_create(&common);
    if (!ctx)
        return CLI_IO;
    int worst = CLI_OK;
    for (int i = optind; i < argc; i++) {
        gp_image *img;
        gp_image_stats stats;
        gp_status st = gp_image_read(ctx, argv[i], &img);
        if (st != GP_OK) {
            cli_error(cli_exit_code(st), "%s", gp_ctx_last_error(ctx));
            int code = cli_exit_code(st);
            worst = code > worst ? code : worst;
            continue;
        }
        gp_image_compute_stats(img, &stats);
        if (json)
            print_json(argv[i], img, &stats);
        else
            print_text(argv[i], img, &stats);
        gp_image_destroy(img);
    }
    if (fflush(stdout) != 0)
        worst = cli_error(CLI_IO, "-: cannot write to standard output");
    gp_ctx_destroy(ctx);
    return worst;
}
