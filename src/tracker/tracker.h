// ft::Tracker - the per-frame loop tying the stages together.
//
// Represents: one tracked face stream. push_frame() validates and converts the
// frame to gray (src/image), runs the landmark stage and the 3D kernel when they
// are present, and publishes a TrackState. Data flows one way:
// frame -> landmarks -> kernel -> state.
// Requires: a config already checked by the C ABI layer.
// Promises: state() returns the newest complete state (never a torn one) and a
// state never carries a value no stage measured (unfilled fields stay zero).
// Thread safety: push_frame/push_landmarks/reset* from one thread at a time;
// state() and stats() from any thread at any time: they copy under a mutex
// held only for the copy, never while a frame is processed.
#pragma once

#include <atomic>
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "blendshapes/blendshape_estimator.h"
#include "common/track_state.h"
#include "face3d/face_basis.h"
#include "image/frame.h"
#include "kernel/face_kernel.h"
#include "landmarks/landmark_tracker.h"
#include "tracker/tracker_config.h"

namespace ft {

// A glide at the hand-over between the landmark stage's views: on the frame a
// tracked face's view changes and the frames - 1 after it, the landmark noise
// given to the kernel is scaled by 1 + (peak_scale - 1)(frames - k) / frames
// (k = 0 on the change), meant to move the kernel to the new model's reading of
// the face over those frames rather than at once (the two models place a turned
// face's jaw differently). Off (frames = 0) by default: measured, the kernel all
// but stops during the glide and catches up after it, and where the views change
// back and forth it falls behind the turn (bench/landmarks/turned_heads.txt,
// thirty-fourth round). jaw_only scales the jaw outline's noise (iBUG 0-16)
// alone, so that the inner points, on which the views agree where they hand
// over (ViewSwitch::tracked_max_disagreement), keep driving the pose through
// the change; measured, it leaves the same hand-overs jumping, so the jaw is
// not what moves the kernel there (thirty-fifth round). Both off by default.
struct HandOverGlide {
  float peak_scale = 1.0f;
  int frames = 0;
  bool jaw_only = false;
};

class Tracker {
 public:
  // For evaluations (eval-pose), not the C ABI: neutral_landmarks is the face
  // model's landmark geometry (FaceBasis; default the shipped one),
  // adjust_kernel may change the kernel's settings after the config's, and
  // stage_neutral_landmarks is the geometry the kernel fits the landmark
  // stage's own points with near frontal (FaceKernel::set_source_geometry;
  // default the shipped one; empty = neutral_landmarks throughout).
  explicit Tracker(const TrackerConfig& config, const Eigen::Matrix3Xd& neutral_landmarks = shipped_neutral_landmarks(),
                   const std::function<void(KernelConfig&)>& adjust_kernel = {},
                   const Eigen::Matrix3Xd& stage_neutral_landmarks = landmark_stage_neutral_landmarks());
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  void push_frame(const Frame& frame);
  void push_landmarks(const PushedLandmarks& landmarks);
  // For evaluations (eval-pose --replay-landmarks), not the C ABI: the stages
  // after the landmark stage on a recorded landmark-stage output, exactly as
  // push_frame runs them on the stage's own (its noise model, hidden points).
  // The landmark stage itself is neither run nor moved.
  void push_landmark_result(const LandmarkResult& landmarks, int width, int height, int64_t timestamp_us);
  // The glide at the views' hand-over (default HandOverGlide{}). Same thread as push_frame.
  void set_hand_over_glide(const HandOverGlide& glide) { glide_ = glide; }
  // What the landmark stage gave on the last push_frame (or the last replayed
  // result); a default (not found) result before any. Same thread as push_frame.
  const LandmarkResult& last_landmark_result() const { return last_landmarks_; }
  // For evaluations: the level reference applied to the landmark stage's points
  // (degrees, FaceKernel::set_level_pitch_deg) instead of the shipped model's.
  void set_landmark_model_level_pitch(double deg, bool fades_with_yaw, double gain = 0.0) {
    landmark_model_level_pitch_deg_ = deg;
    landmark_model_level_fades_ = fades_with_yaw;
    landmark_model_level_gain_ = gain;
  }
  // For evaluations (eval-pose --track-start-modes, --track-start-below):
  // TrackMode::start_modes and start_modes_below_deg of the landmark stage's
  // frontal tracking. Same thread as push_frame.
  void set_tracking_start_modes(int modes, float below_deg) { landmarks_->set_tracking_start_modes(modes, below_deg); }
  void reset();
  void reset_registration();
  // Called on the processing thread with every published state, before the
  // observers (the C ABI wraps the user's callback in one); empty = none.
  using StateCallback = std::function<void(const TrackState&)>;
  void set_state_callback(StateCallback callback);

  TrackState state() const;
  TrackerStats stats() const;
  // The blendshapes of the newest published state (same frame as state() when
  // read from an observer or the state callback). Any thread.
  BlendshapeFrame blendshapes() const;
  // Size of the image behind the newest state (0 x 0 before the first). Any thread.
  std::array<int, 2> image_size() const;
  // The next tracked frames capture the user's neutral face anew (blendshapes
  // read zero meanwhile). Same thread rules as push_frame.
  void recapture_neutral();

  // Camera side (src/tracker/camera_pipeline): the status every following state
  // carries, also written into the published state at once so readers see a
  // camera that is gone without waiting for a frame. Any thread.
  void set_camera_status(CameraStatus camera_status);
  // Frames replaced by a newer one before processing (ASYNC and camera workers). Any thread.
  void count_dropped(uint64_t frames);
  const TrackerConfig& config() const { return config_; }

  // The fitted Candide-3 mesh projected into the newest processed frame (for
  // overlays); false when no face is tracked. Same thread rules as push_frame
  // (call it from the state callback or between frames).
  bool projected_mesh(std::vector<cv::Point2f>& vertices, std::vector<cv::Vec3i>& triangles) const;

  // Internal observers (the head mouse, src/mouse): called on the processing
  // thread after every published state, after the user's state callback.
  // remove_observer() returns only once no call of that observer is running,
  // so its owner may be freed right after. on_detach runs from ~Tracker for
  // observers still registered. Observers must not add or remove observers.
  // Any thread.
  using StateObserver = std::function<void(const TrackState&)>;
  int add_observer(StateObserver on_state, std::function<void()> on_detach);
  void remove_observer(int id);

 private:
  // Runs every stage after the image stage on one gray frame (colour: the
  // frame in BGR on demand, for the landmark stage's CNN search).
  // arrival_time: the frame had no timestamp and was stamped on arrival.
  void process_gray(const cv::Mat& gray, int64_t timestamp_us, bool arrival_time, double convert_ms,
                    const LandmarkTracker::ColourSource& colour);
  // Everything after the landmark stage, on its result for a width x height frame.
  void process_landmark_result(const LandmarkResult& landmarks, int width, int height, int64_t timestamp_us,
                               bool arrival_time, double convert_ms, const LandmarkTiming& timing);
  void publish(TrackState& state, const TrackerStats& frame_stats);
  int64_t resolve_timestamp(int64_t timestamp_us) const;
  // Runs the 3D kernel on landmarks (from push_landmarks or the landmark
  // stage, with the noise of their origin) and times it. Throws for a
  // non-increasing timestamp, before anything changes.
  KernelResult run_kernel(const KernelInput& input, TrackerStats& frame_stats);
  // Fills the pose/AU/measure fields of this frame's state from a kernel
  // result; a kernel that lost the face leaves SEARCHING with every field zero.
  static void fill_kernel(const KernelResult& result, TrackState& state);
  // push_landmarks: the given points (missing ones from the fit), their box
  // and the share of points given as the confidence.
  static void fill_pushed_landmarks(const KernelResult& result, const KernelInput& input, TrackState& state);
  // The kernel's eye closure events (kept across frames without a face).
  void fill_eye_events(TrackState& state) const;
  TrackState blank_state(int64_t timestamp_us);
  // Copies the landmark stage's output (points, box, confidence, detected,
  // SEARCHING/TRACKING) into a state.
  static void fill_landmarks(const LandmarkResult& result, TrackState& state);
  // The landmark noise for this frame of a face in `view` (the glide after a
  // change of view, HandOverGlide); counts the frames since the change.
  std::array<double, kLandmarkCount> glided_sigma_iod(FaceView view);

  TrackerConfig config_;
  cv::Mat gray_scratch_, colour_scratch_;
  std::unique_ptr<FaceBasis> face_basis_;  // Candide-3, shared by the kernel
  std::unique_ptr<FaceKernel> kernel_;
  std::unique_ptr<LandmarkTracker> landmarks_;  // detector + SDM (src/detect, src/landmarks)
  std::array<double, kLandmarkCount> image_sigma_iod_{};  // landmark noise of frames (fixed per model)
  LandmarkResult last_landmarks_;  // the landmark stage's last output (processing thread only)
  HandOverGlide glide_;
  // The view of the last frame with a face, and the frames since it changed (processing thread only).
  std::optional<FaceView> last_view_;
  int frames_since_view_change_ = 0;
  Eigen::Matrix3Xd landmark_stage_offset_;  // the stage's geometry minus the basis's (3 x 68 or empty)
  double landmark_model_level_pitch_deg_;  // level reference of the landmark stage's points
  bool landmark_model_level_fades_;        // ... and whether it fades with yaw
  double landmark_model_level_gain_;       // ... and its gain on the pitch (FaceKernel::set_level_pitch_deg)
  uint64_t frame_index_ = 0;
  BlendshapeEstimator blendshape_estimator_;  // processing thread only
  std::array<int, 2> image_size_{};          // processing thread only

  mutable std::mutex publish_mutex_;  // guards published_ and stats_ (copies only)
  TrackState published_;
  TrackerStats stats_;
  BlendshapeFrame published_blendshapes_;
  std::array<int, 2> published_image_size_{};
  double latency_sum_us_ = 0.0;

  std::atomic<CameraStatus> camera_status_{CameraStatus::kNone};

  StateCallback callback_;  // guarded by publish_mutex_

  struct Observer {
    int id;
    StateObserver on_state;
    std::function<void()> on_detach;
  };
  void notify_observers(const TrackState& state);
  std::mutex observer_mutex_;  // guards observers_; held while they run
  std::vector<Observer> observers_;
  int next_observer_id_ = 1;
};

// Microseconds on the steady clock: the time base of "arrival time".
int64_t steady_now_us();

}  // namespace ft
