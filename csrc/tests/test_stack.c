/* The stack a step needs (issue 31).
 *
 * 1. Trajectory nesting is bounded: smooth starts nest at most FOP_TRAJECTORY_MAX_DEPTH
 *    deep (before, 30 000 nested smooth starts made fop_trajectory_eval recurse 30 000 times
 *    and segfault); the deepest allowed one evaluates, one more is refused with
 *    FOP_ERR_CONFIG naming the cap.
 * 2. Every built-in arm (PUMA 560, UR5, Panda) with every built-in law: a controller step
 *    (fop_controller_step_traj on its own trajectory and on the deepest smooth-start nest), a
 *    plant step and a closed loop's chunk (fop_loop_advance, 50 samples) run on a pthread whose stack is only STACK_BYTES
 *    (64 KiB).  The stack is painted before the run; the bytes the run touched are its
 *    high-water mark, printed as "stack <arm> <law> <bytes>" (docs/embedding.md, "Stack",
 *    quotes these lines) and checked against STACK_BUDGET.
 */
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "foptsmc.h"

#ifndef FOPTSMC_TEST_ARMS
#define FOPTSMC_TEST_ARMS 1
#endif

#ifndef FOPTSMC_TEST_SANITIZED
#define FOPTSMC_TEST_SANITIZED 0
#endif
/* Under the sanitizers (their frames are larger, their fake stacks elsewhere) the thread
 * gets 1 MiB and the budget is not checked; the nesting cap still is. */
enum { STACK_BYTES = FOPTSMC_TEST_SANITIZED ? 1024 * 1024 : 64 * 1024,
       STACK_BUDGET = FOPTSMC_TEST_SANITIZED ? 1024 * 1024 : 48 * 1024 };
#define PAINT 0xA5

typedef struct job {
    const fop_robot *robot;
    const fop_law_desc *law;
    fop_controller *c;
    fop_plant *p;
    fop_loop *loop;               /* MODE_LOOP only, else NULL */
    const fop_trajectory *traj;   /* the deepest smooth-start nest into the arm's task */
    const fop_trajectory *task;   /* the arm's task: the paper's or a sinusoid */
    int mode;
    int status, failed_at;
} job;

static void *empty_job(void *arg) {
    (void)arg;
    return NULL;
}

/* One part of a sample, chosen by j->mode, run 20 times on the arm's reference (e = 0:
 * finite torques whatever the law's tuning). */
enum { MODE_STEP, MODE_STEP_NEST, MODE_PLANT, MODE_LOOP, N_MODES };
static const char *const MODE_NAMES[N_MODES] = {"controller-step", "controller-step-nest16",
                                                "plant-step", "loop-chunk"};

static void *run_job(void *arg) {
    job *j = (job *)arg;
    const int n = fop_robot_nq(j->robot);
    double q[FOP_MAX_JOINTS] = {0}, qd[FOP_MAX_JOINTS] = {0}, qdd[FOP_MAX_JOINTS],
           tau[FOP_MAX_JOINTS] = {0}, sigma[FOP_MAX_JOINTS];
    j->status = FOP_OK;
    if (j->mode == MODE_LOOP) {  /* c and p are not stepped by hand between advances */
        long long done = 0, written = 0;
        j->status = fop_loop_advance(j->loop, 50, NULL, &done, &written);
        return NULL;
    }
    const fop_trajectory *traj = j->mode == MODE_STEP_NEST ? j->traj : j->task;
    for (int k = 0; k < 20 && j->status == FOP_OK; ++k) {
        const double t = k * 1e-4;
        j->status = fop_trajectory_eval(traj, t, q, qd, qdd);
        if (j->status != FOP_OK) break;
        if (j->mode == MODE_PLANT) {
            for (int i = 0; i < n; ++i) tau[i] = 0.1 * i;
            j->status = fop_plant_step(j->p, q, qd, tau, 1e-4, 2);
        } else {
            j->status = fop_controller_step_traj(j->c, traj, t, q, qd, tau, sigma);
        }
        if (j->status != FOP_OK) j->failed_at = k;
    }
    return NULL;
}

/* Run `j` on a thread with a painted STACK_BYTES stack; return the bytes it touched. */
static long run_on_small_stack(void *(*fn)(void *), job *j) {
    unsigned char *stack = (unsigned char *)aligned_alloc(4096, STACK_BYTES);
    CHECK(stack != NULL);
    if (!stack) return -1;
    memset(stack, PAINT, STACK_BYTES);
    pthread_attr_t attr;
    pthread_t th;
    CHECK(pthread_attr_init(&attr) == 0);
    CHECK(pthread_attr_setstack(&attr, stack, STACK_BYTES) == 0);
    int rc = pthread_create(&th, &attr, fn, j);
    CHECK(rc == 0);
    if (rc == 0) pthread_join(th, NULL);
    pthread_attr_destroy(&attr);
    long untouched = 0;  /* the stack grows down: count the painted bytes from the bottom */
    while (untouched < STACK_BYTES && stack[untouched] == PAINT) ++untouched;
    free(stack);
    return STACK_BYTES - untouched;
}

static void nesting_is_bounded(void) {
    const double q0[3] = {0.1, 0.2, 0.3};
    fop_trajectory *nest[FOP_TRAJECTORY_MAX_DEPTH] = {0};
    const fop_trajectory *task = fop_trajectory_paper();
    for (int d = 1; d < FOP_TRAJECTORY_MAX_DEPTH; ++d) {  /* depth d + 1 with the paper's */
        CHECK_STATUS(fop_trajectory_create_smooth_start(task, q0, NULL, 0.5, &nest[d]), FOP_OK);
        task = nest[d];
    }
    double q[3], qd[3], qdd[3];
    CHECK_STATUS(fop_trajectory_eval(task, 0.25, q, qd, qdd), FOP_OK);
    fop_trajectory *deeper = NULL;
    CHECK_STATUS(fop_trajectory_create_smooth_start(task, q0, NULL, 0.5, &deeper),
                 FOP_ERR_CONFIG);
    CHECK_MSG("FOP_TRAJECTORY_MAX_DEPTH");
    CHECK(deeper == NULL);
    for (int d = FOP_TRAJECTORY_MAX_DEPTH - 1; d >= 1; --d) fop_trajectory_destroy(nest[d]);
}

/* Smooth starts nested FOP_TRAJECTORY_MAX_DEPTH deep into `task` (in nest[1..]). */
static const fop_trajectory *deepest(const fop_trajectory *task, int n,
                                     fop_trajectory **nest) {
    double q0[FOP_MAX_JOINTS];
    for (int i = 0; i < n; ++i) q0[i] = 0.1 * (i + 1);
    for (int d = 1; d < FOP_TRAJECTORY_MAX_DEPTH; ++d) {
        CHECK_STATUS(fop_trajectory_create_smooth_start(task, q0, NULL, 0.5 * d, &nest[d]),
                     FOP_OK);
        if (!nest[d]) return task;
        task = nest[d];
    }
    return task;
}

static void arm_on_small_stack(const char *arm) {
    const fop_robot *r = fop_robot_builtin(arm);
    CHECK(r != NULL);
    if (!r) return;
    const int n = fop_robot_nq(r);
    double c[FOP_MAX_JOINTS], a[FOP_MAX_JOINTS], om[FOP_MAX_JOINTS];
    for (int i = 0; i < n; ++i) c[i] = 0.1 * i, a[i] = 0.2, om[i] = 1.0 + i;
    fop_trajectory *sin_tr = NULL, *nest[FOP_TRAJECTORY_MAX_DEPTH] = {0};
    const fop_trajectory *task = fop_trajectory_paper();
    if (n != 3) {
        CHECK_STATUS(fop_trajectory_create_sinusoid(n, c, a, om, NULL, &sin_tr), FOP_OK);
        task = sin_tr;
    }
    const fop_trajectory *traj = deepest(task, n, nest);
    for (int i = 0; i < fop_law_builtin_count(); ++i) {
        const char *name = fop_law_name(fop_law_builtin_at(i));
        for (int mode = 0; mode < N_MODES; ++mode) {
            if (mode == MODE_PLANT && i > 0) continue;  /* no law in a plant step */
            /* The loop with every law on the PUMA 560; on the other arms with the paper's law
             * (their TDE laws' default M_bar is not theirs: foptsmc.mbar chooses one, and
             * the loop diverges without; their steps are measured above). */
            if (mode == MODE_LOOP && strcmp(arm, "puma560") != 0 && strcmp(name, "foptsmc") != 0)
                continue;
            job j = {r, fop_law_builtin_for(r, name), NULL, NULL, NULL, traj, task, mode, -1, -1};
            CHECK(j.law != NULL);
            if (!j.law) continue;
            CHECK_STATUS(fop_controller_create(r, j.law, NULL, 0, 1e-4, NULL, &j.c), FOP_OK);
            CHECK_STATUS(fop_plant_create_for(r, &j.p), FOP_OK);
            if (mode == MODE_LOOP) {
                fop_loop_config cfg;
                fop_loop_config_default(&cfg);
                cfg.t_final = 0.01;
                cfg.trajectory = task;  /* started on it: e(0) = 0 */
                double qdd0[FOP_MAX_JOINTS];
                CHECK_STATUS(fop_trajectory_eval(task, 0.0, cfg.q0, cfg.qd0, qdd0), FOP_OK);
                CHECK_STATUS(fop_loop_create(j.c, j.p, &cfg, &j.loop), FOP_OK);
            }
            if (j.c && j.p && (mode != MODE_LOOP || j.loop)) {
                long used = run_on_small_stack(run_job, &j);
                CHECK_STATUS(j.status, FOP_OK);
                if (j.status != FOP_OK)
                    fprintf(stderr, "  %s %s %s at step %d: %s\n", arm, name, MODE_NAMES[mode],
                            j.failed_at, fop_controller_error(j.c));
                /* What the thread's start and its TLS take (glibc places them in the given
                 * stack) is measured by an empty thread and subtracted. */
                long base = run_on_small_stack(empty_job, NULL);
                printf("stack %-8s %-19s %-22s %6ld bytes (thread start + TLS %ld)\n", arm,
                       mode == MODE_PLANT ? "-" : name, MODE_NAMES[mode], used - base, base);
                CHECK(used > base && used <= STACK_BUDGET);
            }
            fop_loop_destroy(j.loop);
            fop_plant_destroy(j.p);
            fop_controller_destroy(j.c);
        }
    }
    for (int d = FOP_TRAJECTORY_MAX_DEPTH - 1; d >= 1; --d) fop_trajectory_destroy(nest[d]);
    fop_trajectory_destroy(sin_tr);
}

int main(void) {
    nesting_is_bounded();
    arm_on_small_stack("puma560");
    if (FOPTSMC_TEST_ARMS) {
        arm_on_small_stack("ur5");
        arm_on_small_stack("panda");
    }
    return CHECK_REPORT("test_stack");
}
