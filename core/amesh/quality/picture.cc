// SVG picture of a mesh and its quality report (see picture.h).
#include "amesh/quality/picture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <limits>
#include <vector>

namespace amesh {
namespace {

// Appends printf-formatted text.
void appendf(std::string& s, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void appendf(std::string& s, const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n > 0) s.append(buf, static_cast<std::size_t>(std::min<int>(n, sizeof buf - 1)));
}

std::string xml_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Red -> yellow -> green ramp for t in [0, 1] (t = 1 is good).
std::array<int, 3> ramp(double t) {
  static constexpr std::array<std::array<double, 3>, 5> kStops = {
      {{215, 48, 39}, {252, 141, 89}, {254, 224, 139}, {145, 207, 96}, {26, 152, 80}}};
  if (!std::isfinite(t)) return {160, 160, 160};
  t = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), kStops.size() - 2);
  const double f = t - static_cast<double>(i);
  std::array<int, 3> c{};
  for (std::size_t k = 0; k < 3; ++k)
    c[k] = static_cast<int>(std::lround(kStops[i][k] * (1 - f) + kStops[i + 1][k] * f));
  return c;
}

struct Frame {  // physical -> picture coordinates
  double xmin = 0, ymax = 0, scale = 1, margin = 20;
  double px(double x) const { return margin + (x - xmin) * scale; }
  double py(double y) const { return margin + (ymax - y) * scale; }
};

void draw_histogram(std::string& s, const QualityReport& r, double x0, double y0,
                    const std::string& title) {
  const auto& a = r.angles;
  const double na = 3.0 * static_cast<double>(r.triangles);
  std::array<double, 18> pct{};
  double top = 0;
  for (std::size_t i = 0; i < 18; ++i) {
    pct[i] = na > 0 ? 100.0 * static_cast<double>(a.hist10[i]) / na : 0.0;
    top = std::max(top, pct[i]);
  }
  top = std::max(5.0, std::ceil(top / 5.0) * 5.0);
  const double w = 432, h = 260, bw = w / 18;
  const double base = y0 + 30 + h;
  appendf(s, "<g font-family=\"sans-serif\" font-size=\"12\">\n");
  if (!title.empty())
    appendf(s, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"15\" font-weight=\"bold\">%s</text>\n", x0,
            y0 - 4, xml_escape(title).c_str());
  appendf(s,
          "<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\">Triangle angles (%% of %lld corners "
          "per 10&#176; bin)</text>\n",
          x0, y0 + 16, static_cast<long long>(3 * r.triangles));
  // Axes, grid every 5 %.
  for (double g = 0; g <= top + 1e-9; g += top > 40 ? 10 : 5) {
    const double y = base - h * g / top;
    appendf(s,
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
            "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\" font-size=\"10\">%g</text>\n",
            x0, y, x0 + w, y, x0 - 4, y + 3, g);
  }
  for (std::size_t i = 0; i < 18; ++i) {
    const double bh = h * pct[i] / top;
    const double x = x0 + bw * static_cast<double>(i);
    const char* fill = i >= 12 ? "#d7301f" : (i >= 7 && i < 10 ? "#1a9850" : "#4575b4");
    appendf(s,
            "<rect class=\"bar\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
            "fill=\"%s\"/>\n",
            x + 1, base - bh, bw - 2, bh, fill);
    if (pct[i] > 0)
      appendf(s, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"9\" text-anchor=\"middle\">%.1f</text>\n",
              x + bw / 2, base - bh - 3, pct[i]);
  }
  appendf(s, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#000\"/>\n", x0, base,
          x0 + w, base);
  for (int d = 0; d <= 180; d += 30)
    appendf(s, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"10\">%d</text>\n",
            x0 + w * d / 180.0, base + 13, d);

  // Figures.
  std::vector<std::string> lines;
  auto line = [&](const char* fmt, auto... args) {
    std::string t;
    appendf(t, fmt, args...);
    lines.push_back(xml_escape(t));
  };
  line("%lld vertices, %lld triangles, %lld quads", static_cast<long long>(r.vertices),
       static_cast<long long>(r.triangles), static_cast<long long>(r.quads));
  line("valid: %s", r.validity.ok ? "yes" : ("NO: " + r.validity.first_problem).c_str());
  if (r.triangles > 0) {
    line("angles > 120: %.2f %%   > 150: %.2f %%   > 160: %.2f %%", a.pct_gt120, a.pct_gt150,
         a.pct_gt160);
    line("angles in [70, 100]: %.2f %%   min %.1f   max %.1f", a.pct_70_100, a.min, a.max);
  }
  const auto& e = r.edge_length;
  if (e.n > 0) {
    line("metric edge length: mean %.3f  median %.3f", e.mean, e.median);
    line("  in [0.71, 1.41]: %.1f %%   < 0.5: %.1f %%   > 2: %.1f %%", e.pct_unit, e.pct_lt_half,
         e.pct_gt_2);
  }
  if (r.triangles > 0)
    line("metric quality: mean %.3f  min %.3f  < 0.5: %.1f %%", r.quality.mean, r.quality.min,
         r.quality.pct_lt_half);
  if (r.alignment.n_aniso_edges > 0)
    line("alignment: %.1f %% of %lld anisotropic edges within 10 deg", r.alignment.pct_within_10deg,
         static_cast<long long>(r.alignment.n_aniso_edges));
  double y = base + 40;
  for (const auto& l : lines) {
    appendf(s, "<text x=\"%.1f\" y=\"%.1f\" xml:space=\"preserve\">%s</text>\n", x0, y, l.c_str());
    y += 18;
  }
  appendf(s, "</g>\n");
}

void draw_legend(std::string& s, PictureOptions::Colour colour, double x0, double y0) {
  const bool q = colour == PictureOptions::Colour::kQuality;
  appendf(s, "<g font-family=\"sans-serif\" font-size=\"11\">\n");
  appendf(s, "<text x=\"%.1f\" y=\"%.1f\">%s</text>\n", x0, y0 - 4,
          q ? "metric quality" : "largest angle (deg)");
  for (int i = 0; i < 20; ++i) {
    const auto c = ramp(q ? i / 19.0 : 1.0 - i / 19.0);
    appendf(s, "<rect x=\"%.1f\" y=\"%.1f\" width=\"10\" height=\"12\" fill=\"rgb(%d,%d,%d)\"/>\n",
            x0 + 10.0 * i, y0, c[0], c[1], c[2]);
  }
  appendf(s,
          "<text x=\"%.1f\" y=\"%.1f\">%s</text><text x=\"%.1f\" y=\"%.1f\" "
          "text-anchor=\"end\">%s</text>\n",
          x0, y0 + 25, q ? "0" : "60", x0 + 200, y0 + 25, q ? "1" : "180");
  appendf(s, "</g>\n");
}

}  // namespace

Expected<std::string> render_svg(const Mesh& mesh, const QualityReport& report,
                                 const PictureOptions& options) {
  using Colour = PictureOptions::Colour;
  if (options.size < 100 || options.size > 20000)
    return invalid_argument("picture size " + std::to_string(options.size) +
                            " out of range [100, 20000]");
  if (options.colour == Colour::kQuality && options.field == nullptr)
    return invalid_argument("colouring by metric quality needs a metric field");

  const std::size_t nv = mesh.xy.size();
  auto ok_index = [nv](Index i) { return i >= 0 && static_cast<std::size_t>(i) < nv; };
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const Vec2& p : mesh.xy) {
    if (!is_finite(p)) continue;
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  }
  if (!(xmin <= xmax)) xmin = ymin = 0, xmax = ymax = 1;
  const double span = std::max({xmax - xmin, ymax - ymin, 1e-300});
  Frame fr;
  fr.xmin = xmin;
  fr.ymax = ymax;
  fr.scale = options.size / span;
  const double mesh_w = (xmax - xmin) * fr.scale + 2 * fr.margin;
  const double mesh_h = (ymax - ymin) * fr.scale + 2 * fr.margin;
  const double panel_w = options.histogram ? 520 : 0;
  const double width = mesh_w + panel_w;
  const double height = std::max(mesh_h, options.histogram ? 640.0 : 0.0);

  std::vector<double> value;
  if (options.colour == Colour::kQuality) value = element_metric_quality(mesh, *options.field);
  if (options.colour == Colour::kMaxAngle) value = element_max_angle(mesh);

  const std::size_t ne = mesh.tri.size() + mesh.quad.size();
  // Stroke: a tenth of the typical element size, between 0.02 and 0.8 px.
  const double typical = ne ? options.size * std::sqrt(1.0 / static_cast<double>(ne)) : 10.0;
  const double stroke = std::clamp(0.1 * typical, 0.02, 0.8);

  std::string s;
  s.reserve(256 + ne * 64);
  appendf(s,
          "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
          "viewBox=\"0 0 %.0f %.0f\">\n"
          "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
          width, height, width, height);
  appendf(s,
          "<g id=\"mesh\" stroke=\"#202020\" stroke-width=\"%.3g\" stroke-linejoin=\"round\" "
          "fill=\"%s\">\n",
          stroke, options.colour == Colour::kPlain ? "#f4f4f4" : "none");
  auto polygon = [&](const Index* v, int n, std::size_t element) {
    for (int k = 0; k < n; ++k)
      if (!ok_index(v[k]) || !is_finite(mesh.xy[static_cast<std::size_t>(v[k])])) return;
    s += "<polygon points=\"";
    for (int k = 0; k < n; ++k) {
      const Vec2 p = mesh.xy[static_cast<std::size_t>(v[k])];
      appendf(s, k ? " %.3f,%.3f" : "%.3f,%.3f", fr.px(p.x), fr.py(p.y));
    }
    s += '"';
    if (!value.empty()) {
      double t = value[element];
      if (options.colour == Colour::kMaxAngle) t = 1.0 - (t - 60.0) / 120.0;
      const auto c = ramp(t);
      appendf(s, " fill=\"#%02x%02x%02x\"", c[0], c[1], c[2]);
    }
    s += "/>\n";
  };
  for (std::size_t t = 0; t < mesh.tri.size(); ++t) polygon(mesh.tri[t].data(), 3, t);
  for (std::size_t q = 0; q < mesh.quad.size(); ++q)
    polygon(mesh.quad[q].data(), 4, mesh.tri.size() + q);
  s += "</g>\n";

  if (options.histogram) {
    draw_histogram(s, report, mesh_w + 50, 40, options.title);
    if (options.colour != Colour::kPlain) draw_legend(s, options.colour, mesh_w + 50, height - 50);
  }
  s += "</svg>\n";
  return s;
}

Status write_svg(const Mesh& mesh, const QualityReport& report, const std::string& path,
                 const PictureOptions& options) {
  AMESH_ASSIGN_OR_RETURN(std::string svg, render_svg(mesh, report, options));
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return io_error("cannot open " + path + " for writing");
  f.write(svg.data(), static_cast<std::streamsize>(svg.size()));
  f.close();
  if (!f) return io_error("writing " + path + " failed");
  return {};
}

}  // namespace amesh
