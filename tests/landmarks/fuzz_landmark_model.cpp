// libFuzzer target: arbitrary bytes through the landmark model parser. Half of
// the inputs get a valid header (of a readable version) and checksum, so
// mutations reach the payload parser too. Anything but a model or an ft::Error (a crash, another exception,
// a sanitizer report) is a bug.
#include <cstdint>
#include <cstring>
#include <string>

#include "common/error.h"
#include "landmarks/sdm_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  bool fix = (data[0] & 1) != 0;
  std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (fix && bytes.size() >= 24) {
    std::memcpy(&bytes[0], "FTLM", 4);
    // Every readable format: version 1 payloads lack the stages' descriptor
    // normalisation, versions 1-2 the shape prior, 1-3 where it applies, 1-4
    // the detection lead.
    uint32_t version = ft::kOldestModelVersion + static_cast<uint32_t>((data[0] >> 1) & 7u) %
                                                     (ft::kModelVersion - ft::kOldestModelVersion + 1);
    std::memcpy(&bytes[4], &version, 4);
    uint64_t payload = bytes.size() - 24;
    std::memcpy(&bytes[8], &payload, 8);
    uint64_t sum = ft::fnv1a64(bytes.data() + 24, payload);
    std::memcpy(&bytes[16], &sum, 8);
  }
  try {
    ft::SdmModel m = ft::parse_model(bytes, "fuzz");
    if (m.stages.empty()) __builtin_trap();  // the parser promises at least one stage
  } catch (const ft::Error&) {
  }
  return 0;
}
