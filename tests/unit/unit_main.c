/* unit_main.c - runs every group of C unit tests. */
#include "check.h"

#include <gsl/gsl_errno.h>

int check_passed, check_failed;

void test_units(void);
void test_lexer(void);
void test_params(void);
void test_beam_reference(void);
void test_gear(void);
void test_literature(void);
void test_dynamics(void);
void test_solver(void);
void test_analysis(void);
void test_gnuplot(void);
void test_tui_plot(void);
void test_opts(void);
void test_views(void);
void test_import(void);
void test_diag(void);
void test_dsp(void);
void test_fuzz_regress(void);
void test_textcut(void);
void test_fit(void);
void test_sweep(void);

static const test_group groups[] = {test_units, test_lexer, test_params, test_beam_reference, test_gear, test_literature, test_dynamics, test_solver, test_analysis, test_gnuplot, test_tui_plot, test_opts, test_views, test_import, test_diag, test_dsp, test_fuzz_regress, test_textcut, test_fit, test_sweep, NULL};

int main(void)
{
    gsl_set_error_handler_off();
    for (int i = 0; groups[i]; i++)
        groups[i]();
    printf("# unit: %d passed, %d failed\n", check_passed, check_failed);
    return check_failed ? 1 : 0;
}
