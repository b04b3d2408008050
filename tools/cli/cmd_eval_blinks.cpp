// `facetrack eval-blinks DIR`: the eye closures and blink events against the
// per-frame labels of the ZJU eye-blink clips (../shared/data/README.md):
// per-frame AUC and its best lag, frame precision / recall and blink-event
// precision / recall / F1 at a threshold, per variant; --folds chooses the
// threshold on the other subjects and scores each fold's held-out subjects.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/utility.hpp>
#include <opencv2/videoio.hpp>

#include "cli/capi_check.h"
#include "cli/command.h"
#include "cli/frame_source.h"
#include "common/error.h"
#include "facetrack.h"
#include "common/model_locator.h"
#include "face3d/candide_model.h"
#include "face3d/face_basis.h"
#include "kernel/eye_closure.h"
#include "kernel/projection.h"

namespace {

using ft::cli::check_call;

constexpr const char* kUsage =
    "usage: facetrack eval-blinks DIR [--threshold T] [--folds K] [--score closure|ratio] [--views 1|2]\n"
    "                                 [--landmark-model M] [--frames-csv OUT] [--time-meter]\n"
    "  DIR holds ZJU-format clips: CLIP.avi, CLIP.frames.csv (tag frame -> decoded frame) and\n"
    "  CLIP.labels.csv (per tag frame: blink_id, left/right_closed, left/right_visible; the set's\n"
    "  'left' is the eye on the image left, the subject's right). CLIP = SSSSSSG_VVV (subject,\n"
    "  variant). A fresh tracker per clip gets the frames in tag order at 30 fps.\n"
    "  Scores per eye: --score closure (default) = au[FT_AU_LEFT/RIGHT_EYE_CLOSED]; ratio = 1 - the\n"
    "  eye aspect ratio of the published landmarks (a reference, no neutral).\n"
    "  Frame AUC: positives = the eye labelled closed, negatives = frames outside any blink (eye\n"
    "  visible); best lag = the offset L in -3..3 (score of frame t+L against the label of t) with\n"
    "  the highest AUC. Frame precision / recall at --threshold (default FT_EYE_CLOSED_AT).\n"
    "  Events: runs of frames in which either eye's score >= T, matched one-to-one (in time order)\n"
    "  to labelled blinks (runs of one blink_id, widened by 1 frame each side) they overlap.\n"
    "  --folds K: subjects split into K consecutive groups; for each, T is chosen on the others\n"
    "  (0.30..0.90 by 0.05, highest event F1, ties to the higher T) and the events are counted on\n"
    "  the held-out group at that T.\n"
    "  --frames-csv writes one row per frame and eye; --time-meter times the eye closure meter\n"
    "  on the clips' landmarks (microseconds per frame, both eyes).\n";

namespace fs = std::filesystem;
constexpr int kMaxLag = 3;
constexpr int64_t kFrameUs = 33333;

struct Frame {
  int tag = 0;
  int blink_id = -1;
  bool tracked = false;
  // Index 0 = the subject's left eye (the set's "right"), 1 = the subject's right.
  std::array<bool, 2> closed{}, visible{};
  std::array<double, 2> score{}, score_std{};
  std::array<bool, 2> state_closed{};
  std::array<std::array<float, 2>, 68> landmarks{};
};

struct Clip {
  std::string name, variant;
  int subject = 0;
  std::vector<Frame> frames;
};

std::vector<std::vector<std::string>> read_csv(const fs::path& path, std::vector<std::string>& header) {
  std::ifstream in(path);
  if (!in) throw ft::Error(ft::Status::kIo, "cannot read " + path.string());
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (first) header = cells;
    else rows.push_back(cells);
    first = false;
  }
  return rows;
}

int column(const std::vector<std::string>& header, const std::string& name, const fs::path& path) {
  auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw ft::Error(ft::Status::kIo, path.string() + " has no column '" + name + "'");
  return static_cast<int>(it - header.begin());
}

int to_int(const std::string& s, const fs::path& path) {
  try {
    return std::stoi(s);
  } catch (const std::exception&) {
    throw ft::Error(ft::Status::kIo, path.string() + ": '" + s + "' is not an integer");
  }
}

std::vector<cv::Mat> decode_all(const fs::path& avi) {
  cv::VideoCapture cap(avi.string());
  if (!cap.isOpened()) throw ft::Error(ft::Status::kIo, "cannot decode " + avi.string());
  std::vector<cv::Mat> frames;
  cv::Mat f;
  while (cap.read(f)) frames.push_back(f.clone());
  if (frames.empty()) throw ft::Error(ft::Status::kIo, avi.string() + " has no frames");
  return frames;
}


double eye_ratio_score(const ft_state& s, int eye) {
  // 1 - the eye aspect ratio of the published landmarks (eye 0 = 42-47).
  const int c0 = eye == 0 ? 42 : 36;
  auto d = [&](int a, int b) { return std::hypot(s.landmarks[a][0] - s.landmarks[b][0], s.landmarks[a][1] - s.landmarks[b][1]); };
  const double width = d(c0, c0 + 3);
  if (width <= 0) return 0;
  return 1.0 - 0.5 * (d(c0 + 1, c0 + 5) + d(c0 + 2, c0 + 4)) / width;
}

Clip load_and_track(const fs::path& labels_path, const ft_config& config, bool ratio_score) {
  Clip clip;
  const std::string stem = labels_path.filename().string().substr(0, labels_path.filename().string().size() - 11);
  clip.name = stem;
  const size_t us = stem.find('_');
  if (us == std::string::npos || us < 6) throw ft::Error(ft::Status::kIo, "clip name '" + stem + "' is not SSSSSSG_VVV");
  clip.subject = to_int(stem.substr(0, 6), labels_path);
  clip.variant = stem.substr(us + 1);
  const fs::path dir = labels_path.parent_path();
  std::vector<std::string> fh, lh;
  const fs::path frames_path = dir / (stem + ".frames.csv");
  std::map<int, int> decoded_of_tag;
  for (const auto& r : read_csv(frames_path, fh))
    decoded_of_tag[to_int(r.at(static_cast<size_t>(column(fh, "tag_frame", frames_path))), frames_path)] =
        to_int(r.at(static_cast<size_t>(column(fh, "decoded_index", frames_path))), frames_path);
  const std::vector<cv::Mat> video = decode_all(dir / (stem + ".avi"));
  const auto rows = read_csv(labels_path, lh);
  const int c_frame = column(lh, "frame", labels_path), c_blink = column(lh, "blink_id", labels_path);
  // The set's left = the image's left = the subject's right: our eye 1.
  const int c_closed[2] = {column(lh, "right_closed", labels_path), column(lh, "left_closed", labels_path)};
  const int c_visible[2] = {column(lh, "right_visible", labels_path), column(lh, "left_visible", labels_path)};

  ft_tracker* tracker = nullptr;
  check_call(ft_create(&config, &tracker), nullptr, "creating the tracker");
  std::unique_ptr<ft_tracker, void (*)(ft_tracker*)> guard(tracker, ft_destroy);
  for (const auto& r : rows) {
    Frame f;
    f.tag = to_int(r.at(static_cast<size_t>(c_frame)), labels_path);
    f.blink_id = to_int(r.at(static_cast<size_t>(c_blink)), labels_path);
    for (int e = 0; e < 2; ++e) {
      f.closed[e] = to_int(r.at(static_cast<size_t>(c_closed[e])), labels_path) == 1;
      f.visible[e] = to_int(r.at(static_cast<size_t>(c_visible[e])), labels_path) == 1;
    }
    auto it = decoded_of_tag.find(f.tag);
    if (it == decoded_of_tag.end() || it->second < 0 || it->second >= static_cast<int>(video.size()))
      throw ft::Error(ft::Status::kIo, clip.name + ": tag frame " + std::to_string(f.tag) + " has no decoded frame");
    const cv::Mat& bgr = video[static_cast<size_t>(it->second)];
    const ft_frame frame =
        ft::cli::frame_view(bgr, FT_PIXEL_BGR24, (static_cast<int64_t>(clip.frames.size()) + 1) * kFrameUs);
    check_call(ft_push_frame(tracker, &frame), tracker, "processing a frame");
    ft_state s;
    s.struct_size = sizeof(s);
    check_call(ft_get_state(tracker, &s), tracker, "reading the state");
    f.tracked = s.tracking == FT_TRACKING_TRACKING;
    const int au[2] = {FT_AU_LEFT_EYE_CLOSED, FT_AU_RIGHT_EYE_CLOSED};
    for (int e = 0; e < 2; ++e) {
      f.score[e] = !f.tracked ? 0.0 : ratio_score ? eye_ratio_score(s, e) : s.au[au[e]];
      f.score_std[e] = f.tracked ? s.au_std[au[e]] : 0.0;
      f.state_closed[e] = s.eye_closed_now[e] != 0;
    }
    for (int i = 0; i < 68; ++i) f.landmarks[static_cast<size_t>(i)] = {s.landmarks[i][0], s.landmarks[i][1]};
    clip.frames.push_back(f);
  }
  return clip;
}

// Mann-Whitney AUC of positives over negatives (ties count half).
double auc(std::vector<double> pos, std::vector<double> neg) {
  if (pos.empty() || neg.empty()) return NAN;
  std::sort(neg.begin(), neg.end());
  double wins = 0;
  for (double p : pos) {
    auto lo = std::lower_bound(neg.begin(), neg.end(), p), hi = std::upper_bound(neg.begin(), neg.end(), p);
    wins += static_cast<double>(lo - neg.begin()) + 0.5 * static_cast<double>(hi - lo);
  }
  return wins / (static_cast<double>(pos.size()) * static_cast<double>(neg.size()));
}

bool positive(const Frame& f, int e) { return f.visible[e] && f.closed[e]; }
bool negative(const Frame& f, int e) { return f.visible[e] && f.blink_id < 0; }

double clip_auc(const std::vector<const Clip*>& clips, int lag) {
  std::vector<double> pos, neg;
  for (const Clip* c : clips)
    for (size_t t = 0; t < c->frames.size(); ++t) {
      const long u = static_cast<long>(t) + lag;
      if (u < 0 || u >= static_cast<long>(c->frames.size())) continue;
      for (int e = 0; e < 2; ++e) {
        const double s = c->frames[static_cast<size_t>(u)].score[e];
        if (positive(c->frames[t], e)) pos.push_back(s);
        else if (negative(c->frames[t], e)) neg.push_back(s);
      }
    }
  return auc(pos, neg);
}

struct Run {
  size_t first, last;
};

std::vector<Run> runs_where(const std::vector<bool>& on) {
  std::vector<Run> runs;
  for (size_t t = 0; t < on.size(); ++t) {
    if (!on[t]) continue;
    if (!runs.empty() && runs.back().last + 1 == t) runs.back().last = t;
    else runs.push_back({t, t});
  }
  return runs;
}

struct Counts {
  long detected = 0, labelled = 0, matched = 0;
  long frame_tp = 0, frame_fp = 0, frame_fn = 0;
  void add(const Counts& o) {
    detected += o.detected, labelled += o.labelled, matched += o.matched;
    frame_tp += o.frame_tp, frame_fp += o.frame_fp, frame_fn += o.frame_fn;
  }
  double precision() const { return detected ? static_cast<double>(matched) / static_cast<double>(detected) : NAN; }
  double recall() const { return labelled ? static_cast<double>(matched) / static_cast<double>(labelled) : NAN; }
  double f1() const { return detected + labelled ? 2.0 * static_cast<double>(matched) / static_cast<double>(detected + labelled) : NAN; }
  double frame_precision() const { return frame_tp + frame_fp ? static_cast<double>(frame_tp) / static_cast<double>(frame_tp + frame_fp) : NAN; }
  double frame_recall() const { return frame_tp + frame_fn ? static_cast<double>(frame_tp) / static_cast<double>(frame_tp + frame_fn) : NAN; }
};

Counts count_clip(const Clip& c, double threshold) {
  Counts k;
  std::vector<bool> on(c.frames.size());
  std::map<int, Run> blinks;
  for (size_t t = 0; t < c.frames.size(); ++t) {
    const Frame& f = c.frames[t];
    on[t] = std::max(f.score[0], f.score[1]) >= threshold;
    for (int e = 0; e < 2; ++e) {
      const bool says = f.score[e] >= threshold;
      if (positive(f, e)) (says ? k.frame_tp : k.frame_fn)++;
      else if (negative(f, e) && says) k.frame_fp++;
    }
    if (f.blink_id >= 0) {
      auto it = blinks.find(f.blink_id);
      if (it == blinks.end()) blinks[f.blink_id] = {t, t};
      else it->second.last = t;
    }
  }
  const std::vector<Run> detected = runs_where(on);
  std::vector<Run> labelled;
  for (const auto& [id, run] : blinks) labelled.push_back(run);
  std::sort(labelled.begin(), labelled.end(), [](const Run& a, const Run& b) { return a.first < b.first; });
  std::vector<bool> used(detected.size(), false);
  for (const Run& b : labelled) {
    const size_t lo = b.first > 0 ? b.first - 1 : 0, hi = b.last + 1;
    for (size_t d = 0; d < detected.size(); ++d)
      if (!used[d] && detected[d].first <= hi && detected[d].last >= lo) {
        used[d] = true;
        ++k.matched;
        break;
      }
  }
  k.detected = static_cast<long>(detected.size());
  k.labelled = static_cast<long>(labelled.size());
  return k;
}

Counts count_clips(const std::vector<const Clip*>& clips, double threshold) {
  Counts k;
  for (const Clip* c : clips) k.add(count_clip(*c, threshold));
  return k;
}

std::map<std::string, std::vector<const Clip*>> by_variant(const std::vector<Clip>& clips) {
  std::map<std::string, std::vector<const Clip*>> groups;
  for (const Clip& c : clips) {
    groups["all"].push_back(&c);
    groups[c.variant].push_back(&c);
  }
  return groups;
}

void print_group(const std::string& name, const std::vector<const Clip*>& clips, double threshold) {
  long frames = 0, tracked = 0;
  for (const Clip* c : clips)
    for (const Frame& f : c->frames) frames++, tracked += f.tracked ? 1 : 0;
  int best_lag = 0;
  double best = -1;
  std::string lags;
  for (int lag = -kMaxLag; lag <= kMaxLag; ++lag) {
    const double a = clip_auc(clips, lag);
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%s%.3f", lag == -kMaxLag ? "" : " ", a);
    lags += buf;
    if (a > best + 1e-12) best = a, best_lag = lag;
  }
  const Counts k = count_clips(clips, threshold);
  std::printf("%-4s clips %2zu frames %5ld tracked %5.1f%%  AUC %.3f  best lag %+d (%.3f)  frame P/R %.3f / %.3f  "
              "events %ld labelled %ld detected %ld matched: P/R/F1 %.3f / %.3f / %.3f\n",
              name.c_str(), clips.size(), frames, 100.0 * static_cast<double>(tracked) / static_cast<double>(std::max(1L, frames)),
              clip_auc(clips, 0), best_lag, best, k.frame_precision(), k.frame_recall(), k.labelled, k.detected,
              k.matched, k.precision(), k.recall(), k.f1());
  std::printf("     AUC at lags -3..3: %s\n", lags.c_str());
}

double choose_threshold(const std::vector<const Clip*>& clips) {
  double best_t = 0, best_f1 = -1;
  for (int step = 0; step <= 12; ++step) {
    const double t = 0.30 + 0.05 * step;
    const double f1 = count_clips(clips, t).f1();
    if (f1 >= best_f1 - 1e-12) best_f1 = f1, best_t = t;  // ties: the higher threshold
  }
  return best_t;
}

void print_folds(const std::vector<Clip>& clips, int folds) {
  std::set<int> subject_set;
  for (const Clip& c : clips) subject_set.insert(c.subject);
  const std::vector<int> subjects(subject_set.begin(), subject_set.end());
  if (folds < 2 || folds > static_cast<int>(subjects.size()))
    throw ft::cli::UsageError("--folds must be between 2 and the number of subjects (" + std::to_string(subjects.size()) + ")");
  std::map<std::string, Counts> held;
  std::printf("leave-subjects-out, %d folds (threshold chosen on the other subjects by event F1):\n", folds);
  for (int k = 0; k < folds; ++k) {
    const size_t lo = subjects.size() * static_cast<size_t>(k) / static_cast<size_t>(folds);
    const size_t hi = subjects.size() * static_cast<size_t>(k + 1) / static_cast<size_t>(folds);
    const std::set<int> out(subjects.begin() + static_cast<long>(lo), subjects.begin() + static_cast<long>(hi));
    std::vector<const Clip*> train, test;
    for (const Clip& c : clips) (out.count(c.subject) ? test : train).push_back(&c);
    const double t = choose_threshold(train);
    std::string names;
    for (int s : out) names += (names.empty() ? "" : ",") + std::to_string(s);
    const Counts all = count_clips(test, t);
    std::printf("  fold %d: held-out subjects %s, threshold %.2f, held-out events P/R/F1 %.3f / %.3f / %.3f\n", k,
                names.c_str(), t, all.precision(), all.recall(), all.f1());
    for (const Clip* c : test) {
      held["all"].add(count_clip(*c, t));
      held[c->variant].add(count_clip(*c, t));
    }
  }
  for (const auto& [name, k] : held)
    std::printf("  held-out %-4s events %3ld detected %3ld matched %3ld: P/R/F1 %.3f / %.3f / %.3f\n", name.c_str(),
                k.labelled, k.detected, k.matched, k.precision(), k.recall(), k.f1());
}

// How long closures last at the threshold (for the head mouse's durations):
// runs of frames with both eyes' scores at or above it, and runs with exactly one.
void print_durations(const std::vector<Clip>& clips, double threshold) {
  std::vector<double> both_ms, one_ms;
  for (const Clip& c : clips) {
    std::vector<bool> both(c.frames.size()), one(c.frames.size());
    for (size_t t = 0; t < c.frames.size(); ++t) {
      const bool l = c.frames[t].score[0] >= threshold, r = c.frames[t].score[1] >= threshold;
      both[t] = l && r;
      one[t] = l != r;
    }
    for (const Run& run : runs_where(both)) both_ms.push_back(1000.0 * static_cast<double>(run.last - run.first + 1) / 30.0);
    for (const Run& run : runs_where(one)) one_ms.push_back(1000.0 * static_cast<double>(run.last - run.first + 1) / 30.0);
  }
  auto describe = [](std::vector<double> v) {
    if (v.empty()) return std::string("none");
    std::sort(v.begin(), v.end());
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%zu runs, median %.0f ms, 95th pct %.0f ms, longest %.0f ms", v.size(), v[v.size() / 2],
                  v[std::min(v.size() - 1, v.size() * 95 / 100)], v.back());
    return std::string(buf);
  };
  std::printf("closures at %.2f (frames at 30 fps, either clip end cut): both eyes %s; one eye only %s\n", threshold,
              describe(both_ms).c_str(), describe(one_ms).c_str());
}

// The state's own events against the threshold runs of the same scores (a check
// that eye_closed_now is the closure at FT_EYE_CLOSED_AT) and the closure std
// against the scatter of open frames.
void print_state_checks(const std::vector<Clip>& clips) {
  long frames = 0, agree = 0, open = 0, within = 0;
  for (const Clip& c : clips)
    for (const Frame& f : c.frames) {
      if (!f.tracked) continue;
      for (int e = 0; e < 2; ++e) {
        ++frames;
        agree += f.state_closed[e] == (f.score[e] >= FT_EYE_CLOSED_AT) ? 1 : 0;
        if (negative(f, e) && f.score_std[e] > 0) {
          ++open;
          within += std::abs(f.score[e]) <= 2.0 * f.score_std[e] ? 1 : 0;
        }
      }
    }
  std::printf("state: eye_closed_now equals closure >= %.2f on %ld of %ld tracked eye-frames; on open frames "
              "|closure| <= 2 std in %.1f%% (%ld eye-frames; 95%% if the std is honest and the neutral right)\n",
              static_cast<double>(FT_EYE_CLOSED_AT), agree, frames, 100.0 * static_cast<double>(within) / static_cast<double>(std::max(1L, open)), open);
}

// The closure std's scale on open frames (truth: the neutral, 0): RMS of
// closure / std, chosen per fold on the other subjects, and the share of the
// held-out subjects' open eye-frames within 2 scaled stds.
void print_std_folds(const std::vector<Clip>& clips, int folds) {
  std::set<int> subject_set;
  for (const Clip& c : clips) subject_set.insert(c.subject);
  const std::vector<int> subjects(subject_set.begin(), subject_set.end());
  long held = 0, within = 0;
  std::string scales;
  for (int k = 0; k < folds; ++k) {
    const size_t lo = subjects.size() * static_cast<size_t>(k) / static_cast<size_t>(folds);
    const size_t hi = subjects.size() * static_cast<size_t>(k + 1) / static_cast<size_t>(folds);
    const std::set<int> out(subjects.begin() + static_cast<long>(lo), subjects.begin() + static_cast<long>(hi));
    double z2 = 0;
    long n = 0;
    for (const Clip& c : clips)
      for (const Frame& f : c.frames)
        for (int e = 0; e < 2; ++e)
          if (!out.count(c.subject) && f.tracked && negative(f, e) && f.score_std[e] > 0) {
            z2 += (f.score[e] / f.score_std[e]) * (f.score[e] / f.score_std[e]);
            ++n;
          }
    const double scale = std::sqrt(z2 / static_cast<double>(std::max(1L, n)));
    char buf[16];
    std::snprintf(buf, sizeof(buf), "%s%.3f", k ? " " : "", scale);
    scales += buf;
    for (const Clip& c : clips)
      for (const Frame& f : c.frames)
        for (int e = 0; e < 2; ++e)
          if (out.count(c.subject) && f.tracked && negative(f, e) && f.score_std[e] > 0) {
            ++held;
            within += std::abs(f.score[e]) <= 2.0 * scale * f.score_std[e] ? 1 : 0;
          }
  }
  std::printf("  closure std scale per fold (RMS closure/std on the other subjects' open frames): %s; held-out "
              "open eye-frames within 2 scaled std: %.1f%% of %ld\n",
              scales.c_str(), 100.0 * static_cast<double>(within) / static_cast<double>(std::max(1L, held)), held);
}

void time_meter(const std::vector<Clip>& clips) {
  ft::EyeClosureMeter meter;
  ft::BlinkEvents events;
  std::array<double, 68> sigma{};
  sigma.fill(1.0);
  long n = 0;
  double sink = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int round = 0; round < 20; ++round)
    for (const Clip& c : clips) {
      meter.reset();
      for (const Frame& f : c.frames) {
        const auto eyes = meter.measure(f.landmarks, sigma);
        events.update({eyes[0].closure >= 0.6, eyes[1].closure >= 0.6}, (n + 1) * kFrameUs);
        sink += eyes[0].closure;
        ++n;
      }
    }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  // The kernel's other addition per frame: the fitted face at neutral animation
  // (FaceKernel::result, the neutral eyelid opening), one projection of the model landmarks.
  const ft::FaceBasis basis(ft::load_candide3(ft::locate_model(nullptr, "candide3.wfm")));
  const ft::FaceProjection projection(basis, 63.0, false);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(projection.layout().size());
  const auto start_projection = std::chrono::steady_clock::now();
  const long projections = 100000;
  for (long k = 0; k < projections; ++k) {
    x[projection.layout().shape()] = 1e-9 * static_cast<double>(k);
    sink += projection.camera_landmarks(x, false)(2, 0);
  }
  const double projection_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start_projection).count() /
      static_cast<double>(projections);
  std::printf("eye closure meter + events: %.3f us per frame (%ld frames); neutral-opening projection %.3f us; "
              "total added %.3f us = %.4f ms per frame (checksum %.1f)\n",
              us / static_cast<double>(n), n, projection_us, us / static_cast<double>(n) + projection_us,
              1e-3 * (us / static_cast<double>(n) + projection_us), sink);
}

void write_frames(const std::string& path, const std::vector<Clip>& clips) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (out == nullptr) throw ft::Error(ft::Status::kIo, "cannot write " + path);
  std::fprintf(out, "clip,subject,variant,tag_frame,eye,blink_id,closed,visible,tracked,score,score_std,state_closed\n");
  for (const Clip& c : clips)
    for (const Frame& f : c.frames)
      for (int e = 0; e < 2; ++e)
        std::fprintf(out, "%s,%d,%s,%d,%s,%d,%d,%d,%d,%.5f,%.5f,%d\n", c.name.c_str(), c.subject, c.variant.c_str(), f.tag,
                     e == 0 ? "left" : "right", f.blink_id, f.closed[e] ? 1 : 0, f.visible[e] ? 1 : 0, f.tracked ? 1 : 0,
                     f.score[e], f.score_std[e], f.state_closed[e] ? 1 : 0);
  if (std::fclose(out) != 0) throw ft::Error(ft::Status::kIo, "cannot write " + path);
}

int run_eval_blinks(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--threshold", "--folds", "--score", "--views", "--landmark-model", "--frames-csv"},
                     {"--time-meter"});
  if (args.has("--help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (args.positional().size() != 1) throw ft::cli::UsageError(std::string("one DIR is required\n") + kUsage);
  const fs::path dir = args.positional()[0];
  if (!fs::is_directory(dir)) throw ft::Error(ft::Status::kNotFound, "no directory '" + dir.string() + "'");
  const std::string score = args.get("--score", "closure");
  if (score != "closure" && score != "ratio") throw ft::cli::UsageError("--score must be closure or ratio");
  const double threshold = args.get_double("--threshold", FT_EYE_CLOSED_AT);
  cv::setNumThreads(1);

  ft_config config;
  ft_config_init(&config);
  config.landmark_views = static_cast<int32_t>(args.get_int("--views", 1));
  const std::string model = args.get("--landmark-model");
  if (!model.empty()) config.landmark_model_path = model.c_str();

  std::vector<fs::path> label_files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string n = entry.path().filename().string();
    if (n.size() > 11 && n.compare(n.size() - 11, 11, ".labels.csv") == 0) label_files.push_back(entry.path());
  }
  std::sort(label_files.begin(), label_files.end());
  if (label_files.empty()) throw ft::Error(ft::Status::kNotFound, "no CLIP.labels.csv in '" + dir.string() + "'");
  std::vector<Clip> clips;
  for (const fs::path& p : label_files) clips.push_back(load_and_track(p, config, score == "ratio"));

  std::printf("eval-blinks %s: %zu clips, score %s, views %d, threshold %.2f\n", dir.string().c_str(), clips.size(),
              score.c_str(), config.landmark_views, threshold);
  for (const auto& [name, group] : by_variant(clips)) print_group(name, group, threshold);
  if (args.has("--folds")) {
    print_folds(clips, static_cast<int>(args.get_int("--folds", 5)));
    if (score == "closure") print_std_folds(clips, static_cast<int>(args.get_int("--folds", 5)));
  }
  print_durations(clips, threshold);
  if (score == "closure") print_state_checks(clips);
  if (args.has("--time-meter")) time_meter(clips);
  if (args.has("--frames-csv")) write_frames(args.get("--frames-csv"), clips);
  return 0;
}

FT_REGISTER_COMMAND("eval-blinks", "eye closures and blink events against labelled clips (ZJU format)", run_eval_blinks);

}  // namespace
