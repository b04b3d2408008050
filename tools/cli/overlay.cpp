#include "cli/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace ft::cli {

namespace {

const cv::Scalar kLandmarkColor(0, 255, 255), kMeshColor(255, 200, 80), kTextColor(255, 255, 255);

// Head-frame vector to the camera frame with the state's quaternion (w, x, y, z).
cv::Point3f rotate(const float q[4], cv::Point3f v) {
  float w = q[0], x = q[1], y = q[2], z = q[3];
  // v' = v + 2w (u x v) + 2 u x (u x v), u = (x, y, z)
  cv::Point3f u(x, y, z);
  cv::Point3f t = 2.0f * u.cross(v);
  return v + w * t + u.cross(t);
}

bool project(const Intrinsics& k, cv::Point3f p, cv::Point2f& out) {
  if (p.z <= 1.0f) return false;  // behind or at the camera
  out = {k.focal_px * p.x / p.z + k.cx, k.focal_px * p.y / p.z + k.cy};
  return std::isfinite(out.x) && std::isfinite(out.y);
}

void draw_landmarks(cv::Mat& img, const ft_state& s) {
  // iBUG 68 groups: jaw, brows, nose bridge, nostrils, eyes (closed), lips (closed).
  const int groups[][3] = {{0, 16, 0},  {17, 21, 0}, {22, 26, 0}, {27, 30, 0}, {31, 35, 0},
                           {36, 41, 1}, {42, 47, 1}, {48, 59, 1}, {60, 67, 1}};
  for (const auto& g : groups)
    for (int i = g[0]; i < g[1] + g[2]; ++i) {
      int j = (i == g[1]) ? g[0] : i + 1;
      cv::line(img, {cvRound(s.landmarks[i][0]), cvRound(s.landmarks[i][1])},
               {cvRound(s.landmarks[j][0]), cvRound(s.landmarks[j][1])}, kLandmarkColor, 1, cv::LINE_AA);
    }
  for (const auto& p : s.landmarks)
    cv::circle(img, {cvRound(p[0]), cvRound(p[1])}, 2, kLandmarkColor, cv::FILLED, cv::LINE_AA);
}

void draw_mesh(cv::Mat& img, const OverlayMesh& mesh) {
  auto ok = [&](int i) { return i >= 0 && i < static_cast<int>(mesh.vertices.size()); };
  for (const auto& t : mesh.triangles) {
    if (!ok(t[0]) || !ok(t[1]) || !ok(t[2])) continue;
    for (int e = 0; e < 3; ++e)
      cv::line(img, mesh.vertices[static_cast<size_t>(t[e])], mesh.vertices[static_cast<size_t>(t[(e + 1) % 3])],
               kMeshColor, 1, cv::LINE_AA);
  }
}

void draw_axes(cv::Mat& img, const ft_state& s, const Intrinsics& k) {
  cv::Point3f origin(s.translation_mm[0], s.translation_mm[1], s.translation_mm[2]);
  cv::Point2f o;
  if (!project(k, origin, o)) return;
  const float length_mm = 60.0f;
  const cv::Point3f axes[3] = {{length_mm, 0, 0}, {0, length_mm, 0}, {0, 0, length_mm}};
  const cv::Scalar colors[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
  for (int a = 0; a < 3; ++a) {
    cv::Point2f end;
    if (project(k, origin + rotate(s.quaternion, axes[a]), end))
      cv::arrowedLine(img, o, end, colors[a], 2, cv::LINE_AA, 0, 0.15);
  }
}

void draw_au_bars(cv::Mat& img, const ft_state& s) {
  const int x0 = 6, bar_w = 48, row_h = 9;
  int y0 = img.rows - row_h * FT_AU_COUNT - 6;
  for (int i = 0; i < FT_AU_COUNT; ++i) {
    int y = y0 + i * row_h;
    float v = std::clamp(s.au[i], -1.0f, 1.0f), sd = std::min(std::fabs(s.au_std[i]), 1.0f);
    int zero = x0 + bar_w / 2, end = zero + cvRound(v * bar_w / 2);
    cv::rectangle(img, {x0, y + 1}, {x0 + bar_w, y + row_h - 1}, {60, 60, 60}, cv::FILLED);
    cv::rectangle(img, {std::min(zero, end), y + 1}, {std::max(zero, end), y + row_h - 1}, {0, 200, 255}, cv::FILLED);
    int lo = end - cvRound(sd * bar_w / 2), hi = end + cvRound(sd * bar_w / 2);
    cv::line(img, {lo, y + row_h / 2}, {hi, y + row_h / 2}, {255, 255, 255}, 1);
    cv::putText(img, ft_au_name(i), {x0 + bar_w + 4, y + row_h - 2}, cv::FONT_HERSHEY_PLAIN, 0.6, kTextColor, 1,
                cv::LINE_AA);
  }
}

void draw_status(cv::Mat& img, const ft_state& s, const ft_stats& st) {
  const char* what = s.tracking == FT_TRACKING_TRACKING ? "TRACKING"
                     : s.tracking == FT_TRACKING_SEARCHING ? "SEARCHING"
                                                           : "NO FACE MODEL";
  char line1[160], line2[160];
  std::snprintf(line1, sizeof(line1), "#%llu %s conf %.2f%s", static_cast<unsigned long long>(s.frame_index), what,
                s.confidence, s.detected ? " [detect]" : "");
  std::snprintf(line2, sizeof(line2), "latency %.1f ms | det %.1f lm %.1f kf %.1f total %.1f ms",
                static_cast<double>(s.latency_us) / 1000.0, st.detect_ms, st.landmarks_ms, st.kernel_ms, st.total_ms);
  for (int pass = 0; pass < 2; ++pass) {  // dark outline, then the text
    cv::Scalar c = pass == 0 ? cv::Scalar(0, 0, 0) : kTextColor;
    int thick = pass == 0 ? 3 : 1;
    cv::putText(img, line1, {8, 16}, cv::FONT_HERSHEY_PLAIN, 1.0, c, thick, cv::LINE_AA);
    cv::putText(img, line2, {8, 32}, cv::FONT_HERSHEY_PLAIN, 0.9, c, thick, cv::LINE_AA);
    if (s.tracking == FT_TRACKING_TRACKING && s.translation_mm[2] > 0.0f) {
      char line3[160];
      std::snprintf(line3, sizeof(line3), "yaw %+.1f pitch %+.1f roll %+.1f deg  z %.0f mm", s.rotation_deg[0],
                    s.rotation_deg[1], s.rotation_deg[2], s.translation_mm[2]);
      cv::putText(img, line3, {8, 48}, cv::FONT_HERSHEY_PLAIN, 0.9, c, thick, cv::LINE_AA);
    }
  }
}

}  // namespace

Intrinsics intrinsics_for(const ft_config& config, cv::Size image) {
  Intrinsics k;
  k.focal_px = config.focal_length_px > 0.0f ? config.focal_length_px : static_cast<float>(image.width);
  k.cx = config.principal_x > 0.0f ? config.principal_x : 0.5f * static_cast<float>(image.width - 1);
  k.cy = config.principal_y > 0.0f ? config.principal_y : 0.5f * static_cast<float>(image.height - 1);
  return k;
}

void draw_overlay(cv::Mat& bgr, const ft_state& state, const ft_stats& stats, const Intrinsics& camera,
                  const OverlayMesh* mesh) {
  if (state.tracking == FT_TRACKING_TRACKING) {
    if (mesh != nullptr) draw_mesh(bgr, *mesh);
    draw_landmarks(bgr, state);
    if (state.translation_mm[2] > 0.0f) {  // a pose was fitted (not just landmarks)
      draw_axes(bgr, state, camera);
      draw_au_bars(bgr, state);
    }
  }
  draw_status(bgr, state, stats);
}

}  // namespace ft::cli
