/* SPDX-License-Identifier: MIT */
/*
 * The report's plots as inline SVG: a small line and scatter plotter with axes, "nice" ticks and
 * a legend, used by report_html.c. Text goes through svg_text so that no name can break the
 * markup.
 */
#include "report/report_svg.h"

#include <math.h>
#include <string.h>

/* The plot's box in SVG user units, and its margins. */
#define PLOT_W 520.0
#define PLOT_H 300.0
#define MARGIN_L 62.0
#define MARGIN_R 16.0
#define MARGIN_T 30.0
#define MARGIN_B 44.0

void
gp__html_text(FILE *fp, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '<':
            fputs("&lt;", fp);
            break;
        case '>':
            fputs("&gt;", fp);
            break;
        case '&':
            fputs("&amp;", fp);
            break;
        case '"':
            fputs("&quot;", fp);
            break;
        case '\'':
            fputs("&#39;", fp);
            break;
        default:
            fputc(*s, fp);
        }
    }
}

/* A step of 1, 2 or 5 times a power of ten that cuts [lo, hi] into about n pieces. */
static double
nice_step(double lo, double hi, int n)
{
    double raw = (hi - lo) / n;
    if (!(raw > 0))
        return 1;
    double p = pow(10, floor(log10(raw)));
    double f = raw / p;
    return (f < 1.5 ? 1 : (f < 3.5 ? 2 : (f < 7.5 ? 5 : 10))) * p;
}

/* The data range of every series on one axis, padded; a flat range is widened. */
static void
auto_range(const gp__plot *p, bool x_axis, double *lo, double *hi)
{
    double a = HUGE_VAL, b = -HUGE_VAL;
    for (int s = 0; s < p->nseries; s++)
        for (int i = 0; i < p->series[s].n; i++) {
            double v = x_axis ? p->series[s].x[i] : p->series[s].y[i];
            if (isfinite(v)) {
                a = v < a ? v : a;
                b = v > b ? v : b;
            }
        }
    if (!(a <= b)) {
        a = 0;
        b = 1;
    }
    if (b - a < 1e-12) {
        double d = fabs(a) > 1e-12 ? fabs(a) * 0.1 : 1;
        a -= d;
        b += d;
    }
    bool dots = false;
    for (int s = 0; s < p->nseries; s++)
        dots = dots || p->series[s].points;
    if (!x_axis || dots) { /* dots on the frame's edge would be cut in half */
        double pad = (b - a) * 0.05;
        a -= pad;
        b += pad;
    }
    *lo = a;
    *hi = b;
}

static void
svg_ticks(FILE *fp, double lo, double hi, bool x_axis, double x0, double y0, double w, double h)
{
    double step = nice_step(lo, hi, x_axis ? 6 : 5);
    for (double v = ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
        double u = (v - lo) / (hi - lo);
        double shown = fabs(v) < step * 1e-6 ? 0 : v;
        if (x_axis) {
            double x = x0 + u * w;
            fprintf(fp,
                    "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"grid\"/>"
                    "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n",
                    x, y0, x, y0 + h, x, y0 + h + 15, shown);
        } else {
            double y = y0 + h - u * h;
            fprintf(fp,
                    "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"grid\"/>"
                    "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n",
                    x0, y, x0 + w, y, x0 - 5, y + 4, shown);
        }
    }
}

void
gp__svg_plot(FILE *fp, const gp__plot *p)
{
    double x_lo = p->x0, x_hi = p->x1, y_lo = p->y0, y_hi = p->y1;
    if (!(x_hi > x_lo))
        auto_range(p, true, &x_lo, &x_hi);
    if (!(y_hi > y_lo))
        auto_range(p, false, &y_lo, &y_hi);
    const double x0 = MARGIN_L, y0 = MARGIN_T;
    const double w = PLOT_W - MARGIN_L - MARGIN_R, h = PLOT_H - MARGIN_T - MARGIN_B;
    fprintf(fp,
            "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 %g %g\" "
            "role=\"img\" aria-label=\"",
            PLOT_W, PLOT_H);
    gp__html_text(fp, p->title);
    fputs("\">\n<text x=\"8\" y=\"18\" class=\"title\">", fp);
    gp__html_text(fp, p->title);
    fputs("</text>\n", fp);
    svg_ticks(fp, x_lo, x_hi, true, x0, y0, w, h);
    svg_ticks(fp, y_lo, y_hi, false, x0, y0, w, h);
    fprintf(fp, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" class=\"frame\"/>\n",
            x0, y0, w, h);
    fprintf(fp, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", x0 + w / 2, PLOT_H - 8);
    gp__html_text(fp, p->xlabel);
    fprintf(fp,
            "</text>\n<text transform=\"translate(14 %.1f) rotate(-90)\" "
            "text-anchor=\"middle\">",
            y0 + h / 2);
    gp__html_text(fp, p->ylabel);
    fputs("</text>\n", fp);
    fprintf(fp,
            "<clipPath id=\"clip-%s\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
            "height=\"%.1f\"/></clipPath>\n<g clip-path=\"url(#clip-%s)\">\n",
            p->id, x0, y0, w, h, p->id);
    for (int s = 0; s < p->nseries; s++) {
        const gp__series *se = &p->series[s];
        if (se->points) {
            fprintf(fp, "<g fill=\"%s\" fill-opacity=\"0.6\">", se->colour);
            for (int i = 0; i < se->n; i++) {
                if (!isfinite(se->x[i]) || !isfinite(se->y[i]))
                    continue;
                fprintf(fp, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.8\"/>",
                        x0 + (se->x[i] - x_lo) / (x_hi - x_lo) * w,
                        y0 + h - (se->y[i] - y_lo) / (y_hi - y_lo) * h);
            }
            fputs("</g>\n", fp);
            continue;
        }
        fprintf(fp, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%s\"%s points=\"",
                se->colour, se->dashed ? "1.5" : "2",
                se->dashed ? " stroke-dasharray=\"5 4\"" : "");
        for (int i = 0; i < se->n; i++)
            if (isfinite(se->x[i]) && isfinite(se->y[i]))
                fprintf(fp, "%.2f,%.2f ", x0 + (se->x[i] - x_lo) / (x_hi - x_lo) * w,
                        y0 + h - (se->y[i] - y_lo) / (y_hi - y_lo) * h);
        fputs("\"/>\n", fp);
    }
    fputs("</g>\n", fp);
    /* The legend, one line per named series, in the top right corner. */
    double ly = y0 + 14;
    for (int s = 0; s < p->nseries; s++) {
        const gp__series *se = &p->series[s];
        if (!se->name)
            continue;
        double lx = x0 + w - 150;
        if (se->points)
            fprintf(fp, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>", lx + 9, ly - 4,
                    se->colour);
        else
            fprintf(fp,
                    "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                    "stroke-width=\"2\"%s/>",
                    lx, ly - 4, lx + 18, ly - 4, se->colour,
                    se->dashed ? " stroke-dasharray=\"5 4\"" : "");
        fprintf(fp, "<text x=\"%.1f\" y=\"%.1f\" class=\"legend\">", lx + 24, ly);
        gp__html_text(fp, se->name);
        fputs("</text>\n", fp);
        ly += 15;
    }
    fputs("</svg>\n", fp);
}
