/* SPDX-License-Identifier: MIT */
/*
 * The separation's JSON: the transform's parameters (profiles, intent, black-point
 * compensation), the coverage limit and what it changed, and the job's geometry, so that a
 * chart printed to measure a gamut can go through the same path.
 */
#include "core/atomic.h"
#include "core/json_string.h"

#include <lcms2.h>
#include <string.h>
#include <sys/stat.h>

static const char *
intent_name(int intent)
{
    static const char *const names[4] = {"perceptual", "relative-colorimetric", "saturation",
                                         "absolute-colorimetric"};
    return intent >= 0 && intent < 4 ? names[intent] : "unknown";
}

/* The SHA-256 of an output as this run leaves it (held and not yet committed: a stream's bytes
 * too; or in place) into `hex`; "" for one that cannot be read again (standard output or a FIFO
 * already written). That case is tested first so that no error reaches the context's callback. */
static void
output_digest(gp_ctx *ctx, const char *path, char hex[GP_SHA256_HEX_SIZE])
{
    struct stat sb;
    hex[0] = '\0';
    if (!path || !path[0] ||
        (!gp__held_temp(ctx, path) && (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode))))
        return;
    if (gp_file_sha256(ctx, path, hex) != GP_OK) {
        hex[0] = '\0';
        gp_ctx_clear_error(ctx);
    }
}

static void
write_json(FILE *fp, const gp_separation_info *i, const char *source_path, const char *job_path,
           const char *job_sha256, const char *proof_sha256)
{
    fprintf(fp, "{\n  \"glossprint\": \"" GP_VERSION_STRING "\",\n  \"job\": ");
    gp__json_string(fp, job_path);
    /* A reader checks that the job beside the report is the one this run wrote: a SIGKILL or a
     * power cut between the commit's renames can leave one new and the other old. */
    if (job_sha256[0])
        fprintf(fp, ",\n  \"job_sha256\": \"%s\"", job_sha256);
    fprintf(fp, ",\n  \"source\": ");
    gp__json_string(fp, source_path);
    fprintf(fp, ",\n  \"format\": \"%s\",\n", i->format == GP_SEPARATE_PDF ? "pdf/x-4" : "tiff");
    int v = cmsGetEncodedCMMversion();
    fprintf(fp, "  \"transform\": {\n    \"cmm\": \"Little CMS %d.%d\",\n    \"ink_profile\": ",
            v / 1000, v % 1000 / 10);
    gp__json_string(fp, i->ink_profile);
    fprintf(fp, ",\n    \"ink_profile_description\": ");
    gp__json_string(fp, i->ink_description);
    fprintf(fp, ",\n    \"press_profile\": ");
    gp__json_string(fp, i->press_profile);
    fprintf(fp, ",\n    \"press_profile_description\": ");
    gp__json_string(fp, i->press_description);
    fprintf(fp, ",\n    \"press_profile_id\": ");
    gp__json_string(fp, i->press_profile_id);
    fprintf(fp, ",\n    \"press_profile_is_stand_in\": %s,\n",
            i->press_is_default ? "true" : "false");
    fprintf(fp, "    \"press_table\": ");
    gp__json_string(fp, i->press_table);
    fprintf(fp, ",\n    \"ink_table\": ");
    gp__json_string(fp, i->ink_table);
    fprintf(fp, ",\n");
    fprintf(fp, "    \"intent\": %d,\n    \"intent_name\": \"%s\",\n", i->intent,
            intent_name(i->intent));
    fprintf(fp, "    \"black_point_compensation\": %s,\n",
            i->black_point_compensation ? "true" : "false");
    fprintf(fp, "    \"white\": \"extra channel copied unchanged (cmsFLAGS_COPY_ALPHA)\",\n");
    fprintf(fp, "    \"bits\": %d\n  },\n", i->bits);
    fprintf(fp, "  \"tac\": {\n    \"detected_percent\": %.2f,\n    \"limit_percent\": %.2f,\n",
            i->tac_detected_percent, i->tac_percent);
    fprintf(fp, "    \"pixels\": %llu,\n    \"pixels_limited\": %llu,\n",
            (unsigned long long)i->pixels, (unsigned long long)i->pixels_limited);
    fprintf(fp, "    \"max_coverage_percent\": %.2f\n  },\n", i->max_coverage_percent);
    fprintf(fp, "  \"spot\": {\n    \"name\": ");
    gp__json_string(fp, i->white_name);
    fprintf(fp, ",\n    \"holds\": \"%s\",\n", i->silver ? "1 - white" : "white");
    fprintf(fp, "    \"alternate_cmyk\": [%.4f, %.4f, %.4f, %.4f]", i->white_alternate[0],
            i->white_alternate[1], i->white_alternate[2], i->white_alternate[3]);
    if (i->format == GP_SEPARATE_TIFF)
        fprintf(fp, ",\n    \"tiff_form\": \"%s\"",
                i->tiff_form == GP_SEPARATE_TIFF_MULTIINK ? "multiink" : "photoshop");
    fprintf(fp, "\n  },\n  \"geometry\": {\n    \"width_px\": %d,\n    \"height_px\": %d,\n",
            (int)i->width, (int)i->height);
    fprintf(fp, "    \"dpi\": %.4f,\n    \"width_mm\": %.4f,\n    \"height_mm\": %.4f,\n", i->dpi,
            i->width_mm, i->height_mm);
    fprintf(fp, "    \"bleed_mm\": %.4f", i->bleed_mm);
    if (i->format == GP_SEPARATE_PDF)
        fprintf(fp, ",\n    \"slug_mm\": %.4f", i->slug_mm);
    fprintf(fp, "\n  }");
    if (i->proof[0]) {
        fprintf(fp, ",\n  \"proof\": {\n    \"path\": ");
        gp__json_string(fp, i->proof);
        if (proof_sha256[0])
            fprintf(fp, ",\n    \"sha256\": \"%s\"", proof_sha256);
        fprintf(fp,
                ",\n    \"transform\": \"press profile to sRGB\",\n    \"intent\": %d,\n    "
                "\"intent_name\": \"%s\",\n    \"black_point_compensation\": false,\n",
                i->proof_intent, intent_name(i->proof_intent));
        fprintf(fp, "    \"metal\": %.4f,\n    \"base\": \"w + (1 - w) * metal, linear\"\n  }",
                i->proof_metal);
    }
    if (i->format == GP_SEPARATE_PDF) {
        fprintf(fp, ",\n  \"output_condition\": ");
        gp__json_string(fp, i->condition);
        fprintf(fp, ",\n  \"output_condition_registered\": %s",
                i->condition_registered ? "true" : "false");
        fprintf(fp, ",\n  \"document_id\": ");
        gp__json_string(fp, i->document_id);
    }
    fprintf(fp, "\n}\n");
}

gp_status
gp_separation_info_write(gp_ctx *ctx, const gp_separation_info *info, const char *source_path,
                         const char *job_path, const char *path)
{
    if (!ctx || !info || !path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                              "gp_separation_info_write: bad arguments")
                   : GP_ERR_INVALID_ARG;
    if (!gp__output_size_ok(info->size, sizeof *info))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "gp_separation_info_write: bad arguments (initialize the info with "
                        "GP_SEPARATION_INFO_INIT)");
    /* What the caller's struct lacks (built against an older header) is written as zero. */
    gp_separation_info full = GP_SEPARATION_INFO_INIT;
    memcpy(&full, info, info->size);
    char job_sha256[GP_SHA256_HEX_SIZE], proof_sha256[GP_SHA256_HEX_SIZE];
    output_digest(ctx, job_path, job_sha256);
    output_digest(ctx, full.proof[0] ? full.proof : NULL, proof_sha256);
    gp__atomic a;
    gp_status st = gp__atomic_begin(ctx, path, &a);
    if (st != GP_OK)
        return st;
    write_json(a.fp, &full, source_path, job_path, job_sha256, proof_sha256);
    return gp__atomic_commit(ctx, &a);
}
