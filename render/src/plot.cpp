#include "plot.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "atomic_file.h"

namespace lw::render {

const std::vector<Rgb>& palette() {
  static const std::vector<Rgb> p{{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167},
                                  {230, 159, 0}, {86, 180, 233}, {240, 228, 66}, {0, 0, 0}};
  return p;
}

Figure::Figure(int width, int height, std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)), width_(width), height_(height) {}

void Figure::setXRange(double lo, double hi) { x_lo_ = lo, x_hi_ = hi, x_set_ = true; }
void Figure::setYRange(double lo, double hi) { y_lo_ = lo, y_hi_ = hi, y_set_ = true; }
void Figure::setLogY(bool log_y) { log_y_ = log_y; }
void Figure::setCategories(std::vector<std::string> names) {
  categories_ = std::move(names);
  setXRange(-0.6, double(categories_.size()) - 0.4);
}

void Figure::scatter(const std::vector<double>& x, const std::vector<double>& y, Rgb c, double r, const std::string& label,
                     double alpha) {
  series_.push_back({Series::Kind::Scatter, x, y, c, r, label, alpha});
}
void Figure::line(const std::vector<double>& x, const std::vector<double>& y, Rgb c, double w, const std::string& label,
                  bool markers) {
  Series s{Series::Kind::Line, x, y, c, w, label};
  s.flag = markers;
  series_.push_back(std::move(s));
}
void Figure::horizontalLine(double y, Rgb c, const std::string& label, bool dashed) {
  Series s{Series::Kind::HLine, {}, {y}, c, 2, label};
  s.flag = dashed;
  series_.push_back(std::move(s));
}
void Figure::annotate(double x, double y, const std::string& text, Rgb c) { texts_.push_back({x, y, text, c}); }

void Figure::stripBox(int category, const std::vector<double>& values, Rgb c, const std::string& label, unsigned seed) {
  if (values.empty()) return;
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  auto quantile = [&](double q) {
    const double pos = q * double(sorted.size() - 1);
    const std::size_t i = std::size_t(pos);
    const double f = pos - double(i);
    return i + 1 < sorted.size() ? sorted[i] * (1 - f) + sorted[i + 1] * f : sorted[i];
  };
  std::mt19937 rng(seed + unsigned(category));
  std::uniform_real_distribution<double> jitter(-0.28, 0.28);
  Series pts{Series::Kind::Scatter, {}, values, c, 2.5, label, 0.35};
  for (std::size_t i = 0; i < values.size(); ++i) pts.x.push_back(category + jitter(rng));
  series_.push_back(std::move(pts));
  Series box{Series::Kind::Box, {double(category)}, {}, c, 0.36, ""};
  box.box = {sorted.front(), quantile(0.25), quantile(0.5), quantile(0.75), sorted.back()};
  series_.push_back(std::move(box));
}

namespace {
cv::Scalar bgr(const Rgb& c) { return cv::Scalar(c[2], c[1], c[0]); }

// "Nice" tick positions covering [lo, hi].
std::vector<double> niceTicks(double lo, double hi, int target) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step) ticks.push_back(std::abs(t) < 1e-12 * span ? 0.0 : t);
  return ticks;
}

std::string formatTick(double v) {
  char buf[32];
  if (v != 0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3)) std::snprintf(buf, sizeof buf, "%.0e", v);
  else std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void putTextCentred(cv::Mat& img, const std::string& text, cv::Point centre, double scale, int thickness, cv::Scalar colour) {
  int base = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &base);
  cv::putText(img, text, {centre.x - size.width / 2, centre.y + size.height / 2}, cv::FONT_HERSHEY_SIMPLEX, scale, colour,
              thickness, cv::LINE_AA);
}
}  // namespace

namespace {
void writePngAtomically(const cv::Mat& img, const std::string& path) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png)) throw std::runtime_error("cannot encode PNG for '" + path + "'");
  writeFileAtomically(path, [&](std::ostream& out) { out.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size())); });
}
}  // namespace

void Figure::save(const std::string& path) const {
  const std::vector<unsigned char> pixels = renderBgr();
  writePngAtomically(cv::Mat(height_, width_, CV_8UC3, const_cast<unsigned char*>(pixels.data())), path);
}

void saveSideBySide(const std::vector<const Figure*>& figures, const std::string& path) {
  std::vector<cv::Mat> panels;
  std::vector<std::vector<unsigned char>> pixels;
  int height = 0;
  for (const Figure* f : figures) height = std::max(height, f->height());
  for (const Figure* f : figures) {
    pixels.push_back(f->renderBgr());
    cv::Mat panel(height, f->width(), CV_8UC3, cv::Scalar(255, 255, 255));
    cv::Mat(f->height(), f->width(), CV_8UC3, pixels.back().data()).copyTo(panel(cv::Rect(0, 0, f->width(), f->height())));
    panels.push_back(panel);
  }
  cv::Mat row;
  cv::hconcat(panels, row);
  writePngAtomically(row, path);
}

namespace {

// The y axis label, turned a quarter, centred on the plot area left of it.
void drawYLabel(cv::Mat& img, const std::string& text, const cv::Rect& area, int left) {
  int base = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.65, 1, &base);
  cv::Mat label(size.height + 12, size.width + 8, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(label, text, {4, size.height + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.65, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y0 = std::max(0, area.y + area.height / 2 - rotated.rows / 2);
  if (y0 + rotated.rows <= img.rows && rotated.cols + 8 <= left) rotated.copyTo(img(cv::Rect(8, y0, rotated.cols, rotated.rows)));
}

struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  bool dot = false;  // a scatter's dot, else a line
};

// The legend, top right inside the plot area.
void drawLegend(cv::Mat& img, const std::vector<LegendEntry>& entries, const cv::Rect& area) {
  if (entries.empty()) return;
  int w = 0;
  for (const LegendEntry& e : entries) {
    int base = 0;
    w = std::max(w, cv::getTextSize(e.label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &base).width);
  }
  const int h = 24 * int(entries.size()) + 10, x0 = area.x + area.width - w - 60, y0 = area.y + 10;
  cv::rectangle(img, {x0, y0, w + 50, h}, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, {x0, y0, w + 50, h}, cv::Scalar(90, 90, 90), 1);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int y = y0 + 20 + 24 * int(i);
    if (entries[i].dot) cv::circle(img, {x0 + 18, y - 4}, 5, entries[i].colour, cv::FILLED, cv::LINE_AA);
    else cv::line(img, {x0 + 6, y - 4}, {x0 + 30, y - 4}, entries[i].colour, 2, cv::LINE_AA);
    cv::putText(img, entries[i].label, {x0 + 38, y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
}

}  // namespace

void Figure::dataRanges(double& xlo, double& xhi, double& ylo, double& yhi) const {
  if (!x_set_ || !y_set_) {
    double axlo = 1e300, axhi = -1e300, aylo = 1e300, ayhi = -1e300;
    for (const auto& s : series_) {
      for (double v : s.x) axlo = std::min(axlo, v), axhi = std::max(axhi, v);
      for (double v : s.y)
        if (!log_y_ || v > 0) aylo = std::min(aylo, v), ayhi = std::max(ayhi, v);
      if (s.kind == Series::Kind::Box) aylo = std::min(aylo, s.box[0]), ayhi = std::max(ayhi, s.box[4]);
    }
    if (!x_set_ && axlo < axhi) {
      const double pad = 0.04 * (axhi - axlo);
      xlo = axlo - pad, xhi = axhi + pad;
    }
    if (!y_set_ && aylo <= ayhi) {
      if (log_y_) {
        ylo = std::pow(10.0, std::floor(std::log10(aylo))), yhi = std::pow(10.0, std::ceil(std::log10(ayhi)));
      } else {
        const double pad = 0.06 * std::max(ayhi - aylo, 1e-9);
        ylo = aylo - pad, yhi = ayhi + pad;
      }
    }
  }
}

std::vector<unsigned char> Figure::renderBgr() const {
  cv::Mat img(height_, width_, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 110, right = 40, top = 70, bottom = 90;
  const cv::Rect area(left, top, width_ - left - right, height_ - top - bottom);
  double xlo = x_lo_, xhi = x_hi_, ylo = y_lo_, yhi = y_hi_;
  dataRanges(xlo, xhi, ylo, yhi);
  auto ty = [&](double v) { return log_y_ ? std::log10(std::max(v, 1e-300)) : v; };
  const double tylo = ty(ylo), tyhi = ty(yhi);
  auto px = [&](double x, double y) {
    return cv::Point2d(area.x + (x - xlo) / (xhi - xlo) * area.width, area.y + area.height - (ty(y) - tylo) / (tyhi - tylo) * area.height);
  };
  const cv::Scalar black(0, 0, 0), grey(225, 225, 225);
  // Grid and ticks.
  std::vector<double> yticks;
  if (log_y_) {
    for (double e = std::ceil(tylo); e <= tyhi + 1e-9; e += 1) yticks.push_back(std::pow(10.0, e));
  } else {
    yticks = niceTicks(ylo, yhi, 6);
  }
  for (double t : yticks) {
    const int y = int(std::lround(px(xlo, t).y));
    cv::line(img, {area.x, y}, {area.x + area.width, y}, grey, 1, cv::LINE_AA);
    cv::line(img, {area.x - 6, y}, {area.x, y}, black, 1, cv::LINE_AA);
    int base = 0;
    const std::string label = formatTick(t);
    const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &base);
    cv::putText(img, label, {area.x - 10 - size.width, y + size.height / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  }
  if (!categories_.empty()) {
    for (std::size_t c = 0; c < categories_.size(); ++c) {
      const int x = int(std::lround(px(double(c), ylo).x));
      cv::line(img, {x, area.y + area.height}, {x, area.y + area.height + 6}, black, 1, cv::LINE_AA);
      putTextCentred(img, categories_[c], {x, area.y + area.height + 22}, 0.6, 1, black);
    }
  } else {
    for (double t : niceTicks(xlo, xhi, 8)) {
      const int x = int(std::lround(px(t, ylo).x));
      cv::line(img, {x, area.y}, {x, area.y + area.height}, grey, 1, cv::LINE_AA);
      cv::line(img, {x, area.y + area.height}, {x, area.y + area.height + 6}, black, 1, cv::LINE_AA);
      putTextCentred(img, formatTick(t), {x, area.y + area.height + 20}, 0.5, 1, black);
    }
  }
  // Series, clipped to the plot area.
  cv::Mat plot = img(area);
  const cv::Point2d origin(area.x, area.y);
  for (const auto& s : series_) {
    const cv::Scalar c = bgr(s.colour);
    switch (s.kind) {
      case Series::Kind::Scatter: {
        cv::Mat layer = plot.clone();
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
          if (log_y_ && s.y[i] <= 0) continue;
          cv::circle(layer, px(s.x[i], s.y[i]) - origin, int(std::ceil(s.size)), c, cv::FILLED, cv::LINE_AA);
        }
        cv::addWeighted(layer, s.alpha, plot, 1 - s.alpha, 0, plot);
        break;
      }
      case Series::Kind::Line: {
        std::vector<cv::Point> pts;
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) pts.push_back(px(s.x[i], s.y[i]) - origin);
        cv::polylines(plot, pts, false, c, int(std::lround(s.size)), cv::LINE_AA);
        if (s.flag)
          for (const auto& p : pts) cv::circle(plot, p, int(s.size) + 3, c, cv::FILLED, cv::LINE_AA);
        break;
      }
      case Series::Kind::HLine: {
        const int y = int(std::lround(px(xlo, s.y[0]).y - origin.y));
        for (int x = 0; x < area.width; x += s.flag ? 16 : area.width)
          cv::line(plot, {x, y}, {std::min(area.width, x + (s.flag ? 10 : area.width)), y}, c, 2, cv::LINE_AA);
        break;
      }
      case Series::Kind::Box: {
        const double cx = s.x[0], hw = s.size;
        const cv::Point2d a = px(cx - hw, s.box[3]) - origin, b = px(cx + hw, s.box[1]) - origin;
        cv::rectangle(plot, a, b, c, 2, cv::LINE_AA);
        cv::line(plot, px(cx - hw, s.box[2]) - origin, px(cx + hw, s.box[2]) - origin, c, 3, cv::LINE_AA);
        cv::line(plot, px(cx, s.box[3]) - origin, px(cx, s.box[4]) - origin, c, 1, cv::LINE_AA);
        cv::line(plot, px(cx, s.box[1]) - origin, px(cx, s.box[0]) - origin, c, 1, cv::LINE_AA);
        break;
      }
    }
  }
  for (const auto& t : texts_)
    cv::putText(img, t.text, px(t.x, t.y), cv::FONT_HERSHEY_SIMPLEX, 0.5, bgr(t.colour), 1, cv::LINE_AA);
  cv::rectangle(img, area, black, 1);
  // Labels and title.
  putTextCentred(img, title_, {width_ / 2, 32}, 0.8, 2, black);
  putTextCentred(img, x_label_, {area.x + area.width / 2, height_ - 28}, 0.65, 1, black);
  drawYLabel(img, y_label_, area, left);
  std::vector<LegendEntry> legend;
  for (const auto& s : series_)
    if (!s.label.empty()) legend.push_back({s.label, bgr(s.colour), s.kind == Series::Kind::Scatter});
  drawLegend(img, legend, area);
  return std::vector<unsigned char>(img.data, img.data + img.total() * img.elemSize());
}

}  // namespace lw::render
