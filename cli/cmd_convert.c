/* SPDX-License-Identifier: MIT */
/* glossprint convert: HDR in, any format of the image layer out. */
#include "cli.h"
#include "arg_loop.h"
#include "context.h"
#include "messages.h"
#include "numbers.h"
#include "paths.h"

#include <stdio.h>
#include <string.h>

static const char usage_text[] =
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
    "  --help             this text\n";

static const cli_help help = {usage_text, false};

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
    cli_common common = {false, 0, false};
    bool known;
    gp_write_options wo = GP_WRITE_OPTIONS_INIT;
    long bits = 8;
    const char *pos[2] = {NULL, NULL};
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        bool has = val != NULL;
#define IS(short_name, long_name) (strcmp(arg, short_name) == 0 || strcmp(arg, long_name) == 0)
        if (IS("-e", "--exposure")) {
            if (!has || !cli_parse_double(val, -100, 100, &wo.exposure_stops))
                return cli_usage_error("convert",
                                       "--exposure needs a number of stops in "
                                       "[-100, 100], not '%s'",
                                       has ? val : "");
            i++;
        } else if (IS("-b", "--bits")) {
            if (!has || !cli_parse_int(val, 8, 16, &bits) || (bits != 8 && bits != 16))
                return cli_usage_error("convert", "--bits must be 8 or 16, not '%s'",
                                       has ? val : "");
            i++;
        } else if (IS("-H", "--half")) {
            wo.exr_half = 1;
        } else if (IS("-f", "--format")) {
            wo.format = has ? parse_format(val) : GP_FORMAT_UNKNOWN;
            if (wo.format == GP_FORMAT_UNKNOWN)
                return cli_usage_error("convert", "unknown --format '%s'", has ? val : "");
            i++;
        } else if (IS("-P", "--primaries")) {
            wo.exr_chromaticities = has ? parse_primaries(val, &known) : NULL;
            if (!has || !known)
                return cli_usage_error(
                    "convert", "--primaries must be rec709, xyz or ap0, not '%s'", has ? val : "");
            i++;
        } else if (strcmp(arg, "-A") == 0) {
            common.adapt_white = true;
        } else {
            int rc = cli_shared_arg("convert", argc, argv, &i, &common, &help, pos, 2);
            if (rc >= 0)
                return rc;
        }
#undef IS
    }
    if (!pos[1])
        return cli_usage_error("convert", "needs an input and an output");
    const char *in = pos[0], *out = pos[1];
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
