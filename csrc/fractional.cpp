#include "fractional.hpp"

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <Eigen/Eigenvalues>
#include <vector>
#include <new>
#include <utility>

#include "portable.hpp"
#include "status.hpp"

namespace fop {
namespace {

// Zeroed reals on a 64-byte boundary (a cache line; full-width vector loads of the SOE
// arrays never straddle two).  Freed with std::free.
real *alloc_doubles(long long n) {
    const size_t bytes = (static_cast<size_t>(n > 0 ? n : 1) * sizeof(real) + 63) / 64 * 64;
    void *p = fop_aligned_alloc(64, bytes);
    if (p) std::memset(p, 0, bytes);
    return static_cast<real *>(p);
}

// Dot product of the exact window: four accumulators (two SIMD pairs at -O3), so that
// short windows pay no call overhead and long GL windows still vectorise.
real dot(const real *__restrict a, const real *__restrict b, int n) {
    real s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int k = 0;
    if (n < 16) {  // the SOE window (8 taps by default): two accumulators suffice
        for (; k + 2 <= n; k += 2) {
            s0 += a[k] * b[k];
            s1 += a[k + 1] * b[k + 1];
        }
        if (k < n) s0 += a[k] * b[k];
        return s0 + s1;
    }
    for (; k + 4 <= n; k += 4) {
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
        s2 += a[k + 2] * b[k + 2];
        s3 += a[k + 3] * b[k + 3];
    }
    for (; k < n; ++k) s0 += a[k] * b[k];
    return (s0 + s1) + (s2 + s3);
}

// The tail update of every channel c: next_cj = r_j old_cj + g_j leaving_c for the K nodes
// (K a multiple of 8: the storage is padded), and sum_c = the sum of the next_cj over eight
// accumulators (j mod 8), added in a fixed order.  Eight, not four: the sum is a chain of
// dependent additions, and two independent vector chains halve its latency; all channels
// in one call, so that one channel's chain overlaps the next one's loads.  The same
// operations in the same order on every build, so the same bits: the AVX2 clone (chosen at
// load time on CPUs that have it, gcc's target_clones) holds the accumulators in two
// 256-bit registers instead of four 128-bit ones.  No FMA in either: a fused multiply-add
// would round differently.
// On a Cortex-M core whose FPU has the real type (double: fpv5-d16, the M7; float: the
// M4F's fpv4-sp), the loop is written in assembly (below); FOPTSMC_NO_TAIL_ASM: the C loop.
#if defined(__arm__) && defined(__thumb2__) && defined(__GNUC__) && defined(__ARM_FP) && \
    !defined(FOPTSMC_NO_TAIL_ASM) && \
    ((defined(FOPTSMC_REAL_FLOAT) && (__ARM_FP & 4)) || (!defined(FOPTSMC_REAL_FLOAT) && (__ARM_FP & 8)))
#define FOP_TAIL_ASM 1
#if defined(FOPTSMC_REAL_FLOAT)
#define FOP_R(n) "s" #n
#define FOP_F ".f32"
#define FOP_CLOBBERS "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", \
                     "s12", "s13", "s14"
#else
#define FOP_R(n) "d" #n
#define FOP_F ".f64"
#define FOP_CLOBBERS "d0", "d1", "d2", "d3", "d4", "d5", "d6", "d7", "d8", "d9", "d10", "d11", \
                     "d12", "d13", "d14"
#endif
// Terms j + a and j + b (accumulators a, b): o in R8-R9, r in R10-R11, g in R12-R13, in R14.
#define FOP_TAIL_PAIR(a, b)                                                         \
    "vldmia %[o]!, {" FOP_R(8) "-" FOP_R(9) "}\n\t"                               \
    "vldmia %[rp]!, {" FOP_R(10) "-" FOP_R(11) "}\n\t"                            \
    "vldmia %[gp]!, {" FOP_R(12) "-" FOP_R(13) "}\n\t"                            \
    "vmul" FOP_F " " FOP_R(8) ", " FOP_R(8) ", " FOP_R(10) "\n\t"                 \
    "vmul" FOP_F " " FOP_R(9) ", " FOP_R(9) ", " FOP_R(11) "\n\t"                 \
    "vmla" FOP_F " " FOP_R(8) ", " FOP_R(12) ", " FOP_R(14) "\n\t"                \
    "vmla" FOP_F " " FOP_R(9) ", " FOP_R(13) ", " FOP_R(14) "\n\t"                \
    "vstmia %[nx]!, {" FOP_R(8) "-" FOP_R(9) "}\n\t"                              \
    "vadd" FOP_F " " FOP_R(a) ", " FOP_R(a) ", " FOP_R(8) "\n\t"                  \
    "vadd" FOP_F " " FOP_R(b) ", " FOP_R(b) ", " FOP_R(9) "\n\t"
#else
#define FOP_TAIL_ASM 0
#endif
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(FOPTSMC_NO_CLONES)
__attribute__((target_clones("avx2", "default")))
#endif
void tail_update(const real *__restrict r, const real *__restrict g,
                 const real *__restrict old, real *__restrict next,
                 const real *__restrict leaving, int K, int channels, real *__restrict sum) {
#if FOP_TAIL_ASM
    // Cortex-M (the FPU of the real type): the same operations as the C loop below, in the
    // same order and rounding -- nj = fl(fl(o_j r_j) + fl(g_j in)) (VMLA is the unfused
    // multiply-accumulate: the product is rounded first), acc[j mod 8] += nj, the same
    // final tree -- with block loads and stores that advance their pointers (VLDM/VSTM):
    // 5 instructions per term and channel instead of 7.75 (GCC addresses every element
    // with its own VLDR/VSTR and adds the four pointers per block).  docs/embedded.md.
    static const real kZeros[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    const real *o = old;
    real *nx = next;
    for (int c = 0; c < channels; ++c) {
        const real *rp = r, *gp = g;
        int blocks = K / 8;
        if (blocks == 0) {
            sum[c] = 0;
            continue;
        }
        __asm__ volatile(
            "vldmia %[z], {" FOP_R(0) "-" FOP_R(7) "}\n\t"
            "vldr " FOP_R(14) ", [%[lp]]\n\t"
            "1:\n\t"
            FOP_TAIL_PAIR(0, 1) FOP_TAIL_PAIR(2, 3) FOP_TAIL_PAIR(4, 5) FOP_TAIL_PAIR(6, 7)
            "subs %[n], %[n], #1\n\t"
            "bne 1b\n\t"
            "vadd" FOP_F " " FOP_R(0) ", " FOP_R(0) ", " FOP_R(4) "\n\t"
            "vadd" FOP_F " " FOP_R(1) ", " FOP_R(1) ", " FOP_R(5) "\n\t"
            "vadd" FOP_F " " FOP_R(2) ", " FOP_R(2) ", " FOP_R(6) "\n\t"
            "vadd" FOP_F " " FOP_R(3) ", " FOP_R(3) ", " FOP_R(7) "\n\t"
            "vadd" FOP_F " " FOP_R(0) ", " FOP_R(0) ", " FOP_R(1) "\n\t"
            "vadd" FOP_F " " FOP_R(2) ", " FOP_R(2) ", " FOP_R(3) "\n\t"
            "vadd" FOP_F " " FOP_R(0) ", " FOP_R(0) ", " FOP_R(2) "\n\t"
            "vstr " FOP_R(0) ", [%[s]]\n\t"
            : [o] "+r"(o), [nx] "+r"(nx), [rp] "+r"(rp), [gp] "+r"(gp), [n] "+r"(blocks)
            : [z] "r"(kZeros), [lp] "r"(leaving + c), [s] "r"(sum + c)
            : FOP_CLOBBERS, "cc", "memory");
    }
#else
    for (int c = 0; c < channels; ++c) {
        const real *__restrict o = old + static_cast<long long>(K) * c;
        real *__restrict nx = next + static_cast<long long>(K) * c;
        const real in = leaving[c];
        real acc[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        for (int j = 0; j + 8 <= K; j += 8) {
            for (int l = 0; l < 8; ++l) {
                const real nj = r[j + l] * o[j + l] + g[j + l] * in;
                nx[j + l] = nj;
                acc[l] += nj;
            }
        }
        sum[c] = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
    }
#endif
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
    scale_ = static_cast<real>(std::pow(dt, -alpha));
    inv_dt_ = static_cast<real>(1.0 / dt);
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
    for (int k = 1; k < window; ++k)
        weights_[k] = static_cast<real>(weights_[k - 1] * (1.0 - (alpha + 1.0) / k));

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

// Node design, two stages.
//
// 1. Trapezoid rule in u = ln s for the integral representation of w_k, k in [W, N]:
//   lower end  s_min = tol^(1/(1+alpha)) / (3 N): the neglected part int_0^s_min is below
//              tol relative to w_N ~ N^-(1+alpha);
//   upper end  s_max = (ln(1/tol) + 3) / W: e^(-k s) < tol e^-3 for every k >= W beyond it;
//   step       du = pi^2 / (ln(1/tol) + 3): the integrand is analytic in the strip
//              |Im u| < pi/2, so the trapezoid error decays like exp(-pi^2 / du).
//   Measured relative error of the kernel ~ tol for alpha <= 0.5, ~ 13 tol at alpha = 0.9.
//   Most of these nodes (about 60 of 108 at alpha = 0.01, h = 1e-4, one hour) lie far below
//   1/N, where the integrand only decays like s^(1+alpha): there e^(-k s) hardly varies
//   over the whole horizon (k s <= c for every k <= N).
// 2. Gauss compression of that cluster: the nodes with s_j < c / N carry the discrete
//   measure sum_j |c_j| delta(s - s_j); its m-point Gauss rule (Lanczos on diag(s_j) from
//   sqrt(|c_j|), then the eigen-decomposition of the m x m Jacobi matrix: Golub-Welsch)
//   integrates e^(-k s) = a polynomial of degree < 2m in s to an error ~ (c/4)^(2m)/(2m)!
//   of the cluster's mass, with nodes inside the cluster and positive weights.  c and m
//   are chosen at init, a posteriori: for c in {1, 2, 4, ..., 64}, the least m whose
//   compressed kernel agrees with the stage-1 kernel to tol/10 relative on 160
//   log-spaced lags in [W, N] (and at N); the c giving the fewest terms wins; if none
//   does, stage 1 is kept as it is.  K = 46 instead of 108 for the controller's design,
//   the accuracy against the exact weights unchanged (tests/test_fractional.py checks the
//   rule for orders across (0, 1)).
namespace {

// m-point Gauss rule of the discrete measure sum_j w_j delta(x - x_j) (w_j > 0, x_j in
// (0, 1]); false if Lanczos breaks down or a node is not positive.
bool gauss_rule(const std::vector<double> &x, const std::vector<double> &w, int m,
                std::vector<double> &nodes, std::vector<double> &weights) {
    const int n = static_cast<int>(x.size());
    double mass = 0.0;
    for (double v : w) mass += v;
    Eigen::MatrixXd V = Eigen::MatrixXd::Zero(n, m);
    for (int i = 0; i < n; ++i) V(i, 0) = std::sqrt(w[i] / mass);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(m), b = Eigen::VectorXd::Zero(m);
    const Eigen::Map<const Eigen::VectorXd> X(x.data(), n);
    for (int i = 0; i < m; ++i) {
        Eigen::VectorXd z = X.cwiseProduct(V.col(i));
        a(i) = V.col(i).dot(z);
        for (int pass = 0; pass < 2; ++pass)  // full reorthogonalisation, twice
            for (int j = 0; j <= i; ++j) z -= V.col(j).dot(z) * V.col(j);
        if (i + 1 < m) {
            b(i) = z.norm();
            if (!(b(i) > 1e-300)) return false;
            V.col(i + 1) = z / b(i);
        }
    }
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i) {
        T(i, i) = a(i);
        if (i + 1 < m) T(i, i + 1) = T(i + 1, i) = b(i);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(T);
    if (eig.info() != Eigen::Success) return false;
    nodes.resize(m);
    weights.resize(m);
    for (int i = 0; i < m; ++i) {
        nodes[i] = eig.eigenvalues()(i);
        const double v0 = eig.eigenvectors()(0, i);
        weights[i] = mass * v0 * v0;
        if (!(nodes[i] > 0.0) || !(weights[i] > 0.0)) return false;
    }
    return true;
}

}  // namespace

// Margin (in e-folds) of the trapezoid rule beyond ln(1/tol): 5 puts the kernel error at
// ~0.15 tol for alpha = 0.01 (3, the earlier rule, gave ~1 tol).
constexpr double kSoeMargin = 5.0;

int FracEngine::design_soe_nodes(double horizon, double tolerance) {
    const double n_max = std::ceil(horizon / dt_) + window_;
    const double log_tol = std::log(1.0 / tolerance) + kSoeMargin;
    const double s_min = std::pow(tolerance, 1.0 / (1.0 + alpha_)) / (3.0 * n_max);
    const double s_max = log_tol / window_;
    const double du = kPi * kPi / log_tol;
    const double u_min = std::log(s_min), u_max = std::log(s_max);
    const double k_real = std::ceil((u_max - u_min) / du) + 1.0;
    if (!(k_real >= 1.0) || k_real > kFracMaxTerms)
        return fail(FOP_ERR_CONFIG,
                    "SOE design needs %g terms (max %d): reduce the horizon or the accuracy",
                    k_real, kFracMaxTerms);
    // Stage 1: trapezoid nodes (s ascending) and weights (all of the sign of -sin(pi a)).
    std::vector<double> s, c;
    FOP_TRY {
        const int k1 = static_cast<int>(k_real);
        s.resize(k1);
        c.resize(k1);
        const double front = -std::sin(kPi * alpha_) / kPi * du;
        for (int j = 0; j < k1; ++j) {
            s[j] = std::exp(u_min + j * du);
            c[j] = front * s[j] * std::pow(std::expm1(s[j]), alpha_);
        }
        compress_low_cluster(n_max, tolerance, s, c);
    } FOP_CATCH_ALL {
        return fail(FOP_ERR_NOMEM, "cannot allocate the SOE design");
    }
    terms_ = static_cast<int>(s.size());
    // Storage padded to a multiple of 8 terms with r = g = 0 (they stay 0): the step's loop
    // (tail_update) then has no remainder.
    stride_ = (terms_ + 7) / 8 * 8;
    decay_ = alloc_doubles(stride_);
    gain_ = alloc_doubles(stride_);
    tail_ = alloc_doubles(static_cast<long long>(stride_) * channels_);
    tail_next_ = alloc_doubles(static_cast<long long>(stride_) * channels_);
    if (!decay_ || !gain_ || !tail_ || !tail_next_)
        return fail(FOP_ERR_NOMEM, "cannot allocate %d SOE terms", terms_);
    for (int j = 0; j < terms_; ++j) {
        decay_[j] = static_cast<real>(std::exp(-s[j]));
        gain_[j] = static_cast<real>(c[j] * std::exp(-s[j] * window_));
    }
    return FOP_OK;
}

void FracEngine::compress_low_cluster(double n_max, double tolerance, std::vector<double> &s,
                                      std::vector<double> &c) {
    const int k1 = static_cast<int>(s.size());
    // Lags at which the compressed kernel is checked (the largest first: the compression
    // error grows with the lag, so a failing rule fails at once), and the stage-1 kernel.
    constexpr int kLags = 160;
    std::vector<double> lags(kLags + 1), ref(kLags + 1, 0.0), part(kLags + 1);
    lags[0] = n_max;
    for (int i = 1; i <= kLags; ++i)
        lags[i] = std::round(n_max * std::pow(window_ / n_max, (i - 1.0) / (kLags - 1.0)));
    for (int i = 0; i <= kLags; ++i)
        for (int j = 0; j < k1; ++j) ref[i] += c[j] * std::exp(-lags[i] * s[j]);
    const double sign = c[0] < 0 ? -1.0 : 1.0;
    const double accept = 0.1 * tolerance;
    int best_terms = k1;
    std::vector<double> best_s, best_c, x, w, gn, gw;
    for (double cut_c = 1.0; cut_c <= 64.0; cut_c *= 2.0) {
        const double cut = cut_c / n_max;
        int lo = 0;
        while (lo < k1 && s[lo] < cut) ++lo;
        if (lo < 3) continue;
        x.assign(s.begin(), s.begin() + lo);
        w.assign(c.begin(), c.begin() + lo);
        for (int j = 0; j < lo; ++j) {
            x[j] /= cut;
            w[j] = std::fabs(w[j]);
        }
        // The cluster's part of the stage-1 kernel at each lag.
        for (int i = 0; i <= kLags; ++i) {
            part[i] = 0.0;
            for (int j = 0; j < lo; ++j) part[i] += c[j] * std::exp(-lags[i] * s[j]);
        }
        // At most 40 Gauss nodes (about 10 are needed): bounds the design's cost (full
        // reorthogonalisation is O(lo m^2) per m) for any horizon and tolerance.
        for (int m = 2; m <= 40 && m < lo && m + (k1 - lo) < best_terms; ++m) {
            if (!gauss_rule(x, w, m, gn, gw)) break;
            bool ok = true;
            for (int i = 0; i <= kLags && ok; ++i) {
                double diff = part[i];
                for (int j = 0; j < m; ++j) diff -= sign * gw[j] * std::exp(-lags[i] * gn[j] * cut);
                ok = std::fabs(diff) <= accept * std::fabs(ref[i]);
            }
            if (ok) {
                best_terms = m + (k1 - lo);
                best_s.assign(m, 0.0);
                best_c.assign(m, 0.0);
                for (int j = 0; j < m; ++j) {
                    best_s[j] = gn[j] * cut;
                    best_c[j] = sign * gw[j];
                }
                best_s.insert(best_s.end(), s.begin() + lo, s.end());
                best_c.insert(best_c.end(), c.begin() + lo, c.end());
                break;
            }
        }
    }
    if (best_terms < k1) {
        s.swap(best_s);
        c.swap(best_c);
    }
}

void FracEngine::release() {
    for (real **p : {&weights_, &history_, &decay_, &gain_, &tail_, &tail_next_,
                       &y_prev_, &y_next_, &x_next_}) {
        std::free(*p);
        *p = nullptr;
    }
    channels_ = window_ = terms_ = stride_ = head_ = 0;
    samples_ = 0;
    horizon_ = 0;
}

void FracEngine::reset() {
    std::memset(history_, 0, sizeof(real) * 2 * window_ * channels_);
    if (terms_ > 0) {
        std::memset(tail_, 0, sizeof(real) * stride_ * channels_);
        std::memset(tail_next_, 0, sizeof(real) * stride_ * channels_);
    }
    std::memset(y_prev_, 0, sizeof(real) * channels_);
    std::memset(y_next_, 0, sizeof(real) * channels_);
    std::memset(x_next_, 0, sizeof(real) * channels_);
    head_ = 0;
    samples_ = 0;
}

void FracEngine::evaluate(const real *x, real *d_alpha, real *d_1alpha) {
    const int W = window_, K = stride_;
    bool finite = true;
    real leaving[kFracMaxChannels], tail[kFracMaxChannels];
    if (K > 0) {
        // The sample at lag W-1 now moves to lag W: it leaves the window for the tail.
        // tail_j = c_j sum_(k >= W) r_j^(k-W) x_(n-k): the weights are folded in, so the
        // tail's contribution is the plain sum of the updated terms.
        for (int c = 0; c < channels_; ++c) leaving[c] = history_[2LL * W * c + head_ + W - 1];
        tail_update(decay_, gain_, tail_, tail_next_, leaving, K, channels_, tail);
    }
    for (int c = 0; c < channels_; ++c) {
        const real *hist = history_ + 2LL * W * c + head_;  // hist[k-1] = x_(n+1-k)
        real sum = weights_[0] * x[c] + dot(weights_ + 1, hist, W - 1);
        if (K > 0) sum += tail[c];
        const real y = scale_ * sum, dy = (y - y_prev_[c]) * inv_dt_;
        x_next_[c] = x[c];
        y_next_[c] = y;
        finite = finite && std::isfinite(y) && std::isfinite(dy);
        if (d_alpha) d_alpha[c] = y;
        if (d_1alpha) d_1alpha[c] = dy;
    }
    pending_finite_ = finite;
}

void FracEngine::commit() {
    const int W = window_;
    head_ = (head_ == 0) ? W - 1 : head_ - 1;
    for (int c = 0; c < channels_; ++c) {
        real *ring = history_ + 2LL * W * c;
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
#if defined(FOPTSMC_REAL_FLOAT)
    // The engine's real type is float: the C API's doubles converted (kFracMaxChannels).
    fop::real xr[fop::kFracMaxChannels], ya[fop::kFracMaxChannels], yb[fop::kFracMaxChannels];
    const int ch = f->engine.channels();
    for (int i = 0; i < ch; ++i) xr[i] = static_cast<fop::real>(x[i]);
    f->engine.evaluate(xr, d_alpha ? ya : nullptr, d_1alpha ? yb : nullptr);
    for (int i = 0; d_alpha && i < ch; ++i) d_alpha[i] = ya[i];
    for (int i = 0; d_1alpha && i < ch; ++i) d_1alpha[i] = yb[i];
#else
    f->engine.evaluate(x, d_alpha, d_1alpha);
#endif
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
