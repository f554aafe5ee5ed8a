#include "amesh/quality/picture.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "quality_test_util.h"

namespace amesh {
namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(Picture, SvgHasOnePolygonPerElementAndTheHistogram) {
  const Mesh m = testing_util::jittered_square(12, 0.2, 0.25, 4);
  const testing_util::ConstantField f(Metric2(400.0, 0.0, 100.0));
  const QualityReport r = compute_quality(m, f);
  PictureOptions o;
  o.colour = PictureOptions::Colour::kQuality;
  o.field = &f;
  o.title = "a <test> & more";
  auto svg = render_svg(m, r, o);
  ASSERT_TRUE(svg) << svg.status().to_string();
  EXPECT_EQ(svg->rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(*svg, "<svg "), 1u);
  EXPECT_EQ(count(*svg, "</svg>"), 1u);
  EXPECT_EQ(count(*svg, "<polygon "), m.tri.size() + m.quad.size());
  EXPECT_GT(m.quad.size(), 0u);
  EXPECT_EQ(count(*svg, "class=\"bar\""), 18u);
  EXPECT_NE(svg->find("a &lt;test&gt; &amp; more"), std::string::npos);  // escaped title
  EXPECT_NE(svg->find("angles &gt; 120"), std::string::npos);
  // Every element filled with a colour from the ramp (and the 18 bars).
  EXPECT_EQ(count(*svg, " fill=\"#"), m.tri.size() + m.quad.size() + 18);
}

TEST(Picture, WritesAFileThatParsesAsXml) {
  const Mesh m = testing_util::jittered_square(30, 0.3, 0.1, 9);
  const QualityReport r = compute_quality(m, testing_util::ConstantField(Metric2()));
  PictureOptions o;
  o.colour = PictureOptions::Colour::kMaxAngle;
  const auto path = std::filesystem::temp_directory_path() /
                    ("amesh_picture_" + std::to_string(::getpid()) + ".svg");
  ASSERT_TRUE(write_svg(m, r, path.string(), o).ok());
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(count(ss.str(), "<polygon "), m.tri.size() + m.quad.size());
  if (std::system("/usr/bin/python3 -c 'pass' >/dev/null 2>&1") == 0) {
    const std::string cmd =
        "/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as E; "
        "E.parse(sys.argv[1])\" " +
        path.string();
    EXPECT_EQ(std::system(cmd.c_str()), 0) << "not well-formed XML";
  }
  std::filesystem::remove(path);
}

TEST(Picture, ErrorsAreStatuses) {
  const Mesh m = testing_util::jittered_square(2, 0.0, 0.0, 1);
  const QualityReport r;
  PictureOptions o;
  o.colour = PictureOptions::Colour::kQuality;  // no field
  EXPECT_EQ(render_svg(m, r, o).status().code(), StatusCode::kInvalidArgument);
  o.colour = PictureOptions::Colour::kPlain;
  o.size = 5;
  EXPECT_EQ(render_svg(m, r, o).status().code(), StatusCode::kInvalidArgument);
  o.size = 300;
  EXPECT_EQ(write_svg(m, r, "/nonexistent-dir/x.svg", o).code(), StatusCode::kIoError);
  // Bad indices are skipped, not read.
  Mesh bad = m;
  bad.tri.push_back({0, 1, 99});
  auto svg = render_svg(bad, r, o);
  ASSERT_TRUE(svg);
  EXPECT_EQ(count(*svg, "<polygon "), m.tri.size());
}

}  // namespace
}  // namespace amesh
