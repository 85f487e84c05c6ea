/* labels.h - the kinematic labels of spectral peaks, from a set's machine.
 *
 * A peak is labelled only from the sources the machine has: a gear train
 * gives shaft harmonics, mesh harmonics and their shaft sidebands
 * (docs/analysis.md); a bearing gives BPFI, BPFO, BSF, FTF, their
 * harmonics and shaft-rate sidebands ("BPFI+2fr"); a machine with neither
 * gives no labels.  The domain says what the peaks' abscissa is: Hz (a
 * spectrum or an envelope spectrum), orders of the reference shaft (an
 * order spectrum), or seconds of quefrency (a cepstrum: rahmonics of the
 * shaft periods).
 *
 * Never prints; fills p[i].label ("" when nothing fits within tol). */
#ifndef LABELS_H
#define LABELS_H

#include "analysis.h"
#include "sigset.h"

/* A bearing's defect lines are not where its kinematics put them: the
 * rolling elements slip, by 1-2 % (Randall and Antoni 2011, "Rolling
 * element bearing diagnostics -- a tutorial", MSSP 25, section 2.1), and a
 * record's nominal speed is itself a rounded figure.  A defect line is
 * therefore matched within 1 % of its frequency, or the bin when that is
 * wider; shaft and mesh lines, which do not slip, within the bin. */
#define LABEL_BEARING_SLIP 0.01

typedef enum label_domain { LABEL_HZ, LABEL_ORDER, LABEL_QUEFRENCY } label_domain;

/* shaft_hz: the reference (input) shaft's speed in Hz; tol in the
 * domain's unit.  Returns the number of peaks labelled. */
size_t peaks_label_machine(spectral_peak *p, size_t n, const machine *m, double shaft_hz, double tol,
                           label_domain d);

#endif
