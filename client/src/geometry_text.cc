// The geometry text format (amesh/client/geometry_text.h) into v1::Geometry.
#include "amesh/client/geometry_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <vector>

#include "amesh/client/client.h"

namespace amesh::client {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct P {
  double x, y;
};

std::optional<double> to_double(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::int32_t> to_ref(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE ||
      v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
    return std::nullopt;
  return static_cast<std::int32_t>(v);
}

class Parser {
 public:
  explicit Parser(std::string name) : name_(std::move(name)) {}

  Result<v1::Geometry> run(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      ++line_no_;
      if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
      std::istringstream ls(line);
      std::vector<std::string> tok;
      for (std::string t; ls >> t;) tok.push_back(t);
      if (tok.empty()) continue;
      std::optional<Error> e;
      if (tok[0] == "point") {
        e = point(tok);
      } else if (tok[0] == "segment") {
        e = segment(tok);
      } else if (tok[0] == "arc") {
        e = arc(tok);
      } else if (tok[0] == "circle") {
        e = circle(tok);
      } else if (tok[0] == "spline") {
        e = spline(tok);
      } else {
        e = fail("unknown statement '" + tok[0] +
                 "' (expected point, segment, arc, circle or spline)");
      }
      if (e) return *e;
    }
    if (open_) {
      return fail("the loop started at line " + std::to_string(open_line_) +
                  " is not closed (its last curve ends at point '" + last_ +
                  "', not at its first point '" + first_ + "')");
    }
    if (g_.loops_size() == 0) return fail("no curves");
    return g_;
  }

 private:
  Error fail(const std::string& what) const {
    return Error(grpc::StatusCode::INVALID_ARGUMENT,
                 name_ + ":" + std::to_string(line_no_) + ": " + what);
  }

  // The statement's last word as the curve's ref.
  std::optional<Error> ref_of(const std::vector<std::string>& tok, v1::GeometryCurve* c) const {
    const auto r = to_ref(tok.back());
    if (!r) return fail(tok[0] + ": ref '" + tok.back() + "' is not a 32-bit integer");
    c->set_ref(*r);
    return std::nullopt;
  }

  std::optional<Error> lookup(const std::string& id, P* p) const {
    const auto it = points_.find(id);
    if (it == points_.end()) return fail("unknown point '" + id + "'");
    *p = it->second;
    return std::nullopt;
  }

  std::optional<Error> point(const std::vector<std::string>& tok) {
    if (tok.size() != 4) return fail("point: expected 'point ID X Y'");
    const auto x = to_double(tok[2]), y = to_double(tok[3]);
    if (!x || !y) return fail("point " + tok[1] + ": coordinates must be finite numbers");
    if (!points_.emplace(tok[1], P{*x, *y}).second)
      return fail("point '" + tok[1] + "' is defined twice");
    return std::nullopt;
  }

  // Chains a curve from point `a` to point `b` into the current loop (or starts one); closes the
  // loop when b is its first point.
  std::optional<Error> chain(const std::string& a, const std::string& b, v1::GeometryCurve c) {
    if (!open_) {
      loop_ = g_.add_loops();
      open_ = true;
      open_line_ = line_no_;
      first_ = a;
    } else if (a != last_) {
      return fail("the curve starts at point '" + a + "', but the previous curve ended at point '" +
                  last_ + "' (list a loop's curves in order)");
    }
    *loop_->add_curves() = std::move(c);
    last_ = b;
    if (b == first_) open_ = false;
    return std::nullopt;
  }

  std::optional<Error> segment(const std::vector<std::string>& tok) {
    if (tok.size() != 4) return fail("segment: expected 'segment A B REF'");
    P a{}, b{};
    if (auto e = lookup(tok[1], &a)) return e;
    if (auto e = lookup(tok[2], &b)) return e;
    if (a.x == b.x && a.y == b.y) return fail("segment: its two points coincide");
    v1::GeometryCurve c;
    if (auto e = ref_of(tok, &c)) return e;
    auto* s = c.mutable_segment();
    s->set_x0(a.x);
    s->set_y0(a.y);
    s->set_x1(b.x);
    s->set_y1(b.y);
    return chain(tok[1], tok[2], std::move(c));
  }

  std::optional<Error> arc(const std::vector<std::string>& tok) {
    if (tok.size() != 5) return fail("arc: expected 'arc A M B REF' (from A through M to B)");
    P a{}, m{}, b{};
    for (auto [id, p] : {std::pair{&tok[1], &a}, {&tok[2], &m}, {&tok[3], &b}})
      if (auto e = lookup(*id, p)) return e;
    v1::GeometryCurve c;
    if (auto e = ref_of(tok, &c)) return e;
    auto* arc = c.mutable_arc();
    if ((a.x == m.x && a.y == m.y) || (m.x == b.x && m.y == b.y))
      return fail("arc: repeated point");
    if (a.x == b.x && a.y == b.y) {
      // The full circle through A and the opposite point M.
      if (open_) return fail("arc: an arc from a point back to itself is a loop by itself");
      const double cx = 0.5 * (a.x + m.x), cy = 0.5 * (a.y + m.y);
      arc->set_cx(cx);
      arc->set_cy(cy);
      arc->set_radius(std::hypot(a.x - cx, a.y - cy));
      arc->set_start(std::atan2(a.y - cy, a.x - cx));
      arc->set_sweep(kTwoPi);
      return chain(tok[1], tok[3], std::move(c));
    }
    // The circumcentre, relative to A.
    const double ux = m.x - a.x, uy = m.y - a.y, vx = b.x - a.x, vy = b.y - a.y;
    const double d = 2.0 * (ux * vy - uy * vx);
    const double u2 = ux * ux + uy * uy, v2 = vx * vx + vy * vy;
    if (!(std::abs(d) > 1e-14 * std::max(u2, v2)))
      return fail("arc: the three points are collinear");
    const double cx = a.x + (vy * u2 - uy * v2) / d, cy = a.y + (ux * v2 - vx * u2) / d;
    const double ta = std::atan2(a.y - cy, a.x - cx), tb = std::atan2(b.y - cy, b.x - cx);
    double sweep = tb - ta;
    // A -> M -> B counter-clockwise along the circle makes a counter-clockwise triangle.
    if (d > 0) {
      while (sweep <= 0) sweep += kTwoPi;
    } else {
      while (sweep >= 0) sweep -= kTwoPi;
    }
    arc->set_cx(cx);
    arc->set_cy(cy);
    arc->set_radius(std::hypot(a.x - cx, a.y - cy));
    arc->set_start(ta);
    arc->set_sweep(sweep);
    return chain(tok[1], tok[3], std::move(c));
  }

  std::optional<Error> circle(const std::vector<std::string>& tok) {
    if (tok.size() != 5) return fail("circle: expected 'circle CX CY R REF'");
    if (open_)
      return fail("circle: a circle is a loop by itself, but the loop started at line " +
                  std::to_string(open_line_) + " is not closed");
    const auto cx = to_double(tok[1]), cy = to_double(tok[2]), r = to_double(tok[3]);
    if (!cx || !cy || !r) return fail("circle: CX CY R must be finite numbers");
    if (!(*r > 0)) return fail("circle: the radius must be > 0");
    v1::GeometryCurve c;
    if (auto e = ref_of(tok, &c)) return e;
    auto* arc = c.mutable_arc();
    arc->set_cx(*cx);
    arc->set_cy(*cy);
    arc->set_radius(*r);
    arc->set_start(0.0);
    arc->set_sweep(kTwoPi);
    *g_.add_loops()->add_curves() = std::move(c);
    return std::nullopt;
  }

  std::optional<Error> spline(const std::vector<std::string>& tok) {
    if (tok.size() < 4)
      return fail("spline: expected 'spline P1 P2 ... Pn REF' (2 points at least)");
    v1::GeometryCurve c;
    if (auto e = ref_of(tok, &c)) return e;
    auto* s = c.mutable_spline();
    s->set_parametrization(v1::SPLINE_PARAMETRIZATION_CENTRIPETAL);
    const std::size_t n = tok.size() - 2;
    const bool closed = !open_ && n >= 4 && tok[1] == tok[n];
    P prev{};
    for (std::size_t i = 1; i <= (closed ? n - 1 : n); ++i) {
      P p{};
      if (auto e = lookup(tok[i], &p)) return e;
      if (i > 1 && p.x == prev.x && p.y == prev.y)
        return fail("spline: points '" + tok[i - 1] + "' and '" + tok[i] + "' coincide");
      s->add_xy(p.x);
      s->add_xy(p.y);
      prev = p;
    }
    if (closed) {
      s->set_closed(true);
      *g_.add_loops()->add_curves() = std::move(c);
      return std::nullopt;
    }
    if (tok[1] == tok[n]) return fail("spline: a closed spline (Pn = P1) is a loop by itself");
    return chain(tok[1], tok[n], std::move(c));
  }

  std::string name_;
  int line_no_ = 0;
  std::map<std::string, P> points_;
  v1::Geometry g_;
  v1::GeometryLoop* loop_ = nullptr;
  bool open_ = false;
  int open_line_ = 0;
  std::string first_, last_;
};

}  // namespace

Result<v1::Geometry> parse_geometry(const std::string& text, const std::string& name) {
  return Parser(name).run(text);
}

Result<v1::Geometry> read_geometry_file(const std::string& path) {
  Result<std::string> text = read_text_file(path);
  if (!text) return text.error();
  return parse_geometry(*text, path);
}

}  // namespace amesh::client
