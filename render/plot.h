// Paper-style 2D figures drawn with OpenCV and saved as PNG: axes with ticks and units, a
// title, a legend, scatter/line/strip-box series, linear or log y. Used for the experiment
// figures (Figs. 3-6); knows nothing of what the numbers mean.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace lw::render {

using Rgb = std::array<unsigned char, 3>;
// A colour-blind-safe palette (Okabe-Ito) for series and categories.
const std::vector<Rgb>& palette();

class Figure {
 public:
  Figure(int width, int height, std::string title, std::string x_label, std::string y_label);
  void setXRange(double lo, double hi);
  void setYRange(double lo, double hi);
  void setLogY(bool log_y);
  void setCategories(std::vector<std::string> names);  // x positions 0..n-1 labelled by name
  void scatter(const std::vector<double>& x, const std::vector<double>& y, Rgb colour, double radius_px,
               const std::string& label = "", double alpha = 1.0);
  void line(const std::vector<double>& x, const std::vector<double>& y, Rgb colour, double width_px,
            const std::string& label = "", bool markers = false);
  void horizontalLine(double y, Rgb colour, const std::string& label, bool dashed = true);
  // Points of one category jittered around x = category, with its box (quartiles, median).
  void stripBox(int category, const std::vector<double>& values, Rgb colour, const std::string& label, unsigned seed = 1);
  void annotate(double x, double y, const std::string& text, Rgb colour);
  // Renders and writes the PNG atomically; throws std::runtime_error on failure.
  void save(const std::string& path) const;
  int width() const { return width_; }
  int height() const { return height_; }
  // The picture as rows of BGR bytes (height x width x 3).
  std::vector<unsigned char> renderBgr() const;

 private:
  // The axes' ranges where setXRange / setYRange left them open: the data's, padded (decades on a log axis).
  void dataRanges(double& xlo, double& xhi, double& ylo, double& yhi) const;
  struct Series {
    enum class Kind { Scatter, Line, HLine, Box } kind;
    std::vector<double> x, y;
    Rgb colour;
    double size;
    std::string label;
    double alpha = 1.0;
    bool flag = false;            // markers for lines, dashed for horizontal lines
    std::array<double, 5> box{};  // min, q1, median, q3, max
  };
  struct Text {
    double x, y;
    std::string text;
    Rgb colour;
  };
  std::string title_, x_label_, y_label_;
  int width_, height_;
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = 0, y_hi_ = 1;
  bool x_set_ = false, y_set_ = false, log_y_ = false;
  std::vector<std::string> categories_;
  std::vector<Series> series_;
  std::vector<Text> texts_;
};

// Several figures in one PNG, left to right (top-aligned), written atomically.
void saveSideBySide(const std::vector<const Figure*>& figures, const std::string& path);

}  // namespace lw::render
