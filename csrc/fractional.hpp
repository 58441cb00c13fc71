// Fractional-derivative engine (docs/background.md; paper Definition 1).
//
// D^alpha x at sample n is the Gruenwald-Letnikov sum h^-alpha sum_k w_k x_(n-k),
// w_0 = 1, w_k = w_(k-1) (1 - (alpha+1)/k), with x = 0 before the first sample (the
// Riemann-Liouville derivative with lower terminal 0).  D^(1+alpha) comes from the same
// history by differencing, (y_n - y_(n-1)) / h with y = D^alpha x, which equals GL of
// order 1+alpha exactly in exact arithmetic (w^(1+a)_k = w^(a)_k - w^(a)_(k-1)).
//
// Two methods share one exact window of the last W samples:
//   GL  -- the window is all there is (W = `memory` taps; older samples are forgotten).
//   SOE -- full memory: samples older than W are carried by K decaying exponentials,
//          w_k ~= sum_j c_j r_j^k for k >= W, from the integral representation
//          w_k = -(sin(pi alpha)/pi) int_0^inf e^(-k s) (e^s - 1)^alpha ds
//          discretised by the trapezoid rule in u = ln s, the nodes far below 1/N then
//          compressed into a few Gauss nodes (designed at init from alpha, the horizon and
//          the tolerance; see design_soe_nodes).  Cost per sample O(W + K), fixed.
#ifndef FOP_FRACTIONAL_HPP
#define FOP_FRACTIONAL_HPP

#include <vector>

#include "foptsmc.h"
#include "real.hpp"

namespace fop {

constexpr int kFracMaxChannels = 64;
constexpr int kFracDefaultWindow = 8;          // SOE exact window M0
constexpr int kFracDefaultGlMemory = 1000;     // GL taps
constexpr double kFracDefaultHorizon = 3600.0; // s
constexpr double kFracDefaultTolerance = 1e-10;
constexpr int kFracMaxTerms = 2000;
constexpr long long kFracMaxGlMemory = 10000000;
// Largest history (2 x window x channels doubles) an engine may hold.
constexpr long long kFracMaxHistory = 16LL * 1024 * 1024;

class FracEngine {
  public:
    FracEngine() = default;
    FracEngine(const FracEngine &) = delete;
    FracEngine &operator=(const FracEngine &) = delete;
    ~FracEngine() { release(); }

    // Validates and allocates; FOP_OK or an error with fop_last_error() set.
    int init(double alpha, double dt, int channels, const fop_frac_config &cfg);
    void release();

    // Compute D^alpha / D^(1+alpha) at a new sample x without changing the state
    // (either output may be NULL).  commit() then accepts the sample.
    // (real: double, or float in a single-precision build, real.hpp; the design is double.)
    void evaluate(const real *x, real *d_alpha, real *d_1alpha);
    // After evaluate(): the pending D^alpha and D^(1+alpha) are finite (else do not commit).
    bool pending_finite() const { return pending_finite_; }
    void commit();
    void reset();

    int channels() const { return channels_; }
    int window() const { return window_; }
    int terms() const { return terms_; }
    long long samples() const { return samples_; }
    // SOE: samples x dt is beyond the horizon the nodes were designed for (GL: never).
    bool past_horizon() const {
        return terms_ > 0 && static_cast<double>(samples_) * dt_ > horizon_;
    }

  private:
    int design_soe_nodes(double horizon, double tolerance);
    // Stage 2 of the design (fractional.cpp): s ascending, c the stage-1 weights.
    void compress_low_cluster(double n_max, double tolerance, std::vector<double> &s,
                              std::vector<double> &c);

    double alpha_ = 0, dt_ = 0;
    real scale_ = 0, inv_dt_ = 0;  // scale_ = dt^-alpha, inv_dt_ = 1/dt
    double horizon_ = 0;                     // SOE design horizon (s); 0 for GL
    int channels_ = 0, window_ = 0, terms_ = 0, stride_ = 0, head_ = 0;  // stride_: terms_ padded to 8
    long long samples_ = 0;
    bool pending_finite_ = false;  // set by evaluate()
    real *weights_ = nullptr;    // [window_]            w_0 .. w_(W-1)
    real *history_ = nullptr;    // [channels_][2 W]     mirrored ring, newest at head_
    real *decay_ = nullptr;      // [stride_]            r_j
    real *gain_ = nullptr;       // [stride_]            c_j r_j^W
    real *tail_ = nullptr;       // [channels_][stride_]  committed tail sums (times c_j)
    real *tail_next_ = nullptr;  // [channels_][stride_]  pending tail sums
    real *y_prev_ = nullptr;     // [channels_]          committed D^alpha
    real *y_next_ = nullptr;     // [channels_]          pending D^alpha
    real *x_next_ = nullptr;     // [channels_]          pending sample
};

}  // namespace fop

#endif
