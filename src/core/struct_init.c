/* SPDX-License-Identifier: MIT */
/* The versioned initializers of the public structs (the _INIT macros' defaults): a program
 * passes the size of the struct it was built with, and gets the defaults of the fields that
 * size covers, so one built against an older header and one written in another language both
 * start from the library's own defaults (docs/design.md, "The ABI"). */
#include "internal.h"

#include <string.h>

/* Copies the first `size` bytes of `defaults` (a struct of `full` bytes whose first field is
 * its size) over `x` and sets x's size to `size`. */
static gp_status
init_prefix(void *x, size_t size, const void *defaults, size_t full)
{
    if (!x || size <= sizeof(size_t) || size > full)
        return GP_ERR_INVALID_ARG;
    memcpy(x, defaults, size);
    memcpy(x, &size, sizeof size);
    return GP_OK;
}

/* One initializer per struct, from its macro. */
#define GP__STRUCT_INIT(type, macro)                                                               \
    gp_status type##_init(type *x, size_t size)                                                    \
    {                                                                                              \
        static const type defaults = macro;                                                        \
        return init_prefix(x, size, &defaults, sizeof defaults);                                   \
    }

GP__STRUCT_INIT(gp_ctx_config, GP_CTX_CONFIG_INIT)
GP__STRUCT_INIT(gp_write_options, GP_WRITE_OPTIONS_INIT)
GP__STRUCT_INIT(gp_image_stats, GP_IMAGE_STATS_INIT)
GP__STRUCT_INIT(gp_optimize_config, GP_OPTIMIZE_INIT)
GP__STRUCT_INIT(gp_metrics, GP_METRICS_INIT)
GP__STRUCT_INIT(gp_iteration, GP_ITERATION_INIT)
GP__STRUCT_INIT(gp_compose_options, GP_COMPOSE_INIT)
GP__STRUCT_INIT(gp_animation_options, GP_ANIMATION_INIT)
GP__STRUCT_INIT(gp_report_source, GP_REPORT_SOURCE_INIT)
GP__STRUCT_INIT(gp_report_info, GP_REPORT_INFO_INIT)
GP__STRUCT_INIT(gp_report_html_source, GP_REPORT_HTML_INIT)
GP__STRUCT_INIT(gp_separate_config, GP_SEPARATE_INIT)
GP__STRUCT_INIT(gp_separation_info, GP_SEPARATION_INFO_INIT)
GP__STRUCT_INIT(gp_viewing_config, GP_VIEWING_INIT)
