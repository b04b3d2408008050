// Entry point of the `facetrack` CLI: dispatches to the registered subcommands.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>

#include "capi/status_map.h"
#include "cli/command.h"
#include "common/error.h"
#include "facetrack.h"

namespace ft::cli {

std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> commands;
  return commands;
}

Args::Args(int argc, char** argv, const std::vector<std::string>& flags_with_values,
           const std::vector<std::string>& switches) {
  auto listed = [](const std::vector<std::string>& list, const std::string& f) {
    return std::find(list.begin(), list.end(), f) != list.end();
  };
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h") a = "--help";
    if (a.rfind("--", 0) != 0 || a == "--") {
      positional_.push_back(a);
      continue;
    }
    std::string name = a, value;
    size_t eq = a.find('=');
    bool inline_value = eq != std::string::npos;
    if (inline_value) {
      name = a.substr(0, eq);
      value = a.substr(eq + 1);
    }
    if (listed(flags_with_values, name)) {
      if (!inline_value) {
        if (i + 1 >= argc) throw UsageError(name + " needs a value");
        value = argv[++i];
      }
      values_[name] = value;
      all_values_[name].push_back(value);
    } else if (name == "--help" || listed(switches, name)) {
      if (inline_value) throw UsageError(name + " takes no value");
      values_[name] = "1";
    } else {
      throw UsageError("unknown option " + name + " (--help lists the options)");
    }
  }
}

bool Args::has(const std::string& flag) const { return values_.count(flag) != 0; }

std::vector<std::string> Args::get_all(const std::string& flag) const {
  auto it = all_values_.find(flag);
  return it == all_values_.end() ? std::vector<std::string>{} : it->second;
}

std::string Args::get(const std::string& flag, const std::string& fallback) const {
  auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

double Args::get_double(const std::string& flag, double fallback) const {
  if (!has(flag)) return fallback;
  const std::string v = get(flag);
  char* end = nullptr;
  double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0') throw UsageError(flag + ": '" + v + "' is not a number");
  return d;
}

long Args::get_int(const std::string& flag, long fallback) const {
  if (!has(flag)) return fallback;
  const std::string v = get(flag);
  char* end = nullptr;
  long n = std::strtol(v.c_str(), &end, 10);
  if (end == v.c_str() || *end != '\0') throw UsageError(flag + ": '" + v + "' is not an integer");
  return n;
}

}  // namespace ft::cli

namespace {

void print_usage() {
  std::printf("facetrack %u.%u.%u - real-time 3D face tracking\n\nusage: facetrack <command> [options]\n\n",
              FT_VERSION_MAJOR, FT_VERSION_MINOR, FT_VERSION_PATCH);
  for (const auto& [name, command] : ft::cli::registry())
    std::printf("  %-16s %s\n", name.c_str(), command.summary.c_str());
  std::printf("\n'facetrack <command> --help' describes a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    print_usage();
    return argc < 2 ? 2 : 0;
  }
  if (std::string(argv[1]) == "--version") {
    std::printf("%u.%u.%u\n", FT_VERSION_MAJOR, FT_VERSION_MINOR, FT_VERSION_PATCH);
    return 0;
  }
  auto& commands = ft::cli::registry();
  auto it = commands.find(argv[1]);
  if (it == commands.end()) {
    std::fprintf(stderr, "facetrack: unknown command '%s'\n\n", argv[1]);
    print_usage();
    return 2;
  }
  try {
    return it->second.run(argc - 1, argv + 1);
  } catch (const ft::cli::UsageError& e) {
    std::fprintf(stderr, "facetrack %s: %s\n", argv[1], e.what());
    return 2;
  } catch (const ft::Error& e) {
    std::fprintf(stderr, "facetrack %s: %s (%s)\n", argv[1], e.what(), ft_status_string(ft::public_status(e.status())));
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facetrack %s: %s\n", argv[1], e.what());
    return 1;
  }
}
