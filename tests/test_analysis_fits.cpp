// GSL fits: exact recovery from noiseless data, error bars that match the scatter of
// repeated noisy fits (the max(1, chi2/dof) pitfall would overstate them ~1/sigma times),
// and failures that say why.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "analysis/fits.hpp"

using namespace granseg::analysis;

namespace {

double saturation(double t, double y_sat, double y_0, double tau) { return y_sat - (y_sat - y_0) * std::exp(-t / tau); }
double sqrt_form(double c, double b, double d, double ct) { return c < ct ? b : b + d * std::sqrt(c - ct); }
double sigmoid(double c, double b, double d, double ct, double w) { return b + d / (1 + std::exp(-(c - ct) / w)); }

std::vector<double> grid(double lo, double hi, int n) {
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) x[k] = lo + (hi - lo) * k / (n - 1);
  return x;
}

struct Scatter {
  double mean = 0, sd = 0;
};
Scatter scatter(const std::vector<double>& v) {
  Scatter s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / (v.size() - 1));
  return s;
}

}  // namespace

TEST(FitSaturation, RecoversExactParameters) {
  const auto t = grid(0, 30, 300);
  std::vector<double> y;
  for (double x : t) y.push_back(saturation(x, 4.2e-3, 1.1e-3, 5.5));  // W in m, tau in s
  const FitResult r = fit_saturation(t, y);
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_NEAR(r.parameter("y_sat").value, 4.2e-3, 1e-12);
  EXPECT_NEAR(r.parameter("y_0").value, 1.1e-3, 1e-12);
  EXPECT_NEAR(r.parameter("tau").value, 5.5, 1e-8);
  EXPECT_FALSE(r.weighted);
}

TEST(FitSaturation, ErrorBarsMatchTheScatterOfRepeatedFits) {
  // 300 noisy realisations, noise sd 2e-3 on values of order 1. The estimated error of y_sat
  // must match the scatter of the fitted y_sat: with 300 realisations the sample sd is known
  // to 1/sqrt(2 * 300) = 4%, so a 15% tolerance is ~4 sigma. The coverage of +-1 error must
  // be 68% within 4 binomial sigma (4 * 2.7%).
  const auto t = grid(0, 20, 120);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 2e-3);
  std::vector<double> values, errors;
  int covered = 0;
  for (int k = 0; k < 300; ++k) {
    std::vector<double> y;
    for (double x : t) y.push_back(saturation(x, 0.8, 0.3, 4.0) + noise(rng));
    const FitResult r = fit_saturation(t, y);
    ASSERT_TRUE(r.converged) << r.reason;
    const auto& p = r.parameter("y_sat");
    values.push_back(p.value);
    errors.push_back(p.error);
    covered += std::abs(p.value - 0.8) < p.error;
  }
  const Scatter s = scatter(values);
  const double mean_error = std::accumulate(errors.begin(), errors.end(), 0.0) / errors.size();
  EXPECT_NEAR(s.mean, 0.8, 4 * s.sd / std::sqrt(300.0));
  EXPECT_NEAR(mean_error / s.sd, 1.0, 0.15);
  EXPECT_NEAR(covered / 300.0, 0.683, 4 * 0.027);
}

TEST(FitSaturation, FailuresSayWhy) {
  // Constant data: tau is not determined (the fit wanders in tau and says so).
  const auto t = grid(0, 10, 50);
  const FitResult flat = fit_saturation(t, std::vector<double>(t.size(), 2.0));
  EXPECT_FALSE(flat.converged);
  EXPECT_NE(flat.reason.find("not determined"), std::string::npos) << flat.reason;
  EXPECT_TRUE(flat.parameters.empty());
  const FitResult few = fit_saturation({0, 1, 2}, {1, 2, 3});
  EXPECT_FALSE(few.converged);
  EXPECT_NE(few.reason.find("too few points"), std::string::npos) << few.reason;
  const FitResult nan = fit_saturation({0, 1, 2, 3, 4}, {1, 2, NAN, 3, 3});
  EXPECT_FALSE(nan.converged);
  EXPECT_NE(nan.reason.find("not finite"), std::string::npos) << nan.reason;
}

TEST(FitTransition, SqrtFormRecoversExactParameters) {
  const auto c = grid(0.40, 0.74, 18);  // 0.02 apart; C_t = 0.55 falls between points
  std::vector<double> w;
  for (double x : c) w.push_back(sqrt_form(x, 2.0, 9.0, 0.55));
  const FitResult r = fit_sqrt_transition(c, w, {});
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_NEAR(r.parameter("B").value, 2.0, 1e-9);
  EXPECT_NEAR(r.parameter("D").value, 9.0, 1e-8);
  EXPECT_NEAR(r.parameter("C_t").value, 0.55, 1e-9);
}

TEST(FitTransition, SigmoidRecoversExactParameters) {
  const auto c = grid(0.40, 0.74, 18);
  std::vector<double> w;
  for (double x : c) w.push_back(sigmoid(x, 2.0, 6.0, 0.58, 0.025));
  const FitResult r = fit_sigmoid_transition(c, w, {});
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_NEAR(r.parameter("B").value, 2.0, 1e-8);
  EXPECT_NEAR(r.parameter("D").value, 6.0, 1e-8);
  EXPECT_NEAR(r.parameter("C_t").value, 0.58, 1e-9);
  EXPECT_NEAR(r.parameter("width").value, 0.025, 1e-9);
}

TEST(FitTransition, WeightedErrorsTrustTheErrorBars) {
  // Error bars that differ point to point; noise drawn with exactly those sd. Unscaled
  // covariance: the estimated error of C_t must match the scatter of C_t over 200
  // realisations (sample sd known to 5%; tolerance 20%).
  const auto c = grid(0.40, 0.74, 18);
  std::mt19937_64 rng(9);
  std::vector<double> err;
  for (std::size_t k = 0; k < c.size(); ++k) err.push_back(0.05 + 0.1 * (k % 3));
  std::vector<double> ct, ct_err;
  for (int k = 0; k < 200; ++k) {
    std::vector<double> w;
    for (std::size_t i = 0; i < c.size(); ++i)
      w.push_back(sigmoid(c[i], 2.0, 6.0, 0.58, 0.025) + std::normal_distribution<double>(0, err[i])(rng));
    const FitResult r = fit_sigmoid_transition(c, w, err);
    ASSERT_TRUE(r.converged) << r.reason;
    EXPECT_TRUE(r.weighted);
    ct.push_back(r.parameter("C_t").value);
    ct_err.push_back(r.parameter("C_t").error);
  }
  const Scatter s = scatter(ct);
  const double mean_error = std::accumulate(ct_err.begin(), ct_err.end(), 0.0) / ct_err.size();
  EXPECT_NEAR(mean_error / s.sd, 1.0, 0.2);
  EXPECT_NEAR(s.mean, 0.58, 4 * s.sd / std::sqrt(200.0));
}

TEST(FitTransition, BadErrorBarsAndUndeterminedTransitionAreRefused) {
  const auto c = grid(0.40, 0.74, 18);
  std::vector<double> w(c.size(), 1.0), err(c.size(), 0.1);
  err[3] = 0;
  const FitResult zero = fit_sigmoid_transition(c, w, err);
  EXPECT_FALSE(zero.converged);
  EXPECT_NE(zero.reason.find("error bar"), std::string::npos) << zero.reason;
  // Flat data: no transition to find (D = 0 leaves C_t free).
  const FitResult flat = fit_sqrt_transition(c, w, {});
  EXPECT_FALSE(flat.converged);
  EXPECT_FALSE(flat.reason.empty());
}

TEST(FitTransition, HalfSlopeOnsetIsExactAndItsErrorCoversTheScatter) {
  // Exact logistic data: the onset is C_t - 2 acosh(sqrt 2) width = 0.58 - 1.7627 x 0.025.
  const auto c = grid(0.40, 0.785, 10);
  std::vector<double> w;
  for (double x : c) w.push_back(sigmoid(x, 2.0, 6.0, 0.62, 0.025));
  const FitResult exact = fit_sigmoid_transition(c, w, std::vector<double>(c.size(), 0.1));
  ASSERT_TRUE(exact.converged) << exact.reason;
  const double k = 2 * std::acosh(std::sqrt(2.0));
  EXPECT_NEAR(k, 1.762747, 1e-6);
  EXPECT_NEAR(sigmoid_half_slope_onset(exact).value, 0.62 - k * 0.025, 1e-9);
  // With Gaussian noise of the stated error bars, the onset's error from the covariance (C_t and
  // width are correlated) must cover the true value as a standard error does: within 1 error in
  // 68.3 % of 300 realisations, binomial sd 2.7 %, tolerance 4 sd.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.15);
  int covered = 0, fitted = 0;
  for (int r = 0; r < 300; ++r) {
    std::vector<double> y;
    for (double x : c) y.push_back(sigmoid(x, 2.0, 6.0, 0.62, 0.025) + noise(rng));
    const FitResult f = fit_sigmoid_transition(c, y, std::vector<double>(c.size(), 0.15));
    if (!f.converged) continue;
    ++fitted;
    const FitParameter on = sigmoid_half_slope_onset(f);
    covered += std::abs(on.value - (0.62 - k * 0.025)) < on.error;
  }
  ASSERT_GT(fitted, 290);
  EXPECT_NEAR(static_cast<double>(covered) / fitted, 0.683, 4 * 0.027);
}

TEST(CombineRuns, TwoRunsGiveMeanAndHalfDifference) {
  const RunMean p = combine_runs({3.0, 4.0});
  EXPECT_DOUBLE_EQ(p.mean, 3.5);
  EXPECT_DOUBLE_EQ(p.error, 0.5);
  EXPECT_DOUBLE_EQ(combine_runs({4.0, 3.0}).error, 0.5);
}

TEST(CombineRuns, SeveralRunsGiveTheStandardErrorOfTheMean) {
  // 1, 2, 3, 6: mean 3, sample variance (4 + 1 + 0 + 9) / 3 = 14/3, error sqrt(14/3 / 4).
  const RunMean p = combine_runs({1.0, 2.0, 3.0, 6.0});
  EXPECT_DOUBLE_EQ(p.mean, 3.0);
  EXPECT_NEAR(p.error, std::sqrt(14.0 / 12.0), 1e-15);
  EXPECT_TRUE(std::isnan(combine_runs({2.0}).error));
}

// The straight line the claims' trends are judged by: exact on a noiseless line, and its slope's
// error equal to the scatter of slopes fitted to noisy copies (an error model that ignored the
// weights, or scaled them by chi^2, would miss by the noise's factor).
TEST(FitLine, RecoversAnExactLineAndItsSlopeErrorMatchesTheScatter) {
  const auto x = grid(0.40, 0.76, 9);
  std::vector<double> y, e(x.size(), 0.01);
  for (double c : x) y.push_back(0.5 + 0.3 * c);
  const FitResult exact = fit_line(x, y, e);
  ASSERT_TRUE(exact.converged) << exact.reason;
  EXPECT_NEAR(exact.parameter("b").value, 0.3, 1e-12);
  EXPECT_NEAR(exact.parameter("a").value, 0.5, 1e-12);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> slopes;
  for (int k = 0; k < 2000; ++k) {
    std::vector<double> yn = y;
    for (double& v : yn) v += noise(rng);
    slopes.push_back(fit_line(x, yn, e).parameter("b").value);
  }
  const double mean = std::accumulate(slopes.begin(), slopes.end(), 0.0) / slopes.size();
  double var = 0;
  for (double s : slopes) var += (s - mean) * (s - mean) / (slopes.size() - 1);
  // 2000 samples: the sample sd is within 1.6 % of the true one at 1 sd; 5 % is 3 sd.
  EXPECT_NEAR(std::sqrt(var) / exact.parameter("b").error, 1.0, 0.05);
  EXPECT_FALSE(fit_line({0.1, 0.2}, {1, 2}, {0.1, 0.1}).converged);
  EXPECT_FALSE(fit_line({0.1, 0.2, 0.3}, {1, 2, 3}, {0.1, 0.0, 0.1}).converged);
}
