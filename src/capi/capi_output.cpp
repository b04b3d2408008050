// Exported blendshape and sender functions: argument checks, then the
// tracker's blendshapes (src/blendshapes) or its ft::SenderHub (src/output),
// inside the exception firewall. The hub is created with the first sender and
// fed by an internal observer on the processing thread, which only copies the
// frame into the hub's mailbox.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>

#include "blendshapes/blendshape_set.h"
#include "capi/firewall.h"
#include "capi/handle.h"
#include "capi/status_map.h"
#include "capi/struct_size.h"
#include "common/error.h"

using ft::Error;
using ft::format;
using ft::guarded;
using ft::require_handle;

namespace {

ft_blendshapes to_public(const ft::BlendshapeFrame& b) {
  ft_blendshapes out;
  std::memset(&out, 0, sizeof(out));
  out.struct_size = sizeof(out);
  out.frame_index = b.frame_index;
  out.valid = b.valid ? 1 : 0;
  out.neutral_ready = b.neutral_ready ? 1 : 0;
  out.neutral_frames = b.neutral_frames;
  for (int i = 0; i < FT_BLENDSHAPE_COUNT; ++i) out.values[i] = b.values[static_cast<size_t>(i)];
  return out;
}

ft::OutputFrame output_frame(const ft::Tracker& t, const ft::TrackState& s) {
  ft::OutputFrame f;
  f.state = s;
  f.blendshapes = t.blendshapes();
  std::array<int, 2> size = t.image_size();
  f.image_width = size[0];
  f.image_height = size[1];
  f.focal_px = t.config().focal_length_px > 0 ? static_cast<double>(t.config().focal_length_px) : size[0];
  f.interpupillary_mm = t.config().interpupillary_mm;
  f.wall_time_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  return f;
}

void start_senders(ft_tracker* tracker) {
  {
    std::lock_guard<std::mutex> lock(tracker->senders_mutex);
    tracker->senders = std::make_unique<ft::SenderHub>();
  }
  ft::Tracker* t = tracker->impl.get();
  ft::SenderHub* hub = tracker->senders.get();
  tracker->sender_observer =
      t->add_observer([t, hub](const ft::TrackState& s) { hub->submit(output_frame(*t, s)); }, nullptr);
}

template <size_t N>
void copy_text(char (&dst)[N], const std::string& src) {
  size_t n = std::min(src.size(), N - 1);
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

}  // namespace

extern "C" {

FT_API const char* ft_blendshape_name(int32_t index) { return ft::blendshape_name(index); }

FT_API int32_t ft_blendshape_observed(int32_t index) {
  if (index < 0 || index >= FT_BLENDSHAPE_COUNT) return -1;
  return ft::blendshape_unobservable(index) ? 0 : 1;
}

FT_API ft_status ft_get_blendshapes(ft_tracker* tracker, ft_blendshapes* out) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    ft::require_struct_size(out, "ft_blendshapes");
    ft::write_struct_prefix(to_public(tracker->impl->blendshapes()), *out);
  });
}

FT_API ft_status ft_capture_neutral(ft_tracker* tracker) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    tracker->exclusive([](ft::Tracker& t) { t.recapture_neutral(); });
  });
}

FT_API void ft_sender_config_init(ft_sender_config* config) {
  if (config == nullptr) return;
  std::memset(config, 0, sizeof(*config));
  config->struct_size = sizeof(ft_sender_config);
  config->max_rate_hz = 60.0f;
  config->vmc_arkit_names = 1;
  config->vmc_vrm_names = 1;
}

FT_API ft_status ft_sender_check_url(const char* url) {
  return guarded(nullptr, [&] {
    if (url == nullptr) throw Error(ft::Status::kNullPointer, "sender URL is NULL");
    ft::parse_sender_url(url);
  });
}

FT_API ft_status ft_sender_add(ft_tracker* tracker, const ft_sender_config* config, int32_t* out_id) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    ft::require_struct_size(config, "ft_sender_config");
    ft_sender_config full;
    ft_sender_config_init(&full);
    ft::read_struct_prefix(*config, full);
    if (full.url == nullptr) throw Error(ft::Status::kNullPointer, "ft_sender_config.url is NULL");
    ft::SenderSettings settings;
    settings.url = full.url;
    settings.max_rate_hz = full.max_rate_hz;
    settings.vmc.arkit_names = full.vmc_arkit_names != 0;
    settings.vmc.vrm_names = full.vmc_vrm_names != 0;
    if (!tracker->senders) start_senders(tracker);
    int32_t id = tracker->senders->add(settings);
    if (out_id != nullptr) *out_id = id;
  });
}

FT_API ft_status ft_sender_remove(ft_tracker* tracker, int32_t id) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    std::lock_guard<std::mutex> lock(tracker->senders_mutex);
    if (!tracker->senders || !tracker->senders->remove(id))
      throw Error(ft::Status::kNotFound, format("ft_sender_remove: no sender with id %d on this tracker", id));
  });
}

FT_API ft_status ft_sender_get_info(ft_tracker* tracker, int32_t id, ft_sender_info* info) {
  std::string* err = tracker ? &tracker->last_error : nullptr;
  return guarded(err, [&] {
    require_handle(tracker);
    ft::require_struct_size(info, "ft_sender_info");
    ft::SenderInfo found;
    std::lock_guard<std::mutex> lock(tracker->senders_mutex);  // against a first ft_sender_add creating the hub
    if (!tracker->senders || !tracker->senders->info(id, found))
      throw Error(ft::Status::kNotFound, format("ft_sender_get_info: no sender with id %d on this tracker", id));
    ft_sender_info out;
    std::memset(&out, 0, sizeof(out));
    out.struct_size = sizeof(out);
    out.protocol = static_cast<int32_t>(found.protocol);
    copy_text(out.address, found.address);
    out.frames_sent = found.counters.frames_sent;
    out.frames_skipped = found.counters.frames_skipped;
    out.packets_sent = found.counters.packets_sent;
    out.send_errors = found.counters.send_errors;
    out.bytes_sent = found.counters.bytes_sent;
    out.last_error = ft::public_status(found.counters.last_error);
    copy_text(out.error_message, found.counters.error_message);
    ft::write_struct_prefix(out, *info);
  });
}

}  // extern "C"
