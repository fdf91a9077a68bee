// Least-squares fits of Sec. III with GSL's gsl_multifit_nlinear (trust region,
// Levenberg-Marquardt): late-time values of W(t) and of the available area, and the two
// forms of W_sat(C). A fit that does not converge says why instead of giving numbers.
#pragma once
#include <string>
#include <vector>

namespace granseg::analysis {

struct FitParameter {
  std::string name;
  double value = 0, error = 0;  // error: one standard deviation
};

struct FitResult {
  bool converged = false;
  std::string reason;  // why it failed (empty when converged)
  std::vector<FitParameter> parameters;
  double chi2 = 0;  // sum of squared (weighted) residuals
  int dof = 0;      // points - parameters
  int iterations = 0;
  bool weighted = false;
  // Unweighted fits scale the covariance by chi2/dof (the scatter measures the noise);
  // weighted fits trust the given error bars and do not scale (GSL's
  // example scales by max(1, chi2/dof), which overstates errors of unweighted fits).
  const FitParameter& parameter(const std::string& name) const;
  // Covariance of the reported parameters (same order; log-scaled ones by the delta method),
  // for quantities derived from several parameters, such as an onset C_t - k width.
  std::vector<std::vector<double>> covariance;
  double covariance_of(const std::string& a, const std::string& b) const;
};

// y(t) = y_sat - (y_sat - y_0) exp(-t / tau), tau > 0 (fitted as log tau). Unweighted.
// Parameters "y_sat", "y_0", "tau" (units of t).
FitResult fit_saturation(const std::vector<double>& t, const std::vector<double>& y);

// W(C) = B for C < C_t, B + D sqrt(C - C_t) above (the experimental form, Ref. [7]).
// Weighted by 1/error^2 when `error` is not empty. Parameters "B", "D", "C_t".
FitResult fit_sqrt_transition(const std::vector<double>& c, const std::vector<double>& w,
                              const std::vector<double>& error);

// W(C) = B + D / (1 + exp(-(C - C_t) / width)), width > 0 (fitted as its log).
// Parameters "B", "D", "C_t", "width".
FitResult fit_sigmoid_transition(const std::vector<double>& c, const std::vector<double>& w,
                                 const std::vector<double>& error);

// Where a fitted sigmoid's slope first reaches half its maximum, C_t - k width with
// k = 2 acosh(sqrt 2) (the slope is proportional to sech^2((C - C_t) / (2 width))), and its
// standard error from the fit's covariance.
FitParameter sigmoid_half_slope_onset(const FitResult& sigmoid);

// y = a + b x weighted by 1/error^2 (GSL's gsl_fit_wlinear), trusting the errors (no chi^2
// scaling, as the other weighted fits). Parameters "a" and "b"; fails on fewer than 3 points or
// a non-positive or non-finite error.
FitResult fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& error);

// Several runs per point (Figs. 5 and 6): their mean, and its standard error from their scatter,
// s / sqrt(n) with s the sample standard deviation; for two runs that is the paper's bar, half
// their difference. One run has no scatter: error NaN.
struct RunMean {
  double mean = 0, error = 0;
};
RunMean combine_runs(const std::vector<double>& values);

}  // namespace granseg::analysis
