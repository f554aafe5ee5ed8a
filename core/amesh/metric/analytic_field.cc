#include "amesh/metric/analytic_field.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "amesh/metric/sym2_spectral.h"

namespace amesh {
namespace {

constexpr double kPi = std::numbers::pi;
using Params = std::map<std::string, double>;
const double kLn5 = std::log(5.0);

enum class Kind { kCross, kCircle, kDiag, kChi, kUniform, kIsotropicRamp };

struct Entry {
  const char* name;
  Kind kind;
  const char* summary;
  std::map<std::string, double> defaults;
};

const std::vector<Entry>& catalog() {
  static const std::vector<Entry> entries = {
      {"cross",
       Kind::kCross,
       "M = diag(hx^-2, hy^-2), h = min(0.005 * 2^(20|t - 0.5|), 0.1) (cases.py)",
       {{"scale", 1.0}}},
      {"circle",
       Kind::kCircle,
       "radial size min(0.002 * 5^a, 0.1), tangential min(0.05 * 2^a, 0.1), a = 10|0.75 - r| "
       "(cases.py)",
       {{"scale", 1.0}}},
      {"diag",
       Kind::kDiag,
       "Hessian metric (c = 2/9) of tanh(50 (y - 0.2 x - 0.5)) (cases.py)",
       {{"eps", kDiagEps}, {"scale", 1.0}}},
      {"chi",
       Kind::kChi,
       "Hessian metric (c = 2/9) of tanh(-100 (y - 0.5 - 0.25 sin 2 pi x)) + tanh(100 (y - x)) "
       "(cases.py)",
       {{"eps", kChiEps}, {"scale", 1.0}}},
      {"uniform", Kind::kUniform, "isotropic, constant size h", {{"h", 0.05}, {"scale", 1.0}}},
      {"isotropic_ramp",
       Kind::kIsotropicRamp,
       "isotropic, size h0 * growth^x",
       {{"h0", 0.01}, {"growth", 10.0}, {"scale", 1.0}}},
  };
  return entries;
}

const Entry* find_entry(const std::string& name) {
  for (const Entry& e : catalog()) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

std::string known_names() {
  std::string s;
  for (const Entry& e : catalog()) {
    if (!s.empty()) s += ", ";
    s += e.name;
  }
  return s;
}

// tanh(u) with its first two derivatives, as cases._tanh_derivs (d1 = 1 - t^2, d2 = -2 t d1).
// For |u| >= 20 tanh(u) rounds to +-1 exactly in double, so d1 = d2 = 0 bit for bit.
struct TanhDerivs {
  double d1, d2;
};
// Away from 0, tanh |u| = (1 - e) / (1 + e) with e = exp(-2 |u|) <= 1/e has no cancellation
// (within ~2 ulp of std::tanh) and costs one exp instead of tanh's expm1.
inline TanhDerivs tanh_derivs(double u) {
  const double au = std::abs(u);
  if (au >= 20.0) return {0.0, 0.0};
  double t;
  if (au >= 0.5) {
    const double e = std::exp(-2.0 * au);
    t = std::copysign((1.0 - e) / (1.0 + e), u);
  } else {
    t = std::tanh(u);
  }
  const double d1 = 1.0 - t * t;
  return {d1, -2.0 * t * d1};
}

inline Sym2 hess_diag(Vec2 p) {
  const double u = 50.0 * (p.y - 0.2 * p.x - 0.5);
  const double d2 = tanh_derivs(u).d2;
  const double gx = -10.0, gy = 50.0;
  return {d2 * gx * gx, d2 * gx * gy, d2 * gy * gy};
}

inline Sym2 hess_chi(Vec2 p) {
  const double s2 = std::sin(2.0 * kPi * p.x);
  const double c2 = std::cos(2.0 * kPi * p.x);
  const double u1 = -100.0 * (p.y - 0.5 - 0.25 * s2);
  const double u1x = 50.0 * kPi * c2;
  const double u1y = -100.0;
  const double u1xx = -100.0 * (kPi * kPi) * s2;
  const TanhDerivs t1 = tanh_derivs(u1);
  double h11 = t1.d2 * u1x * u1x + t1.d1 * u1xx;
  double h12 = t1.d2 * u1x * u1y;
  double h22 = t1.d2 * u1y * u1y;
  const double u2 = 100.0 * (p.y - p.x);
  const double e2 = tanh_derivs(u2).d2;
  h11 = h11 + e2 * 1e4;
  h12 = h12 - e2 * 1e4;
  h22 = h22 + e2 * 1e4;
  return {h11, h12, h22};
}

double f_diag(Vec2 p) { return std::tanh(50.0 * (p.y - 0.2 * p.x - 0.5)); }
double f_chi(Vec2 p) {
  return std::tanh(-100.0 * (p.y - 0.5 - 0.25 * std::sin(2.0 * kPi * p.x))) +
         std::tanh(100.0 * (p.y - p.x));
}

// cases.hessian_metric: eigenvalues c |l_i| / eps clipped to [hmax^-2, hmin^-2], eigenvectors of H.
inline Metric2 hessian_metric(const Sym2& h, double c_over_eps) {
  constexpr double lo = 1.0 / (kHessianMetricHmax * kHessianMetricHmax);
  constexpr double hi = 1.0 / (kHessianMetricHmin * kHessianMetricHmin);
  const SymSpectral sp = sym_spectral(h);
  const double m1 = std::clamp(c_over_eps * std::abs(sp.l1), lo, hi);
  const double m2 = std::clamp(c_over_eps * std::abs(sp.l2), lo, hi);
  return Metric2::from_sym(spectral_apply(sp, m1, m2));
}

class AnalyticField final : public MetricField {
 public:
  AnalyticField(const Entry& entry, std::map<std::string, double> params)
      : entry_(entry), params_(std::move(params)) {
    scale_ = params_.at("scale");
    switch (entry_.kind) {
      case Kind::kDiag:
      case Kind::kChi:
        c_over_eps_ = kHessianMetricC / (params_.at("eps") / scale_);
        break;
      case Kind::kUniform: {
        const double h = params_.at("h");
        iso_ = scale_ / (h * h);
        break;
      }
      case Kind::kIsotropicRamp:
        h0_ = params_.at("h0");
        ln_growth_ = std::log(params_.at("growth"));
        break;
      default:
        break;
    }
  }

  Metric2 at(Vec2 p, LocateHint& /*hint*/) const override {
    switch (entry_.kind) {
      case Kind::kCross: {
        const double hx = std::min(std::exp2(20.0 * std::abs(p.x - 0.5)) * 0.005, 0.1);
        const double hy = std::min(std::exp2(20.0 * std::abs(p.y - 0.5)) * 0.005, 0.1);
        return {scale_ / (hx * hx), 0.0, scale_ / (hy * hy)};
      }
      case Kind::kCircle: {
        const double r = std::sqrt(p.x * p.x + p.y * p.y);
        const double alpha = 10.0 * std::abs(0.75 - r);
        const double h1 = std::min(0.002 * std::exp(alpha * kLn5), 0.1);
        const double h2 = std::min(0.05 * std::exp2(alpha), 0.1);
        // (cos, sin) of atan2(y, x) without trigonometry; atan2(0, 0) = 0.
        const double c = r > 0 ? p.x / r : 1.0;
        const double s = r > 0 ? p.y / r : 0.0;
        const double a1 = scale_ / (h1 * h1), a2 = scale_ / (h2 * h2);
        return {a1 * c * c + a2 * s * s, (a1 - a2) * c * s, a1 * s * s + a2 * c * c};
      }
      case Kind::kDiag:
        return hessian_metric(hess_diag(p), c_over_eps_);
      case Kind::kChi:
        return hessian_metric(hess_chi(p), c_over_eps_);
      case Kind::kUniform:
        return {iso_, 0.0, iso_};
      case Kind::kIsotropicRamp: {
        // h = h0 growth^x  ->  h^-2 = h0^-2 exp(-2 x ln growth).
        const double v = scale_ * std::exp(-2.0 * p.x * ln_growth_) / (h0_ * h0_);
        return {v, 0.0, v};
      }
    }
    return {};
  }
  using MetricField::at;

  std::string describe() const override {
    std::ostringstream os;
    os.precision(6);
    os << "analytic:" << entry_.name;
    for (const auto& [k, v] : params_) os << ' ' << k << '=' << v;
    return os.str();
  }

 private:
  const Entry& entry_;
  std::map<std::string, double> params_;
  double scale_ = 1.0;
  double c_over_eps_ = 0.0;
  double iso_ = 1.0;
  double h0_ = 1.0, ln_growth_ = 0.0;
};

// Looks the entry up and merges `params` over its defaults, validating every key and value.
Expected<std::map<std::string, double>> resolve(const std::string& name,
                                                const std::map<std::string, double>& params,
                                                const Entry** entry_out) {
  const Entry* entry = find_entry(name);
  if (entry == nullptr) {
    return invalid_argument("unknown analytic metric field '" + name +
                            "' (known: " + known_names() + ")");
  }
  std::map<std::string, double> merged = entry->defaults;
  for (const auto& [key, value] : params) {
    auto it = merged.find(key);
    if (it == merged.end()) {
      std::string keys;
      for (const auto& [k, v] : entry->defaults) keys += (keys.empty() ? "" : ", ") + k;
      return invalid_argument("analytic field '" + name + "': unknown parameter '" + key +
                              "' (accepted: " + keys + ")");
    }
    if (!std::isfinite(value) || !(value > 0.0)) {
      std::ostringstream os;
      os << "analytic field '" << name << "': parameter " << key << " = " << value
         << " must be finite and > 0";
      return invalid_argument(os.str());
    }
    it->second = value;
  }
  *entry_out = entry;
  return merged;
}

}  // namespace

Expected<std::shared_ptr<const MetricField>> make_analytic_field(
    const std::string& name, const std::map<std::string, double>& params) {
  const Entry* entry = nullptr;
  AMESH_ASSIGN_OR_RETURN(Params merged, resolve(name, params, &entry));
  return std::shared_ptr<const MetricField>(
      std::make_shared<const AnalyticField>(*entry, std::move(merged)));
}

std::vector<std::string> analytic_field_names() {
  std::vector<std::string> names;
  for (const Entry& e : catalog()) names.emplace_back(e.name);
  return names;
}

std::vector<AnalyticFieldInfo> analytic_field_catalog() {
  std::vector<AnalyticFieldInfo> out;
  for (const Entry& e : catalog()) out.push_back({e.name, e.summary, e.defaults});
  return out;
}

Expected<std::function<double(Vec2)>> analytic_function(const std::string& name) {
  if (name == "diag") return std::function<double(Vec2)>(f_diag);
  if (name == "chi") return std::function<double(Vec2)>(f_chi);
  return invalid_argument("analytic field '" + name +
                          "' has no scalar function (only diag and chi are Hessian metrics)");
}

Expected<std::function<Sym2(Vec2)>> analytic_hessian(const std::string& name) {
  if (name == "diag") return std::function<Sym2(Vec2)>(hess_diag);
  if (name == "chi") return std::function<Sym2(Vec2)>(hess_chi);
  return invalid_argument("analytic field '" + name +
                          "' has no scalar function (only diag and chi are Hessian metrics)");
}

Mesh unit_square_grid(int n) {
  Mesh mesh;
  if (n < 1) return mesh;
  const Index stride = n + 1;
  const double step = 1.0 / n;  // numpy.linspace: i * step, last exactly 1
  auto coord = [&](int i) { return i == n ? 1.0 : i * step; };
  mesh.xy.reserve(static_cast<std::size_t>(stride) * stride);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) mesh.xy.emplace_back(coord(i), coord(j));
  }
  auto v = [&](int i, int j) { return static_cast<Index>(j * stride + i); };
  mesh.tri.reserve(2 * static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh.tri.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      mesh.tri.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  }
  for (int i = 0; i < n; ++i) {
    mesh.edge.push_back({v(i, 0), v(i + 1, 0)});
    mesh.edge_ref.push_back(1);
  }
  for (int j = 0; j < n; ++j) {
    mesh.edge.push_back({v(n, j), v(n, j + 1)});
    mesh.edge_ref.push_back(2);
  }
  for (int i = n; i > 0; --i) {
    mesh.edge.push_back({v(i, n), v(i - 1, n)});
    mesh.edge_ref.push_back(3);
  }
  for (int j = n; j > 0; --j) {
    mesh.edge.push_back({v(0, j), v(0, j - 1)});
    mesh.edge_ref.push_back(4);
  }
  mesh.corners = {v(0, 0), v(n, 0), v(n, n), v(0, n)};
  return mesh;
}

}  // namespace amesh
