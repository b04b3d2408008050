#include "tracker/tracker.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/error.h"
#include "common/model_locator.h"
#include "image/colour_image.h"
#include "image/gray_image.h"

namespace ft {

namespace {

// Our landmark model's lids stay apart on a shut eye: the ZJU clips' shut
// frames read a median 1 - r / n of 0.57 (EyeClosureMeter), open ones at most
// 0.33. Chosen on five leave-two-subjects-out folds of subjects 1-10 (the
// folds' threshold on 1 - r / n was 0.40 in four, 0.35 in one): FT_EYE_CLOSED_AT
// (0.6) / 0.40 (bench/eyes/blinks_cv.txt). A new landmark model must re-run it.
constexpr double kLandmarkModelEyeClosureGain = 1.5;
// Its lid errors mostly move the lid pair together: on the clips' open frames
// the closure scatters by 0.064-0.073 of the independent-error std (the
// median of the five folds' scales, each the RMS of closure / std over the
// other subjects' open frames; held-out coverage in bench/eyes/blinks_cv.txt).
constexpr double kLandmarkModelEyeStdScale = 0.069;
// Where our landmark model's points put a level head (FaceKernel::set_level_pitch_deg):
// fitted to its own points, the kernel read AFLW2000-3D dev faces ~3.9 degrees more
// pitched up than from the hand-annotated points of the same faces (brows, jaw and nose
// placed differently), most on frontal faces. The offset b cos^2(yaw) (chosen over a
// constant by 5-fold CV, bench/kernel/pose_cv.txt, third round) is the least-squares b
// over the faces found, at focal 1800 (close to the labels' weak perspective) and
// relative to the line of sight. With the landmark stage's own near-frontal table
// (landmark_stage_neutral_landmarks, twenty-sixth round), which takes in most of that
// convention, b = 1.32 on the replay of all 979 dev faces (3.47 before). A new landmark
// model must re-learn both (bench/kernel/pose_replay.sh, docs/kernel.md).
constexpr double kLandmarkModelLevelPitchDeg = 1.32;
constexpr bool kLandmarkModelLevelFadesWithYaw = true;
// The level reference's gain on the pitch (FaceKernel::set_level_pitch_deg): 0, none
// (bench/kernel/pose_cv.txt, seventh round).
constexpr double kLandmarkModelLevelGain = 0.0;
// Where the landmark stage's own geometry applies (FaceKernel::set_source_geometry):
// fully while the fitted head is turned less than 20 degrees from the line of
// sight, fading out by 35, where the views hand over (bench/kernel/pose_cv.txt,
// twenty-sixth round).
constexpr double kLandmarkStageGeometryFullBelowDeg = 20.0;
constexpr double kLandmarkStageGeometryZeroFromDeg = 35.0;

// The kernel's settings from the public config (0 fields keep the defaults).
KernelConfig kernel_config_from(const TrackerConfig& c) {
  KernelConfig k;
  k.focal_length_px = c.focal_length_px;
  k.principal_x = c.principal_x;
  k.principal_y = c.principal_y;
  if (c.interpupillary_mm > 0) k.interpupillary_mm = c.interpupillary_mm;
  k.motion_model = c.motion_model;
  if (c.fading_alpha >= 1.0f) k.fading_alpha = c.fading_alpha;
  k.robust_landmarks = c.robust_landmarks;
  if (c.registration_frames > 0) k.registration_frames = c.registration_frames;
  return k;
}

// Copies a kernel result's pose, AU and measures (and shape_registered) into a state.
void fill_kernel_measures(const KernelResult& r, TrackState& s) {
  s.shape_registered = r.shape_registered;
  if (!r.tracking) return;
  for (int k = 0; k < 3; ++k) {
    s.rotation_deg[k] = static_cast<float>(r.rotation_deg[k]);
    s.rotation_std_deg[k] = static_cast<float>(r.rotation_std_deg[k]);
    s.translation_mm[k] = static_cast<float>(r.translation_mm[k]);
    s.translation_std_mm[k] = static_cast<float>(r.translation_std_mm[k]);
  }
  for (int k = 0; k < 4; ++k) s.quaternion[k] = static_cast<float>(r.quaternion[k]);
  for (int k = 0; k < kAuCount; ++k) {
    s.au[k] = static_cast<float>(r.au[static_cast<size_t>(k)]);
    s.au_std[k] = static_cast<float>(r.au_std[static_cast<size_t>(k)]);
  }
  s.eyelid_mm[0] = static_cast<float>(r.eyelid_mm[0]);
  s.eyelid_mm[1] = static_cast<float>(r.eyelid_mm[1]);
  s.mouth_width_mm = static_cast<float>(r.mouth_width_mm);
  s.mouth_height_mm = static_cast<float>(r.mouth_height_mm);
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int64_t steady_now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Tracker::Tracker(const TrackerConfig& config, const Eigen::Matrix3Xd& neutral_landmarks,
                 const std::function<void(KernelConfig&)>& adjust_kernel, const Eigen::Matrix3Xd& stage_neutral_landmarks)
    : config_(config), landmark_model_level_pitch_deg_(kLandmarkModelLevelPitchDeg),
      landmark_model_level_fades_(kLandmarkModelLevelFadesWithYaw),
      landmark_model_level_gain_(kLandmarkModelLevelGain) {
  // Threading::kAsync is served by ft::FrameWorker around this class (src/capi
  // creates it): the Tracker itself always processes on the calling thread.
  face_basis_ = std::make_unique<FaceBasis>(load_candide3(locate_model(config_.face_model_path, "candide3.wfm")),
                                            neutral_landmarks);
  if (stage_neutral_landmarks.cols() != 0) {
    if (stage_neutral_landmarks.cols() != kLandmarkCount || !stage_neutral_landmarks.allFinite())
      throw Error(Status::kInvalidArgument, format("the landmark stage's geometry has %d finite points, not %d",
                                                   static_cast<int>(stage_neutral_landmarks.cols()), kLandmarkCount));
    const Eigen::Map<const Eigen::Matrix3Xd> base(face_basis_->landmark_mean().data(), 3, kLandmarkCount);
    landmark_stage_offset_ = stage_neutral_landmarks - base;
  }
  KernelConfig kernel_config = kernel_config_from(config_);
  if (adjust_kernel) adjust_kernel(kernel_config);
  kernel_ = std::make_unique<FaceKernel>(*face_basis_, kernel_config);
  LandmarkStageConfig landmark_stage;
  landmark_stage.landmark_model_path = config_.landmark_model_path;
  landmark_stage.detector_path = config_.detector_path;
  landmark_stage.min_face_px = config_.min_face_px;
  landmark_stage.min_confidence = config_.min_confidence;
  landmark_stage.landmark_views = config_.landmark_views;
  landmarks_ = make_landmark_tracker(landmark_stage);
  // The landmark model's measured residuals are the image stage's noise (R of the EKF).
  for (size_t i = 0; i < image_sigma_iod_.size(); ++i) image_sigma_iod_[i] = landmarks_->residual_std_iod()[i];
}

Tracker::~Tracker() {
  std::lock_guard<std::mutex> lock(observer_mutex_);
  for (Observer& o : observers_)
    if (o.on_detach) o.on_detach();
  observers_.clear();
}

int64_t Tracker::resolve_timestamp(int64_t timestamp_us) const {
  return timestamp_us != 0 ? timestamp_us : steady_now_us();
}

TrackState Tracker::blank_state(int64_t timestamp_us) {
  TrackState s;  // every pose field zero: nothing measured yet
  s.frame_index = ++frame_index_;
  s.timestamp_us = timestamp_us;
  s.tracking = Tracking::kNone;
  s.camera_status = camera_status_.load();
  return s;
}

void Tracker::push_frame(const Frame& frame) {
  auto start = std::chrono::steady_clock::now();
  validate_frame(frame);
  int64_t timestamp = resolve_timestamp(frame.timestamp_us);
  cv::Mat gray = to_gray(frame, gray_scratch_);
  // Only the colour entry of the landmark stage's search cycle asks for colour.
  const LandmarkTracker::ColourSource colour = [&]() { return to_bgr(frame, colour_scratch_); };
  process_gray(gray, timestamp, frame.timestamp_us == 0, ms_since(start), colour);
}

void Tracker::process_gray(const cv::Mat& gray, int64_t timestamp_us, bool arrival_time, double convert_ms,
                           const LandmarkTracker::ColourSource& colour) {
  LandmarkTiming timing;
  last_landmarks_ = landmarks_->process(gray, &timing, colour);
  process_landmark_result(last_landmarks_, gray.cols, gray.rows, timestamp_us, arrival_time, convert_ms, timing);
}

void Tracker::push_landmark_result(const LandmarkResult& landmarks, int width, int height, int64_t timestamp_us) {
  last_landmarks_ = landmarks;
  process_landmark_result(landmarks, width, height, timestamp_us, false, 0.0, LandmarkTiming{});
}

void Tracker::process_landmark_result(const LandmarkResult& landmarks, int width, int height, int64_t timestamp_us,
                                      bool arrival_time, double convert_ms, const LandmarkTiming& timing) {
  TrackState state = blank_state(timestamp_us);
  TrackerStats frame_stats;
  image_size_ = {width, height};
  frame_stats.convert_ms = convert_ms;
  frame_stats.detect_ms = timing.detect_ms;
  frame_stats.landmarks_ms = timing.landmarks_ms;
  fill_landmarks(landmarks, state);
  if (landmarks.found && landmarks.other_face && kernel_->tracking()) {
    kernel_->landmarks_lost();  // another person than the one tracked: the pose starts over
    last_view_.reset();
  }
  if (landmarks.found) {
    KernelInput input;
    for (int i = 0; i < kLandmarkCount; ++i)
      input.points[static_cast<size_t>(i)] = {landmarks.points[static_cast<size_t>(i)].x,
                                              landmarks.points[static_cast<size_t>(i)].y};
    for (int i = 0; i < kLandmarkCount; ++i)
      input.hidden[static_cast<size_t>(i)] = landmarks.visible[static_cast<size_t>(i)] == 0;
    input.image_width = width;
    input.image_height = height;
    input.timestamp_us = timestamp_us;
    input.arrival_time = arrival_time;
    kernel_->set_landmark_sigma_iod(glided_sigma_iod(landmarks.view));
    kernel_->set_jaw_convention(JawConvention::kOutline);  // the landmark stage's jaw is the outline
    kernel_->set_eye_closure_source(kLandmarkModelEyeClosureGain, kLandmarkModelEyeStdScale);
    kernel_->set_level_pitch_deg(landmark_model_level_pitch_deg_, landmark_model_level_fades_,
                                 landmark_model_level_gain_);
    kernel_->set_source_geometry(landmark_stage_offset_, kLandmarkStageGeometryFullBelowDeg,
                                 kLandmarkStageGeometryZeroFromDeg);
    fill_kernel(run_kernel(input, frame_stats), state);
  } else {
    kernel_->landmarks_lost();
    last_view_.reset();  // a face found again is a new detection, not a hand-over
    state.shape_registered = kernel_->shape_registered();  // the person is kept
  }
  fill_eye_events(state);
  frame_stats.total_ms = convert_ms + timing.detect_ms + timing.landmarks_ms + frame_stats.kernel_ms;
  publish(state, frame_stats);
}

std::array<double, kLandmarkCount> Tracker::glided_sigma_iod(FaceView view) {
  if (!last_view_) frames_since_view_change_ = glide_.frames;  // a new face: no glide
  else if (*last_view_ != view) frames_since_view_change_ = 0;
  else if (frames_since_view_change_ < glide_.frames) ++frames_since_view_change_;
  last_view_ = view;
  std::array<double, kLandmarkCount> sigma = image_sigma_iod_;
  const int k = frames_since_view_change_;
  if (k >= glide_.frames) return sigma;
  const double scale = 1.0 + (glide_.peak_scale - 1.0) * (glide_.frames - k) / glide_.frames;
  const size_t glided = glide_.jaw_only ? static_cast<size_t>(kLastJawPoint + 1) : sigma.size();
  for (size_t i = 0; i < glided; ++i) sigma[i] *= scale;
  return sigma;
}

void Tracker::fill_landmarks(const LandmarkResult& result, TrackState& state) {
  state.detected = result.detected;
  state.tracking = result.found ? Tracking::kTracking : Tracking::kSearching;
  if (!result.found) return;  // every landmark field stays zero
  for (int i = 0; i < kLandmarkCount; ++i) {
    state.landmarks[i][0] = result.points[static_cast<size_t>(i)].x;
    state.landmarks[i][1] = result.points[static_cast<size_t>(i)].y;
    state.landmark_visible[i] = result.visible[static_cast<size_t>(i)];
  }
  state.face_box[0] = result.box.x;
  state.face_box[1] = result.box.y;
  state.face_box[2] = result.box.width;
  state.face_box[3] = result.box.height;
  state.confidence = result.confidence;
}

void Tracker::push_landmarks(const PushedLandmarks& landmarks) {
  KernelInput input;
  for (int i = 0; i < kLandmarkCount; ++i)
    input.points[static_cast<size_t>(i)] = {landmarks.points[i][0], landmarks.points[i][1]};
  input.image_width = landmarks.image_width;
  input.image_height = landmarks.image_height;
  input.timestamp_us = resolve_timestamp(landmarks.timestamp_us);
  input.arrival_time = landmarks.timestamp_us == 0;
  image_size_ = {landmarks.image_width, landmarks.image_height};
  TrackerStats frame_stats;
  kernel_->set_landmark_sigma_iod(kernel_->config().unknown_origin_sigma_iod(landmarks.jaw));
  kernel_->set_jaw_convention(landmarks.jaw);
  kernel_->set_eye_closure_source(1.0, 1.0);  // lids of unknown origin: taken to meet when shut
  kernel_->set_level_pitch_deg(0.0);          // and their level: the model face's own
  kernel_->set_source_geometry(Eigen::Matrix3Xd(), 0.0, 0.0);  // and their geometry: the shared table
  KernelResult result = run_kernel(input, frame_stats);
  TrackState state = blank_state(input.timestamp_us);
  fill_kernel(result, state);
  fill_pushed_landmarks(result, input, state);
  fill_eye_events(state);
  frame_stats.total_ms = frame_stats.kernel_ms;
  publish(state, frame_stats);
}

KernelResult Tracker::run_kernel(const KernelInput& input, TrackerStats& frame_stats) {
  auto start = std::chrono::steady_clock::now();
  KernelResult result = kernel_->process(input);  // throws before any state changes
  frame_stats.kernel_ms = ms_since(start);
  return result;
}

void Tracker::fill_kernel(const KernelResult& result, TrackState& state) {
  state.tracking = result.tracking ? Tracking::kTracking : Tracking::kSearching;
  if (!result.tracking) {
    // No 3D fit: nothing below is measured (the landmarks did not fit a face).
    std::memset(state.landmarks, 0, sizeof(state.landmarks));
    std::memset(state.landmark_visible, 0, sizeof(state.landmark_visible));
    std::memset(state.face_box, 0, sizeof(state.face_box));
    state.confidence = 0.0f;
  }
  fill_kernel_measures(result, state);
}

void Tracker::fill_eye_events(TrackState& state) const {
  const std::array<EyeEvents, 2>& eyes = kernel_->eye_events();
  for (size_t e = 0; e < 2; ++e) {
    state.eye_closed_now[e] = eyes[e].closed_now;
    state.blink_count[e] = eyes[e].count;
    state.last_closure_start_us[e] = eyes[e].last_start_us;
    state.last_closure_ms[e] = static_cast<float>(eyes[e].last_ms);
  }
}

void Tracker::fill_pushed_landmarks(const KernelResult& result, const KernelInput& input, TrackState& state) {
  if (result.tracking) {
    // Landmarks as given; a missing one is replaced by the fitted model's point.
    int usable = 0;
    float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
    for (int i = 0; i < kLandmarkCount; ++i) {
      const auto& p = input.points[static_cast<size_t>(i)];
      bool given = std::isfinite(p[0]) && std::isfinite(p[1]);
      usable += given ? 1 : 0;
      state.landmark_visible[i] = given ? 1 : 0;
      for (int axis = 0; axis < 2; ++axis) {
        float v = given ? p[static_cast<size_t>(axis)] : static_cast<float>(result.projected_landmarks(axis, i));
        state.landmarks[i][axis] = v;
        lo[axis] = std::min(lo[axis], v);
        hi[axis] = std::max(hi[axis], v);
      }
    }
    state.face_box[0] = lo[0];
    state.face_box[1] = lo[1];
    state.face_box[2] = hi[0] - lo[0];
    state.face_box[3] = hi[1] - lo[1];
    state.confidence = static_cast<float>(usable) / kLandmarkCount;
  }
}

bool Tracker::projected_mesh(std::vector<cv::Point2f>& vertices, std::vector<cv::Vec3i>& triangles) const {
  return kernel_->projected_mesh(vertices, triangles);
}

void Tracker::publish(TrackState& state, const TrackerStats& frame_stats) {
  state.latency_us = steady_now_us() - state.timestamp_us;
  if (state.latency_us < 0) state.latency_us = 0;  // caller timestamps on another clock
  BlendshapeFrame blendshapes = blendshape_estimator_.update(state);
  StateCallback callback;
  {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    published_ = state;
    published_blendshapes_ = blendshapes;
    published_image_size_ = image_size_;
    stats_.frames_processed++;
    stats_.convert_ms = frame_stats.convert_ms;
    stats_.detect_ms = frame_stats.detect_ms;
    stats_.landmarks_ms = frame_stats.landmarks_ms;
    stats_.kernel_ms = frame_stats.kernel_ms;
    stats_.total_ms = frame_stats.total_ms;
    if (state.detected) stats_.detections++;
    stats_.last_latency_us = state.latency_us;
    latency_sum_us_ += static_cast<double>(state.latency_us);
    stats_.mean_latency_us = latency_sum_us_ / static_cast<double>(stats_.frames_processed);
    callback = callback_;
  }
  if (callback) callback(state);
  notify_observers(state);
}

void Tracker::notify_observers(const TrackState& state) {
  std::lock_guard<std::mutex> lock(observer_mutex_);
  for (Observer& o : observers_) o.on_state(state);
}

int Tracker::add_observer(StateObserver on_state, std::function<void()> on_detach) {
  std::lock_guard<std::mutex> lock(observer_mutex_);
  int id = next_observer_id_++;
  observers_.push_back({id, std::move(on_state), std::move(on_detach)});
  return id;
}

void Tracker::remove_observer(int id) {
  std::lock_guard<std::mutex> lock(observer_mutex_);
  for (auto it = observers_.begin(); it != observers_.end(); ++it)
    if (it->id == id) {
      observers_.erase(it);
      return;
    }
}

void Tracker::reset() {
  kernel_->reset();
  landmarks_->reset();
  last_landmarks_ = LandmarkResult{};
  last_view_.reset();
  blendshape_estimator_.reset();
  std::lock_guard<std::mutex> lock(publish_mutex_);
  published_blendshapes_ = BlendshapeFrame{};
  uint64_t index = published_.frame_index;
  published_ = TrackState{};
  published_.frame_index = index;
  published_.camera_status = camera_status_.load();
}

void Tracker::reset_registration() {
  kernel_->reset_registration();
  blendshape_estimator_.reset();  // a new person: a new neutral face
}

void Tracker::recapture_neutral() { blendshape_estimator_.recapture_neutral(); }

BlendshapeFrame Tracker::blendshapes() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return published_blendshapes_;
}

std::array<int, 2> Tracker::image_size() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return published_image_size_;
}

void Tracker::set_state_callback(StateCallback callback) {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  callback_ = std::move(callback);
}

void Tracker::set_camera_status(CameraStatus camera_status) {
  camera_status_.store(camera_status);
  std::lock_guard<std::mutex> lock(publish_mutex_);
  published_.camera_status = camera_status;
}

void Tracker::count_dropped(uint64_t frames) {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  stats_.frames_dropped += frames;
}

TrackState Tracker::state() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return published_;
}

TrackerStats Tracker::stats() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return stats_;
}

}  // namespace ft
