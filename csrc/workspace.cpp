#include "workspace.hpp"

#include <cstdlib>

#include "status.hpp"

namespace fop {

int WorkSizes::add(const fop_function &f) {
    long long a = 0, r = 0, iw_n = 0, w_n = 0;
    if (!f.work || f.work(&a, &r, &iw_n, &w_n) != 0)
        return fail(FOP_ERR_ROBOT, "%s_work() failed", f.name ? f.name : "(unnamed)");
    if (a > arg) arg = a;
    if (r > res) res = r;
    if (iw_n > iw) iw = iw_n;
    if (w_n > w) w = w_n;
    return FOP_OK;
}

int Workspace::init(const WorkSizes &s) {
    release();
    // +1: calloc(0) may return NULL; keep every pointer valid.
    arg_ = static_cast<const double **>(std::calloc(s.arg + 1, sizeof *arg_));
    res_ = static_cast<double **>(std::calloc(s.res + 1, sizeof *res_));
    iw_ = static_cast<long long *>(std::calloc(s.iw + 1, sizeof *iw_));
    w_ = static_cast<double *>(std::calloc(s.w + 1, sizeof *w_));
    if (!arg_ || !res_ || !iw_ || !w_) {
        release();
        return fail(FOP_ERR_NOMEM, "cannot allocate the generated-code workspace");
    }
    n_arg_ = s.arg;
    n_res_ = s.res;
    return FOP_OK;
}

void Workspace::release() {
    std::free(arg_);
    std::free(res_);
    std::free(iw_);
    std::free(w_);
    arg_ = nullptr;
    res_ = nullptr;
    iw_ = nullptr;
    w_ = nullptr;
    n_arg_ = n_res_ = 0;
}

}  // namespace fop
