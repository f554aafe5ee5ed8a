// THE cross-check: compute_quality agrees with ../shared/eval/evaluate.py on a mesh of the chi
// case, figure by figure, to 1e-6 relative. Skips (with a message) when the evaluator or
// python3-numpy is missing. The meshes are jittered on purpose: on a lattice in the clipped
// (isotropic) part of chi many edges have a metric length of exactly 1/sqrt2 or 0.5 up to the
// last bit, and numpy's SIMD tanh/sin/cos round differently from libm, so the percentages of
// such ties can differ (measured: 15.8% vs 15.1% in [1/sqrt2, sqrt2] on a 20x20 lattice).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "amesh/io/io.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/quality/quality_report.h"
#include "quality_test_util.h"

namespace amesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kShared = AMESH_SHARED_DIR;
const char* kPython = "/usr/bin/python3";

bool evaluator_available(std::string& why) {
  if (!fs::exists(kShared / "eval" / "evaluate.py")) {
    why = "evaluator not found at " + (kShared / "eval" / "evaluate.py").string();
    return false;
  }
  if (!fs::exists(kPython)) {
    why = std::string(kPython) + " not found";
    return false;
  }
  const std::string cmd = std::string(kPython) + " -c \"import numpy\" >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    why = "python3-numpy is not installed";
    return false;
  }
  return true;
}

double calibrated_eps(const std::string& name) {
  std::ifstream f(kShared / "eval" / "eps_calibrated.json");
  return json::parse(f)[name]["eps"].get<double>();
}

void expect_close(const json& py, double ours, const std::string& what) {
  ASSERT_TRUE(py.is_number()) << what << " is not a number in evaluate.py's output: " << py;
  const double p = py.get<double>();
  const double tol = 1e-6 * std::max(std::abs(p), std::abs(ours));
  EXPECT_TRUE(std::abs(p - ours) <= tol || std::abs(p - ours) <= 1e-12)
      << what << ": evaluate.py " << p << " vs amesh " << ours;
}

// Compares every figure evaluate.py and compute_quality share.
void compare(const json& py, const Mesh& mesh, const MetricField& field);

// Runs evaluate.py on `mesh` for `case_name` and compares every shared figure with the
// report computed with each of `fields`.
void cross_check(const Mesh& mesh, std::initializer_list<const MetricField*> fields,
                 const std::string& case_name, const std::string& tag) {
  std::string why;
  if (!evaluator_available(why)) GTEST_SKIP() << why;
  const fs::path dir =
      fs::temp_directory_path() / ("amesh_quality_" + tag + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path mesh_path = dir / "m.mesh", out_path = dir / "out.json";
  const Status written = io::write_mesh(mesh, mesh_path.string());
  ASSERT_TRUE(written.ok()) << written.to_string();
  const std::string cmd = std::string(kPython) + " " + (kShared / "eval" / "evaluate.py").string() +
                          " " + mesh_path.string() + " " + case_name + " --out " +
                          out_path.string() + " >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream f(out_path);
  const json py = json::parse(f);
  fs::remove_all(dir);
  for (const MetricField* field : fields) {
    SCOPED_TRACE(field->describe());
    compare(py, mesh, *field);
  }
}

void compare(const json& py, const Mesh& mesh, const MetricField& field) {
  const QualityReport r = compute_quality(mesh, field);
  // Our JSON carries the same keys for the same figures: compare key by key.
  const json ours = json::parse(to_json(r));
  EXPECT_EQ(py["nv"].get<std::int64_t>(), r.vertices);
  EXPECT_EQ(py["nt"].get<std::int64_t>(), r.triangles);
  EXPECT_EQ(py["nq"].get<std::int64_t>(), r.quads);

  const auto& pv = py["valid"];
  const auto& ov = ours["valid"];
  for (const char* k : {"orientation_consistent", "area_ok"})
    EXPECT_EQ(pv[k].get<bool>(), ov[k].get<bool>()) << k;
  for (const char* k : {"n_pos", "n_neg", "n_zero_area", "n_duplicate_vertices",
                        "n_unused_vertices", "n_nonmanifold_edges", "n_boundary_edges"})
    EXPECT_EQ(pv[k].get<std::int64_t>(), ov[k].get<std::int64_t>()) << k;
  for (const char* k : {"area_sum", "min_abs_area"}) expect_close(pv[k], ov[k].get<double>(), k);
  // evaluate.py's "ok" also requires the boundary on the unit square, which this mesh has.
  EXPECT_EQ(pv["ok"].get<bool>(), ov["ok"].get<bool>());

  const auto& pa = py["angles"];
  const auto& oa = ours["angles"];
  EXPECT_EQ(pa["hist10_counts"], oa["hist10_counts"]);
  ASSERT_EQ(pa["hist10_pct"].size(), 18u);
  for (std::size_t i = 0; i < 18; ++i)
    expect_close(pa["hist10_pct"][i], oa["hist10_pct"][i].get<double>(),
                 "hist10_pct[" + std::to_string(i) + "]");
  for (const char* k : {"pct_gt120", "pct_gt150", "pct_gt160", "pct_70_100", "min", "max"})
    expect_close(pa[k], oa[k].get<double>(), std::string("angles.") + k);

  const auto& pe = py["edge_len_metric"];
  const auto& oe = ours["edge_len_metric"];
  EXPECT_EQ(pe["n_edges"].get<std::int64_t>(), oe["n_edges"].get<std::int64_t>());
  for (const char* k :
       {"mean", "median", "min", "max", "std", "pct_in_[1/sqrt2,sqrt2]", "pct_lt_0.5", "pct_gt_2"})
    expect_close(pe[k], oe[k].get<double>(), std::string("edge_len_metric.") + k);

  const auto& pq = py["quality_metric"];
  const auto& oq = ours["quality_metric"];
  for (const char* k : {"mean", "min", "median", "pct_lt_0.5", "pct_lt_0.8"})
    expect_close(pq[k], oq[k].get<double>(), std::string("quality_metric.") + k);

  const auto& pl = py["alignment"];
  const auto& ol = ours["alignment"];
  EXPECT_EQ(pl["n_aniso_edges"].get<std::int64_t>(), ol["n_aniso_edges"].get<std::int64_t>());
  EXPECT_GT(ol["n_aniso_edges"].get<std::int64_t>(), 100);  // the check means something
  for (const char* k : {"pct_aniso_edges", "mean_dev_deg", "median_dev_deg", "pct_within_10deg"})
    expect_close(pl[k], ol[k].get<double>(), std::string("alignment.") + k);
}

TEST(QualityCrossCheck, ChiOnJitteredMixedMeshAgreesWithEvaluatePy) {
  std::string why;
  if (!evaluator_available(why)) GTEST_SKIP() << why;
  // 80x80 cells, jittered, 15% quads: triangles of every shape, many anisotropic edges.
  const Mesh m = testing_util::jittered_square(80, 0.35, 0.15, 11);
  auto chi = make_analytic_field("chi");
  ASSERT_TRUE(chi) << chi.status().to_string();
  const testing_util::ChiField own(calibrated_eps("chi"));
  cross_check(m, {chi->get(), &own}, "chi", "chi_mixed");
}

TEST(QualityCrossCheck, ChiOnFineTriangleMeshAgreesWithEvaluatePy) {
  std::string why;
  if (!evaluator_available(why)) GTEST_SKIP() << why;
  const Mesh m = testing_util::jittered_square(150, 0.45, 0.0, 23);
  auto chi = make_analytic_field("chi");
  ASSERT_TRUE(chi) << chi.status().to_string();
  cross_check(m, {chi->get()}, "chi", "chi_tri");
}

}  // namespace
}  // namespace amesh
