/* SPDX-License-Identifier: MIT */
/* glossprint convert: HDR in, any format of the image layer out. */
#include "cli.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

static void
usage(FILE *fp)
{
    fprintf(fp,
            "usage: glossprint convert [options] IN OUT\n\n"
            "Converts an HDR image (OpenEXR, Radiance RGBE, PFM) to the format OUT's extension\n"
            "names: .exr (linear), .hdr/.pic (Radiance RGBE, run-length encoded), .pfm,\n"
            ".png or .tif (sRGB, values above 1 clipped). '-' reads standard input or writes\n"
            "standard output (then --format is needed). The output is written under a\n"
            "temporary name and renamed into place, so a failure leaves no file.\n\n"
            "  --exposure STOPS   multiply by 2^STOPS first (default 0)\n"
            "  --bits 8|16        PNG and TIFF sample depth (default 8)\n"
            "  --half             OpenEXR: half channels instead of float\n"
            "  --format NAME      exr, hdr, pfm, png or tif, overriding the extension\n"
            "  --primaries NAME   OpenEXR output: rec709 (default), xyz (CIE XYZ) or ap0\n"
            "                     (ACES), with the chromaticities attribute\n"
            "  --adapt-white      adapt the input's white point to D65 (Bradford) instead of\n"
            "                     converting through XYZ as OpenEXR does\n"
            "  --quiet            no warnings\n"
            "  --help             this text\n");
}

/* Chromaticities by name: CIE XYZ as OpenEXR's own XYZ files declare it, ACES AP0 (SMPTE ST
 * 2065-1). NULL for an unknown name. */
static const float *
parse_primaries(const char *name, bool *known)
{
    static const float xyz[8] = {1.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 1.0f / 3, 1.0f / 3};
    static const float ap0[8] = {0.7347f, 0.2653f, 0.0f,     1.0f,
                                 0.0001f, -0.077f, 0.32168f, 0.33767f};
    *known = true;
    if (strcmp(name, "xyz") == 0)
        return xyz;
    if (strcmp(name, "ap0") == 0)
        return ap0;
    *known = strcmp(name, "rec709") == 0;
    return NULL;
}

static gp_format
parse_format(const char *name)
{
    char path[32];
    snprintf(path, sizeof path, "x.%s", name);
    return gp_format_from_path(path);
}

int
cmd_convert(int argc, char **argv)
{
    static const struct option options[] = {{"exposure", required_argument, NULL, 'e'},
                                            {"bits", required_argument, NULL, 'b'},
                                            {"half", no_argument, NULL, 'H'},
                                            {"format", required_argument, NULL, 'f'},
                                            {"quiet", no_argument, NULL, 'q'},
                                            {"primaries", required_argument, NULL, 'P'},
                                            {"adapt-white", no_argument, NULL, 'A'},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    cli_common common = {false, 0, false};
    bool known;
    gp_write_options wo = GP_WRITE_OPTIONS_INIT;
    long bits = 8;
    int opt;
    optind = 1;
    opterr = 0;
    while ((opt = getopt_long(argc, argv, "e:b:Hf:qP:Ah", options, NULL)) != -1) {
        switch (opt) {
        case 'e':
            if (!cli_parse_double(optarg, -100, 100, &wo.exposure_stops))
                return cli_usage_error("convert",
                                       "--exposure needs a number of stops in "
                                       "[-100, 100], not '%s'",
                                       optarg);
            break;
        case 'b':
            if (!cli_parse_int(optarg, 8, 16, &bits) || (bits != 8 && bits != 16))
                return cli_usage_error("convert", "--bits must be 8 or 16, not '%s'", optarg);
            break;
        case 'H':
            wo.exr_half = 1;
            break;
        case 'f':
            wo.format = parse_format(optarg);
            if (wo.format == GP_FORMAT_UNKNOWN)
                return cli_usage_error("convert", "unknown --format '%s'", optarg);
            break;
        case 'q':
            common.quiet = true;
            break;
        case 'P':
            wo.exr_chromaticities = parse_primaries(optarg, &known);
            if (!known)
                return cli_usage_error("convert",
                                       "--primaries must be rec709, xyz or ap0, not '%s'", optarg);
            break;
        case 'A':
            common.adapt_white = true;
            break;
        case 'h':
            usage(stdout);
            return CLI_OK;
        default:
            return cli_usage_error("convert", "unknown option or missing value '%s'",
                                   argv[optind - 1]);
        }
    }
    if (argc - optind != 2)
        return cli_usage_error("convert", "needs an input and an output");
    const char *in = argv[optind], *out = argv[optind + 1];
    wo.bits = (int)bits;
    if (wo.format == GP_FORMAT_UNKNOWN && gp_format_from_path(out) == GP_FORMAT_UNKNOWN)
        return cli_usage_error("convert",
                               "cannot tell the format of '%s' (use .exr, .hdr, .pic, .pfm, "
                               ".png, .tif or --format)",
                               out);
    if (cli_same_file(in, out))
        return cli_usage_error("convert", "the output '%s' is the input", out);
    gp_ctx *ctx = cli_ctx_create(&common);
    if (!ctx)
        return CLI_IO;
    gp_image *img;
    gp_status st = gp_image_read(ctx, in, &img);
    if (st == GP_OK) {
        st = gp_image_write(ctx, img, out, &wo);
        gp_image_destroy(img);
    }
    int code = st == GP_OK ? CLI_OK : cli_error(cli_exit_code(st), "%s", gp_ctx_last_error(ctx));
    code = cli_finish(ctx, code);
    gp_ctx_destroy(ctx);
    return code;
}
