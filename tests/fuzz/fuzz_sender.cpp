// libFuzzer target: sender URLs through the public ft_sender_check_url (and
// the parser behind ft_sender_add), and arbitrary states - NaN, infinities,
// huge values, any tracking code - through the three encoders and the
// blendshape mapping. Any crash, sanitizer report, a datagram over the size
// limit or a blendshape outside 0..1 is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "blendshapes/blendshape_estimator.h"
#include "capi/state_map.h"
#include "common/error.h"
#include "facetrack.h"
#include "output/packets.h"
#include "output/sender_url.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t mode = data[0];
  ++data;
  --size;
  if (mode & 1) {
    std::string url(reinterpret_cast<const char*>(data), size);
    ft_status s = ft_sender_check_url(url.c_str());
    if (s != FT_OK && s != FT_ERR_INVALID_ARGUMENT) std::abort();
    if (s == FT_OK) {
      ft::SenderUrl parsed = ft::parse_sender_url(url);
      if (parsed.port == 0 || parsed.host.empty()) std::abort();
    }
    return 0;
  }
  ft::OutputFrame f;
  ft_state raw;  // arbitrary bytes as a caller's state, read as the C ABI reads one
  std::memset(&raw, 0, sizeof(raw));
  std::memcpy(&raw, data, std::min(size, sizeof(raw)));
  raw.struct_size = sizeof(raw);
  f.state = ft::core_state(raw);
  f.image_width = 640;
  f.image_height = 480;
  f.focal_px = (mode & 2) ? 0.0 : 600.0;
  ft::BlendshapeEstimator estimator(1);
  f.blendshapes = estimator.update(f.state);
  f.blendshapes = estimator.update(f.state);
  for (float v : f.blendshapes.values)
    if (!(v >= 0.0f && v <= 1.0f)) std::abort();
  for (const ft::Datagram& d : ft::encode_vmc(f, ft::VmcOptions{}, 1.0f))
    if (d.size() > ft::kMaxDatagram) std::abort();
  ft::Datagram o = ft::encode_opentrack(f);
  if (!o.empty() && o.size() != 48) std::abort();
  ft::Datagram osf = ft::encode_osf(f);
  if (!osf.empty() && osf.size() != ft::kOsfPacketSize) std::abort();
  return 0;
}
