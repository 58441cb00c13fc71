#include "fractional.hpp"

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>

#include "status.hpp"

namespace fop {
namespace {

double *alloc_doubles(long long n) {
    return static_cast<double *>(std::calloc(static_cast<size_t>(n > 0 ? n : 1), sizeof(double)));
}

double dot(const double *a, const double *b, int n) {
    if (n <= 0) return 0.0;
    return Eigen::Map<const Eigen::VectorXd>(a, n).dot(Eigen::Map<const Eigen::VectorXd>(b, n));
}

}  // namespace

int FracEngine::init(double alpha, double dt, int channels, const fop_frac_config &cfg) {
    release();
    if (!std::isfinite(alpha) || !(alpha > 0.0 && alpha < 1.0))
        return fail(FOP_ERR_PARAM, "fractional order alpha = %g must lie in (0, 1)", alpha);
    if (!std::isfinite(dt) || !(dt > 0.0))
        return fail(FOP_ERR_DT, "time step dt = %g must be positive and finite", dt);
    if (channels < 1 || channels > kFracMaxChannels)
        return fail(FOP_ERR_CONFIG, "channels = %d must lie in [1, %d]", channels,
                    kFracMaxChannels);

    int window = cfg.memory;
    if (cfg.method == FOP_FRAC_GL) {
        if (window == 0) window = kFracDefaultGlMemory;
        if (window < 1 || window > kFracMaxGlMemory)
            return fail(FOP_ERR_CONFIG, "GL memory = %d taps must lie in [1, %lld]", cfg.memory,
                        kFracMaxGlMemory);
    } else if (cfg.method == FOP_FRAC_SOE) {
        if (window == 0) window = kFracDefaultWindow;
        if (window < 2 || window > 100000)
            return fail(FOP_ERR_CONFIG, "SOE exact window = %d taps must lie in [2, 100000]",
                        cfg.memory);
    } else {
        return fail(FOP_ERR_CONFIG, "unknown fractional method %d (0: soe, 1: gl)", cfg.method);
    }
    // The history is 2 x window x channels doubles: bounded (16 Mi doubles, 128 MiB).
    const long long history = 2LL * window * channels;
    if (history > kFracMaxHistory)
        return fail(FOP_ERR_CONFIG,
                    "memory %d taps x %d channels needs %.0f MiB of history, more than the "
                    "%.0f MiB allowed", window, channels, history * 8.0 / 1048576.0,
                    kFracMaxHistory * 8.0 / 1048576.0);

    alpha_ = alpha;
    dt_ = dt;
    scale_ = std::pow(dt, -alpha);
    if (!std::isfinite(scale_) || !std::isfinite(1.0 / dt))
        return fail(FOP_ERR_DT, "dt = %g is too small: dt^-alpha or 1/dt overflows", dt);
    channels_ = channels;
    window_ = window;
    weights_ = alloc_doubles(window);
    history_ = alloc_doubles(2LL * window * channels);
    y_prev_ = alloc_doubles(channels);
    y_next_ = alloc_doubles(channels);
    x_next_ = alloc_doubles(channels);
    if (!weights_ || !history_ || !y_prev_ || !y_next_ || !x_next_) {
        release();
        return fail(FOP_ERR_NOMEM, "cannot allocate the fractional history (%d taps)", window);
    }
    weights_[0] = 1.0;
    for (int k = 1; k < window; ++k) weights_[k] = weights_[k - 1] * (1.0 - (alpha + 1.0) / k);

    if (cfg.method == FOP_FRAC_SOE) {
        const double horizon = cfg.horizon == 0.0 ? kFracDefaultHorizon : cfg.horizon;
        const double tolerance = cfg.tolerance == 0.0 ? kFracDefaultTolerance : cfg.tolerance;
        if (!std::isfinite(horizon) || !(horizon > 0.0)) {
            release();
            return fail(FOP_ERR_CONFIG, "SOE horizon = %g s must be positive and finite",
                        cfg.horizon);
        }
        if (!std::isfinite(tolerance) || !(tolerance >= 1e-14 && tolerance <= 1e-2)) {
            release();
            return fail(FOP_ERR_CONFIG, "SOE tolerance = %g must lie in [1e-14, 1e-2]",
                        cfg.tolerance);
        }
        int status = design_soe_nodes(horizon, tolerance);
        if (status != FOP_OK) {
            release();
            return status;
        }
        horizon_ = horizon;
    }
    reset();
    return FOP_OK;
}

// Trapezoid rule in u = ln s for the integral representation of w_k, k in [W, N]:
//   lower end  s_min = tol^(1/(1+alpha)) / (3 N): the neglected part int_0^s_min is below
//              tol relative to w_N ~ N^-(1+alpha);
//   upper end  s_max = (ln(1/tol) + 3) / W: e^(-k s) < tol e^-3 for every k >= W beyond it;
//   step       du = pi^2 / (ln(1/tol) + 3): the integrand is analytic in the strip
//              |Im u| < pi/2, so the trapezoid error decays like exp(-pi^2 / du).
// Measured relative error of the kernel ~ tol for alpha <= 0.5, ~ 13 tol at alpha = 0.9.
int FracEngine::design_soe_nodes(double horizon, double tolerance) {
    const double n_max = std::ceil(horizon / dt_) + window_;
    const double log_tol = std::log(1.0 / tolerance) + 3.0;
    const double s_min = std::pow(tolerance, 1.0 / (1.0 + alpha_)) / (3.0 * n_max);
    const double s_max = log_tol / window_;
    const double du = M_PI * M_PI / log_tol;
    const double u_min = std::log(s_min), u_max = std::log(s_max);
    const double k_real = std::ceil((u_max - u_min) / du) + 1.0;
    if (!(k_real >= 1.0) || k_real > kFracMaxTerms)
        return fail(FOP_ERR_CONFIG,
                    "SOE design needs %g terms (max %d): reduce the horizon or the accuracy",
                    k_real, kFracMaxTerms);
    terms_ = static_cast<int>(k_real);
    coef_ = alloc_doubles(terms_);
    decay_ = alloc_doubles(terms_);
    decay_w_ = alloc_doubles(terms_);
    tail_ = alloc_doubles(static_cast<long long>(terms_) * channels_);
    tail_next_ = alloc_doubles(static_cast<long long>(terms_) * channels_);
    if (!coef_ || !decay_ || !decay_w_ || !tail_ || !tail_next_)
        return fail(FOP_ERR_NOMEM, "cannot allocate %d SOE terms", terms_);
    const double front = -std::sin(M_PI * alpha_) / M_PI * du;
    for (int j = 0; j < terms_; ++j) {
        const double s = std::exp(u_min + j * du);
        coef_[j] = front * s * std::pow(std::expm1(s), alpha_);
        decay_[j] = std::exp(-s);
        decay_w_[j] = std::exp(-s * window_);
    }
    return FOP_OK;
}

void FracEngine::release() {
    for (double **p : {&weights_, &history_, &coef_, &decay_, &decay_w_, &tail_, &tail_next_,
                       &y_prev_, &y_next_, &x_next_}) {
        std::free(*p);
        *p = nullptr;
    }
    channels_ = window_ = terms_ = head_ = 0;
    samples_ = 0;
    horizon_ = 0;
}

void FracEngine::reset() {
    std::memset(history_, 0, sizeof(double) * 2 * window_ * channels_);
    if (terms_ > 0) {
        std::memset(tail_, 0, sizeof(double) * terms_ * channels_);
        std::memset(tail_next_, 0, sizeof(double) * terms_ * channels_);
    }
    std::memset(y_prev_, 0, sizeof(double) * channels_);
    std::memset(y_next_, 0, sizeof(double) * channels_);
    std::memset(x_next_, 0, sizeof(double) * channels_);
    head_ = 0;
    samples_ = 0;
}

void FracEngine::evaluate(const double *x, double *d_alpha, double *d_1alpha) {
    const int W = window_, K = terms_;
    for (int c = 0; c < channels_; ++c) {
        const double *hist = history_ + 2LL * W * c + head_;  // hist[k-1] = x_(n+1-k)
        double sum = weights_[0] * x[c] + dot(weights_ + 1, hist, W - 1);
        if (K > 0) {
            // The sample at lag W-1 now moves to lag W: it leaves the window for the tail.
            const double leaving = hist[W - 1];
            using Arr = Eigen::Map<Eigen::ArrayXd>;
            using CArr = Eigen::Map<const Eigen::ArrayXd>;
            Arr next(tail_next_ + static_cast<long long>(K) * c, K);
            next = CArr(decay_, K) * CArr(tail_ + static_cast<long long>(K) * c, K) +
                   CArr(decay_w_, K) * leaving;
            sum += dot(coef_, next.data(), K);
        }
        const double y = scale_ * sum;
        x_next_[c] = x[c];
        y_next_[c] = y;
        if (d_alpha) d_alpha[c] = y;
        if (d_1alpha) d_1alpha[c] = (y - y_prev_[c]) / dt_;
    }
}

bool FracEngine::pending_finite() const {
    for (int c = 0; c < channels_; ++c)
        if (!std::isfinite(y_next_[c]) || !std::isfinite((y_next_[c] - y_prev_[c]) / dt_))
            return false;
    return true;
}

void FracEngine::commit() {
    const int W = window_;
    head_ = (head_ == 0) ? W - 1 : head_ - 1;
    for (int c = 0; c < channels_; ++c) {
        double *ring = history_ + 2LL * W * c;
        ring[head_] = x_next_[c];
        ring[head_ + W] = x_next_[c];
        y_prev_[c] = y_next_[c];
    }
    std::swap(tail_, tail_next_);
    ++samples_;
}

}  // namespace fop

// ----------------------------------------------------------------------------- C API

struct fop_frac {
    fop::FracEngine engine;
    const char *error;
};

extern "C" {

void fop_frac_config_default(fop_frac_config *cfg) {
    if (!cfg) return;
    cfg->method = FOP_FRAC_SOE;
    cfg->memory = 0;
    cfg->horizon = 0.0;
    cfg->tolerance = 0.0;
}

int fop_frac_create(double alpha, double dt, int channels, const fop_frac_config *cfg,
                    fop_frac **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_frac_create: out is NULL");
    *out = nullptr;
    fop_frac_config defaults;
    fop_frac_config_default(&defaults);
    void *mem = std::calloc(1, sizeof(fop_frac));
    if (!mem) return fop::fail(FOP_ERR_NOMEM, "cannot allocate the fractional engine");
    fop_frac *f = new (mem) fop_frac();
    int status = f->engine.init(alpha, dt, channels, cfg ? *cfg : defaults);
    if (status != FOP_OK) {
        fop_frac_destroy(f);
        return status;
    }
    f->error = "";
    *out = f;
    return FOP_OK;
}

int fop_frac_step(fop_frac *f, const double *x, double *d_alpha, double *d_1alpha) {
    if (!f) return FOP_ERR_NULL;
    if (!x) {
        f->error = "fop_frac_step: x is NULL";
        return FOP_ERR_NULL;
    }
    if (!fop::all_finite(x, f->engine.channels())) {
        f->error = "fop_frac_step: the input sample contains NaN or Inf (state unchanged)";
        return FOP_ERR_NONFINITE;
    }
    f->engine.evaluate(x, d_alpha, d_1alpha);
    if (!f->engine.pending_finite()) {
        f->error = "fop_frac_step: the derivative overflows (state unchanged)";
        return FOP_ERR_NUMERIC;
    }
    f->engine.commit();
    f->error = "";
    return FOP_OK;
}

int fop_frac_run(fop_frac *f, const double *x, long long n, double *d_alpha, double *d_1alpha,
                 long long *n_done) {
    if (n_done) *n_done = 0;
    if (!f) return FOP_ERR_NULL;
    if (n < 0) {
        f->error = "fop_frac_run: n is negative";
        return FOP_ERR_SIZE;
    }
    const long long ch = f->engine.channels();
    for (long long k = 0; k < n; ++k) {
        int s = fop_frac_step(f, x ? x + k * ch : nullptr, d_alpha ? d_alpha + k * ch : nullptr,
                              d_1alpha ? d_1alpha + k * ch : nullptr);
        if (s != FOP_OK) return s;
        if (n_done) *n_done = k + 1;
    }
    return FOP_OK;
}

void fop_frac_reset(fop_frac *f) {
    if (f) f->engine.reset();
}

void fop_frac_destroy(fop_frac *f) {
    if (!f) return;
    f->~fop_frac();
    std::free(f);
}

long long fop_frac_samples(const fop_frac *f) { return f ? f->engine.samples() : -1; }
int fop_frac_terms(const fop_frac *f) { return f ? f->engine.terms() : -1; }
int fop_frac_window(const fop_frac *f) { return f ? f->engine.window() : -1; }
int fop_frac_past_horizon(const fop_frac *f) { return f && f->engine.past_horizon() ? 1 : 0; }
const char *fop_frac_error(const fop_frac *f) { return f ? f->error : "NULL engine"; }

}  // extern "C"
