#include "analysis/fits.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace granseg::analysis {

const FitParameter& FitResult::parameter(const std::string& name) const {
  for (const auto& p : parameters)
    if (p.name == name) return p;
  throw std::out_of_range("fit has no parameter '" + name + "'");
}

double FitResult::covariance_of(const std::string& a, const std::string& b) const {
  std::size_t i = parameters.size(), j = parameters.size();
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    if (parameters[k].name == a) i = k;
    if (parameters[k].name == b) j = k;
  }
  if (i == parameters.size() || j == parameters.size() || covariance.size() != parameters.size())
    throw std::out_of_range("fit has no covariance of '" + a + "' and '" + b + "'");
  return covariance[i][j];
}

FitParameter sigmoid_half_slope_onset(const FitResult& sigmoid) {
  const double k = 2.0 * std::acosh(std::sqrt(2.0));
  const double ct = sigmoid.parameter("C_t").value, width = sigmoid.parameter("width").value;
  const double var = sigmoid.covariance_of("C_t", "C_t") + k * k * sigmoid.covariance_of("width", "width") -
                     2.0 * k * sigmoid.covariance_of("C_t", "width");
  return {"onset_half_slope", ct - k * width, std::sqrt(std::max(0.0, var))};
}

RunMean combine_runs(const std::vector<double>& values) {
  const double n = static_cast<double>(values.size());
  if (values.empty()) return {NAN, NAN};
  double mean = 0, var = 0;
  for (double v : values) mean += v / n;
  if (values.size() == 2) return {mean, 0.5 * std::abs(values[0] - values[1])};  // exact form, same value
  for (double v : values) var += (v - mean) * (v - mean) / (n - 1);
  return {mean, values.size() > 1 ? std::sqrt(var / n) : NAN};
}

namespace {

// A model in internal parameters q (unbounded): value and gradient dy/dq at x.
struct Model {
  std::vector<std::string> names;
  std::function<double(const std::vector<double>& q, double x, std::vector<double>* grad)> eval;
  // Internal -> reported parameter and d(reported)/d(internal) (identity or exp).
  std::vector<bool> log_scale;
};

struct Data {
  const Model* model;
  const std::vector<double>* x;
  const std::vector<double>* y;
};

std::vector<double> to_vec(const gsl_vector* v) {
  std::vector<double> q(v->size);
  for (std::size_t k = 0; k < v->size; ++k) q[k] = gsl_vector_get(v, k);
  return q;
}

int residuals(const gsl_vector* qv, void* params, gsl_vector* f) {
  const auto* d = static_cast<const Data*>(params);
  const auto q = to_vec(qv);
  for (std::size_t i = 0; i < d->x->size(); ++i)
    gsl_vector_set(f, i, d->model->eval(q, (*d->x)[i], nullptr) - (*d->y)[i]);
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* qv, void* params, gsl_matrix* jac) {
  const auto* d = static_cast<const Data*>(params);
  const auto q = to_vec(qv);
  std::vector<double> g(q.size());
  for (std::size_t i = 0; i < d->x->size(); ++i) {
    d->model->eval(q, (*d->x)[i], &g);
    for (std::size_t k = 0; k < q.size(); ++k) gsl_matrix_set(jac, i, k, g[k]);
  }
  return GSL_SUCCESS;
}

std::string check_inputs(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& err,
                         std::size_t n_params) {
  if (x.size() != y.size()) return "x and y have different lengths";
  if (!err.empty() && err.size() != y.size()) return "error column has a different length";
  if (x.size() <= n_params)
    return "too few points (" + std::to_string(x.size()) + ") for " + std::to_string(n_params) + " parameters";
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) return "point " + std::to_string(i) + " is not finite";
    if (!err.empty() && !(err[i] > 0 && std::isfinite(err[i])))
      return "point " + std::to_string(i) + " has error bar " + std::to_string(err[i]) + " (must be > 0)";
  }
  return "";
}

// The first parameter whose Jacobian column is linearly dependent on the others (GSL's
// covariance zeroes its row), or "" when the Jacobian has full rank.
std::string undetermined_parameter(gsl_multifit_nlinear_workspace* w, const Model& m) {
  const std::size_t p = m.names.size();
  gsl_matrix* covar = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 1e-10, covar);
  std::string name;
  for (std::size_t k = 0; k < p && name.empty(); ++k) {
    const double var = gsl_matrix_get(covar, k, k);
    if (!(var > 0) || !std::isfinite(var)) name = m.names[k];
  }
  gsl_matrix_free(covar);
  return name;
}

FitResult least_squares(const Model& m, const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& err, std::vector<double> q0) {
  FitResult r;
  r.weighted = !err.empty();
  const std::size_t n = x.size(), p = q0.size();
  if (std::string bad = check_inputs(x, y, err, p); !bad.empty()) {
    r.reason = bad;
    return r;
  }
  gsl_set_error_handler_off();  // report through the return codes, never abort()

  Data data{&m, &x, &y};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, n, p);
  gsl_vector_view q = gsl_vector_view_array(q0.data(), p);
  std::vector<double> weights(n, 1.0);
  for (std::size_t i = 0; r.weighted && i < n; ++i) weights[i] = 1.0 / (err[i] * err[i]);
  gsl_vector_view wv = gsl_vector_view_array(weights.data(), n);
  int status = r.weighted ? gsl_multifit_nlinear_winit(&q.vector, &wv.vector, &fdf, w)
                          : gsl_multifit_nlinear_init(&q.vector, &fdf, w);
  int info = 0;
  const int max_iterations = 500;
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(max_iterations, 1e-12, 1e-12, 0.0, nullptr, nullptr, &info, w);
  r.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  gsl_blas_ddot(f, f, &r.chi2);
  r.dof = static_cast<int>(n - p);
  const auto qf = to_vec(gsl_multifit_nlinear_position(w));

  // An exact fit (zero residual) can stop with "no progress" at the solution: accept it when
  // the residuals are rounding noise relative to the data.
  if (status == GSL_ENOPROG && r.chi2 <= 1e-20 * std::inner_product(y.begin(), y.end(), y.begin(), 0.0))
    status = GSL_SUCCESS;
  if (status != GSL_SUCCESS) {
    r.reason = status == GSL_EMAXITER ? "no convergence within " + std::to_string(max_iterations) + " iterations"
                                      : std::string("GSL: ") + gsl_strerror(status);
    if (const std::string loose = undetermined_parameter(w, m); !loose.empty())
      r.reason += "; parameter " + loose + " is not determined by the data (singular Jacobian)";
  } else if (!std::all_of(qf.begin(), qf.end(), [](double v) { return std::isfinite(v); }) || !std::isfinite(r.chi2)) {
    r.reason = "parameters or chi^2 not finite at the end of the fit";
  } else {
    gsl_matrix* covar = gsl_matrix_alloc(p, p);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 1e-10, covar);
    const double scale = r.weighted ? 1.0 : (r.dof > 0 ? r.chi2 / r.dof : 0.0);
    r.converged = true;
    for (std::size_t k = 0; k < p; ++k) {
      const double var = gsl_matrix_get(covar, k, k);
      if (!(var > 0) || !std::isfinite(var)) {
        r.converged = false;
        r.reason = "parameter " + m.names[k] + " is not determined by the data (singular Jacobian)";
        break;
      }
      FitParameter fpar;
      fpar.name = m.names[k];
      const double sd = std::sqrt(var * scale);
      // Log-scaled parameters: value exp(q), error by the delta method exp(q) sd(q).
      fpar.value = m.log_scale[k] ? std::exp(qf[k]) : qf[k];
      fpar.error = m.log_scale[k] ? fpar.value * sd : sd;
      r.parameters.push_back(fpar);
    }
    if (r.converged) {
      r.covariance.assign(p, std::vector<double>(p, 0.0));
      auto jacobian_of = [&](std::size_t k) { return m.log_scale[k] ? std::exp(qf[k]) : 1.0; };
      for (std::size_t k = 0; k < p; ++k)
        for (std::size_t l = 0; l < p; ++l)
          r.covariance[k][l] = gsl_matrix_get(covar, k, l) * scale * jacobian_of(k) * jacobian_of(l);
    }
    gsl_matrix_free(covar);
    if (!r.converged) r.parameters.clear();
  }
  gsl_multifit_nlinear_free(w);
  return r;
}

double mean_of_last(const std::vector<double>& y, std::size_t count) {
  count = std::max<std::size_t>(1, std::min(count, y.size()));
  return std::accumulate(y.end() - static_cast<long>(count), y.end(), 0.0) / static_cast<double>(count);
}

}  // namespace

FitResult fit_saturation(const std::vector<double>& t, const std::vector<double>& y) {
  Model m;
  m.names = {"y_sat", "y_0", "tau"};
  m.log_scale = {false, false, true};
  m.eval = [](const std::vector<double>& q, double x, std::vector<double>* g) {
    const double tau = std::exp(q[2]);
    const double e = std::exp(-x / tau);
    if (g) {
      (*g)[0] = 1 - e;
      (*g)[1] = e;
      (*g)[2] = -(q[0] - q[1]) * e * (x / tau);  // d/d(log tau)
    }
    return q[0] - (q[0] - q[1]) * e;
  };
  if (t.size() < 2 || t.size() != y.size()) {
    FitResult r;
    r.reason = t.size() != y.size() ? "t and y have different lengths"
                                    : "too few points (" + std::to_string(t.size()) + ") for 3 parameters";
    return r;
  }
  // Start: late mean, first value, and the time the curve has covered 1 - 1/e of its change.
  const double y_sat = mean_of_last(y, y.size() / 10), y_0 = y.front();
  const double target = y_sat - (y_sat - y_0) / std::exp(1.0);
  double tau = (t.back() - t.front()) / 5;
  for (std::size_t i = 0; i < t.size(); ++i)
    if ((y_sat - y_0) * (y[i] - target) >= 0) {
      tau = std::max(t[i] - t.front(), (t.back() - t.front()) / t.size());
      break;
    }
  if (!(tau > 0)) tau = 1;
  return least_squares(m, t, y, {}, {y_sat, y_0, std::log(tau)});
}

namespace {

double sqrt_form(const std::vector<double>& q, double c, std::vector<double>* g) {
  const double d = c - q[2];
  const double s = d > 0 ? std::sqrt(d) : 0.0;
  if (g) {
    (*g)[0] = 1;
    (*g)[1] = s;
    (*g)[2] = d > 0 ? -q[1] / (2 * s) : 0.0;
  }
  return q[0] + q[1] * s;
}

// Weighted linear least squares for B and D at fixed C_t: the start of the nonlinear fit.
double linear_sqrt_fit(const std::vector<double>& c, const std::vector<double>& w, const std::vector<double>& err,
                       double c_t, double* b, double* d) {
  double s00 = 0, s01 = 0, s11 = 0, r0 = 0, r1 = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double wt = err.empty() ? 1.0 : 1.0 / (err[i] * err[i]);
    const double s = c[i] > c_t ? std::sqrt(c[i] - c_t) : 0.0;
    s00 += wt;
    s01 += wt * s;
    s11 += wt * s * s;
    r0 += wt * w[i];
    r1 += wt * s * w[i];
  }
  const double det = s00 * s11 - s01 * s01;
  if (!(std::abs(det) > 1e-300)) return std::numeric_limits<double>::infinity();
  *b = (s11 * r0 - s01 * r1) / det;
  *d = (s00 * r1 - s01 * r0) / det;
  double chi2 = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double wt = err.empty() ? 1.0 : 1.0 / (err[i] * err[i]);
    const double res = *b + *d * (c[i] > c_t ? std::sqrt(c[i] - c_t) : 0.0) - w[i];
    chi2 += wt * res * res;
  }
  return chi2;
}

}  // namespace

FitResult fit_sqrt_transition(const std::vector<double>& c, const std::vector<double>& w,
                              const std::vector<double>& err) {
  Model m;
  m.names = {"B", "D", "C_t"};
  m.log_scale = {false, false, false};
  m.eval = sqrt_form;
  if (std::string bad = check_inputs(c, w, err, 3); !bad.empty()) {
    FitResult r;
    r.reason = bad;
    return r;
  }
  // The model's kink makes the least-squares surface rough in C_t: start from the best C_t
  // on a grid (B and D solved linearly there), between the lowest and highest compacity.
  const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
  double best = std::numeric_limits<double>::infinity(), b0 = 0, d0 = 0, ct0 = *lo;
  const int grid = 400;
  for (int k = 0; k < grid; ++k) {
    const double ct = *lo + (*hi - *lo) * (k + 0.5) / grid;
    double b = 0, d = 0;
    const double chi2 = linear_sqrt_fit(c, w, err, ct, &b, &d);
    if (chi2 < best) {
      best = chi2;
      b0 = b;
      d0 = d;
      ct0 = ct;
    }
  }
  return least_squares(m, c, w, err, {b0, d0, ct0});
}

FitResult fit_sigmoid_transition(const std::vector<double>& c, const std::vector<double>& w,
                                 const std::vector<double>& err) {
  Model m;
  m.names = {"B", "D", "C_t", "width"};
  m.log_scale = {false, false, false, true};
  m.eval = [](const std::vector<double>& q, double x, std::vector<double>* g) {
    const double width = std::exp(q[3]);
    const double z = (x - q[2]) / width;
    const double s = 1.0 / (1.0 + std::exp(-z));
    if (g) {
      (*g)[0] = 1;
      (*g)[1] = s;
      (*g)[2] = -q[1] * s * (1 - s) / width;
      (*g)[3] = -q[1] * s * (1 - s) * z;  // d/d(log width)
    }
    return q[0] + q[1] * s;
  };
  if (std::string bad = check_inputs(c, w, err, 4); !bad.empty()) {
    FitResult r;
    r.reason = bad;
    return r;
  }
  // Start: the data's range and the compacity where W crosses its midpoint.
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return c[a] < c[b]; });
  const auto [wlo, whi] = std::minmax_element(w.begin(), w.end());
  const double mid = 0.5 * (*wlo + *whi);
  double ct = 0.5 * (c[order.front()] + c[order.back()]);
  for (std::size_t k = 1; k < order.size(); ++k) {
    const double a = w[order[k - 1]], b = w[order[k]];
    if ((a - mid) * (b - mid) <= 0 && a != b) {
      ct = c[order[k - 1]] + (mid - a) / (b - a) * (c[order[k]] - c[order[k - 1]]);
      break;
    }
  }
  const double sign = w[order.back()] >= w[order.front()] ? 1.0 : -1.0;
  const double width = std::max(1e-12, (c[order.back()] - c[order.front()]) / 10);
  const double b0 = sign > 0 ? *wlo : *whi;
  return least_squares(m, c, w, err, {b0, sign * (*whi - *wlo), ct, std::log(width)});
}

FitResult fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& error) {
  FitResult r;
  r.weighted = true;
  if (x.size() != y.size() || x.size() != error.size()) throw std::invalid_argument("fit_line: sizes differ");
  if (x.size() < 3) {
    r.reason = "fewer than 3 points";
    return r;
  }
  std::vector<double> w;
  for (double e : error) {
    if (!(e > 0) || !std::isfinite(e)) {
      r.reason = "an error that is not positive and finite";
      return r;
    }
    w.push_back(1.0 / (e * e));
  }
  double a = 0, b = 0, caa = 0, cab = 0, cbb = 0, chi2 = 0;
  gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &a, &b, &caa, &cab, &cbb, &chi2);
  r.converged = std::isfinite(a) && std::isfinite(b);
  if (!r.converged) {
    r.reason = "degenerate abscissae";
    return r;
  }
  r.parameters = {{"a", a, std::sqrt(caa)}, {"b", b, std::sqrt(cbb)}};
  r.covariance = {{caa, cab}, {cab, cbb}};
  r.chi2 = chi2;
  r.dof = static_cast<int>(x.size()) - 2;
  return r;
}

}  // namespace granseg::analysis
