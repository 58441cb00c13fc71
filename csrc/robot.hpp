// The checked, immutable robot shared by controllers and plants (Pinocchio's Model).
#ifndef FOP_ROBOT_HPP
#define FOP_ROBOT_HPP

#include "foptsmc.h"
#include "workspace.hpp"

struct fop_robot {
    const fop_robot_desc *desc = nullptr;
    int nq = 0;
    bool owned = false;       // created by fop_robot_create (the built-in one is static)
    fop::WorkSizes sizes;     // the largest work sizes over all its functions
};

namespace fop {
// The robot, or the built-in PUMA 560 for NULL.
inline const fop_robot *robot_or_default(const fop_robot *r) {
    return r ? r : fop_robot_puma560();
}
}  // namespace fop

#endif
