/* The closed loop's scenario options (fop_loop_io, log_every) and the chunked loop API:
 * defaults are today's loop bit for bit, a chunked run equals one fop_loop_run bit for bit,
 * torque limits clip what the plant receives and are counted, noise is seeded and
 * reproducible, and bad options are refused with a message. */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "foptsmc.h"

enum { NQ = 3 };

typedef struct run {
    long long n, written;
    double *t, *q, *tau, *cmd;
    fop_log log;
} run;

static void run_alloc(run *r, long long n) {
    memset(r, 0, sizeof *r);
    r->n = n;
    r->t = calloc(n, sizeof(double));
    r->q = calloc(NQ * n, sizeof(double));
    r->tau = calloc(NQ * n, sizeof(double));
    r->cmd = calloc(NQ * n, sizeof(double));
    r->log.capacity = n;
    r->log.t = r->t;
    r->log.q = r->q;
    r->log.tau = r->tau;
    r->log.tau_command = r->cmd;
}

static void run_free(run *r) {
    free(r->t);
    free(r->q);
    free(r->tau);
    free(r->cmd);
}

static int full_run(const fop_loop_config *cfg, run *r) {
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    fop_controller_create_foptsmc(NULL, 1e-4, NULL, &c);
    fop_plant_create(&p);
    run_alloc(r, fop_loop_samples(cfg, 1e-4));
    int s = fop_loop_run(c, p, cfg, &r->log, &r->written);
    fop_controller_destroy(c);
    fop_plant_destroy(p);
    return s;
}

static int same(const double *a, const double *b, long long n) {
    return memcmp(a, b, (size_t)n * sizeof(double)) == 0;
}

int main(void) {
    const double limit[NQ] = {97.6, 186.4, 89.4};  /* AKB Table 7 */
    fop_loop_config base;
    fop_loop_config_default(&base);
    base.t_final = 0.5;

    /* Unlimited joints (HUGE_VAL) and zero noise are the default loop, bit for bit. */
    run r0, r1;
    CHECK_STATUS(full_run(&base, &r0), FOP_OK);
    fop_loop_config inf = base;
    const double huge[NQ] = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
    inf.io.torque_limit = huge;
    CHECK_STATUS(full_run(&inf, &r1), FOP_OK);
    CHECK(same(r0.q, r1.q, NQ * r0.n) && same(r0.tau, r1.tau, NQ * r0.n));
    CHECK(same(r0.tau, r0.cmd, NQ * r0.n));  /* no limit: applied = command */
    CHECK(r1.log.saturated[0] == 0 && r1.log.saturated[1] == 0);
    run_free(&r1);

    /* Torque limits: applied within limits, the command beyond them, counts consistent. */
    fop_loop_config lim = base;
    lim.io.torque_limit = limit;
    CHECK_STATUS(full_run(&lim, &r1), FOP_OK);
    long long over[NQ] = {0, 0, 0};
    double peak_cmd = 0;
    for (long long k = 0; k < r1.n; ++k)
        for (int i = 0; i < NQ; ++i) {
            const double a = r1.tau[NQ * k + i], cmd = r1.cmd[NQ * k + i];
            CHECK(fabs(a) <= limit[i]);
            if (fabs(cmd) > limit[i]) {
                ++over[i];
                CHECK(a == (cmd > 0 ? limit[i] : -limit[i]));
            } else {
                CHECK(a == cmd);
            }
            if (fabs(cmd) / limit[i] > peak_cmd) peak_cmd = fabs(cmd) / limit[i];
        }
    for (int i = 0; i < NQ; ++i) CHECK(over[i] == r1.log.saturated[i]);
    CHECK(r1.log.saturated[1] > 0);
    CHECK(peak_cmd > 5.0);  /* Table 1's gains ask ~6x joint 2's limit at t = 0 */
    printf("saturated samples per joint: %lld %lld %lld of %lld\n", r1.log.saturated[0],
           r1.log.saturated[1], r1.log.saturated[2], r1.n);

    /* Decimation: every 7th sample of the full run, bit for bit. */
    fop_loop_config dec = lim;
    dec.log_every = 7;
    run r2;
    CHECK_STATUS(full_run(&dec, &r2), FOP_OK);
    CHECK(r2.n == (r1.n - 1) / 7 + 1 && r2.written == r2.n);
    int dec_ok = 1;
    for (long long j = 0; j < r2.n; ++j)
        dec_ok &= same(r2.q + NQ * j, r1.q + NQ * 7 * j, NQ) && r2.t[j] == r1.t[7 * j];
    CHECK(dec_ok);
    for (int i = 0; i < NQ; ++i) CHECK(r2.log.saturated[i] == r1.log.saturated[i]);

    /* Chunks: the same run advanced 1000 samples at a time (log_every 7, chunk boundaries
     * not multiples of 7) gives the decimated log and the final state of one call. */
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    fop_loop *l = NULL;
    fop_controller_create_foptsmc(NULL, 1e-4, NULL, &c);
    fop_plant_create(&p);
    CHECK_STATUS(fop_loop_create(c, p, &dec, &l), FOP_OK);
    CHECK(fop_loop_length(l) == r1.n && fop_loop_position(l) == 0);
    run rc;
    run_alloc(&rc, r2.n);
    long long at = 0, sat_total[NQ] = {0, 0, 0};
    for (;;) {
        fop_log chunk = rc.log;
        chunk.t = rc.t + at;
        chunk.q = rc.q + NQ * at;
        chunk.tau = rc.tau + NQ * at;
        chunk.tau_command = rc.cmd + NQ * at;
        chunk.capacity = rc.n - at;
        long long done = 0, written = 0;
        CHECK_STATUS(fop_loop_advance(l, 1000, &chunk, &done, &written), FOP_OK);
        at += written;
        for (int i = 0; i < NQ; ++i) sat_total[i] += chunk.saturated[i];
        if (done == 0) break;
    }
    CHECK(at == r2.n && fop_loop_position(l) == r1.n);
    CHECK(same(rc.q, r2.q, NQ * r2.n) && same(rc.tau, r2.tau, NQ * r2.n));
    for (int i = 0; i < NQ; ++i) CHECK(sat_total[i] == r1.log.saturated[i]);
    double t_end, q_end[NQ], qd_end[NQ];
    CHECK_STATUS(fop_loop_state(l, &t_end, q_end, qd_end), FOP_OK);
    CHECK(same(q_end, r1.q + NQ * (r1.n - 1), NQ));
    CHECK_CLOSE(t_end, 0.5, 1e-12);
    /* A chunk whose log is too small is refused before it runs. */
    fop_loop *l2 = NULL;
    CHECK_STATUS(fop_loop_create(c, p, &dec, &l2), FOP_OK);
    fop_log small = rc.log;
    small.capacity = 2;
    CHECK_STATUS(fop_loop_advance(l2, 100, &small, NULL, NULL), FOP_ERR_SIZE);
    CHECK(strstr(fop_loop_error(l2), "capacity") != NULL);
    CHECK(fop_loop_position(l2) == 0);
    CHECK_STATUS(fop_loop_advance(l2, -1, NULL, NULL, NULL), FOP_ERR_CONFIG);
    fop_loop_destroy(l2);
    /* log_every near LLONG_MAX (issue 21: (k0 + every - 1) overflowed, undefined behaviour,
     * and a later chunk was refused for capacity): only sample 0 is due, once. */
    fop_loop_config sparse = dec;
    sparse.log_every = LLONG_MAX;
    CHECK(fop_loop_samples(&sparse, 1e-4) == 1);
    fop_loop *l3 = NULL;
    CHECK_STATUS(fop_loop_create(c, p, &sparse, &l3), FOP_OK);
    fop_log one = rc.log;
    one.capacity = 1;
    long long done3 = 0, written3 = 0;
    CHECK_STATUS(fop_loop_advance(l3, 10, &one, &done3, &written3), FOP_OK);
    CHECK(done3 == 10 && written3 == 1);
    one.capacity = 0;
    CHECK_STATUS(fop_loop_advance(l3, LLONG_MAX, &one, &done3, &written3), FOP_OK);
    CHECK(written3 == 0 && fop_loop_position(l3) == r1.n);
    fop_loop_destroy(l3);
    fop_loop_destroy(l);
    run_free(&rc);

    /* Noise: the same seed gives the same run, another seed another run. */
    fop_loop_config noisy = base;
    for (int i = 0; i < NQ; ++i) {
        noisy.io.noise_std_q[i] = 1e-4;
        noisy.io.noise_std_qd[i] = 1e-2;
        noisy.io.quantum_q[i] = 1e-5;
    }
    noisy.io.seed = 42;
    run a, b, d;
    CHECK_STATUS(full_run(&noisy, &a), FOP_OK);
    CHECK_STATUS(full_run(&noisy, &b), FOP_OK);
    noisy.io.seed = 43;
    CHECK_STATUS(full_run(&noisy, &d), FOP_OK);
    CHECK(same(a.q, b.q, NQ * a.n) && same(a.tau, b.tau, NQ * a.n));
    CHECK(!same(a.tau, d.tau, NQ * a.n));
    CHECK(!same(a.tau, r0.tau, NQ * a.n));
    run_free(&a);
    run_free(&b);
    run_free(&d);

    /* Bad options: refused with the field named, nothing run. */
    fop_loop_config bad = base;
    const double neg[NQ] = {97.6, -1.0, 89.4};
    bad.io.torque_limit = neg;
    fop_log none;
    memset(&none, 0, sizeof none);
    CHECK_STATUS(fop_loop_run(c, p, &bad, &none, NULL), FOP_ERR_PARAM);
    CHECK(strstr(fop_last_error(), "torque_limit[1]") != NULL);
    const double nan_lim[NQ] = {NAN, 1, 1};
    bad.io.torque_limit = nan_lim;
    CHECK_STATUS(fop_loop_run(c, p, &bad, &none, NULL), FOP_ERR_PARAM);
    bad = base;
    bad.io.noise_std_qd[2] = NAN;
    CHECK_STATUS(fop_loop_run(c, p, &bad, &none, NULL), FOP_ERR_NONFINITE);
    CHECK(strstr(fop_last_error(), "noise_std_qd[2]") != NULL);
    bad = base;
    bad.io.quantum_q[0] = -1e-3;
    CHECK_STATUS(fop_loop_run(c, p, &bad, &none, NULL), FOP_ERR_PARAM);
    bad = base;
    bad.io.quantum_q[1] = 1e-320;  /* q / Q would overflow */
    CHECK_STATUS(fop_loop_run(c, p, &bad, &none, NULL), FOP_ERR_PARAM);
    CHECK(strstr(fop_last_error(), "quantum_q[1]") != NULL);
    /* A failure inside a chunked run stops the loop for good, and says so. */
    fop_loop_config wild = base;
    for (int i = 0; i < NQ; ++i) wild.io.noise_std_q[i] = 1e300;
    fop_loop *lf = NULL;
    CHECK_STATUS(fop_loop_create(c, p, &wild, &lf), FOP_OK);
    CHECK(fop_loop_failed(lf) == 0);
    CHECK(fop_loop_advance(lf, 10, NULL, NULL, NULL) == FOP_ERR_NUMERIC);
    CHECK(fop_loop_failed(lf) == 1);
    CHECK_STATUS(fop_loop_advance(lf, 10, NULL, NULL, NULL), FOP_ERR_CONFIG);
    CHECK(strstr(fop_loop_error(lf), "non-finite") != NULL);
    fop_loop_destroy(lf);
    CHECK(fop_loop_failed(NULL) == 0);
    bad = base;
    bad.log_every = 0;
    CHECK_STATUS(fop_loop_run(c, p, &bad, &none, NULL), FOP_ERR_CONFIG);
    CHECK(strstr(fop_last_error(), "log_every") != NULL);
    CHECK(fop_loop_samples(&bad, 1e-4) == -1);
    CHECK_STATUS(fop_loop_create(c, p, &bad, &l), FOP_ERR_CONFIG);
    CHECK(l == NULL);

    /* The real-time runner applies the same limits (and counts them). */
    fop_rt_config rt;
    fop_rt_config_default(&rt);
    rt.cycles = 200;
    rt.use_fifo = 0;
    rt.use_mlockall = 0;
    rt.io.torque_limit = limit;
    fop_rt_result res;
    CHECK_STATUS(fop_rt_run(c, p, &rt, &res, NULL, NULL), FOP_OK);
    CHECK(res.cycles_run == 200);
    CHECK(res.saturated[1] == 200);  /* joint 2 is clipped through the first 20 ms */
    rt.io.noise_std_q[0] = -1.0;
    CHECK_STATUS(fop_rt_run(c, p, &rt, &res, NULL, NULL), FOP_ERR_PARAM);

    fop_controller_destroy(c);
    fop_plant_destroy(p);
    run_free(&r0);
    run_free(&r1);
    run_free(&r2);
    return CHECK_REPORT("test_loop_options");
}
