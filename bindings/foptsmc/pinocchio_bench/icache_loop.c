/* Instruction-cache footprint of one robot's closed loop (issue 23, code size): runs N
 * cycles of the FoPtSMC controller step and the RK4 plant step of a generated robot
 * package, regulating to its home pose, under valgrind's cache simulation:
 *   valgrind --tool=callgrind --cache-sim=yes --I1=32768,8,64 \
 *       fop_icache_loop ROBOT_LIBRARY GETTER MODE N
 * The controller runs the FoPtSMC law generated with the robot (fop_law_desc_<name>_foptsmc).
 * MODE: loop (controller then plant, every cycle), controller (controller steps only, on
 * the states of the loop recorded first), plant (plant steps only, the same states).
 * The I1 misses per cycle of `loop` beyond those of the two parts alone are what the
 * controller and the plant cost each other by not fitting the L1i together. */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "foptsmc.h"

int main(int argc, char **argv) {
    if (argc < 5) {
        fprintf(stderr, "usage: fop_icache_loop ROBOT_LIBRARY GETTER loop|controller|plant N\n");
        return 2;
    }
    void *h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!h) return fprintf(stderr, "%s\n", dlerror()), 1;
    const fop_robot_desc *(*getter)(void) = (const fop_robot_desc *(*)(void))dlsym(h, argv[2]);
    if (!getter) return fprintf(stderr, "no %s\n", argv[2]), 1;
    const char *mode = argv[3];
    const long n = atol(argv[4]);
    fop_robot *robot = NULL;
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    /* the FoPtSMC law generated with the robot (its package holds the built-in laws) */
    char law_name[200];
    snprintf(law_name, sizeof law_name, "fop_law_desc_%s_foptsmc", getter()->name);
    const fop_law_desc *(*law)(void) = (const fop_law_desc *(*)(void))dlsym(h, law_name);
    if (!law) return fprintf(stderr, "no %s in %s\n", law_name, argv[1]), 1;
    if (fop_robot_create(getter(), &robot) ||
        fop_controller_create(robot, law(), NULL, 0, 1e-4, NULL, &c) ||
        fop_plant_create_for(robot, &p))
        return fprintf(stderr, "%s\n", fop_last_error()), 1;
    const int nq = fop_robot_nq(robot);
    const fop_robot_desc *d = getter();
    double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS], qdes[FOP_MAX_JOINTS], zero[FOP_MAX_JOINTS];
    double tau[FOP_MAX_JOINTS];
    double *rec = malloc(sizeof(double) * 3 * nq * (size_t)(n > 0 ? n : 1));
    if (!rec) return 1;
    for (int i = 0; i < nq; ++i) {
        qdes[i] = d->home ? d->home[i] : 0.0;
        q[i] = qdes[i] - 0.2;
        qd[i] = zero[i] = 0.0;
    }
    const int loop = !strcmp(mode, "loop"), ctl = !strcmp(mode, "controller");
    for (long k = 0; k < n; ++k) {  /* the closed loop (recorded for the other modes) */
        if (fop_controller_step(c, q, qd, qdes, zero, zero, tau, NULL)) return 1;
        memcpy(rec + 3 * nq * k, q, sizeof(double) * nq);
        memcpy(rec + 3 * nq * k + nq, qd, sizeof(double) * nq);
        memcpy(rec + 3 * nq * k + 2 * nq, tau, sizeof(double) * nq);
        if (fop_plant_step(p, q, qd, tau, 1e-4, 1)) return 1;
    }
    if (!loop) {  /* replay one part alone on the recorded states */
        fop_controller_reset(c);
        for (long k = 0; k < n; ++k) {
            double *r = rec + 3 * nq * k;
            if (ctl) {
                if (fop_controller_step(c, r, r + nq, qdes, zero, zero, tau, NULL)) return 1;
            } else {
                memcpy(q, r, sizeof(double) * nq);
                memcpy(qd, r + nq, sizeof(double) * nq);
                if (fop_plant_step(p, q, qd, r + 2 * nq, 1e-4, 1)) return 1;
            }
        }
    }
    printf("%s %s %ld cycles, q0 = %g\n", d->name, mode, n, q[0]);
    free(rec);
    return 0;
}
