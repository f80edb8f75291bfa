/* SPDX-License-Identifier: MIT */
/*
 * The virtual press: a physical model of glossy colour and white inks on a metallic substrate
 * that stands in for a measured gamut (docs/design.md, "The model"; docs/virtual-press.md), and the
 * "name = value" file that changes its parameters.
 *
 * Per ink c = (r, g, b, w) and colour channel it computes a two-lobe reflectance, the metal's
 * sharp lobe seen through the inks and the white ink's broad lobe, plus a diffuse term, and
 * fits one Ward lobe to it, as Dong 2012 (Sec. 3.1) fitted one to each measured swatch.
 */
#include "internal.h"
#include "core/input.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* The fraction of the mirror that full white ink hides from unscattered light, both ways.
 * Opaque white on foil; docs/virtual-press.md gives the reasoning. */
#define WHITE_HIDING 0.995

/* The half angles (degrees) the single lobe is fitted at: dense near the mirror direction,
 * where the metal's lobe lives, and out to the paper's 45 degrees. */
static const double fit_half_angles[] = {0,  0.5, 1,  1.5, 2,  3,  4,  5,  6, 8,
                                         10, 12,  15, 20,  25, 30, 35, 40, 45};
#define NFIT (sizeof fit_half_angles / sizeof fit_half_angles[0])

/* What the press derives once from its parameters. */
typedef struct press_model {
    gp_press_params p;
    double extinction; /* white ink's extinction (S + K) per unit coverage */
    double km_q;       /* white ink's K / S, calibrated so full coverage gives white_rho_d */
} press_model;

void
gp_press_params_default(gp_press_params *params)
{
    if (!params)
        return;
    memset(params, 0, sizeof *params);
    params->size = sizeof *params;
    params->substrate_rho_s[0] = 0.88;
    params->substrate_rho_s[1] = 0.885;
    params->substrate_rho_s[2] = 0.89;
    params->substrate_rho_d = 0.02;
    params->substrate_alpha = 0.04;
    static const double density[3][3] = {
        {1.52, 0.58, 0.26}, {0.25, 1.40, 0.85}, {0.07, 0.11, 1.15}};
    memcpy(params->density, density, sizeof density);
    params->surface_reflection = 0.04;
    params->white_rho_d = 0.7;
    params->white_rho_s = 0.08;
    params->white_alpha = 0.2;
}

gp_status
gp_press_params_init(gp_press_params *x, size_t size)
{
    if (!x || size <= sizeof(size_t) || size > sizeof *x)
        return GP_ERR_INVALID_ARG;
    gp_press_params defaults;
    gp_press_params_default(&defaults);
    memcpy(x, &defaults, size);
    x->size = size;
    return GP_OK;
}

/* Kubelka-Munk reflectance of a layer of scattering power sx and K/S = q over a background of
 * reflectance rg (Kubelka 1948, the hyperbolic solution). */
static double
km_reflectance(double sx, double q, double rg)
{
    if (sx <= 0)
        return rg;
    if (q < 1e-9) /* non-absorbing limit */
        return (rg + sx * (1 - rg)) / (1 + sx * (1 - rg));
    double a = 1 + q, b = sqrt(a * a - 1);
    double coth = 1.0 / tanh(b * sx);
    return (1 - rg * (a - b * coth)) / (a - rg + b * coth);
}

/* The fraction of the mirror hidden by white ink of coverage w in 0..1. */
static double
white_hiding(const press_model *m, double w)
{
    return 1 - exp(-2 * m->extinction * w);
}

/* The diffuse reflectance of white ink of coverage w over the substrate in channel ch, before
 * the colour inks: what the Kubelka-Munk layer reflects less the metal's unscattered lobe. */
static double
white_diffuse(const press_model *m, double w, int ch)
{
    const gp_press_params *p = &m->p;
    double rg = p->substrate_rho_s[ch] + p->substrate_rho_d;
    double s = m->extinction / (1 + m->km_q);
    double d =
        km_reflectance(s * w, m->km_q, rg) - (1 - white_hiding(m, w)) * p->substrate_rho_s[ch];
    return d > 0 ? d : 0;
}

static gp_status
check_params(gp_ctx *ctx, gp_status code, const char *path, const gp_press_params *p)
{
    const char *bad = NULL;
    double value = 0;
#define REQUIRE(cond, name, v)                                                                     \
    if (!bad && !(cond)) {                                                                         \
        bad = name;                                                                                \
        value = v;                                                                                 \
    }
    for (int ch = 0; ch < 3; ch++)
        REQUIRE(p->substrate_rho_s[ch] >= 0 && p->substrate_rho_s[ch] <= 1,
                "substrate_rho_s (must be in 0..1)", p->substrate_rho_s[ch]);
    REQUIRE(p->substrate_rho_d >= 0 && p->substrate_rho_d <= 1, "substrate_rho_d (must be in 0..1)",
            p->substrate_rho_d);
    for (int ch = 0; ch < 3; ch++)
        REQUIRE(p->substrate_rho_s[ch] + p->substrate_rho_d <= 1,
                "substrate_rho_s + substrate_rho_d (must be <= 1)",
                p->substrate_rho_s[ch] + p->substrate_rho_d);
    REQUIRE(p->substrate_alpha > 0 && p->substrate_alpha <= 10,
            "substrate_alpha (must be in (0, 10])", p->substrate_alpha);
    for (int i = 0; i < 3; i++)
        for (int ch = 0; ch < 3; ch++)
            REQUIRE(p->density[i][ch] >= 0 && p->density[i][ch] <= 10, "density (must be in 0..10)",
                    p->density[i][ch]);
    REQUIRE(p->white_rho_s >= 0 && p->white_rho_s <= 1, "white_rho_s (must be in 0..1)",
            p->white_rho_s);
    double rs_min = fmin(fmin(p->substrate_rho_s[0], p->substrate_rho_s[1]),
                         fmin(p->substrate_rho_s[2], p->white_rho_s));
    REQUIRE(p->surface_reflection >= 0 && p->surface_reflection <= rs_min,
            "surface_reflection (must be in 0..min(substrate_rho_s, white_rho_s): the surface "
            "is part of what the substrate and white ink reflect)",
            p->surface_reflection);
    REQUIRE(p->white_rho_d >= 0 && p->white_rho_d < 1, "white_rho_d (must be in [0, 1))",
            p->white_rho_d);
    REQUIRE(p->white_alpha > 0 && p->white_alpha <= 10, "white_alpha (must be in (0, 10])",
            p->white_alpha);
#undef REQUIRE
    if (bad)
        return gp__fail(ctx, code, path, "press parameter %s is %g", bad, value);
    return GP_OK;
}

/* Derives the white ink's Kubelka-Munk constants from the parameters. */
static gp_status
model_init(gp_ctx *ctx, gp_status code, const char *path, const gp_press_params *p, press_model *m)
{
    m->p = *p;
    m->extinction = -log(1 - WHITE_HIDING) / 2;
    /* white_diffuse at full coverage falls as K/S grows: bisect in log(1 + q). The calibration
     * uses the mean of the channels' substrate reflectance. */
    double target = p->white_rho_d, lo = 0, hi = 1e3;
    m->km_q = 0;
    double top = (white_diffuse(m, 1, 0) + white_diffuse(m, 1, 1) + white_diffuse(m, 1, 2)) / 3;
    if (target > top)
        return gp__fail(ctx, code, path,
                        "press parameter white_rho_d is %g, more than an opaque non-absorbing "
                        "white layer over this substrate reflects (%.3f)",
                        target, top);
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        m->km_q = mid;
        double d = (white_diffuse(m, 1, 0) + white_diffuse(m, 1, 1) + white_diffuse(m, 1, 2)) / 3;
        if (d > target)
            lo = mid;
        else
            hi = mid;
    }
    m->km_q = 0.5 * (lo + hi);
    return GP_OK;
}

/* The Ward lobe without rho_s at half angle th (radians) in the fit's geometry: the view at
 * 45 degrees, the light in the same plane at 2 th - 45 degrees (the default viewing). */
static double
fit_lobe(double alpha, double th)
{
    double ti = 2 * th - PI / 4, to = PI / 4;
    double t = tan(th), a2 = alpha * alpha;
    return exp(-t * t / a2) / (4 * PI * a2 * sqrt(cos(ti) * cos(to)));
}

/* The log-space misfit of one lobe (a, alpha) to the two-lobe reflectance over the fit's half
 * angles, the diffuse term d/pi included: relative errors, so the tail counts as much as the
 * peak, as when fitting measured BRDFs. */
static double
fit_error(double alpha, double a, const double two[NFIT], double d)
{
    double e = 0;
    for (size_t j = 0; j < NFIT; j++) {
        double th = fit_half_angles[j] * PI / 180;
        double r = log(d + two[j]) - log(d + a * fit_lobe(alpha, th));
        e += r * r;
    }
    return e;
}

/* The roughness of the single Ward lobe that best fits white ink of coverage w with no colour
 * ink in channel ch. Its energy is that of the two lobes together; a scan of log(alpha) between
 * the two lobes' roughness, then golden-section refinement, finds the best roughness. */
static double
fit_alpha(const press_model *m, double w, int ch)
{
    const gp_press_params *p = &m->p;
    double h = white_hiding(m, w);
    double a1 = (1 - h) * p->substrate_rho_s[ch]; /* no colour: T^2 = 1 */
    double a2 = h * p->white_rho_s;
    double d = white_diffuse(m, w, ch) / PI;
    if (d < 1e-6)
        d = 1e-6;
    double two[NFIT];
    for (size_t j = 0; j < NFIT; j++) {
        double th = fit_half_angles[j] * PI / 180;
        two[j] = a1 * fit_lobe(p->substrate_alpha, th) + a2 * fit_lobe(p->white_alpha, th);
    }
    double a = a1 + a2;
    if (a <= 0)
        return p->substrate_alpha;
    double lo = log(fmin(p->substrate_alpha, p->white_alpha));
    double hi = log(fmax(p->substrate_alpha, p->white_alpha));
    if (hi - lo < 1e-9)
        return exp(lo);
    enum { SCAN = 64 };
    int best = 0;
    double best_e = HUGE_VAL;
    for (int i = 0; i <= SCAN; i++) {
        double e = fit_error(exp(lo + (hi - lo) * i / SCAN), a, two, d);
        if (e < best_e) {
            best_e = e;
            best = i;
        }
    }
    double x0 = lo + (hi - lo) * (best > 0 ? best - 1 : 0) / SCAN;
    double x3 = lo + (hi - lo) * (best < SCAN ? best + 1 : SCAN) / SCAN;
    const double g = 0.6180339887498949;
    double x1 = x3 - g * (x3 - x0), x2 = x0 + g * (x3 - x0);
    double e1 = fit_error(exp(x1), a, two, d), e2 = fit_error(exp(x2), a, two, d);
    for (int it = 0; it < 60; it++) {
        if (e1 < e2) {
            x3 = x2;
            x2 = x1;
            e2 = e1;
            x1 = x3 - g * (x3 - x0);
            e1 = fit_error(exp(x1), a, two, d);
        } else {
            x0 = x1;
            x1 = x2;
            e1 = e2;
            x2 = x0 + g * (x3 - x0);
            e2 = fit_error(exp(x2), a, two, d);
        }
    }
    return exp(0.5 * (x0 + x3));
}

/* The Ward parameters of one ink (device values 0-255), given the roughness fitted for its
 * white level. */
static void
press_ink(const press_model *m, const float ink[4], const double alpha[3], gp_ward *out)
{
    const gp_press_params *p = &m->p;
    /* Colour inks: C = 1 - r/255 etc. (docs/design.md). Densities add (Beer-Lambert), and a
     * reflection density counts both passes, so the two-way transmission is 10^-D. */
    double amount[3] = {1 - ink[0] / 255.0, 1 - ink[1] / 255.0, 1 - ink[2] / 255.0};
    double w = ink[3] / 255.0;
    double h = white_hiding(m, w), f = p->surface_reflection;
    for (int ch = 0; ch < 3; ch++) {
        double dens = 0;
        for (int i = 0; i < 3; i++)
            dens += amount[i] * p->density[i][ch];
        double t2 = pow(10.0, -dens);
        /* The surface's colourless reflection f is part of what bare foil and white ink
         * reflect; only the rest lies under the colour ink and is filtered (Franz 2006:
         * specular light rising with the ink's squared transmission). */
        double a1 = (1 - h) * (f + (p->substrate_rho_s[ch] - f) * t2);
        double a2 = h * (f + (p->white_rho_s - f) * t2);
        out->rho_d[ch] = (float)(white_diffuse(m, w, ch) * t2);
        out->rho_s[ch] = (float)(a1 + a2);
        out->alpha[ch] = (float)alpha[ch];
    }
}

gp_status
gp_gamut_virtual(gp_ctx *ctx, const gp_press_params *params, int levels, gp_gamut **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_gamut_virtual: bad arguments")
                   : GP_ERR_INVALID_ARG;
    if (levels < 2 || levels > 256)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, "virtual press",
                        "%d levels per ink (must be 2 to 256)", levels);
    gp_press_params p;
    gp_press_params_default(&p);
    if (params) {
        if (!gp__options_prefix(&p, params, sizeof p))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, "virtual press",
                            "gp_press_params.size is %zu, expected up to %zu", params->size,
                            sizeof(gp_press_params));
    }
    gp_status st = check_params(ctx, GP_ERR_INVALID_ARG, "virtual press", &p);
    if (st != GP_OK)
        return st;
    press_model m;
    st = model_init(ctx, GP_ERR_INVALID_ARG, "virtual press", &p, &m);
    if (st != GP_OK)
        return st;
    gp_gamut_levels lv;
    memset(&lv, 0, sizeof lv);
    for (int c = 0; c < 4; c++) {
        lv.count[c] = levels;
        for (int i = 0; i < levels; i++)
            lv.value[c][i] = (float)(255.0 * i / (levels - 1));
    }
    gp_gamut *g;
    st = gp_gamut_create(ctx, &lv, &g);
    if (st != GP_OK)
        return st;
    /* The roughness depends on the white level only (docs/virtual-press.md): fit it once per
     * level and channel. */
    double(*alpha)[3] = gp__alloc_array(ctx, (size_t)levels, sizeof *alpha);
    if (!alpha) {
        gp_gamut_destroy(g);
        return ctx->last_status;
    }
    for (int i = 0; i < levels; i++)
        for (int ch = 0; ch < 3; ch++)
            alpha[i][ch] = fit_alpha(&m, lv.value[3][i] / 255.0, ch);
    gp_ward *samples = gp_gamut_samples(g);
    const long n = (long)gp_gamut_sample_count(g);
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (long k = 0; k < n; k++) {
        float ink[4];
        gp_gamut_sample_ink(g, (size_t)k, ink);
        press_ink(&m, ink, alpha[(size_t)k % (size_t)levels], &samples[k]);
    }
    gp__free(ctx, alpha);
    *out = g;
    return GP_OK;
}

/* Parses "x" or "x, y, z" (commas or blanks) into 1 or 3 numbers; returns the count, 0 on
 * error. */
static int
parse_values(const char *s, double v[3])
{
    int n = 0;
    while (*s) {
        while (*s == ' ' || *s == '\t' || *s == ',')
            s++;
        if (!*s)
            break;
        if (n == 3)
            return 0;
        char *end;
        errno = 0;
        double x = strtod(s, &end);
        if (end == s || errno || !isfinite(x))
            return 0;
        if (*end && *end != ' ' && *end != '\t' && *end != ',')
            return 0;
        v[n++] = x;
        s = end;
    }
    return n == 1 || n == 3 ? n : 0;
}

gp_status
gp_press_params_load(gp_ctx *ctx, const char *path, gp_press_params *params)
{
    if (!ctx || !path || !params)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_press_params_load: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp_press_params p;
    gp_press_params_default(&p);
    if (!gp__options_prefix(&p, params, sizeof p))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "gp_press_params.size is %zu, expected up to %zu (fill it with "
                        "gp_press_params_default first)",
                        params->size, sizeof(gp_press_params));
    uint8_t *data;
    size_t size;
    gp_status st = gp__file_read_all(ctx, path, &data, &size);
    if (st != GP_OK)
        return st;
    const char *text = (const char *)data;
    size_t pos = 0, lineno = 0;
    while (st == GP_OK && pos < size) {
        lineno++;
        size_t start = pos;
        while (pos < size && text[pos] != '\n')
            pos++;
        size_t len = pos - start;
        pos++;
        char line[512];
        if (len >= sizeof line) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line %zu: longer than %zu characters",
                          lineno, sizeof line - 1);
            break;
        }
        memcpy(line, text + start, len);
        line[len] = '\0';
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        char *s = line;
        while (*s == ' ' || *s == '\t')
            s++;
        size_t n = strlen(s);
        while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r'))
            s[--n] = '\0';
        if (!*s)
            continue;
        char *eq = strchr(s, '=');
        if (!eq) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line %zu: expected 'name = value'", lineno);
            break;
        }
        *eq = '\0';
        char *name = s, *value = eq + 1;
        while (*value == ' ' || *value == '\t')
            value++;
        n = strlen(name);
        while (n > 0 && (name[n - 1] == ' ' || name[n - 1] == '\t'))
            name[--n] = '\0';
        double v[3];
        int count = parse_values(value, v);
        if (count == 0) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                          "line %zu: %s: '%s' is not one or three numbers", lineno, name, value);
            break;
        }
        double *dst = NULL;
        int want = 1;
        if (strcmp(name, "substrate_rho_s") == 0) {
            dst = p.substrate_rho_s;
            want = 3;
        } else if (strcmp(name, "substrate_rho_d") == 0) {
            dst = &p.substrate_rho_d;
        } else if (strcmp(name, "substrate_alpha") == 0) {
            dst = &p.substrate_alpha;
        } else if (strcmp(name, "density_c") == 0) {
            dst = p.density[0];
            want = 3;
        } else if (strcmp(name, "density_m") == 0) {
            dst = p.density[1];
            want = 3;
        } else if (strcmp(name, "density_y") == 0) {
            dst = p.density[2];
            want = 3;
        } else if (strcmp(name, "surface_reflection") == 0) {
            dst = &p.surface_reflection;
        } else if (strcmp(name, "white_rho_d") == 0) {
            dst = &p.white_rho_d;
        } else if (strcmp(name, "white_rho_s") == 0) {
            dst = &p.white_rho_s;
        } else if (strcmp(name, "white_alpha") == 0) {
            dst = &p.white_alpha;
        } else {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                          "line %zu: unknown parameter '%s' (see docs/virtual-press.md)", lineno,
                          name);
            break;
        }
        if (want == 1 && count != 1) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line %zu: %s takes one number", lineno,
                          name);
            break;
        }
        for (int i = 0; i < want; i++)
            dst[i] = v[count == 1 ? 0 : i];
    }
    gp__free(ctx, data);
    if (st != GP_OK)
        return st;
    press_model m;
    st = check_params(ctx, GP_ERR_BAD_INPUT, path, &p);
    if (st == GP_OK)
        st = model_init(ctx, GP_ERR_BAD_INPUT, path, &p, &m);
    if (st != GP_OK)
        return st;
    /* Only the fields the caller's struct has, its size kept. */
    size_t given = params->size;
    memcpy(params, &p, given);
    params->size = given;
    return GP_OK;
}
