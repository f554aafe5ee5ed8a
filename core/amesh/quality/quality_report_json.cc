// QualityReport as JSON (evaluate.py's keys) and as a human table.
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "amesh/quality/quality_report.h"

namespace amesh {
namespace {

using Json = nlohmann::ordered_json;

// numpy's round(x, 4): rint(x * 1e4) / 1e4.
double round4(double x) { return std::nearbyint(x * 1e4) / 1e4; }

Json number_or_null(double x, bool present) {
  return present && std::isfinite(x) ? Json(x) : Json();
}

}  // namespace

std::string to_json(const QualityReport& r, int indent) {
  Json j;
  j["nv"] = r.vertices;
  j["nt"] = r.triangles;
  j["nq"] = r.quads;
  if (!r.metric.empty()) j["metric"] = r.metric;

  const auto& v = r.validity;
  Json valid;
  valid["orientation_consistent"] = v.orientation_consistent;
  valid["n_pos"] = v.n_pos;
  valid["n_neg"] = v.n_neg;
  valid["n_zero_area"] = v.n_zero_area;
  valid["area_sum"] = v.area_sum;
  valid["area_ok"] = v.area_ok;
  valid["domain_area"] = v.domain_area;
  valid["n_duplicate_vertices"] = v.duplicate_vertices;
  valid["n_unused_vertices"] = v.unused_vertices;
  valid["n_nonmanifold_edges"] = v.nonmanifold_edges;
  valid["n_boundary_edges"] = r.boundary_edges;
  valid["n_bad_indices"] = v.bad_indices;
  valid["min_abs_area"] = v.min_abs_area;
  valid["ok"] = v.ok;
  if (!v.first_problem.empty()) valid["first_problem"] = v.first_problem;
  j["valid"] = valid;

  const auto& a = r.angles;
  const bool has_tri = r.triangles > 0 && v.bad_indices == 0;
  const double na = 3.0 * static_cast<double>(r.triangles);
  Json counts = Json::array(), pct = Json::array();
  for (std::int64_t c : a.hist10) {
    counts.push_back(c);
    pct.push_back(has_tri ? round4(100.0 * static_cast<double>(c) / na) : 0.0);
  }
  Json ang;
  ang["hist10_counts"] = counts;
  ang["hist10_pct"] = pct;
  ang["pct_gt120"] = a.pct_gt120;
  ang["pct_gt150"] = a.pct_gt150;
  ang["pct_gt160"] = a.pct_gt160;
  ang["pct_70_100"] = a.pct_70_100;
  ang["min"] = number_or_null(a.min, has_tri);
  ang["max"] = number_or_null(a.max, has_tri);
  j["angles"] = ang;

  const auto& e = r.edge_length;
  const bool has_e = e.n > 0;
  Json el;
  el["n_edges"] = e.n;
  el["mean"] = number_or_null(e.mean, has_e);
  el["median"] = number_or_null(e.median, has_e);
  el["min"] = number_or_null(e.min, has_e);
  el["max"] = number_or_null(e.max, has_e);
  el["std"] = number_or_null(e.std, has_e);
  el["pct_in_[1/sqrt2,sqrt2]"] = e.pct_unit;
  el["pct_lt_0.5"] = e.pct_lt_half;
  el["pct_gt_2"] = e.pct_gt_2;
  j["edge_len_metric"] = el;

  const auto& q = r.quality;
  Json qm;
  qm["mean"] = number_or_null(q.mean, has_tri);
  qm["min"] = number_or_null(q.min, has_tri);
  qm["median"] = number_or_null(q.median, has_tri);
  qm["pct_lt_0.5"] = q.pct_lt_half;
  qm["pct_lt_0.8"] = q.pct_lt_08;
  j["quality_metric"] = qm;

  const auto& al = r.alignment;
  const bool has_al = al.n_aniso_edges > 0;
  Json aj;
  aj["n_aniso_edges"] = al.n_aniso_edges;
  aj["pct_aniso_edges"] = al.pct_aniso_edges;
  aj["mean_dev_deg"] = number_or_null(al.mean_dev_deg, has_al);
  aj["median_dev_deg"] = number_or_null(al.median_dev_deg, has_al);
  aj["pct_within_10deg"] = number_or_null(al.pct_within_10deg, has_al);
  j["alignment"] = aj;

  Json t = Json::object();
  for (const auto& st : r.timings) {
    if (t.contains(st.stage))
      t[st.stage] = t[st.stage].get<double>() + st.seconds;
    else
      t[st.stage] = st.seconds;
  }
  t["quality"] = r.compute_seconds;
  j["timings"] = t;
  return j.dump(indent < 0 ? -1 : indent);
}

std::string to_text(const QualityReport& r) {
  std::string s;
  char buf[256];
  auto line = [&](const char* fmt, auto... args) {
    std::snprintf(buf, sizeof buf, fmt, args...);
    s += buf;
    s += '\n';
  };
  const auto& v = r.validity;
  line("mesh        %lld vertices, %lld triangles, %lld quads, %lld edges (%lld boundary)",
       static_cast<long long>(r.vertices), static_cast<long long>(r.triangles),
       static_cast<long long>(r.quads), static_cast<long long>(r.edges),
       static_cast<long long>(r.boundary_edges));
  if (!r.metric.empty()) line("metric      %s", r.metric.c_str());
  line("valid       %s%s%s", v.ok ? "yes" : "NO", v.first_problem.empty() ? "" : ": ",
       v.first_problem.c_str());
  if (v.bad_indices > 0) return s;
  line("  area      %.12g (boundary loops enclose %.12g), min |element area| %.3g", v.area_sum,
       v.domain_area, v.min_abs_area);
  line(
      "  counts    %lld positive, %lld negative, %lld zero-area; %lld duplicate, %lld unused "
      "vertices; %lld non-manifold edges",
      static_cast<long long>(v.n_pos), static_cast<long long>(v.n_neg),
      static_cast<long long>(v.n_zero_area), static_cast<long long>(v.duplicate_vertices),
      static_cast<long long>(v.unused_vertices), static_cast<long long>(v.nonmanifold_edges));
  const auto& a = r.angles;
  if (r.triangles > 0) {
    line(
        "angles      >120: %.2f%%  >150: %.2f%%  >160: %.2f%%  in [70,100]: %.2f%%  "
        "min %.2f  max %.2f",
        a.pct_gt120, a.pct_gt150, a.pct_gt160, a.pct_70_100, a.min, a.max);
    const double na = 3.0 * static_cast<double>(r.triangles);
    std::string h = "  hist10   ";
    for (std::size_t i = 0; i < a.hist10.size(); ++i) {
      std::snprintf(buf, sizeof buf, " %.1f", 100.0 * static_cast<double>(a.hist10[i]) / na);
      h += buf;
    }
    s += h + "  (% per 10 degree bin)\n";
  }
  const auto& e = r.edge_length;
  if (e.n > 0)
    line(
        "edge len_M  mean %.4f  median %.4f  min %.4f  max %.4f  std %.4f  in [0.71,1.41]: "
        "%.2f%%  <0.5: %.2f%%  >2: %.2f%%",
        e.mean, e.median, e.min, e.max, e.std, e.pct_unit, e.pct_lt_half, e.pct_gt_2);
  const auto& q = r.quality;
  if (r.triangles > 0)
    line("quality_M   mean %.4f  median %.4f  min %.4f  <0.5: %.2f%%  <0.8: %.2f%%", q.mean,
         q.median, q.min, q.pct_lt_half, q.pct_lt_08);
  const auto& al = r.alignment;
  if (al.n_aniso_edges > 0)
    line(
        "alignment   %lld anisotropic edges (%.1f%%): mean dev %.2f deg, median %.2f, "
        "within 10 deg: %.2f%%",
        static_cast<long long>(al.n_aniso_edges), al.pct_aniso_edges, al.mean_dev_deg,
        al.median_dev_deg, al.pct_within_10deg);
  else
    line("alignment   no anisotropic edge (ratio >= 2)");
  for (const auto& t : r.timings) line("time        %-12s %.4f s", t.stage.c_str(), t.seconds);
  line("time        quality      %.4f s", r.compute_seconds);
  return s;
}

}  // namespace amesh
