#include "capi/firewall.h"
#include "capi/status_map.h"

#include <new>
#include <opencv2/core.hpp>

#include "common/error.h"

namespace ft {

namespace {
thread_local std::string t_last_error;
}

const char* thread_last_error() { return t_last_error.c_str(); }

ft_status record_failure(std::string* handle_error, ft_status status, const std::string& message) {
  // Assigning a std::string can itself throw bad_alloc; the firewall must not.
  try {
    t_last_error = message;
    if (handle_error != nullptr) *handle_error = message;
  } catch (...) {
  }
  return status;
}

ft_status translate_current_exception(std::string* handle_error) noexcept {
  try {
    throw;
  } catch (const Error& e) {
    return record_failure(handle_error, public_status(e.status()), e.what());
  } catch (const cv::Exception& e) {
    return record_failure(handle_error, FT_ERR_INTERNAL, std::string("OpenCV error: ") + e.what());
  } catch (const std::bad_alloc&) {
    return record_failure(handle_error, FT_ERR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return record_failure(handle_error, FT_ERR_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return record_failure(handle_error, FT_ERR_INTERNAL, "internal error: unknown exception");
  }
}

}  // namespace ft
