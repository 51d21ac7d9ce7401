#include <algorithm>
#include <cmath>

#include "report.h"
#include "text_format.h"

namespace wmbench {

namespace {

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A step of 1, 2 or 5 times a power of ten, near `rough`.
double niceStep(double rough) {
  if (!(rough > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(rough)));
  const double f = rough / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

}  // namespace

// The RMS distance against bits per input vertex, log RMS, like Fig. 3 of the Wavemesh paper:
// one polyline with a marker per level for each predictor, and Draco cl10's single point.
std::string rdSvg(const RdResult& r) {
  const double width = 760, height = 500;
  const double left = 88, right = 24, top = 58, bottom = 64;
  const double px0 = left, px1 = width - right, py0 = top, py1 = height - bottom;

  // Ranges over everything plotted (RMS must be positive on a log axis).
  double xmax = 0, ymin = kNaN, ymax = kNaN;
  auto include = [&](const RdPoint& p) {
    if (!std::isfinite(p.bpv) || !(p.rms > 0) || !std::isfinite(p.rms)) return;
    xmax = std::max(xmax, p.bpv);
    ymin = std::isfinite(ymin) ? std::min(ymin, p.rms) : p.rms;
    ymax = std::isfinite(ymax) ? std::max(ymax, p.rms) : p.rms;
  };
  for (const RdPoint& p : r.adaptive.points) include(p);
  for (const RdPoint& p : r.midpoint.points) include(p);
  if (r.draco_ok) include(r.draco);
  if (!std::isfinite(ymin)) ymin = ymax = 1e-3;
  const double xstep = niceStep(std::max(xmax, 1e-9) / 8);
  const double xtop = std::max(xstep, std::ceil(xmax * 1.02 / xstep) * xstep);
  int dlo = static_cast<int>(std::floor(std::log10(ymin)));
  int dhi = static_cast<int>(std::ceil(std::log10(ymax)));
  if (dhi <= dlo) dhi = dlo + 1;
  auto X = [&](double bpv) { return px0 + (px1 - px0) * bpv / xtop; };
  auto Y = [&](double rms) {
    return py1 - (py1 - py0) * (std::log10(rms) - dlo) / static_cast<double>(dhi - dlo);
  };

  std::string s;
  s += format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
              "viewBox=\"0 0 %.0f %.0f\" font-family=\"Helvetica, Arial, sans-serif\">\n",
              width, height, width, height);
  s += format("<rect width=\"%.0f\" height=\"%.0f\" fill=\"white\"/>\n", width, height);
  s += format("<text x=\"%.1f\" y=\"24\" font-size=\"17\" text-anchor=\"middle\">", width / 2) +
       xmlEscape(r.name) + format(", %d-bit positions: RMS distance against rate</text>\n", r.bits);
  s += format("<text x=\"%.1f\" y=\"43\" font-size=\"12\" fill=\"#555\" text-anchor=\"middle\">"
              "symmetric surface distance to the original, one marker per level received</text>\n",
              width / 2);

  // Grid and ticks.
  s += "<g stroke=\"#e4e4e4\" stroke-width=\"1\">\n";
  for (int d = dlo; d < dhi; ++d) {
    for (int m = 2; m <= 9; ++m) {
      const double y = Y(m * std::pow(10.0, d));
      s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#f2f2f2\"/>\n",
                  px0, y, px1, y);
    }
  }
  for (int d = dlo; d <= dhi; ++d) {
    const double y = Y(std::pow(10.0, d));
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", px0, y, px1, y);
  }
  for (double x = 0; x <= xtop + xstep * 1e-6; x += xstep) {
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", X(x), py0, X(x), py1);
  }
  s += "</g>\n";
  s += format("<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
              "stroke=\"#333\"/>\n",
              px0, py0, px1 - px0, py1 - py0);
  s += "<g font-size=\"12\" fill=\"#222\">\n";
  for (double x = 0; x <= xtop + xstep * 1e-6; x += xstep) {
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n", X(x),
                py1, X(x), py1 + 5);
    s += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", X(x), py1 + 19,
                std::round(x / xstep) * xstep);
  }
  for (int d = dlo; d <= dhi; ++d) {
    const double y = Y(std::pow(10.0, d));
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n", px0 - 5,
                y, px0, y);
    s += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">10<tspan dy=\"-6\" "
                "font-size=\"9\">%d</tspan></text>\n",
                px0 - 8, y + 4, d);
    if (d < dhi) {
      for (int m = 2; m <= 9; ++m) {
        const double ym = Y(m * std::pow(10.0, d));
        s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n",
                    px0 - 3, ym, px0, ym);
      }
    }
  }
  s += "</g>\n";
  s += format("<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\" text-anchor=\"middle\">bits per input "
              "vertex received (8 &#215; bytes / %llu vertices)</text>\n",
              (px0 + px1) / 2, height - 18, static_cast<unsigned long long>(r.vertices));
  s += format("<text transform=\"translate(22 %.1f) rotate(-90)\" font-size=\"13\" "
              "text-anchor=\"middle\">RMS distance / bounding-box diagonal</text>\n",
              (py0 + py1) / 2);

  // Curves.
  auto tooltip = [&](const char* what, const RdPoint& p) {
    return format("<title>%s level %d: %llu vertices, %llu bytes, %.3f bpv, RMS %s, Hausdorff "
                  "%s</title>",
                  what, p.level, static_cast<unsigned long long>(p.vertices),
                  static_cast<unsigned long long>(p.bytes), p.bpv, distance(p.rms).c_str(),
                  distance(p.hausdorff).c_str());
  };
  struct Style {
    const RdCurve* curve;
    const char* name;
    const char* colour;
    bool square;
  };
  const Style styles[] = {{&r.midpoint, "midpoint-only", "#e07b00", true},
                          {&r.adaptive, "adaptive", "#1f5fae", false}};
  for (const Style& st : styles) {
    std::string points;
    std::string markers;
    for (const RdPoint& p : st.curve->points) {
      if (!std::isfinite(p.bpv) || !(p.rms > 0) || !std::isfinite(p.rms)) continue;
      const double x = X(p.bpv), y = Y(p.rms);
      points += format("%s%.2f,%.2f", points.empty() ? "" : " ", x, y);
      if (st.square) {
        markers += format("<rect x=\"%.2f\" y=\"%.2f\" width=\"7\" height=\"7\">%s</rect>\n",
                          x - 3.5, y - 3.5, tooltip(st.name, p).c_str());
      } else {
        markers += format("<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3.8\">%s</circle>\n", x, y,
                          tooltip(st.name, p).c_str());
      }
    }
    if (points.empty()) continue;
    // (Concatenated: format() is for short strings.)
    s += std::string("<polyline fill=\"none\" stroke=\"") + st.colour +
         "\" stroke-width=\"1.8\" points=\"" + points + "\"/>\n";
    s += std::string("<g fill=\"") + st.colour + "\" stroke=\"white\" stroke-width=\"0.8\">\n" +
         markers + "</g>\n";
  }
  const char* draco_colour = "#c0262d";
  auto diamond = [](double x, double y, double h) {
    return format("M %.2f %.2f L %.2f %.2f L %.2f %.2f L %.2f %.2f Z", x, y - h, x + h, y, x,
                  y + h, x - h, y);
  };
  if (r.draco_ok && r.draco.rms > 0 && std::isfinite(r.draco.rms)) {
    const double x = X(r.draco.bpv), y = Y(r.draco.rms);
    s += format("<path d=\"%s\" fill=\"%s\" stroke=\"white\" stroke-width=\"0.8\"><title>Draco "
                "cl10: %llu bytes, %.3f bpv, RMS %s, Hausdorff %s</title></path>\n",
                diamond(x, y, 6.5).c_str(), draco_colour,
                static_cast<unsigned long long>(r.draco.bytes), r.draco.bpv,
                distance(r.draco.rms).c_str(), distance(r.draco.hausdorff).c_str());
    // Below the marker (the curves come down from the upper left), unless that is off the plot.
    s += format("<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" fill=\"%s\" text-anchor=\"middle\">"
                "Draco cl10</text>\n",
                x, y + 21 <= py1 - 3 ? y + 21 : y - 11, draco_colour);
  }

  // Legend, top right inside the plot.
  const double lx = px1 - 252, ly = py0 + 12;
  s += format("<g font-size=\"12\" fill=\"#222\">\n<rect x=\"%.1f\" y=\"%.1f\" width=\"240\" "
              "height=\"68\" fill=\"white\" fill-opacity=\"0.9\" stroke=\"#bbb\"/>\n",
              lx, ly);
  s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
              "stroke-width=\"1.8\"/><circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.8\" fill=\"%s\"/>"
              "<text x=\"%.1f\" y=\"%.1f\">adaptive prediction (default)</text>\n",
              lx + 10, ly + 16, lx + 34, ly + 16, styles[1].colour, lx + 22, ly + 16,
              styles[1].colour, lx + 42, ly + 20);
  s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
              "stroke-width=\"1.8\"/><rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" "
              "fill=\"%s\"/><text x=\"%.1f\" y=\"%.1f\">midpoint-only prediction</text>\n",
              lx + 10, ly + 34, lx + 34, ly + 34, styles[0].colour, lx + 18.5, ly + 30.5,
              styles[0].colour, lx + 42, ly + 38);
  s += format("<path d=\"%s\" fill=\"%s\"/><text x=\"%.1f\" y=\"%.1f\">Draco cl10 (full mesh)"
              "</text>\n</g>\n",
              diamond(lx + 22, ly + 52, 6).c_str(), draco_colour, lx + 42, ly + 56);
  s += "</svg>\n";
  return s;
}

}  // namespace wmbench
