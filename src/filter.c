/* filter.c - Butterworth filters as second-order sections and their
 * zero-phase application, after scipy.signal.butter(output='sos') and
 * sosfiltfilt (docs/analysis.md, "Filters and envelope"). */
#include "dsp.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void sos_filter_free(sos_filter *f)
{
    free(f->s);
    f->s = NULL;
    f->nsec = 0;
}

/* The bilinear transform at scipy's normalised fs = 2: z = (4 + s) / (4 - s). */
static double complex bilinear(double complex s)
{
    return (4 + s) / (4 - s);
}

/* A section's response at z = e^{jw}. */
static double complex section_at(const double *s, double w)
{
    double complex z1 = cexp(-I * w), z2 = z1 * z1;
    return (s[0] + s[1] * z1 + s[2] * z2) / (s[3] + s[4] * z1 + s[5] * z2);
}

int butter_design(filter_kind kind, int order, double f1, double f2, double fs, sos_filter *out,
                  gs_err *e)
{
    if (order < 1 || order > FILTER_ORDER_MAX)
        return gs_fail(e, "order '%d' is not allowed: 1 to %d (the zero-phase filter's order is twice that)",
                       order, FILTER_ORDER_MAX);
    if (!(fs > 0) || !isfinite(fs))
        return gs_fail(e, "sampling rate '%g' Hz is not allowed: a filter needs a positive fs", fs);
    double nyq = fs / 2;
    if (kind == FILTER_BAND) {
        if (!(f1 > 0 && f1 < f2 && f2 < nyq))
            return gs_fail(e, "band '%g:%g' Hz is not allowed: it needs 0 < lo < hi < %g Hz (fs/2)", f1, f2,
                           nyq);
    } else if (!(f1 > 0 && f1 < nyq)) {
        return gs_fail(e, "cutoff '%g' Hz is not allowed: it needs 0 < f < %g Hz (fs/2)", f1, nyq);
    }

    /* prewarped analog cutoffs at fs = 2 (scipy's convention) */
    double w1 = 4 * tan(PI * (f1 / nyq) / 2);
    double w2 = kind == FILTER_BAND ? 4 * tan(PI * (f2 / nyq) / 2) : 0;
    size_t nsec = kind == FILTER_BAND ? (size_t)order : (size_t)(order + 1) / 2;
    double (*s)[6] = calloc(nsec, sizeof *s);
    if (!s)
        return gs_fail(e, "out of memory for %zu filter sections", nsec);

    /* The prototype's poles -exp(j pi m / (2N)), m = -N+1, -N+3, .., N-1:
     * the upper half-plane ones (m < 0) each give a conjugate pair (a
     * section), m = 0 (odd N) the real pole. */
    size_t k = 0;
    double bw = w2 - w1, wo = sqrt(w1 * w2);
    for (int m = -order + 1; m <= 0; m += 2) {
        double complex p = -cexp(I * PI * m / (2.0 * order));
        int real_pole = m == 0;
        if (kind == FILTER_BAND) {
            /* lp2bp: s_lp = p bw / 2, s = s_lp +- sqrt(s_lp^2 - wo^2) */
            double complex pl = p * bw / 2, r = csqrt(pl * pl - wo * wo);
            double complex q1 = bilinear(pl + r), q2 = bilinear(pl - r);
            if (real_pole) {
                /* both from a real pole: a conjugate pair, or two reals */
                double *sec = s[k++];
                sec[0] = 1, sec[1] = 0, sec[2] = -1, sec[3] = 1;
                sec[4] = -creal(q1 + q2), sec[5] = creal(q1 * q2);
            } else {
                double complex q[2] = {q1, q2};
                for (int j = 0; j < 2; j++) {
                    double *sec = s[k++];
                    sec[0] = 1, sec[1] = 0, sec[2] = -1, sec[3] = 1;
                    sec[4] = -2 * creal(q[j]), sec[5] = creal(q[j] * conj(q[j]));
                }
            }
        } else {
            /* lp2lp: s = wo p; lp2hp: s = wo / p; zeros at z = -1 (low) or +1 (high) */
            double complex z = bilinear(kind == FILTER_LOW ? w1 * p : w1 / p);
            double zs = kind == FILTER_LOW ? 1 : -1;
            double *sec = s[k++];
            sec[3] = 1;
            if (real_pole) {
                sec[0] = 1, sec[1] = zs, sec[2] = 0;
                sec[4] = -creal(z), sec[5] = 0;
            } else {
                sec[0] = 1, sec[1] = 2 * zs, sec[2] = 1;
                sec[4] = -2 * creal(z), sec[5] = creal(z * conj(z));
            }
        }
    }

    /* Gains: each section scaled to |H_i| = 1 where the Butterworth's gain
     * is exactly 1 (DC, Nyquist, or the band's centre, the image of the
     * analog wo), which spreads the gain evenly over the cascade; the
     * first section takes the sign that makes H there +1. */
    double wref = kind == FILTER_LOW ? 0 : kind == FILTER_HIGH ? PI : 2 * atan(wo / 4);
    double complex phase = 1;
    for (size_t i = 0; i < nsec; i++) {
        double complex h = section_at(s[i], wref);
        double g = 1 / cabs(h);
        for (int j = 0; j < 3; j++)
            s[i][j] *= g;
        phase *= h * g;
    }
    if (creal(phase) < 0)
        for (int j = 0; j < 3; j++)
            s[0][j] = -s[0][j];

    out->kind = kind;
    out->order = order;
    out->f1 = f1;
    out->f2 = kind == FILTER_BAND ? f2 : 0;
    out->fs = fs;
    out->nsec = nsec;
    out->s = s;
    return GS_OK;
}

size_t sos_padlen(const sos_filter *f)
{
    size_t zb = 0, za = 0;
    for (size_t i = 0; i < f->nsec; i++) {
        zb += f->s[i][2] == 0;
        za += f->s[i][5] == 0;
    }
    return 3 * (2 * f->nsec + 1 - (zb < za ? zb : za));
}

/* The steady state of a section's transposed direct form II under a unit
 * step (scipy.signal.lfilter_zi for a 3-tap section): with a0 = 1,
 * z0 = (B0 + B1) / (1 + a1 + a2), z1 = B1 - a2 z0, B_i = b_{i+1} - a_{i+1} b0. */
static void section_zi(const double *s, double *zi)
{
    double B0 = s[1] - s[4] * s[0], B1 = s[2] - s[5] * s[0];
    zi[0] = (B0 + B1) / (1 + s[4] + s[5]);
    zi[1] = B1 - s[5] * zi[0];
}

/* One pass of the cascade over y[0..m-1] in place (step +1) or backwards
 * (step -1), started from the step's steady state times the first sample
 * (scipy's sosfilt_zi: each section's state scaled by the DC gain of the
 * sections before it). */
static void cascade_pass(const sos_filter *f, double *y, size_t m, int backwards)
{
    double x0 = backwards ? y[m - 1] : y[0];
    double scale = 1;
    for (size_t i = 0; i < f->nsec; i++) {
        const double *s = f->s[i];
        double z[2];
        section_zi(s, z);
        z[0] *= scale * x0;
        z[1] *= scale * x0;
        scale *= (s[0] + s[1] + s[2]) / (s[3] + s[4] + s[5]);
        for (size_t t = 0; t < m; t++) {
            size_t at = backwards ? m - 1 - t : t;
            double in = y[at], out = s[0] * in + z[0];
            z[0] = s[1] * in - s[4] * out + z[1];
            z[1] = s[2] * in - s[5] * out;
            y[at] = out;
        }
    }
}

int sos_filtfilt(const sos_filter *f, const double *x, size_t n, double *y, gs_err *e)
{
    size_t edge = sos_padlen(f);
    if (n <= edge)
        return gs_fail(e, "the signal has %zu samples; this filter's edge padding needs more than %zu", n,
                       edge);
    size_t m = n + 2 * edge;
    double *ext = malloc(m * sizeof *ext);
    if (!ext)
        return gs_fail(e, "out of memory for %zu samples", m);
    /* odd extension: 2 x[0] - x[edge..1] before, 2 x[n-1] - x[n-2..n-1-edge] after */
    for (size_t i = 0; i < edge; i++) {
        ext[i] = 2 * x[0] - x[edge - i];
        ext[edge + n + i] = 2 * x[n - 1] - x[n - 2 - i];
    }
    memcpy(ext + edge, x, n * sizeof *x);
    /* the backward pass runs on the reversed output, i.e. from its end */
    cascade_pass(f, ext, m, 0);
    cascade_pass(f, ext, m, 1);
    memcpy(y, ext + edge, n * sizeof *y);
    free(ext);
    return GS_OK;
}
