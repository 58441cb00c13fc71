#include "workspace.hpp"

#include <cstdlib>

#include "status.hpp"

namespace fop {

namespace {
// Largest work size accepted from a generated function: 2^32 entries (32 GiB of doubles),
// far above any model, far below overflow of (size + 1) * sizeof(double).
constexpr long long kMaxWork = 1LL << 32;
}  // namespace

int WorkSizes::add(const fop_function &f) {
    long long a = 0, r = 0, iw_n = 0, w_n = 0;
    if (!f.work || f.work(&a, &r, &iw_n, &w_n) != 0)
        return fail(FOP_ERR_ROBOT, "%s_work() failed", f.name ? f.name : "(unnamed)");
    // A descriptor is data (a robot library): its sizes must be ones init() can add 1 to
    // and multiply by an element size without overflow (issue 21: LLONG_MAX made
    // calloc(s + 1, ...) undefined behaviour).
    if (a < 0 || r < 0 || iw_n < 0 || w_n < 0 || a > kMaxWork || r > kMaxWork ||
        iw_n > kMaxWork || w_n > kMaxWork)
        return fail(FOP_ERR_ROBOT,
                    "%s_work() gave sizes (%lld, %lld, %lld, %lld) outside [0, %lld]",
                    f.name ? f.name : "(unnamed)", a, r, iw_n, w_n, kMaxWork);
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
