#include "common/model_locator.h"

#include <dlfcn.h>
#include <sys/stat.h>

#include <cstdlib>

namespace ft {

namespace {

bool is_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string directory_of_this_library() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&model_search_dirs), &info) == 0 || info.dli_fname == nullptr) return {};
  std::string path(info.dli_fname);
  size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

}  // namespace

std::vector<std::string> model_search_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("FACETRACK_MODEL_DIR"); env != nullptr && *env != '\0') dirs.emplace_back(env);
  std::string lib_dir = directory_of_this_library();
  if (!lib_dir.empty()) dirs.push_back(lib_dir + "/../share/facetrack");
#ifdef FT_INSTALL_MODEL_DIR
  dirs.emplace_back(FT_INSTALL_MODEL_DIR);
#endif
#ifdef FT_SOURCE_MODEL_DIR
  dirs.emplace_back(FT_SOURCE_MODEL_DIR);
#endif
  return dirs;
}

std::string locate_model(const char* configured_path, const char* file_name) {
  if (configured_path != nullptr) return configured_path;
  for (const auto& dir : model_search_dirs()) {
    std::string candidate = dir + "/" + file_name;
    if (is_file(candidate)) return candidate;
  }
  return {};
}

}  // namespace ft
