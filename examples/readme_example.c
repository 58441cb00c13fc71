/* The README's C example (ctest runs it; tests/test_readme.py checks the README shows it). */
#include <stdio.h>
#include "foptsmc.h"

int main(void) {
    fop_foptsmc_params p;
    fop_foptsmc_params_default(&p);                          /* the paper's Table 1 */
    fop_controller *c = NULL;
    if (fop_controller_create_foptsmc(&p, 1e-4, NULL, &c) != FOP_OK) {  /* PUMA 560 */
        fprintf(stderr, "%s\n", fop_last_error());
        return 1;
    }
    double q[3] = {-0.2, -0.2, -0.2}, qd[3] = {0, 0, 0}, tau[3], sigma[3];
    int s = fop_controller_step_traj(c, fop_trajectory_paper(), 0.0, q, qd, tau, sigma);
    printf("status %d, tau = %.2f %.2f %.2f N m\n", s, tau[0], tau[1], tau[2]);
    fop_controller_destroy(c);
    return s;
}
