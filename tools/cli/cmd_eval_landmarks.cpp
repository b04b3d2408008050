// `facetrack eval-landmarks`: NME statistics of predicted .pts against ground truth.
#include <algorithm>
#include <array>
#include <cstdio>
#include <iterator>
#include <filesystem>
#include <limits>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli/command.h"
#include "common/error.h"
#include "landmarks/pts_io.h"

namespace {

constexpr const char* kUsage =
    "usage: facetrack eval-landmarks --pred DIR --gt DIR [--plot ced.png] [--threshold 0.08]\n"
    "                                [--norm outer|pupils]\n"
    "  NME = mean point error / inter-ocular distance: outer eye corners (points 37 and 46,\n"
    "  the 300-W convention; default) or the eyes' centres (--norm pupils, the mean of each\n"
    "  eye's 6 points, the inter-pupil convention of older papers). Also the mean NME of\n"
    "  each region of the markup (jaw, brows, nose, eyes, mouth).\n"
    "  Every NAME.pts in --gt counts; a missing or unreadable prediction is a miss, which\n"
    "  counts as a failure in the failure rate and the AUC.\n";

namespace fs = std::filesystem;

// The regions of the 68-point markup, as 0-based point ranges [first, last].
struct Region {
  const char* name;
  int first, last;
};
constexpr Region kRegions[] = {{"jaw", 0, 16}, {"brows", 17, 26}, {"nose", 27, 35}, {"eyes", 36, 47}, {"mouth", 48, 67}};

cv::Point2f eye_centre(const ft::Shape& s, int first) {
  cv::Point2f c(0, 0);
  for (int i = first; i < first + 6; ++i) c += s[i];
  return c * (1.0f / 6.0f);
}

// Each point's error over the normalising distance of the ground truth.
std::array<double, ft::kShapePoints> point_errors(const ft::Shape& predicted, const ft::Shape& truth, bool pupils) {
  const double norm = pupils ? cv::norm(eye_centre(truth, 36) - eye_centre(truth, 42)) : ft::inter_ocular(truth);
  std::array<double, ft::kShapePoints> e{};
  for (int i = 0; i < ft::kShapePoints; ++i) e[static_cast<size_t>(i)] = cv::norm(predicted[i] - truth[i]) / std::max(norm, 1e-6);
  return e;
}

// Area under the cumulative error distribution up to `limit`, normalised to 1.
double auc(const std::vector<double>& errors_with_misses, double limit) {
  const int steps = 1000;
  double area = 0;
  for (int k = 0; k < steps; ++k) {
    double e = limit * (k + 0.5) / steps;
    auto below = std::count_if(errors_with_misses.begin(), errors_with_misses.end(), [e](double v) { return v <= e; });
    area += static_cast<double>(below) / static_cast<double>(errors_with_misses.size());
  }
  return area / steps;
}

void plot_ced(const std::vector<double>& errors, double limit, const std::string& path) {
  const int w = 640, h = 480, left = 60, bottom = 50, top = 20, right = 20;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto to_px = [&](double e, double frac) {
    return cv::Point(left + static_cast<int>((w - left - right) * e / limit),
                     h - bottom - static_cast<int>((h - top - bottom) * frac));
  };
  cv::rectangle(img, to_px(0, 0), to_px(limit, 1), cv::Scalar(0, 0, 0), 1);
  for (int k = 0; k <= 4; ++k) {
    double e = limit * k / 4, f = k / 4.0;
    cv::putText(img, cv::format("%.2f", e), to_px(e, 0) + cv::Point(-14, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0));
    cv::putText(img, cv::format("%.2f", f), to_px(0, f) + cv::Point(-45, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "NME (inter-ocular)", cv::Point(w / 2 - 70, h - 10), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0));
  cv::putText(img, "fraction of faces", cv::Point(5, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  std::vector<cv::Point> curve;
  for (int k = 0; k <= 400; ++k) {
    double e = limit * k / 400;
    auto below = std::count_if(errors.begin(), errors.end(), [e](double v) { return v <= e; });
    curve.push_back(to_px(e, static_cast<double>(below) / static_cast<double>(errors.size())));
  }
  cv::polylines(img, curve, false, cv::Scalar(200, 60, 0), 2, cv::LINE_AA);
  if (!cv::imwrite(path, img)) throw ft::Error(ft::Status::kIo, ft::format("%s: cannot write the plot", path.c_str()));
}

int run_eval(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--pred", "--gt", "--plot", "--threshold", "--norm"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.has("--pred") || !args.has("--gt")) throw ft::cli::UsageError(std::string("--pred and --gt are required\n") + kUsage);
  const double limit = args.get_double("--threshold", 0.08);
  const std::string norm = args.get("--norm", "outer");
  if (norm != "outer" && norm != "pupils") throw ft::cli::UsageError("--norm takes outer or pupils");
  const bool pupils = norm == "pupils";
  const std::string gt_dir = args.get("--gt"), pred_dir = args.get("--pred");
  for (const auto& d : {gt_dir, pred_dir}) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) throw ft::Error(ft::Status::kNotFound, ft::format("%s: not a directory", d.c_str()));
  }
  std::vector<fs::path> gts;
  for (const auto& e : fs::directory_iterator(gt_dir))
    if (e.is_regular_file() && e.path().extension() == ".pts") gts.push_back(e.path());
  std::sort(gts.begin(), gts.end());
  if (gts.empty()) throw ft::Error(ft::Status::kNotFound, ft::format("%s: no .pts files", gt_dir.c_str()));
  std::vector<double> predicted, all;
  std::array<double, std::size(kRegions)> region_sums{};
  int misses = 0;
  for (const auto& g : gts) {
    ft::Shape truth = ft::read_pts(g.string());  // a bad ground-truth file is an error, not a miss
    fs::path p = fs::path(pred_dir) / g.filename();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      ++misses;
      all.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    try {
      const auto errors = point_errors(ft::read_pts(p.string()), truth, pupils);
      double e = 0;
      for (double v : errors) e += v;
      e /= ft::kShapePoints;
      for (size_t r = 0; r < std::size(kRegions); ++r) {
        double sum = 0;
        for (int i = kRegions[r].first; i <= kRegions[r].last; ++i) sum += errors[static_cast<size_t>(i)];
        region_sums[r] += sum / (kRegions[r].last - kRegions[r].first + 1);
      }
      predicted.push_back(e);
      all.push_back(e);
    } catch (const ft::Error& err) {
      std::fprintf(stderr, "%s (counted as a miss)\n", err.what());
      ++misses;
      all.push_back(std::numeric_limits<double>::infinity());
    }
  }
  std::printf("faces %zu  predicted %zu  missed %d\n", gts.size(), predicted.size(), misses);
  if (!predicted.empty()) {
    std::vector<double> sorted = predicted;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (double e : predicted) mean += e;
    mean /= static_cast<double>(predicted.size());
    size_t n = sorted.size();
    double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    std::printf("mean NME %.2f%%  median NME %.2f%%  (over predicted faces)\n", 100 * mean, 100 * median);
    std::printf("by region, mean NME:");
    for (size_t r = 0; r < std::size(kRegions); ++r)
      std::printf("  %s %.2f%%", kRegions[r].name, 100 * region_sums[r] / static_cast<double>(predicted.size()));
    std::printf("\n");
  }
  if (pupils) std::printf("normalised by the distance of the eyes' centres (--norm pupils)\n");
  auto failures = std::count_if(all.begin(), all.end(), [limit](double v) { return v > limit; });
  std::printf("failure rate @%.2f %.2f%%  AUC@%.2f %.4f  (over all faces; a miss is a failure)\n", limit,
              100.0 * static_cast<double>(failures) / static_cast<double>(all.size()), limit, auc(all, limit));
  if (args.has("--plot")) {
    plot_ced(all, limit, args.get("--plot"));
    std::printf("CED curve: %s\n", args.get("--plot").c_str());
  }
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("eval-landmarks", "NME, failure rate, AUC and CED of predicted .pts vs ground truth", run_eval);
