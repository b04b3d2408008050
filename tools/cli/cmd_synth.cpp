// `facetrack synth`: writes a synthetic landmark sequence with known truth
// (src/kernel/synthetic_sequence.h) as LM.csv, and the truth as a CSV.
#include <cstdio>
#include <memory>

#include <stdexcept>

#include "cli/command.h"
#include "common/error.h"
#include "common/model_locator.h"
#include "facetrack.h"
#include "kernel/synthetic_sequence.h"

namespace {

int run_synth(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--scenario", "--noise", "--seed", "--out", "--truth"});
  if (args.has("--help") || !args.has("--out")) {
    std::printf("usage: facetrack synth --out LM.csv [--truth TRUTH.csv] [--scenario sweep|static|step|ramp|lids]\n"
                "                       [--noise PX] [--seed N]   (640x480, 30 fps, focal 640)\n");
    return args.has("--help") ? 0 : 2;
  }
  ft::FaceBasis basis(ft::load_candide3(ft::locate_model(nullptr, "candide3.wfm")));
  ft::SyntheticSpec spec;
  spec.scenario = args.get("--scenario", "sweep");
  spec.noise_px = args.get_double("--noise", 1.5);
  spec.seed = static_cast<uint32_t>(args.get_int("--seed", 1));
  std::vector<ft::SyntheticFrame> frames = ft::make_synthetic_sequence(basis, spec);

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> lm(std::fopen(args.get("--out").c_str(), "w"), std::fclose);
  if (!lm) throw ft::Error(ft::Status::kIo, "cannot write " + args.get("--out"));
  std::fprintf(lm.get(), "frame,timestamp_us");
  for (int i = 0; i < ft::kLandmarkCount; ++i) std::fprintf(lm.get(), ",x%d,y%d", i, i);
  std::fprintf(lm.get(), "\n");
  for (size_t k = 0; k < frames.size(); ++k) {
    std::fprintf(lm.get(), "%zu,%lld", k + 1, static_cast<long long>(frames[k].input.timestamp_us));
    for (const auto& p : frames[k].input.points)
      std::fprintf(lm.get(), ",%.3f,%.3f", static_cast<double>(p[0]), static_cast<double>(p[1]));
    std::fprintf(lm.get(), "\n");
  }
  if (args.has("--truth")) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> t(std::fopen(args.get("--truth").c_str(), "w"), std::fclose);
    if (!t) throw ft::Error(ft::Status::kIo, "cannot write " + args.get("--truth"));
    std::fprintf(t.get(), "frame,yaw,pitch,roll,tx_mm,ty_mm,tz_mm");
    for (int a = 0; a < FT_AU_COUNT; ++a) std::fprintf(t.get(), ",%s", ft_au_name(a));
    std::fprintf(t.get(), "\n");
    for (size_t k = 0; k < frames.size(); ++k) {
      const auto& f = frames[k];
      std::fprintf(t.get(), "%zu,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f", k + 1, f.rotation_deg[0], f.rotation_deg[1],
                   f.rotation_deg[2], f.translation_mm[0], f.translation_mm[1], f.translation_mm[2]);
      for (double v : f.au) std::fprintf(t.get(), ",%.4f", v);
      std::fprintf(t.get(), "\n");
    }
  }
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("synth", "write a synthetic landmark sequence with known pose/AU truth (LM.csv)", run_synth);
