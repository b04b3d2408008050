// facemark_peer: trains and runs OpenCV contrib's FacemarkLBF and FacemarkKazemi as
// peers of facetrack's own landmark regressor, on the same 300-W faces.
//
// Represents: a benchmark-only tool (never linked into libfacetrack). It trains both
// peers on a folder of NAME.jpg + NAME.pts (300-W, 1-based), then fits them with an
// OpenCV Haar detector in the loop and writes 1-based .pts plus per-face timings, so
// the Python harness scores every peer with one NME implementation.
// Requires: OpenCV 4 with the contrib face module, the Haar cascade from opencv-data.
// Promises: fitting runs on one thread (cv::setNumThreads(1)); timings cover the
// detector and the landmark fit separately, in CPU time of that thread.
// Thread safety: a single-threaded command-line program.
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/face.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using Shape = std::vector<cv::Point2f>;

namespace {

constexpr int kPoints = 68;

// ------------------------------------------------------------------ options
struct Options {
  std::map<std::string, std::string> values;
  std::vector<std::string> positional;

  std::string get(const std::string& key, const std::string& fallback = "") const {
    auto it = values.find(key);
    return it == values.end() ? fallback : it->second;
  }
  std::string need(const std::string& key) const {
    auto it = values.find(key);
    if (it == values.end()) throw std::runtime_error("missing option " + key);
    return it->second;
  }
  int get_int(const std::string& key, int fallback) const {
    return values.count(key) ? std::stoi(values.at(key)) : fallback;
  }
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) == 0) {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      o.values[a] = argv[++i];
    } else {
      o.positional.push_back(a);
    }
  }
  return o;
}

// ------------------------------------------------------------------ 300-W files
// Reads a 300-W .pts file and returns 0-based points (the files are 1-based).
Shape read_pts(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::string line;
  Shape shape;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.find('{') != std::string::npos) { inside = true; continue; }
    if (line.find('}') != std::string::npos) break;
    if (!inside) continue;
    std::istringstream xy(line);
    float x = 0, y = 0;
    if (xy >> x >> y) shape.emplace_back(x - 1.0f, y - 1.0f);
  }
  if (shape.size() != kPoints)
    throw std::runtime_error(path.string() + ": expected 68 points, got " + std::to_string(shape.size()));
  return shape;
}

void write_pts(const fs::path& path, const Shape& shape) {
  std::ofstream out(path);
  out << "version: 1\nn_points:  " << shape.size() << "\n{\n";
  for (const auto& p : shape) out << (p.x + 1.0f) << ' ' << (p.y + 1.0f) << '\n';
  out << "}\n";
}

std::vector<fs::path> images_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".jpg" || e.path().extension() == ".png") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// ------------------------------------------------------------------ detector
// The Haar detector both peers use, at training and at fit time, so the face box
// distribution is the same in both. Settings are those of FacemarkLBF's own
// default detector (equalised gray, scale 1.05, 2 neighbours, min 30 px).
cv::CascadeClassifier& cascade() {
  static cv::CascadeClassifier c;
  return c;
}

std::vector<cv::Rect> detect_faces(const cv::Mat& gray) {
  cv::Mat eq;
  cv::equalizeHist(gray, eq);
  std::vector<cv::Rect> faces;
  cascade().detectMultiScale(eq, faces, 1.05, 2, cv::CASCADE_SCALE_IMAGE, cv::Size(30, 30));
  return faces;
}

bool detector_callback(cv::InputArray image, cv::OutputArray faces, void*) {
  cv::Mat gray = image.getMat();
  if (gray.channels() > 1) cv::cvtColor(gray, gray, cv::COLOR_BGR2GRAY);
  cv::Mat(detect_faces(gray)).copyTo(faces);
  return true;
}

// Of several detections, the one the harness's rule keeps (--pick, as the Python peers):
// "largest" (facetrack's own choice, the default) or "centre" (nearest the image centre,
// where each test crop has its annotated face).
std::string& pick_rule() {
  static std::string rule = "largest";
  return rule;
}

int pick_face(const std::vector<cv::Rect>& faces, cv::Size image) {
  int best = -1;
  double best_cost = 0;
  for (size_t i = 0; i < faces.size(); ++i) {
    const double dx = faces[i].x + faces[i].width / 2.0 - image.width / 2.0;
    const double dy = faces[i].y + faces[i].height / 2.0 - image.height / 2.0;
    const double cost = pick_rule() == "centre" ? dx * dx + dy * dy : -static_cast<double>(faces[i].area());
    if (best < 0 || cost < best_cost) {
      best = static_cast<int>(i);
      best_cost = cost;
    }
  }
  return best;
}

void load_cascade(const Options& o) {
  pick_rule() = o.get("--pick", "largest");
  if (pick_rule() != "largest" && pick_rule() != "centre") throw std::runtime_error("--pick: largest or centre");
  const std::string path = o.get("--cascade", "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml");
  if (!cascade().load(path)) throw std::runtime_error("cannot load cascade " + path);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// CPU time of the calling thread, in ms: with cv::setNumThreads(1) OpenCV computes on
// it, and unlike wall time it is not inflated by other jobs on a shared machine.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) / 1e6;
}

double ms_since(double t0) { return thread_cpu_ms() - t0; }

cv::Mat read_gray(const fs::path& p) {
  cv::Mat img = cv::imread(p.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw std::runtime_error("cannot read image " + p.string());
  return img;
}

// ------------------------------------------------------------------ models
cv::Ptr<cv::face::Facemark> make_peer(const std::string& kind, const Options& o) {
  if (kind == "lbf") {
    cv::face::FacemarkLBF::Params p;
    p.cascade_face = o.get("--cascade", "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml");
    p.initShape_n = o.get_int("--init-shapes", p.initShape_n);
    p.stages_n = o.get_int("--stages", p.stages_n);
    p.tree_n = o.get_int("--trees", p.tree_n);
    p.tree_depth = o.get_int("--tree-depth", p.tree_depth);
    p.model_filename = o.get("--out", "lbf.model");
    p.save_model = true;
    p.verbose = true;
    return cv::face::FacemarkLBF::create(p);
  }
  if (kind == "kazemi") {
    cv::face::FacemarkKazemi::Params p;
    auto k = cv::face::FacemarkKazemi::create(p);
    k->setFaceDetector(detector_callback, nullptr);
    return k;
  }
  throw std::runtime_error("unknown peer kind '" + kind + "' (lbf or kazemi)");
}

// ------------------------------------------------------------------ commands
int cmd_train(const Options& o) {
  const std::string kind = o.need("--kind");
  const fs::path data = o.need("--data");
  const std::string out = o.need("--out");
  const int limit = o.get_int("--limit", 0);
  load_cascade(o);
  cv::setNumThreads(o.get_int("--threads", 1));
  auto peer = make_peer(kind, o);

  std::vector<cv::Mat> images;
  std::vector<Shape> shapes;
  for (const auto& img_path : images_in(data)) {
    if (limit > 0 && static_cast<int>(images.size()) >= limit) break;
    fs::path pts = img_path;
    pts.replace_extension(".pts");
    if (!fs::exists(pts)) continue;
    images.push_back(read_gray(img_path));
    shapes.push_back(read_pts(pts));
  }
  std::cerr << "train " << kind << ": " << images.size() << " faces from " << data << "\n";
  const double t0 = thread_cpu_ms();
  if (kind == "lbf") {
    auto lbf = peer.dynamicCast<cv::face::FacemarkLBF>();
    int kept = 0;
    for (size_t i = 0; i < images.size(); ++i) kept += lbf->addTrainingSample(images[i], shapes[i]) ? 1 : 0;
    std::cerr << "train lbf: " << kept << " faces kept (detector found the annotated face)\n";
    lbf->training();
  } else {
    auto kaz = peer.dynamicCast<cv::face::FacemarkKazemi>();
    const int side = o.get_int("--scale", 300);
    if (!kaz->training(images, shapes, o.need("--config"), cv::Size(side, side), out))
      throw std::runtime_error("FacemarkKazemi::training failed");
  }
  std::cerr << "train " << kind << ": done in " << ms_since(t0) / 60000.0 << " CPU min of the main thread -> " << out
            << "\n";
  return 0;
}

// Fits every image in a folder: detector then landmarks. Writes OUT/NAME.pts (1-based)
// for faces found, and a CSV of name,detect_ms,fit_ms (fit_ms empty when missed).
int cmd_fit(const Options& o) {
  const std::string kind = o.need("--kind");
  const fs::path out = o.need("--out");
  if (o.positional.empty()) throw std::runtime_error("fit: give an image folder");
  const int repeat = std::max(1, o.get_int("--repeat", 1));
  load_cascade(o);
  cv::setNumThreads(1);
  auto peer = make_peer(kind, o);
  peer->loadModel(o.need("--model"));
  fs::create_directories(out);
  std::ofstream csv(o.need("--times"));
  csv << "name,detect_ms,fit_ms\n";
  // FacemarkKazemi is trained on images resized to --scale x --scale and its fit is not
  // scale-free: as OpenCV's own Kazemi sample does, each image is resized to that size
  // before detection and fit, and the points are mapped back to the original image.
  const int side = kind == "kazemi" ? o.get_int("--scale", 300) : 0;
  for (const auto& img_path : images_in(o.positional.front())) {
    const cv::Mat original = read_gray(img_path);
    cv::Mat gray = original;
    if (side > 0) cv::resize(original, gray, cv::Size(side, side), 0, 0, cv::INTER_LINEAR);
    const float back_x = static_cast<float>(original.cols) / static_cast<float>(gray.cols);
    const float back_y = static_cast<float>(original.rows) / static_cast<float>(gray.rows);
    double t0 = thread_cpu_ms();
    const auto faces = detect_faces(gray);
    const double detect_ms = ms_since(t0);
    const int best = pick_face(faces, gray.size());
    const std::string name = img_path.stem().string();
    if (best < 0) {
      std::cerr << kind << ": no face in " << img_path.filename().string() << "\n";
      csv << name << ',' << detect_ms << ",\n";
      continue;
    }
    std::vector<cv::Rect> one{faces[static_cast<size_t>(best)]};
    // The timed fit runs `--repeat` times; its median is kept, as the other peers do.
    std::vector<Shape> fitted;
    std::vector<double> runs;
    bool ok = true;
    for (int r = 0; r < repeat; ++r) {
      fitted.clear();
      t0 = thread_cpu_ms();
      ok = peer->fit(gray, one, fitted) && ok;
      runs.push_back(ms_since(t0));
    }
    const double fit_ms = median(runs);
    if (!ok || fitted.empty() || fitted[0].size() != kPoints) {
      csv << name << ',' << detect_ms << ",\n";
      continue;
    }
    for (auto& p : fitted[0]) p = cv::Point2f(p.x * back_x, p.y * back_y);
    write_pts(out / (name + ".pts"), fitted[0]);
    csv << name << ',' << detect_ms << ',' << fit_ms << '\n';
  }
  return 0;
}

// Tracking-mode loop on a video, the way OpenCV's facemark demos run: every frame is
// converted to gray, the detector runs, and the peer fits the largest face. Prints
// one line: frames, median model ms/frame (fit only) and median whole-loop ms/frame
// (gray + detect + fit, decode excluded). Medians, because the machine is shared.
int cmd_track(const Options& o) {
  const std::string kind = o.need("--kind");
  load_cascade(o);
  cv::setNumThreads(1);
  auto peer = make_peer(kind, o);
  peer->loadModel(o.need("--model"));
  cv::VideoCapture cap(o.need("--video"));
  if (!cap.isOpened()) throw std::runtime_error("cannot open video " + o.need("--video"));
  const int max_frames = o.get_int("--frames", 0);
  cv::Mat frame, gray;
  std::vector<double> model_ms, loop_ms;
  int frames = 0, fitted_frames = 0;
  while (cap.read(frame) && (max_frames <= 0 || frames < max_frames)) {
    const double t_loop = thread_cpu_ms();
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
    const auto faces = detect_faces(gray);
    const int best = pick_face(faces, gray.size());
    if (best >= 0) {
      std::vector<cv::Rect> one{faces[static_cast<size_t>(best)]};
      std::vector<Shape> fitted;
      const double t_fit = thread_cpu_ms();
      if (peer->fit(gray, one, fitted)) ++fitted_frames;
      model_ms.push_back(ms_since(t_fit));
    }
    loop_ms.push_back(ms_since(t_loop));
    ++frames;
  }
  if (frames == 0) throw std::runtime_error("no frames decoded");
  std::printf("frames=%d fitted=%d model_ms=%.4f loop_ms=%.4f\n", frames, fitted_frames, median(model_ms),
              median(loop_ms));
  return 0;
}

// The image scaled to 480 rows (at most 640 columns) on a mid-gray 640x480 frame: the
// webcam-sized input on which facetrack's `bench-landmarks` times its detector.
cv::Mat vga_frame(const cv::Mat& gray) {
  cv::Mat frame(480, 640, CV_8UC1, cv::Scalar(128));
  const double s = std::min(480.0 / gray.rows, 640.0 / gray.cols);
  cv::Mat scaled;
  cv::resize(gray, scaled, cv::Size(), s, s, cv::INTER_LINEAR);
  scaled.copyTo(frame(cv::Rect((640 - scaled.cols) / 2, (480 - scaled.rows) / 2, scaled.cols, scaled.rows)));
  return frame;
}

// Times the Haar detector (the Facemark peers' detector) on the 640x480 frame of every
// image. Prints one line: frames, found (frames with a face) and the median ms.
int cmd_detect_vga(const Options& o) {
  if (o.positional.empty()) throw std::runtime_error("detect-vga: give an image folder");
  load_cascade(o);
  cv::setNumThreads(1);
  std::vector<double> runs;
  int found = 0;
  for (const auto& img_path : images_in(o.positional.front())) {
    const cv::Mat frame = vga_frame(read_gray(img_path));
    const double t0 = thread_cpu_ms();
    found += detect_faces(frame).empty() ? 0 : 1;
    runs.push_back(ms_since(t0));
  }
  std::printf("frames=%zu found=%d detect_ms=%.4f\n", runs.size(), found, median(runs));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: facemark_peer train|fit|track|detect-vga [--kind lbf|kazemi] [options]\n";
    return 2;
  }
  try {
    const std::string cmd = argv[1];
    const Options o = parse(argc, argv);
    if (cmd == "train") return cmd_train(o);
    if (cmd == "fit") return cmd_fit(o);
    if (cmd == "track") return cmd_track(o);
    if (cmd == "detect-vga") return cmd_detect_vga(o);
    std::cerr << "unknown command " << cmd << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "facemark_peer: " << e.what() << "\n";
    return 1;
  }
}
