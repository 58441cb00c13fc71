/* Wall-clock real-time loop from C: FoPtSMC against the simulated PUMA 560 at 10 kHz on
 * absolute CLOCK_MONOTONIC deadlines (SCHED_FIFO and mlockall when permitted).
 *
 *   rt_loop [seconds]     (default 10)
 *
 * Prints wake-up latency and compute time percentiles and missed deadlines.  On a virtual,
 * non-real-time machine these figures describe that machine, not the controller. */
#include <stdio.h>
#include <stdlib.h>

#include "foptsmc.h"

static int cmp(const void *a, const void *b) {
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}

static void report(const char *name, long long *v, long long n) {
    qsort(v, (size_t)n, sizeof *v, cmp);
#define PCT(p) v[(long long)((p) * (double)(n - 1))]
    printf("  %-20s median %7lld  p99 %7lld  p99.9 %7lld  max %8lld ns\n", name, PCT(0.5),
           PCT(0.99), PCT(0.999), v[n - 1]);
#undef PCT
}

int main(int argc, char **argv) {
    double seconds = argc > 1 ? atof(argv[1]) : 10.0;
    fop_rt_config cfg;
    fop_rt_config_default(&cfg);
    cfg.cycles = (long long)(seconds / cfg.period + 0.5);
    if (cfg.cycles < 1) cfg.cycles = 1;
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    if (fop_controller_create_foptsmc(NULL, cfg.period, NULL, &c) != FOP_OK ||
        fop_plant_create(&p) != FOP_OK) {
        fprintf(stderr, "create failed: %s\n", fop_last_error());
        return 2;
    }
    long long *wake = malloc(sizeof(long long) * cfg.cycles);
    long long *compute = malloc(sizeof(long long) * cfg.cycles);
    if (!wake || !compute) return 2;
    fop_rt_result res;
    int status = fop_rt_run(c, p, &cfg, &res, wake, compute);
    printf("real-time loop: %lld cycles at %.0f Hz (%s)\n", res.cycles_run, 1.0 / cfg.period,
           res.note);
    if (status != FOP_OK) fprintf(stderr, "loop failed: %s\n", fop_last_error());
    if (res.cycles_run > 0) {
        report("wake-up latency", wake, res.cycles_run);
        report("compute per cycle", compute, res.cycles_run);
    }
    printf("  missed deadlines: %lld of %lld\n", res.missed_deadlines, res.cycles_run);
    printf("  (virtual machine, not a real-time kernel: figures are this machine's)\n");
    free(wake);
    free(compute);
    fop_plant_destroy(p);
    fop_controller_destroy(c);
    return status == FOP_OK ? 0 : 1;
}
