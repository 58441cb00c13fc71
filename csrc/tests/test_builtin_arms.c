/* The built-in URDF arms (UR5, Panda: generated/fopgen_arms.c): found by accessor and by
 * name, one validated instance each, every built-in law generated for each (found by
 * fop_law_builtin_for, recording the arm's content hash, passing fop_law_check), and a
 * controller + plant closed loop on each that tracks its home pose.  With
 * -DFOPTSMC_BUILTIN_ARMS=OFF (FOPTSMC_TEST_ARMS 0) the accessors return NULL and say why. */
#include <stdlib.h>

#include "check.h"
#include "foptsmc.h"

#ifndef FOPTSMC_TEST_ARMS
#define FOPTSMC_TEST_ARMS 1
#endif

static void check_arm(const fop_robot *r, const fop_robot_desc *d, const char *name, int nq) {
    CHECK(r != NULL && d != NULL);
    if (!r || !d) return;
    CHECK(fop_robot_desc_of(r) == d);
    CHECK(fop_robot_builtin(name) == r);
    CHECK(fop_robot_nq(r) == nq && d->nq == nq);
    CHECK(strcmp(fop_robot_name(r), name) == 0);
    CHECK(d->abi_version == FOP_ROBOT_ABI_VERSION);
    CHECK(d->coriolis.eval == NULL); /* URDF arms give h only */
    CHECK(d->torque_limit != NULL && d->position_lower != NULL && d->home != NULL);
    CHECK(strcmp(d->casadi_version, fop_generated_casadi_version()) == 0);
    CHECK(strlen(d->content_hash) == 16);
    /* Not the PUMA's hash: its laws are not this arm's. */
    CHECK(strcmp(d->content_hash, fop_robot_desc_puma560()->content_hash) != 0);

    /* Every built-in law (the PUMA's list) exists for the arm, is the arm's, passes. */
    for (int i = 0; i < fop_law_builtin_count(); ++i) {
        const char *law_name = fop_law_name(fop_law_builtin_at(i));
        const fop_law_desc *law = fop_law_builtin_for(r, law_name);
        CHECK(law != NULL);
        if (!law) continue;
        CHECK(law != fop_law_builtin_at(i));
        CHECK(strcmp(fop_law_name(law), law_name) == 0);
        CHECK(law->nq == nq);
        CHECK(strcmp(law->robot_hash, d->content_hash) == 0);
        CHECK_STATUS(fop_law_check(law), FOP_OK);
        fop_controller *c = NULL;
        CHECK_STATUS(fop_controller_create(r, law, NULL, 0, 1e-3, NULL, &c), FOP_OK);
        double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS] = {0}, z[FOP_MAX_JOINTS] = {0};
        double tau[FOP_MAX_JOINTS];
        for (int j = 0; j < nq; ++j) q[j] = d->home[j] + 0.05;
        if (c) {
            CHECK_STATUS(fop_controller_step(c, q, qd, d->home, z, z, tau, NULL), FOP_OK);
            for (int j = 0; j < nq; ++j) CHECK(isfinite(tau[j]));
        }
        fop_controller_destroy(c);
        /* The PUMA's law of that name is refused for the arm (another robot's hash). */
        c = NULL;
        CHECK_STATUS(fop_controller_create(r, fop_law_builtin_at(i), NULL, 0, 1e-3, NULL, &c),
                     FOP_ERR_ROBOT);
        CHECK(c == NULL);
    }
    CHECK(fop_law_builtin_for(r, "no_such_law") == NULL);
    CHECK(fop_law_builtin_for(r, NULL) == NULL);

    /* A robot created from the same descriptor has the same laws. */
    fop_robot *made = NULL;
    CHECK_STATUS(fop_robot_create(d, &made), FOP_OK);
    CHECK(made != NULL && made != r);
    CHECK(fop_law_builtin_for(made, "foptsmc") == fop_law_builtin_for(r, "foptsmc"));
    fop_robot_destroy(made);
    fop_robot_destroy((fop_robot *)r); /* a built-in robot is never freed: a no-op */
    CHECK(fop_robot_nq(fop_robot_builtin(name)) == nq);

    /* The typed API's FoPtSMC for this arm: a closed loop from a perturbed home pose
     * settles onto it (the law's point: errors well below the initial 0.05 rad). */
    fop_foptsmc_params p;
    fop_foptsmc_params_default(&p);
    fop_controller *c = NULL;
    fop_plant *plant = NULL;
    CHECK_STATUS(fop_controller_create_foptsmc_for(r, &p, 1e-3, NULL, &c), FOP_OK);
    CHECK_STATUS(fop_plant_create_for(r, &plant), FOP_OK);
    if (c && plant) {
        double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS] = {0}, z[FOP_MAX_JOINTS] = {0};
        double tau[FOP_MAX_JOINTS];
        for (int j = 0; j < nq; ++j) q[j] = d->home[j] + 0.05;
        for (int k = 0; k < 3000; ++k) {
            if (fop_controller_step(c, q, qd, d->home, z, z, tau, NULL) != FOP_OK ||
                fop_plant_step(plant, q, qd, tau, 1e-3, 1) != FOP_OK) {
                CHECK(!"closed-loop step failed");
                break;
            }
        }
        double worst = 0;
        for (int j = 0; j < nq; ++j) worst = fmax(worst, fabs(q[j] - d->home[j]));
        CHECK(worst < 1e-3);
        if (!(worst < 1e-3)) fprintf(stderr, "%s: max |e| after 3 s = %g\n", name, worst);
    }
    fop_controller_destroy(c);
    fop_plant_destroy(plant);
}

int main(void) {
    CHECK(fop_robot_builtin("puma560") == fop_robot_puma560());
    CHECK(fop_law_builtin_for(fop_robot_puma560(), "foptsmc") == fop_law_builtin("foptsmc"));
    CHECK(fop_law_builtin_for(NULL, "foptsmc") == NULL);
    CHECK(fop_robot_builtin("kuka") == NULL);
    CHECK_MSG("puma560, ur5, panda");
    CHECK(fop_robot_builtin(NULL) == NULL);
    CHECK_MSG("NULL");
#if FOPTSMC_TEST_ARMS
    check_arm(fop_robot_ur5(), fop_robot_desc_ur5(), "ur5", 6);
    check_arm(fop_robot_panda(), fop_robot_desc_panda(), "panda", 7);
    CHECK(fop_robot_ur5() == fop_robot_ur5()); /* one instance each */
    CHECK(fop_robot_desc_ur5()->content_hash != fop_robot_desc_panda()->content_hash);
#else
    CHECK(fop_robot_ur5() == NULL);
    CHECK_MSG("FOPTSMC_BUILTIN_ARMS=OFF");
    CHECK(fop_robot_panda() == NULL && fop_robot_desc_ur5() == NULL &&
          fop_robot_desc_panda() == NULL);
#endif
    return CHECK_REPORT("test_builtin_arms");
}
