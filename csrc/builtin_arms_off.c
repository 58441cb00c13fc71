/* The library without the built-in URDF arms (-DFOPTSMC_BUILTIN_ARMS=OFF): in place of
 * generated/fopgen_arms.c and the arms' generated files, empty tables and descriptor
 * functions that return NULL, so the API of foptsmc.h is the same in both builds
 * (fop_robot_ur5() and fop_robot_panda() return NULL and say why). */
#include "foptsmc.h"

const fop_robot_desc *fop_robot_desc_ur5(void) { return 0; }
const fop_robot_desc *fop_robot_desc_panda(void) { return 0; }

/* One unused entry each: C has no empty arrays; the counts are 0. */
const fop_robot_desc *(*const fopgen_builtin_arms[1])(void) = {0};
const int fopgen_n_builtin_arms = 0;
const fop_law_desc *(*const fopgen_arm_laws[1])(void) = {0};
const int fopgen_n_arm_laws = 0;
