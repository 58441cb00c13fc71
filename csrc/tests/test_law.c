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
    return CHECK_REPORT("test_law");
}
