/* The law seam: law descriptors (checks, introspection), the generic controller
 * (fop_controller_create with a robot's law, refusal of a law made for another robot),
 * parameters by vector and by name (validated against the table, a refused call changes
 * nothing, the memory and the law state are kept, the fractional order is fixed), and the
 * typed API as a layer over it (the same torques, bit for bit). */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "foptsmc.h"

#define EXPECT_LAW_REFUSED(desc, word)                                   \
    do {                                                                 \
        CHECK_STATUS(fop_law_check(desc), FOP_ERR_ROBOT);                \
        CHECK_MSG(word);                                                 \
    } while (0)

static int failing_eval(const double **arg, double **res, long long *iw, double *w, int mem) {
    (void)arg, (void)res, (void)iw, (void)w, (void)mem;
    return 1;
}

static void run(fop_controller *c, int steps, double *tau_out, double *sigma_out) {
    double q[3] = {-0.2, -0.1, 0.3}, qd[3] = {0.1, 0, -0.2}, qs[3], qds[3], qdds[3];
    for (int k = 0; k < steps; ++k) {
        fop_paper_trajectory(k * 1e-4, qs, qds, qdds);
        CHECK_STATUS(fop_controller_step(c, q, qd, qs, qds, qdds, tau_out, sigma_out), FOP_OK);
        for (int i = 0; i < 3; ++i) q[i] += 1e-5 * tau_out[i] / 100.0;
    }
}

int main(void) {
    /* Built-in laws and their tables. */
    CHECK(fop_law_builtin_count() >= 2);
    const fop_law_desc *fl = fop_law_builtin("foptsmc"), *bl = fop_law_builtin("baseline");
    CHECK(fl && bl && !fop_law_builtin("no_such_law") && !fop_law_builtin(NULL));
    CHECK(fop_law_builtin_at(-1) == NULL && fop_law_builtin_at(fop_law_builtin_count()) == NULL);
    for (int i = 0; i < fop_law_builtin_count(); ++i)
        CHECK_STATUS(fop_law_check(fop_law_builtin_at(i)), FOP_OK);
    CHECK(strcmp(fop_law_name(fl), "foptsmc") == 0);
    CHECK(fop_law_n_params(fl) == 14 && fop_law_n_values(fl) == 14);
    CHECK(fop_law_n_params(bl) == 8);
    const int ia = fop_law_param_index(fl, "alpha");
    CHECK(ia == 7 && fop_law_param_index(fl, "nope") == -1);
    double lo = 0, hi = 0;
    int flags = 0;
    CHECK_STATUS(fop_law_param_bounds(fl, ia, &lo, &hi, &flags), FOP_OK);
    CHECK(lo == 0.0 && hi == 1.0 && (flags & FOP_PARAM_ORDER) && !(flags & FOP_PARAM_LO_CLOSED));
    CHECK(fop_law_param_default(fl, ia) == 0.01 && fop_law_param_size(fl, ia) == 1);
    CHECK(strlen(fop_law_param_doc(fl, ia)) > 0 && fop_law_param_unit(fl, ia) != NULL);
    CHECK(fop_law_param_name(fl, 99) == NULL && isnan(fop_law_param_default(fl, -1)));
    /* The typed defaults are the table's. */
    fop_foptsmc_params fd;
    fop_foptsmc_params_default(&fd);
    double v[FOP_MAX_LAW_VALUES];
    CHECK_STATUS(fop_law_defaults(fl, v, FOP_MAX_LAW_VALUES), FOP_OK);
    CHECK(memcmp(&fd, v, sizeof fd) == 0);
    CHECK_STATUS(fop_law_defaults(fl, v, 3), FOP_ERR_SIZE);
    /* Table checks: range, size, cross-row constraint (g1 > g2). */
    v[0] = -1.0;
    CHECK_STATUS(fop_law_params_check(fl, v, 14), FOP_ERR_PARAM);
    CHECK_MSG("a1");
    v[0] = NAN;
    CHECK_STATUS(fop_law_params_check(fl, v, 14), FOP_ERR_NONFINITE);
    CHECK_STATUS(fop_law_params_check(fl, v, 13), FOP_ERR_SIZE);
    double bv[8];
    fop_law_defaults(bl, bv, 8);
    bv[2] = 1.4; /* g1 < g2 = 1.5 */
    CHECK_STATUS(fop_law_params_check(bl, bv, 8), FOP_ERR_PARAM);
    CHECK_MSG("g1 = 1.4 must be > g2 = 1.5");
    bv[2] = 1.8;
    bv[3] = 2.5; /* g2 out of its own range: named as such, before g1 > g2 */
    CHECK_STATUS(fop_law_params_check(bl, bv, 8), FOP_ERR_PARAM);
    CHECK_MSG("g2 = 2.5 must lie in (1, 2)");

    /* Law descriptor checks: ABI, functions, shapes, table. */
    fop_law_desc d = *fl;
    d.abi_version = FOP_LAW_ABI_VERSION + 1;
    EXPECT_LAW_REFUSED(&d, "ABI");
    d = *fl;
    d.torque.eval = NULL;
    EXPECT_LAW_REFUSED(&d, "torque");
    d = *fl;
    d.signal.eval = NULL;
    EXPECT_LAW_REFUSED(&d, "signal");
    d = *fl;
    d.torque.sparsity_in = NULL;
    EXPECT_LAW_REFUSED(&d, "torque");
    d = *fl;
    d.surface = bl->torque; /* 12 inputs and 3 outputs instead of 10 and 2 */
    EXPECT_LAW_REFUSED(&d, "surface");
    d = *fl;
    d.n_values = 13;
    EXPECT_LAW_REFUSED(&d, "values");
    d = *fl;
    d.order_row = 0; /* a1 is not the order */
    EXPECT_LAW_REFUSED(&d, "order");
    /* Issue 31: the applied-torque flag with fewer state values than joints would let
     * fop_controller_set_applied_torque write nq values into a shorter state. */
    d = *fl;
    d.flags |= FOP_LAW_APPLIED_TORQUE;
    d.n_state = fl->nq - 1;
    EXPECT_LAW_REFUSED(&d, "FOP_LAW_APPLIED_TORQUE");
    d.n_state = 0;
    EXPECT_LAW_REFUSED(&d, "n_state is 0");
    fop_law_param rows[14];
    memcpy(rows, fl->rows, sizeof rows);
    rows[0].default_value = -3.0; /* a default outside its own range */
    d = *fl;
    d.rows = rows;
    EXPECT_LAW_REFUSED(&d, "defaults");

    /* A law made for another robot is refused, naming both. */
    fop_robot_desc other = *fop_robot_desc_puma560();
    other.name = "puma560_copy";
    other.content_hash = "0123456789abcdef";
    fop_robot *r2 = NULL;
    CHECK_STATUS(fop_robot_create(&other, &r2), FOP_OK);
    fop_controller *c = NULL;
    CHECK_STATUS(fop_controller_create(r2, fl, NULL, 0, 1e-4, NULL, &c), FOP_ERR_ROBOT);
    CHECK_MSG("puma560_copy");
    CHECK_MSG(fop_robot_desc_puma560()->content_hash);
    CHECK(c == NULL);
    /* ... and the typed API points to the generic create for it. */
    CHECK_STATUS(fop_controller_create_foptsmc_for(r2, NULL, 1e-4, NULL, &c), FOP_ERR_ROBOT);
    CHECK_MSG("fop_controller_create");
    fop_robot_destroy(r2);

    /* Generic create == typed create, bit for bit (both laws). */
    fop_controller *g = NULL, *t = NULL;
    double tg[3], sg[3], tt[3], st[3];
    CHECK_STATUS(fop_controller_create(NULL, fl, NULL, 0, 1e-4, NULL, &g), FOP_OK);
    CHECK_STATUS(fop_controller_create_foptsmc(NULL, 1e-4, NULL, &t), FOP_OK);
    CHECK(fop_controller_kind_of(g) == FOP_CONTROLLER_FOPTSMC && fop_controller_law(g) == fl);
    run(g, 300, tg, sg);
    run(t, 300, tt, st);
    CHECK(memcmp(tg, tt, sizeof tg) == 0 && memcmp(sg, st, sizeof sg) == 0);
    fop_controller_destroy(t);

    /* set_params: a refused call changes nothing (the next step equals a twin's). */
    fop_controller *twin = NULL;
    CHECK_STATUS(fop_controller_create(NULL, fl, NULL, 0, 1e-4, NULL, &twin), FOP_OK);
    run(twin, 300, tt, st);
    double p[14], before[14], after[14];
    CHECK_STATUS(fop_controller_get_params(g, p, 14), FOP_OK);
    memcpy(before, p, sizeof p);
    p[3] = -2.0; /* b1 */
    CHECK_STATUS(fop_controller_set_params(g, p, 14), FOP_ERR_PARAM);
    CHECK_MSG("b1");
    CHECK_STATUS(fop_controller_set_params(g, p, 13), FOP_ERR_SIZE);
    CHECK_STATUS(fop_controller_set_params(g, NULL, 14), FOP_ERR_NULL);
    memcpy(p, before, sizeof p);
    p[ia] = 0.5; /* the order is fixed */
    CHECK_STATUS(fop_controller_set_params(g, p, 14), FOP_ERR_PARAM);
    CHECK_MSG("fixed");
    const double neg = -1.0, two[2] = {1, 2};
    CHECK_STATUS(fop_controller_set_param(g, "a1", &neg, 1), FOP_ERR_PARAM);
    CHECK_STATUS(fop_controller_set_param(g, "a1", two, 2), FOP_ERR_SIZE);
    CHECK_STATUS(fop_controller_set_param(g, "zeta", &neg, 1), FOP_ERR_PARAM);
    CHECK_MSG("no parameter 'zeta'");
    CHECK_STATUS(fop_controller_get_params(g, after, 14), FOP_OK);
    CHECK(memcmp(before, after, sizeof before) == 0);
    run(g, 1, tg, sg);
    run(twin, 1, tt, st);
    CHECK(memcmp(tg, tt, sizeof tg) == 0);
    /* An accepted change takes effect at the next step and keeps the memory: the result
     * equals a twin that ran the same history with the gain changed at that step. */
    const double b1 = 60.0;
    CHECK_STATUS(fop_controller_set_param(g, "b1", &b1, 1), FOP_OK);
    CHECK_STATUS(fop_controller_set_param(twin, "b1", &b1, 1), FOP_OK);
    CHECK_STATUS(fop_controller_get_params(g, after, 14), FOP_OK);
    CHECK(after[3] == 60.0);
    run(g, 1, tg, sg);
    run(twin, 1, tt, st);
    CHECK(memcmp(tg, tt, sizeof tg) == 0);
    fop_controller_destroy(g);
    fop_controller_destroy(twin);

    /* The baseline's state (the adaptive gain) is kept by set_params, reset by reset. */
    fop_controller *b = NULL;
    CHECK_STATUS(fop_controller_create(NULL, bl, NULL, 0, 1e-4, NULL, &b), FOP_OK);
    double x[3], x2[3];
    CHECK_STATUS(fop_controller_state(b, x, 3), FOP_OK);
    CHECK(x[0] == 0.0 && x[1] == 0.0 && x[2] == 0.0);
    run(b, 100, tg, sg);
    CHECK_STATUS(fop_controller_state(b, x, 3), FOP_OK);
    CHECK(x[0] > 0.0 && x[1] > 0.0 && x[2] > 0.0); /* khat' = rho_a |s| > 0 */
    const double k0 = 0.7;
    CHECK_STATUS(fop_controller_set_param(b, "kappa0", &k0, 1), FOP_OK);
    CHECK_STATUS(fop_controller_state(b, x2, 3), FOP_OK);
    CHECK(memcmp(x, x2, sizeof x) == 0);
    CHECK_STATUS(fop_controller_state(b, x2, 2), FOP_ERR_SIZE);
    fop_controller_reset(b);
    CHECK_STATUS(fop_controller_state(b, x2, 3), FOP_OK);
    CHECK(x2[0] == 0.0);
    fop_controller_destroy(b);
    /* A law without channels and with per-joint rows (computed torque): a scalar by name
     * is broadcast, a vector sets each joint, the torque is M (qdd_d - kd edot - kp e) + h. */
    const fop_law_desc *ct = fop_law_builtin("computed_torque");
    CHECK(ct && ct->channels == 0 && ct->signal.eval == NULL && ct->n_values == 6);
    fop_controller *k = NULL;
    CHECK_STATUS(fop_controller_create(NULL, ct, NULL, 0, 1e-4, NULL, &k), FOP_OK);
    const double kp3[3] = {100.0, 200.0, 300.0}, kd1 = 30.0;
    CHECK_STATUS(fop_controller_set_param(k, "kp", kp3, 3), FOP_OK);
    CHECK_STATUS(fop_controller_set_param(k, "kd", &kd1, 1), FOP_OK);
    double kv[6];
    CHECK_STATUS(fop_controller_get_params(k, kv, 6), FOP_OK);
    CHECK(kv[0] == 100.0 && kv[2] == 300.0 && kv[3] == 30.0 && kv[5] == 30.0);
    const double bad3[3] = {1.0, -1.0, 1.0};
    CHECK_STATUS(fop_controller_set_param(k, "kp", bad3, 3), FOP_ERR_PARAM);
    CHECK_MSG("kp[1]");
    const double q[3] = {0.1, -0.2, 0.3}, qd[3] = {0.2, 0.0, -0.1}, z[3] = {0, 0, 0};
    double tk[3], m[9], h[3];
    CHECK_STATUS(fop_controller_step(k, q, qd, z, z, z, tk, NULL), FOP_OK);
    CHECK_STATUS(fop_robot_mass(fop_robot_puma560(), q, m), FOP_OK);
    CHECK_STATUS(fop_robot_bias(fop_robot_puma560(), q, qd, h), FOP_OK);
    for (int i = 0; i < 3; ++i) {
        double want = h[i];
        for (int j = 0; j < 3; ++j) want += m[i + 3 * j] * (-30.0 * qd[j] - kp3[j] * q[j]);
        CHECK_CLOSE(tk[i], want, 1e-9 * (1.0 + fabs(want)));
    }
    fop_controller_destroy(k);
    /* The plain torque stage (FOP_PARAM_PLAIN_ZERO rows): the TDE law runs torque_plain
     * while tau_max and v_max are all 0, torque otherwise, switched by set_param.  A copy of
     * the descriptor whose torque_plain fails shows which stage a step ran. */
    const fop_law_desc *td = fop_law_builtin("foptsmc_tde");
    CHECK(td && td->torque_plain.eval != NULL);
    int plain_rows = 0;
    for (int j = 0; j < td->n_rows; ++j)
        if (td->rows[j].flags & FOP_PARAM_PLAIN_ZERO) {
            ++plain_rows;
            CHECK(strcmp(td->rows[j].name, "tau_max") == 0 || strcmp(td->rows[j].name, "v_max") == 0);
        }
    CHECK(plain_rows == 2);
    fop_law_desc tdx = *td;
    tdx.torque_plain.eval = failing_eval;
    fop_controller *px = NULL;
    CHECK_STATUS(fop_controller_create(NULL, &tdx, NULL, 0, 1e-4, NULL, &px), FOP_OK);
    CHECK_STATUS(fop_controller_step(px, q, qd, z, z, z, tk, NULL), FOP_ERR_GENERATED);
    const double big = 1e12, zero = 0.0;
    CHECK_STATUS(fop_controller_set_param(px, "tau_max", &big, 1), FOP_OK);
    CHECK_STATUS(fop_controller_step(px, q, qd, z, z, z, tk, NULL), FOP_OK);
    const double one_joint[3] = {0.0, 0.0, 5.0};
    CHECK_STATUS(fop_controller_set_param(px, "tau_max", &zero, 1), FOP_OK);
    CHECK_STATUS(fop_controller_set_param(px, "v_max", one_joint, 3), FOP_OK);  /* one joint on */
    CHECK_STATUS(fop_controller_step(px, q, qd, z, z, z, tk, NULL), FOP_OK);
    CHECK_STATUS(fop_controller_set_param(px, "v_max", &zero, 1), FOP_OK);
    CHECK_STATUS(fop_controller_step(px, q, qd, z, z, z, tk, NULL), FOP_ERR_GENERATED);
    fop_controller_destroy(px);
    /* torque_plain and PLAIN_ZERO rows go together. */
    fop_law_desc tdn = *td;
    tdn.torque_plain = (fop_function)FOP_FUNCTION_NONE;
    EXPECT_LAW_REFUSED(&tdn, "torque_plain");
    return CHECK_REPORT("test_law");
}
