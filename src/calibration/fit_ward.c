/* SPDX-License-Identifier: MIT */
/*
 * The fit's least squares (Dong 2012, Sec. 3.1: one isotropic Ward lobe per measured swatch and
 * channel): one channel's (rho_d, rho_s, alpha) from its observations, and the photographs'
 * exposure scales from the chart's reference blocks. Both through MINPACK's lmder (cminpack,
 * BSD-style licence) with analytic Jacobians, on the parameters' logarithms.
 */
#include "calibration/fit_internal.h"

#include <cminpack-1/cminpack.h>
#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

/* The grid that seeds alpha: from sharper than any measured metal (Ngan 2005 fits aluminium at
 * about 0.01) to a matte surface, 40 steps in the logarithm. */
#define ALPHA_GRID_MIN 0.004
#define ALPHA_GRID_MAX 1.0
#define ALPHA_GRID_STEPS 40
/* lmder's tolerance on the relative change of the cost and of the parameters. */
#define LM_TOL 1e-12

/* ---- geometry ---- */

bool
gp__fit_geom_from(const double l[3], const double v[3], gp__fit_geom *out)
{
    double ci = l[2], co = v[2];
    if (!(ci > 0) || !(co > 0))
        return false;
    double h[3] = {l[0] + v[0], l[1] + v[1], l[2] + v[2]};
    double hh = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
    double hz2 = h[2] * h[2];
    /* tan^2 of the half angle as gp_ward_eval computes it (src/ward.c), unnormalized. */
    out->tan2 = (hh - hz2) / hz2;
    out->a = ci / PI;
    out->b = ci / (4.0 * PI * sqrt(ci * co));
    return true;
}

bool
gp__fit_geom_at(const gp__fit_photo_info *info, double x, double y, gp__fit_geom *out)
{
    if (!info->close)
        return gp__fit_geom_from(info->light, info->view, out);
    double v[3] = {info->camera[0] - x, info->camera[1] + y, info->camera[2]};
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(n > 0))
        return false;
    for (int i = 0; i < 3; i++)
        v[i] /= n;
    return gp__fit_geom_from(info->light, v, out);
}

void
gp__fit_polar(double theta_deg, double d[3])
{
    d[0] = sin(theta_deg * PI / 180);
    d[1] = 0;
    d[2] = cos(theta_deg * PI / 180);
}

double
gp__fit_geom_eval(const gp__fit_geom *g, double rho_d, double rho_s, double alpha)
{
    double a2 = alpha * alpha;
    return g->a * rho_d + g->b * rho_s * exp(-g->tan2 / a2) / a2;
}

/* ---- one channel ---- */

/* The observations of one channel fit, weighted: z = y / sigma. */
typedef struct channel_job {
    int n;
    double a[GP__FIT_MAX_PHOTOS], b[GP__FIT_MAX_PHOTOS], tan2[GP__FIT_MAX_PHOTOS];
    double z[GP__FIT_MAX_PHOTOS], w[GP__FIT_MAX_PHOTOS]; /* w = 1 / sigma */
} channel_job;

/* lmder's callback: residuals w (model - y), x = (ln rho_d, ln rho_s, ln alpha). The Jacobian
 * of the lobe term E / alpha^2 with E = exp(-tan2 / alpha^2) in ln alpha is
 * E / alpha^2 (2 tan2 / alpha^2 - 2). */
static int
channel_fcn(void *p, int m, int n, const double *x, double *fvec, double *fjac, int ldfjac,
            int iflag)
{
    const channel_job *job = p;
    (void)n;
    double d = exp(x[0]), s = exp(x[1]), alpha = exp(x[2]), a2 = alpha * alpha;
    for (int i = 0; i < m; i++) {
        double e = exp(-job->tan2[i] / a2) / a2;
        if (iflag == 1) {
            fvec[i] = job->w[i] * (job->a[i] * d + job->b[i] * s * e) - job->z[i];
        } else {
            fjac[i] = job->w[i] * job->a[i] * d;
            fjac[i + ldfjac] = job->w[i] * job->b[i] * s * e;
            fjac[i + 2 * ldfjac] = job->w[i] * job->b[i] * s * e * (2.0 * job->tan2[i] / a2 - 2.0);
        }
    }
    return 0;
}

/* The weighted cost of parameters (d, s, alpha). */
static double
channel_cost(const channel_job *job, double d, double s, double alpha)
{
    double a2 = alpha * alpha, cost = 0;
    for (int i = 0; i < job->n; i++) {
        double r =
            job->w[i] * (job->a[i] * d + job->b[i] * s * exp(-job->tan2[i] / a2) / a2) - job->z[i];
        cost += r * r;
    }
    return cost;
}

/* The non-negative least-squares albedos at a fixed alpha: the 2 x 2 normal equations, or one
 * albedo alone where the pair would be negative. */
static void
albedos_at(const channel_job *job, double alpha, double *d, double *s)
{
    double a2 = alpha * alpha, uu = 0, uv = 0, vv = 0, uz = 0, vz = 0;
    for (int i = 0; i < job->n; i++) {
        double u = job->w[i] * job->a[i];
        double v = job->w[i] * job->b[i] * exp(-job->tan2[i] / a2) / a2;
        uu += u * u;
        uv += u * v;
        vv += v * v;
        uz += u * job->z[i];
        vz += v * job->z[i];
    }
    double det = uu * vv - uv * uv;
    if (det > 1e-12 * uu * vv && det > 0) {
        *d = (vv * uz - uv * vz) / det;
        *s = (uu * vz - uv * uz) / det;
        if (*d >= 0 && *s >= 0)
            return;
    }
    /* One albedo alone, whichever fits better. */
    double d_only = uu > 0 ? fmax(uz / uu, 0) : 0, s_only = vv > 0 ? fmax(vz / vv, 0) : 0;
    double cost_d = channel_cost(job, d_only, 0, alpha),
           cost_s = channel_cost(job, 0, s_only, alpha);
    if (cost_d <= cost_s) {
        *d = d_only;
        *s = 0;
    } else {
        *d = 0;
        *s = s_only;
    }
}

bool
gp__ward_fit_channel(const gp__fit_geom *g, const double *y, const double *sigma, int n,
                     gp__ward_channel_fit *out)
{
    memset(out, 0, sizeof *out);
    channel_job job;
    job.n = 0;
    double ymax = 0, amax = 0, bmax = 0;
    for (int i = 0; i < n && i < GP__FIT_MAX_PHOTOS; i++) {
        if (!(sigma[i] > 0) || !isfinite(sigma[i]) || !isfinite(y[i]))
            continue;
        int k = job.n++;
        job.a[k] = g[i].a;
        job.b[k] = g[i].b;
        job.tan2[k] = g[i].tan2;
        job.w[k] = 1.0 / sigma[i];
        job.z[k] = y[i] / sigma[i];
        ymax = fmax(ymax, fabs(y[i]));
        amax = fmax(amax, g[i].a);
        bmax = fmax(bmax, g[i].b);
    }
    out->used = job.n;
    if (job.n < 3)
        return false;

    /* The seed: the best alpha of the grid with its albedos. */
    double best = INFINITY, d0 = 0, s0 = 0, alpha0 = 0.1;
    for (int j = 0; j < ALPHA_GRID_STEPS; j++) {
        double alpha = ALPHA_GRID_MIN *
                       pow(ALPHA_GRID_MAX / ALPHA_GRID_MIN, (double)j / (ALPHA_GRID_STEPS - 1));
        double d, s;
        albedos_at(&job, alpha, &d, &s);
        double cost = channel_cost(&job, d, s, alpha);
        if (cost < best) {
            best = cost;
            d0 = d;
            s0 = s;
            alpha0 = alpha;
        }
    }
    /* A zero albedo has no logarithm: start it a millionth of the signal's scale up, where it
     * changes nothing that the data can see, and let lmder move it. */
    double scale = ymax > 0 ? ymax : 1.0;
    double floor_d = 1e-6 * scale / (amax > 0 ? amax : 1.0);
    double floor_s = 1e-6 * scale / (bmax > 0 ? bmax : 1.0);
    double x[3] = {log(fmax(d0, floor_d)), log(fmax(s0, floor_s)), log(alpha0)};
    double fvec[GP__FIT_MAX_PHOTOS], fjac[GP__FIT_MAX_PHOTOS * 3], wa[5 * 3 + GP__FIT_MAX_PHOTOS];
    int ipvt[3];
    if (job.n >= 3) {
        int info = lmder1(channel_fcn, &job, job.n, 3, x, fvec, fjac, job.n, LM_TOL, ipvt, wa,
                          (int)(sizeof wa / sizeof wa[0]));
        (void)info;
    }
    double d = exp(x[0]), s = exp(x[1]), alpha = exp(x[2]);
    double cost = channel_cost(&job, d, s, alpha);
    if (!(cost <= best) || !isfinite(d) || !isfinite(s) || !(alpha > 0) || !isfinite(alpha)) {
        d = d0;
        s = s0;
        alpha = alpha0;
        cost = best;
    }
    out->rho_d = d;
    out->rho_s = s;
    out->alpha = alpha;
    out->rms = sqrt(cost / job.n);
    return true;
}

/* ---- the exposure scales ---- */

/* One observation of a reference: which reference (0 white, 1 metal), photo and channel. */
typedef struct scale_obs {
    int kind, photo, ch;
    double y, w; /* w = 1 / sigma */
    const gp__fit_geom *g;
} scale_obs;

/* The joint problem: x = 2 references x 3 channels x (ln rho_d, ln rho_s, ln alpha), then
 * ln scale of photos 1 .. photos - 1. */
typedef struct scale_job {
    const scale_obs *obs;
    int photos;
} scale_job;

static int
scale_fcn(void *p, int m, int n, const double *x, double *fvec, double *fjac, int ldfjac, int iflag)
{
    const scale_job *job = p;
    if (iflag == 2)
        for (int j = 0; j < n; j++)
            memset(fjac + (size_t)j * (size_t)ldfjac, 0, (size_t)m * sizeof *fjac);
    for (int i = 0; i < m; i++) {
        const scale_obs *o = &job->obs[i];
        const gp__fit_geom *g = o->g;
        int base = (o->kind * 3 + o->ch) * 3;
        double d = exp(x[base]), s = exp(x[base + 1]), alpha = exp(x[base + 2]);
        double a2 = alpha * alpha, e = exp(-g->tan2 / a2) / a2;
        double sc = o->photo > 0 ? exp(x[18 + o->photo - 1]) : 1.0;
        double model = g->a * d + g->b * s * e;
        size_t row = (size_t)i;
        if (iflag == 1) {
            fvec[i] = o->w * (sc * model - o->y);
        } else {
            fjac[row + (size_t)base * (size_t)ldfjac] = o->w * sc * g->a * d;
            fjac[row + (size_t)(base + 1) * (size_t)ldfjac] = o->w * sc * g->b * s * e;
            fjac[row + (size_t)(base + 2) * (size_t)ldfjac] =
                o->w * sc * g->b * s * e * (2.0 * g->tan2 / a2 - 2.0);
            if (o->photo > 0)
                fjac[row + (size_t)(18 + o->photo - 1) * (size_t)ldfjac] = o->w * sc * model;
        }
    }
    return 0;
}

/* The ratio of the metal to the white in one channel, which no exposure changes: the seed of
 * the joint solve. x = (ln rho_s, ln alpha) of the white with its rho_d held at 1 (the ratio
 * cannot see a scale common to both), then (ln rho_d, ln rho_s, ln alpha) of the metal. */
typedef struct ratio_job {
    int n;
    const gp__fit_geom *geom[GP__FIT_MAX_PHOTOS];
    double r[GP__FIT_MAX_PHOTOS], w[GP__FIT_MAX_PHOTOS]; /* ln(metal / white), 1 / its sigma */
} ratio_job;

/* A lobe's value b rho_s E / alpha^2 and its derivative in ln alpha. */
static double
lobe_term(const gp__fit_geom *g, double rho_s, double alpha, double *d_ln_alpha)
{
    double a2 = alpha * alpha, e = g->b * rho_s * exp(-g->tan2 / a2) / a2;
    *d_ln_alpha = e * (2.0 * g->tan2 / a2 - 2.0);
    return e;
}

static int
ratio_fcn(void *p, int m, int n, const double *x, double *fvec, double *fjac, int ldfjac, int iflag)
{
    const ratio_job *job = p;
    (void)n;
    double sw = exp(x[0]), aw = exp(x[1]), dm = exp(x[2]), sm = exp(x[3]), am = exp(x[4]);
    for (int i = 0; i < m; i++) {
        const gp__fit_geom *g = job->geom[i];
        double dw_lobe, dm_lobe;
        double lw = lobe_term(g, sw, aw, &dw_lobe), lm = lobe_term(g, sm, am, &dm_lobe);
        double W = g->a + lw, M = g->a * dm + lm;
        if (iflag == 1) {
            fvec[i] = job->w[i] * (log(M) - log(W) - job->r[i]);
        } else {
            fjac[i] = -job->w[i] * lw / W;
            fjac[i + ldfjac] = -job->w[i] * dw_lobe / W;
            fjac[i + 2 * ldfjac] = job->w[i] * g->a * dm / M;
            fjac[i + 3 * ldfjac] = job->w[i] * lm / M;
            fjac[i + 4 * ldfjac] = job->w[i] * dm_lobe / M;
        }
    }
    return 0;
}

/* Seeds the references' parameters (up to one scale per channel, `white` with rho_d 1) from
 * the ratios of one channel, from a grid of both roughnesses; false without 6 usable ratios. */
static bool
ratio_seed(const gp__fit_geom *geom, int photos, const gp__fit_reference_obs *white,
           const gp__fit_reference_obs *metal, int ch, double wpar[3], double mpar[3])
{
    ratio_job job;
    job.n = 0;
    for (int p = 0; p < photos; p++) {
        double yw = white->y[p * 3 + ch], sw = white->sigma[p * 3 + ch];
        double ym = metal->y[p * 3 + ch], sm = metal->sigma[p * 3 + ch];
        if (!(yw > 0) || !(ym > 0) || !(sw > 0) || !(sm > 0) || !isfinite(sw) || !isfinite(sm))
            continue;
        job.geom[job.n] = &geom[p];
        job.r[job.n] = log(ym / yw);
        job.w[job.n] = 1.0 / sqrt((sw / yw) * (sw / yw) + (sm / ym) * (sm / ym));
        job.n++;
    }
    if (job.n < 6)
        return false;
    static const double aw_seed[] = {0.05, 0.1, 0.2, 0.4, 0.8};
    static const double am_seed[] = {0.01, 0.025, 0.05, 0.1, 0.2};
    double best = INFINITY;
    for (size_t i = 0; i < sizeof aw_seed / sizeof aw_seed[0]; i++)
        for (size_t j = 0; j < sizeof am_seed / sizeof am_seed[0]; j++) {
            double x[5] = {log(0.1), log(aw_seed[i]), log(0.03), log(1.0), log(am_seed[j])};
            double fvec[GP__FIT_MAX_PHOTOS], fjac[GP__FIT_MAX_PHOTOS * 5];
            double wa[5 * 5 + GP__FIT_MAX_PHOTOS];
            int ipvt[5];
            (void)lmder1(ratio_fcn, &job, job.n, 5, x, fvec, fjac, job.n, 1e-10, ipvt, wa,
                         (int)(sizeof wa / sizeof wa[0]));
            (void)ratio_fcn(&job, job.n, 5, x, fvec, NULL, 0, 1);
            double cost = 0;
            for (int k = 0; k < job.n; k++)
                cost += fvec[k] * fvec[k];
            bool finite = isfinite(cost);
            for (int k = 0; k < 5; k++)
                finite = finite && isfinite(x[k]);
            if (finite && cost < best) {
                best = cost;
                wpar[0] = 1.0;
                wpar[1] = exp(x[0]);
                wpar[2] = exp(x[1]);
                mpar[0] = exp(x[2]);
                mpar[1] = exp(x[3]);
                mpar[2] = exp(x[4]);
            }
        }
    return isfinite(best);
}

/* Seeds the joint solve: each channel's references from its ratios, the scales from the white
 * (each channel's own scale removed by the first photo), their weighted mean over the
 * channels. fits[kind][ch] get the references at the first photo's scale. */
static bool
seed_scales(const gp__fit_geom *geom, int photos, const gp__fit_reference_obs *refs[2],
            double *scale, double par[2][3][3])
{
    bool any = false;
    double num[GP__FIT_MAX_PHOTOS] = {0}, den[GP__FIT_MAX_PHOTOS] = {0};
    for (int ch = 0; ch < 3; ch++) {
        double wpar[3] = {1, 0.1, 0.2}, mpar[3] = {0.03, 1, 0.05};
        if (!ratio_seed(geom, photos, refs[0], refs[1], ch, wpar, mpar))
            continue;
        /* The white's model gives each photo's scale times this channel's unknown factor k. */
        double ls[GP__FIT_MAX_PHOTOS], wt[GP__FIT_MAX_PHOTOS];
        double k_num = 0, k_den = 0;
        for (int p = 0; p < photos; p++) {
            double y = refs[0]->y[p * 3 + ch], s = refs[0]->sigma[p * 3 + ch];
            double model = gp__fit_geom_eval(&geom[p], wpar[0], wpar[1], wpar[2]);
            wt[p] = 0;
            if (!(y > 0) || !(s > 0) || !isfinite(s) || !(model > 0))
                continue;
            ls[p] = log(y / model);
            wt[p] = (y / s) * (y / s);
            if (p == 0) {
                k_num = ls[p];
                k_den = 1;
            }
        }
        if (k_den == 0)
            continue;
        double k = exp(k_num);
        for (int j = 0; j < 3; j++) {
            par[0][ch][j] = wpar[j] * (j < 2 ? k : 1.0);
            par[1][ch][j] = mpar[j] * (j < 2 ? k : 1.0);
        }
        for (int p = 0; p < photos; p++) {
            num[p] += wt[p] * (ls[p] - k_num);
            den[p] += wt[p];
        }
        any = true;
    }
    if (!any)
        return false;
    for (int p = 0; p < photos; p++)
        scale[p] = den[p] > 0 ? exp(num[p] / den[p]) : 1.0;
    scale[0] = 1.0;
    /* A channel without a seed takes another's. */
    for (int ch = 0; ch < 3; ch++)
        if (!(par[0][ch][2] > 0))
            for (int o = 0; o < 3; o++)
                if (par[0][o][2] > 0) {
                    memcpy(par[0][ch], par[0][o], sizeof par[0][ch]);
                    memcpy(par[1][ch], par[1][o], sizeof par[1][ch]);
                    break;
                }
    return true;
}

/* Whether block b's channel ch is usable. */
static bool
block_usable(const gp__fit_block_obs *b, int ch)
{
    return b->sigma[ch] > 0 && isfinite(b->sigma[ch]) && isfinite(b->y[ch]) && b->photo >= 0;
}

gp_status
gp__fit_scales(gp_ctx *ctx, const gp__fit_geom *geom, int photos,
               const gp__fit_reference_obs *white, const gp__fit_reference_obs *metal,
               const gp__fit_block_obs *blocks, size_t nblocks, const char *const *names,
               double *scale, gp_ward *white_out, gp_ward *metal_out)
{
    if (photos < 1 || photos > GP__FIT_MAX_PHOTOS)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "fit: %d photographs (1 to %d)", photos,
                        GP__FIT_MAX_PHOTOS);
    const gp__fit_reference_obs *refs[2] = {white, metal};
    for (int p = 0; p < photos; p++) {
        bool seen = false;
        for (int kind = 0; kind < 2; kind++)
            for (int ch = 0; ch < 3; ch++) {
                double s = refs[kind]->sigma[p * 3 + ch];
                seen = seen || (s > 0 && isfinite(s));
            }
        if (!seen)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, names ? names[p] : NULL,
                            "no reference block (full white ink or bare metal) could be sampled");
        scale[p] = 1.0;
    }

    double par[2][3][3] = {{{0}}};
    if (!seed_scales(geom, photos, refs, scale, par))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, NULL,
                        "fit: fewer than 6 photographs show both the white and the metal "
                        "references: their exposures cannot be tied together");

    /* The joint solve. */
    size_t m = 0;
    if (nblocks > 0) {
        for (size_t b = 0; b < nblocks; b++)
            for (int ch = 0; ch < 3; ch++)
                m += blocks[b].photo < photos && block_usable(&blocks[b], ch);
    } else {
        for (int kind = 0; kind < 2; kind++)
            for (int p = 0; p < photos; p++)
                for (int ch = 0; ch < 3; ch++) {
                    double s = refs[kind]->sigma[p * 3 + ch];
                    if (s > 0 && isfinite(s) && isfinite(refs[kind]->y[p * 3 + ch]))
                        m++;
                }
    }
    int n = 18 + photos - 1;
    size_t fjac_count;
    scale_obs *obs = gp__alloc_array(ctx, m ? m : 1, sizeof *obs);
    double *x = gp__alloc_array(ctx, (size_t)n, sizeof *x);
    double *fvec = gp__alloc_array(ctx, m ? m : 1, sizeof *fvec);
    int *ipvt = gp__alloc_array(ctx, (size_t)n, sizeof *ipvt);
    double *fjac = NULL, *wa = NULL;
    size_t lwa = 0;
    if (gp__size_mul(m, (size_t)n, &fjac_count) && gp__size_add(m, 5 * (size_t)n, &lwa)) {
        fjac = gp__alloc_array(ctx, fjac_count ? fjac_count : 1, sizeof *fjac);
        wa = gp__alloc_array(ctx, lwa, sizeof *wa);
    }
    gp_status st = GP_OK;
    if (!obs || !x || !fvec || !ipvt || !fjac || !wa) {
        st = gp__fail(ctx, GP_ERR_NOMEM, NULL, "fit: no memory for the exposure scales");
        goto done;
    }
    size_t i = 0;
    if (nblocks > 0) {
        for (size_t b = 0; b < nblocks; b++)
            for (int ch = 0; ch < 3; ch++)
                if (blocks[b].photo < photos && block_usable(&blocks[b], ch))
                    obs[i++] =
                        (scale_obs){blocks[b].kind != 0,       blocks[b].photo, ch, blocks[b].y[ch],
                                    1.0 / blocks[b].sigma[ch], &blocks[b].geom};
    } else {
        for (int kind = 0; kind < 2; kind++)
            for (int p = 0; p < photos; p++)
                for (int ch = 0; ch < 3; ch++) {
                    double s = refs[kind]->sigma[p * 3 + ch], y = refs[kind]->y[p * 3 + ch];
                    if (s > 0 && isfinite(s) && isfinite(y))
                        obs[i++] = (scale_obs){kind, p, ch, y, 1.0 / s, &geom[p]};
                }
    }
    for (int kind = 0; kind < 2; kind++)
        for (int ch = 0; ch < 3; ch++) {
            int base = (kind * 3 + ch) * 3;
            x[base] = log(fmax(par[kind][ch][0], 1e-12));
            x[base + 1] = log(fmax(par[kind][ch][1], 1e-12));
            x[base + 2] = log(par[kind][ch][2] > 0 ? par[kind][ch][2] : 0.1);
        }
    for (int p = 1; p < photos; p++)
        x[18 + p - 1] = log(scale[p]);
    if ((size_t)n <= m && m <= (size_t)INT32_MAX && lwa <= (size_t)INT32_MAX) {
        scale_job job = {obs, photos};
        (void)lmder1(scale_fcn, &job, (int)m, n, x, fvec, fjac, (int)m, LM_TOL, ipvt, wa, (int)lwa);
        bool finite = true;
        for (int j = 0; j < n; j++)
            finite = finite && isfinite(x[j]);
        if (finite)
            for (int p = 1; p < photos; p++)
                scale[p] = exp(x[18 + p - 1]);
    }
    for (int kind = 0; kind < 2; kind++) {
        gp_ward *w = kind == 0 ? white_out : metal_out;
        if (!w)
            continue;
        for (int ch = 0; ch < 3; ch++) {
            int base = (kind * 3 + ch) * 3;
            w->rho_d[ch] = (float)exp(x[base]);
            w->rho_s[ch] = (float)exp(x[base + 1]);
            w->alpha[ch] = (float)exp(x[base + 2]);
        }
    }
done:
    gp__free(ctx, obs);
    gp__free(ctx, x);
    gp__free(ctx, fvec);
    gp__free(ctx, ipvt);
    gp__free(ctx, fjac);
    gp__free(ctx, wa);
    return st;
}
