#include "cli/kernel_config_args.h"

#include <algorithm>
#include <map>

#include "cli/command.h"

namespace ft::cli {

void apply_kernel_config(ft::KernelConfig& c, const std::string& list) {
  const std::map<std::string, double*> numbers = {
      {"fading_alpha", &c.fading_alpha},
      {"maneuver_gate_chi2", &c.maneuver_gate_chi2},
      {"rotation_rate_deg", &c.rotation_rate_deg},
      {"translation_rate_mm", &c.translation_rate_mm},
      {"rotation_accel_deg", &c.rotation_accel_deg},
      {"translation_accel_mm", &c.translation_accel_mm},
      {"velocity_damping_s", &c.velocity_damping_s},
      {"cv_pose_noise_fraction", &c.cv_pose_noise_fraction},
      {"maneuver_rate_boost", &c.maneuver_rate_boost},
      {"registration_shrink_tolerance", &c.registration_shrink_tolerance},
      {"registration_change_tolerance", &c.registration_change_tolerance},
      {"animation_rate", &c.animation_rate},
      {"shape_rate", &c.shape_rate},
      {"registration_view_change_deg", &c.registration_view_change_deg},
      {"repeated_view_white_fraction", &c.repeated_view_white_fraction},
      {"contour_noise_factor", &c.contour_noise_factor},
      {"contour_normal_noise_factor", &c.contour_normal_noise_factor},
      {"brow_noise_factor", &c.brow_noise_factor},
      {"unknown_origin_jaw_scale", &c.unknown_origin_jaw_scale},
      {"unknown_origin_chin_scale", &c.unknown_origin_chin_scale},
      {"unknown_origin_brow_scale", &c.unknown_origin_brow_scale},
      {"surface_jaw_scale", &c.surface_jaw_scale},
      {"surface_chin_scale", &c.surface_chin_scale},
      {"animation_prior_std", &c.animation_prior_std},
      {"mouth_corner_far_slide", &c.mouth_corner_far_slide},
      {"mouth_corner_blend", &c.mouth_corner_blend},
      {"shape_prior_std", &c.shape_prior_std},
      {"aspect_prior_std", &c.aspect_prior_std}};
  const std::map<std::string, int*> counts = {{"registration_frames", &c.registration_frames},
                                              {"registration_window", &c.registration_window},
                                              {"registration_first_frames_teach", &c.registration_first_frames_teach}};
  const std::map<std::string, bool*> flags = {{"fade_rates", &c.fade_rates},
                                              {"turn_from_line_of_sight", &c.turn_from_line_of_sight},
                                              {"rate_boost_needs_repeat", &c.rate_boost_needs_repeat},
                                              {"surface_jaw_as_contour", &c.surface_jaw_as_contour}};
  size_t start = 0;
  while (start < list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    start = comma + 1;
    const size_t eq = item.find('=');
    char* end = nullptr;
    const double value = eq == std::string::npos ? 0 : std::strtod(item.c_str() + eq + 1, &end);
    if (eq == std::string::npos || end == item.c_str() + eq + 1 || *end != '\0')
      throw UsageError("--config wants KEY=NUMBER[,KEY=NUMBER...], got '" + item + "'");
    const std::string key = item.substr(0, eq);
    if (numbers.count(key)) *numbers.at(key) = value;
    else if (flags.count(key)) *flags.at(key) = value != 0;
    else if (counts.count(key)) *counts.at(key) = static_cast<int>(value);
    else throw UsageError("--config: unknown setting '" + key + "'");
  }
}

}  // namespace ft::cli
