/* A shared plugin (as in a ros2_control-style process holding several) that embeds
 * libfoptsmc.a: ctest checks with cmake/check_exports.cmake that it exports its own entry
 * point and the fop_* API only -- no generated fopgen_*, no C++ or Eigen internals, which
 * two such plugins in one process would otherwise interpose on each other. */
#include "foptsmc.h"

#if defined(__GNUC__) || defined(__clang__)
#define PLUGIN_API __attribute__((visibility("default")))
#else
#define PLUGIN_API
#endif

/* One FoPtSMC step of the PUMA 560 on the paper's trajectory at t = 0 (pulls in the
 * controller, the fractional engine, the trajectory and the generated code). */
PLUGIN_API int test_plugin_step(double *tau) {
    fop_foptsmc_params p;
    fop_controller *c = 0;
    double q[3] = {0.1, 0.2, 0.3}, qd[3] = {0, 0, 0}, sigma[3];
    int s;
    fop_foptsmc_params_default(&p);
    s = fop_controller_create_foptsmc_for(fop_robot_puma560(), &p, 1e-4, 0, &c);
    if (s != FOP_OK) return s;
    s = fop_controller_step_traj(c, fop_trajectory_paper(), 0.0, q, qd, tau, sigma);
    fop_controller_destroy(c);
    return s;
}
