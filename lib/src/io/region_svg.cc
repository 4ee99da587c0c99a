#include "adrcert/io/region_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "adrcert/io/printable.h"

namespace adrcert {
namespace {

// The picture's geometry [px]: the plot area and the legend to its right.
constexpr double kLeft = 70, kTop = 40, kWidth = 560, kHeight = 400, kLegend = 240;

std::string Num(double x, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

/// Text for an XML attribute or element: control bytes escaped (io/printable.h), then the
/// five XML specials.
std::string Xml(const std::string& text) {
  std::string out;
  for (char c : Printable(text, 256)) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

const char* CellClass(const RegionPoint& p) {
  if (!p.computed) return "not-computed";
  if (p.paper_certified) return "paper";
  if (p.optimized_certified) return "certified";
  return p.exact_stable ? "stable" : "unstable";
}

/// Position along one axis of a log grid of `count` cells drawn over `length` px: the
/// centre of cell k is at (k + ½)·length/count, and values between are log-interpolated.
struct LogAxis {
  double lo, hi;
  int count;
  double length;
  [[nodiscard]] double At(double v) const {
    const double cell = length / count;
    if (count < 2 || hi <= lo) return cell / 2;
    return cell / 2 + (std::log(v) - std::log(lo)) / (std::log(hi) - std::log(lo)) *
                          (length - cell);
  }
  [[nodiscard]] bool Contains(double v) const {
    const double span = count < 2 ? 0.0 : (std::log(hi) - std::log(lo)) / (count - 1) / 2;
    return std::log(v) >= std::log(lo) - span && std::log(v) <= std::log(hi) + span;
  }
  /// The decades inside [lo, hi] (or lo itself when the grid has one point).
  [[nodiscard]] std::vector<double> Ticks() const {
    if (count < 2 || hi <= lo) return {lo};
    std::vector<double> t;
    for (int e = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
         e <= static_cast<int>(std::floor(std::log10(hi) + 1e-9)); ++e)
      t.push_back(std::pow(10.0, e));
    if (t.size() < 2) t = {lo, hi};
    return t;
  }
};

}  // namespace

std::string RegionSvg(const Scenario& s, const RegionSummary& r) {
  const RegionMap& m = r.map;
  const int nw = static_cast<int>(m.omega.size()), nk = static_cast<int>(m.kappa.size());
  const LogAxis x{m.omega.front(), m.omega.back(), nw, kWidth};
  const LogAxis y{m.kappa.front(), m.kappa.back(), nk, kHeight};
  const double cw = kWidth / nw, ch = kHeight / nk;
  const double total_w = kLeft + kWidth + kLegend, total_h = kTop + kHeight + 60;

  std::string o;
  o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(total_w) + "\" height=\"" +
       Num(total_h) + "\" viewBox=\"0 0 " + Num(total_w) + " " + Num(total_h) +
       "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o += "<title>adrcert region: " + Xml(s.source) + "</title>\n";
  o += "<style>.paper{fill:#12325e}.certified{fill:#3b7dd8}.stable{fill:#c9dcf3}"
       ".unstable{fill:#f4d4d4}.not-computed{fill:#e6e6e6}</style>\n";
  o += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  o += "<text x=\"" + Num(kLeft) + "\" y=\"22\" font-size=\"14\">exact stability and "
       "certificates over (ω, κ): " + Xml(s.source) + "</text>\n";
  // Cells: κ rows from the bottom up, ω columns from the left.
  o += "<g id=\"cells\" shape-rendering=\"crispEdges\">\n";
  for (int ik = 0; ik < nk; ++ik) {
    for (int iw = 0; iw < nw; ++iw) {
      const RegionPoint& p = m.points[static_cast<std::size_t>(ik) * nw + iw];
      o += "<rect class=\"" + std::string(CellClass(p)) + "\" x=\"" + Num(kLeft + iw * cw, 7) +
           "\" y=\"" + Num(kTop + kHeight - (ik + 1) * ch, 7) + "\" width=\"" +
           Num(cw + 0.01, 7) + "\" height=\"" + Num(ch + 0.01, 7) + "\"><title>omega " +
           Num(p.omega) + ", kappa " + Num(p.kappa) +
           (p.computed ? ", alpha " + Num(p.spectral_abscissa, 4) : std::string(", not computed")) +
           "</title></rect>\n";
    }
  }
  o += "</g>\n";
  // Frame, ticks and labels.
  o += "<rect x=\"" + Num(kLeft) + "\" y=\"" + Num(kTop) + "\" width=\"" + Num(kWidth) +
       "\" height=\"" + Num(kHeight) + "\" fill=\"none\" stroke=\"#333\"/>\n";
  for (double t : x.Ticks()) {
    const double px = kLeft + x.At(t);
    o += "<line x1=\"" + Num(px) + "\" y1=\"" + Num(kTop + kHeight) + "\" x2=\"" + Num(px) +
         "\" y2=\"" + Num(kTop + kHeight + 5) + "\" stroke=\"#333\"/>";
    o += "<text x=\"" + Num(px) + "\" y=\"" + Num(kTop + kHeight + 18) +
         "\" text-anchor=\"middle\">" + Num(t, 4) + "</text>\n";
  }
  for (double t : y.Ticks()) {
    const double py = kTop + kHeight - y.At(t);
    o += "<line x1=\"" + Num(kLeft - 5) + "\" y1=\"" + Num(py) + "\" x2=\"" + Num(kLeft) +
         "\" y2=\"" + Num(py) + "\" stroke=\"#333\"/>";
    o += "<text x=\"" + Num(kLeft - 8) + "\" y=\"" + Num(py + 4) + "\" text-anchor=\"end\">" +
         Num(t, 4) + "</text>\n";
  }
  o += "<text x=\"" + Num(kLeft + kWidth / 2) + "\" y=\"" + Num(kTop + kHeight + 40) +
       "\" text-anchor=\"middle\">observer bandwidth ω [rad/s] (log)</text>\n";
  o += "<text transform=\"translate(18," + Num(kTop + kHeight / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">kappa (log)</text>\n";
  // The scenario's own point.
  const double w0 = s.gains.omega, k0 = s.gains.kappa;
  if (x.Contains(w0) && y.Contains(k0)) {
    const double px = kLeft + x.At(w0), py = kTop + kHeight - y.At(k0);
    o += "<g id=\"scenario\"><circle cx=\"" + Num(px) + "\" cy=\"" + Num(py) +
         "\" r=\"5\" fill=\"none\" stroke=\"#c00000\" stroke-width=\"2\"/><text x=\"" +
         Num(px + 8) + "\" y=\"" + Num(py - 6) + "\" fill=\"#c00000\">scenario</text></g>\n";
  }
  // Legend.
  const double lx = kLeft + kWidth + 20;
  struct Entry {
    const char* cls;
    const char* text;
  };
  const Entry entries[] = {{"paper", "paper's certificate"},
                           {"certified", "optimized certificate"},
                           {"stable", "stable (alpha < 0, estimate)"},
                           {"unstable", "not stable (alpha >= 0)"},
                           {"not-computed", "not computed"}};
  double ly = kTop;
  o += "<g id=\"legend\">\n";
  for (const Entry& e : entries) {
    o += "<rect class=\"" + std::string(e.cls) + "\" x=\"" + Num(lx) + "\" y=\"" + Num(ly) +
         "\" width=\"14\" height=\"14\" stroke=\"#333\" stroke-width=\"0.5\"/><text x=\"" +
         Num(lx + 20) + "\" y=\"" + Num(ly + 11) + "\">" + Xml(e.text) + "</text>\n";
    ly += 22;
  }
  o += "<text x=\"" + Num(lx) + "\" y=\"" + Num(ly + 14) + "\" font-size=\"10\" fill=\"#555\">" +
       (r.termination == Termination::kComplete ? std::string("complete")
                                                : std::string("time limit: ") +
                                                      std::to_string(m.rows_done) + " of " +
                                                      std::to_string(nk) + " rows") +
       "</text>\n";
  o += "</g>\n</svg>\n";
  return o;
}

}  // namespace adrcert
