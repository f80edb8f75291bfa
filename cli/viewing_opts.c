/* SPDX-License-Identifier: MIT */
/* The viewing options shared by the subcommands: each one into a gp_viewing_config field. */
#include "viewing_opts.h"

#include "cli.h"
#include "messages.h"
#include "numbers.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "  --scenario light|tilt    light: the light moves around the fixed print (default);\n"
    "                           tilt: the print turns under a fixed light and view\n"
    "  --frames T               number of frames, 1 to 256 (default 20)\n"
    "  --view-angle DEG         light scenario: the view's angle from the normal (default 45)\n"
    "  --separation DEG         tilt scenario: angle between light and view (default 45)\n"
    "  --half-angle-min DEG|auto  the first frame's half angle; auto (default, print and\n"
    "                           eval): from 0 up to where the gamut first shows contrast\n"
    "                           (nearer the mirror every ink glares brighter than white)\n"
    "  --half-angle-max DEG     the last frame's half angle (default 45)\n"
    "  --half-angles auto|even|LIST  where the frames are: auto (print and eval's\n"
    "                           default): where the gamut changes, from the first frame\n"
    "                           up to at most --half-angle-max, each frame an equal share\n"
    "                           of the change (docs/seen.md); even: evenly from\n"
    "                           --half-angle-min to --half-angle-max; or a comma-separated,\n"
    "                           strictly rising list of degrees, one per frame (sets\n"
    "                           --frames). --frames, --half-angle-min and --half-angle-max\n"
    "                           replace a list (or a report's frames) by even spacing\n"
    "  --light-color R,G,B      the directional light's colour (default 1,1,1)\n"
    "  --ambient-ratio X        ambient radiance / light irradiance (default 0.01)\n"
    "  --ambient-color R,G,B    the ambient's colour (default 1,1,1)\n"
    "  --probe FILE             a lat-long HDR light probe (2:1, zenith at the top) as the\n"
    "                           ambient, fixed in the room while the print turns (tilt)\n"
    "  --probe-rotate DEG       the probe's azimuth offset (default 0)\n"
    "  --normalize white|global|frame  what the viewer adapts to: per frame the print's\n"
    "                           white, brighter inks clipping as glare (default); the\n"
    "                           gamut's largest value over all frames (one fixed camera\n"
    "                           exposure, the paper's); or per frame\n";

const char *
cli_viewing_help(void)
{
    return help;
}

/* Parses "A,B,..." (finite numbers, comma-separated, at most `max`) into out; the count, or 0
 * if it is not such a list. */
static int
parse_numbers(const char *s, int max, double *out)
{
    int n = 0;
    for (const char *p = s;; n++) {
        char *end;
        errno = 0;
        double x = strtod(p, &end);
        if (end == p || errno || !isfinite(x) || n == max)
            return 0;
        out[n] = x;
        if (*end == '\0')
            return n + 1;
        if (*end != ',')
            return 0;
        p = end + 1;
    }
}

/* Parses "R,G,B" (three finite numbers >= 0). */
static bool
parse_rgb(const char *s, double out[3])
{
    double v[3];
    if (parse_numbers(s, 3, v) != 3 || v[0] < 0 || v[1] < 0 || v[2] < 0)
        return false;
    memcpy(out, v, sizeof v);
    return true;
}

/* "A,B,C": a strictly rising list of half angles in (-90, 90), one per frame, into c. */
static bool
parse_list(const char *s, gp_viewing_config *c)
{
    double v[GP_MAX_FRAMES];
    int n = parse_numbers(s, GP_MAX_FRAMES, v);
    for (int t = 0; t < n; t++)
        if (fabs(v[t]) >= 90 || (t > 0 && !(v[t] > v[t - 1])))
            return false;
    if (n == 0)
        return false;
    memcpy(c->half_angles_deg, v, (size_t)n * sizeof(double));
    c->frames = n;
    c->half_angles_listed = 1;
    c->half_angle_min_deg = v[0];
    c->half_angle_max_deg = v[n - 1];
    return true;
}

cli_viewing_result
cli_viewing_option(gp_viewing_config *c, const char *cmd, const char *name, const char *value)
{
    static const char *const names[] = {"--scenario",    "--frames",         "--view-angle",
                                        "--separation",  "--half-angle-min", "--half-angle-max",
                                        "--light-color", "--ambient-ratio",  "--ambient-color",
                                        "--probe",       "--probe-rotate",   "--normalize",
                                        "--half-angles"};
    int which = -1;
    for (int i = 0; i < (int)(sizeof names / sizeof names[0]); i++)
        if (strcmp(name, names[i]) == 0)
            which = i;
    if (which < 0)
        return CLI_VIEWING_NOT_MINE;
    if (!value) {
        cli_usage_error(cmd, "%s needs a value", name);
        return CLI_VIEWING_ERROR;
    }
    double x;
    long n;
    switch (which) {
    case 0:
        if (strcmp(value, "light") == 0)
            c->scenario = GP_SCENARIO_LIGHT;
        else if (strcmp(value, "tilt") == 0)
            c->scenario = GP_SCENARIO_TILT;
        else
            goto bad;
        break;
    case 1:
        if (!cli_parse_int(value, 1, 256, &n))
            goto bad;
        c->frames = (int)n;
        c->half_angles_listed = 0;
        break;
    case 2:
        if (!cli_parse_double(value, -89.999, 89.999, &x))
            goto bad;
        c->view_angle_deg = x;
        break;
    case 3:
        if (!cli_parse_double(value, 0, 179.999, &x))
            goto bad;
        c->separation_deg = x;
        break;
    case 4:
    case 5:
        c->half_angles_listed = 0;
        if (which == 4 && strcmp(value, "auto") == 0) {
            c->half_angle_min_auto = 1;
            break;
        }
        if (!cli_parse_double(value, -89.999, 89.999, &x))
            goto bad;
        if (which == 4) {
            c->half_angle_min_deg = x;
            c->half_angle_min_auto = 0;
        } else {
            c->half_angle_max_deg = x;
        }
        break;
    case 6:
        if (!parse_rgb(value, c->light_rgb))
            goto bad;
        break;
    case 7:
        if (!cli_parse_double(value, 0, 1e6, &x))
            goto bad;
        c->ambient_ratio = x;
        break;
    case 8:
        if (!parse_rgb(value, c->ambient_rgb))
            goto bad;
        break;
    case 9:
        if (!*value)
            goto bad;
        c->probe_path = value;
        break;
    case 10:
        if (!cli_parse_double(value, -1e6, 1e6, &x))
            goto bad;
        c->probe_rotate_deg = x;
        break;
    case 11:
        if (!gp_normalize_parse(value, &c->normalize))
            goto bad;
        break;
    case 12:
        if (strcmp(value, "auto") == 0 || strcmp(value, "even") == 0) {
            c->half_angles_auto = strcmp(value, "auto") == 0;
            c->half_angles_listed = 0;
        } else if (parse_list(value, c)) {
            c->half_angles_auto = 0;
            c->half_angle_min_auto = 0;
        } else {
            goto bad;
        }
        break;
    default:
        break;
    }
    return CLI_VIEWING_HANDLED;
bad : {
    static const char *const want[] = {"light or tilt",
                                       "an integer from 1 to 256",
                                       "degrees in (-90, 90)",
                                       "degrees in [0, 180)",
                                       "degrees in (-90, 90)",
                                       "degrees in (-90, 90)",
                                       "R,G,B (numbers >= 0)",
                                       "a number from 0 to 1e6",
                                       "R,G,B (numbers >= 0)",
                                       "a file",
                                       "degrees",
                                       "white, global or frame",
                                       "auto, even or a rising list of degrees in (-90, 90), "
                                       "at most 256"};
    cli_usage_error(cmd, "%s '%s': expected %s", name, value, want[which]);
    return CLI_VIEWING_ERROR;
}
}

cli_viewing_result
cli_viewing_parse(gp_viewing_config *config, const char *cmd, int argc, char **argv, int *i)
{
    const char *arg = argv[*i];
    const char *eq = strncmp(arg, "--", 2) == 0 ? strchr(arg, '=') : NULL;
    if (eq) {
        char name[64];
        size_t len = (size_t)(eq - arg);
        if (len >= sizeof name)
            return CLI_VIEWING_NOT_MINE;
        memcpy(name, arg, len);
        name[len] = '\0';
        return cli_viewing_option(config, cmd, name, eq + 1);
    }
    const char *value = *i + 1 < argc ? argv[*i + 1] : NULL;
    cli_viewing_result r = cli_viewing_option(config, cmd, arg, value);
    if (r == CLI_VIEWING_HANDLED)
        (*i)++;
    return r;
}

void
cli_viewing_where_shown(gp_viewing_config *config, const gp_viewing_config *printed)
{
    config->frames = printed->frames;
    memcpy(config->half_angles_deg, printed->half_angles_deg,
           (size_t)printed->frames * sizeof(double));
    config->half_angles_listed = 1;
    config->half_angles_auto = 0;
    config->half_angle_min_auto = 0;
    config->frames_where_shown = 1;
}
