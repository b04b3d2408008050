#include "landmarks/turned_photo.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace ft {

namespace {

cv::Point3f centroid(const Points3d& p) {
  cv::Point3f c(0, 0, 0);
  for (const auto& q : p) c += q;
  return c * (1.0f / static_cast<float>(p.size()));
}

// Points turned by angle (radians) in the plane of their axes a and b (0 = x, 1 = y
// down, 2 = z nearer) about their centroid, the third coordinate kept exactly as it
// is (so a turn's y is the photo's own, to the last bit).
Points3d rotated_in_plane(const Points3d& p, int a, int b, float angle) {
  const cv::Vec3f c(centroid(p));
  const float co = std::cos(angle), si = std::sin(angle);
  Points3d out;
  for (size_t i = 0; i < p.size(); ++i) {
    cv::Vec3f q(p[i]);
    const float u = q[a] - c[a], v = q[b] - c[b];
    q[a] = c[a] + co * u - si * v;
    q[b] = c[b] + si * u + co * v;
    out[i] = cv::Point3f(q);
  }
  return out;
}

// Points turned by angle (radians) about the vertical line through their centroid.
Points3d turned(const Points3d& p, float angle) { return rotated_in_plane(p, 0, 2, angle); }

// Points turned by angle (radians) about the horizontal line through their centroid;
// angle > 0 lifts the face: the nearer points (the nose) rise in the image (y down)
// and the chin comes forward.
Points3d nodded(const Points3d& p, float angle) { return rotated_in_plane(p, 1, 2, angle); }

// Barycentric coordinates of p in triangle t; all >= -eps inside (or on an edge).
cv::Vec3f barycentric(const cv::Point2f t[3], const cv::Point2f& p) {
  const cv::Point2f a = t[1] - t[0], b = t[2] - t[0], q = p - t[0];
  const float det = a.x * b.y - a.y * b.x;
  if (std::abs(det) < 1e-9f) return {-1, -1, -1};  // degenerate: never contains a point
  const float u = (q.x * b.y - q.y * b.x) / det, v = (a.x * q.y - a.y * q.x) / det;
  return {1 - u - v, u, v};
}

// How far the nose tip (30) sits sideways from the outer eye corners' midpoint.
float nose_offset(const Points3d& p) { return p[30].x - 0.5f * (p[36].x + p[45].x); }

// The photo warped so that `points` move to `to` (their projections), the triangles
// nearest the camera (largest z of `to`) drawn last.
TurnedPhoto warped_photo(const cv::Mat& photo, const Points3d& points, const Points3d& to,
                         const std::vector<cv::Point2f>& carried) {
  const float w = static_cast<float>(photo.cols - 1), h = static_cast<float>(photo.rows - 1);
  std::vector<cv::Point2f> src, dst;
  std::vector<float> depth;
  float far = points[0].z;
  for (const auto& q : points) far = std::min(far, q.z);
  for (size_t i = 0; i < points.size(); ++i) {
    src.emplace_back(points[i].x, points[i].y);
    dst.emplace_back(to[i].x, to[i].y);
    depth.push_back(to[i].z);
  }
  for (const cv::Point2f a : {cv::Point2f(0, 0), cv::Point2f(w / 2, 0), cv::Point2f(w, 0), cv::Point2f(w, h / 2),
                              cv::Point2f(w, h), cv::Point2f(w / 2, h), cv::Point2f(0, h), cv::Point2f(0, h / 2)}) {
    src.push_back(a);  // the border stays where it is, behind the face
    dst.push_back(a);
    depth.push_back(far - 1000.0f);
  }
  cv::Subdiv2D subdiv(cv::Rect(0, 0, photo.cols, photo.rows));
  for (const cv::Point2f& p : src) subdiv.insert(p);
  std::vector<cv::Vec6f> tris;
  subdiv.getTriangleList(tris);
  // Each triangle as three point indices (the first point inserted at a vertex).
  auto index_of = [&](float x, float y) {
    for (size_t i = 0; i < src.size(); ++i)
      if (src[i].x == x && src[i].y == y) return static_cast<int>(i);
    return -1;
  };
  std::vector<std::array<int, 3>> faces;
  for (const cv::Vec6f& t : tris) {
    const std::array<int, 3> f{index_of(t[0], t[1]), index_of(t[2], t[3]), index_of(t[4], t[5])};
    if (f[0] >= 0 && f[1] >= 0 && f[2] >= 0) faces.push_back(f);
  }
  std::sort(faces.begin(), faces.end(), [&](const auto& a, const auto& b) {
    return depth[a[0]] + depth[a[1]] + depth[a[2]] < depth[b[0]] + depth[b[1]] + depth[b[2]];
  });
  TurnedPhoto out;
  out.image = photo.clone();
  for (const auto& f : faces) {
    const cv::Point2f s3[3] = {src[f[0]], src[f[1]], src[f[2]]};
    cv::Point2f d3[3] = {dst[f[0]], dst[f[1]], dst[f[2]]};
    const cv::Rect box = cv::boundingRect(std::vector<cv::Point2f>(d3, d3 + 3)) & cv::Rect(0, 0, photo.cols, photo.rows);
    if (box.area() == 0) continue;
    for (cv::Point2f& d : d3) d -= cv::Point2f(static_cast<float>(box.x), static_cast<float>(box.y));
    cv::Mat patch, mask = cv::Mat::zeros(box.size(), CV_8UC1);
    cv::warpAffine(photo, patch, cv::getAffineTransform(s3, d3), box.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    std::vector<cv::Point> poly;
    for (const cv::Point2f& d : d3) poly.emplace_back(cvRound(d.x), cvRound(d.y));
    cv::fillConvexPoly(mask, poly, cv::Scalar(255));
    patch.copyTo(out.image(box), mask);
  }
  for (size_t i = 0; i < points.size(); ++i) out.points[i] = dst[i];
  // Each carried point moves with the source triangle that holds it (the triangulation
  // covers the frame, so one does; the most inside one wins on a shared edge).
  for (const cv::Point2f& p : carried) {
    cv::Point2f moved = p;
    float best = -1e9f;
    for (const auto& f : faces) {
      const cv::Point2f s3[3] = {src[f[0]], src[f[1]], src[f[2]]};
      const cv::Vec3f b = barycentric(s3, p);
      const float inside = std::min({b[0], b[1], b[2]});
      if (inside > best) {
        best = inside;
        moved = b[0] * dst[f[0]] + b[1] * dst[f[1]] + b[2] * dst[f[2]];
      }
    }
    out.carried.push_back(moved);
  }
  return out;
}

}  // namespace

TurnedPhoto turned_photo(const cv::Mat& photo, const Points3d& points, float delta_deg,
                         const std::vector<cv::Point2f>& carried) {
  // The sense that moves the nose further out is "further from frontal".
  const float probe = 10.0f * static_cast<float>(CV_PI) / 180.0f;
  const float sense = std::abs(nose_offset(turned(points, probe))) > std::abs(nose_offset(points)) ? 1.0f : -1.0f;
  return warped_photo(photo, points, turned(points, sense * delta_deg * static_cast<float>(CV_PI) / 180.0f), carried);
}

TurnedPhoto nodded_photo(const cv::Mat& photo, const Points3d& points, float delta_deg,
                         const std::vector<cv::Point2f>& carried) {
  return warped_photo(photo, points, nodded(points, delta_deg * static_cast<float>(CV_PI) / 180.0f), carried);
}

std::vector<float> turn_schedule(int out, int back) {
  std::vector<float> t;
  for (int d = 0; d <= out; ++d) t.push_back(static_cast<float>(d));
  for (int k = 0; k < kTurnHeldFrames; ++k) t.push_back(static_cast<float>(out));
  for (int d = out - 1; d >= -back; --d) t.push_back(static_cast<float>(d));
  for (int d = -back + 1; d <= 0; ++d) t.push_back(static_cast<float>(d));
  return t;
}

}  // namespace ft
