/* One side of an A/B timing of the controller step (docs/laws-measurements.md): the
 * "controller" part of fop_bench_breakdown (the whole fop_controller_step replayed on a
 * recorded closed loop, timed in groups of 16 cycles: sub-ns resolution, where
 * fop_bench_loop's per-step clock reads are quantised to ~10 ns) for FoPtSMC and the
 * baseline on the paper's PUMA 560 loop.  Uses only API both sides have.  Prints:
 *   foptsmc <ns> baseline <ns>
 *   cc -O2 -Icsrc/include scripts/bench_ab_step.c LIB.a -lstdc++ -lm */
#include <stdio.h>

#include "foptsmc.h"

static double step_ns(int baseline) {
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    if ((baseline ? fop_controller_create_baseline(NULL, 1e-4, NULL, &c)
                  : fop_controller_create_foptsmc(NULL, 1e-4, NULL, &c)) ||
        fop_plant_create(&p))
        return -1;
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    double out[FOP_BENCH_PARTS];
    if (fop_bench_breakdown(c, p, &cfg, 20000, 20, out)) {
        fprintf(stderr, "%s\n", fop_last_error());
        return -1;
    }
    fop_controller_destroy(c);
    fop_plant_destroy(p);
    return out[FOP_BENCH_CONTROLLER];
}

int main(void) {
    printf("foptsmc %.1f baseline %.1f\n", step_ns(0), step_ns(1));
    return 0;
}
