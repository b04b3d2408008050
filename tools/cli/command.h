// The `facetrack` CLI: one program, one file per subcommand.
//
// Represents: a registry of subcommands. Each tools/cli/cmd_<name>.cpp defines a
// run function and registers it with FT_REGISTER_COMMAND; main() dispatches on
// argv[1]. Args is a tiny --flag parser shared by all subcommands so their
// options behave the same (--name value, --name=value, repeated positionals).
// Thread safety: registration happens during static initialisation only.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace ft::cli {

class Args {
 public:
  // flags_with_values: the --options that take a value; switches: those that
  // take none (--help is always one). Any other --option throws UsageError, so
  // a mistyped option is reported instead of silently ignored.
  Args(int argc, char** argv, const std::vector<std::string>& flags_with_values,
       const std::vector<std::string>& switches = {});
  bool has(const std::string& flag) const;
  std::string get(const std::string& flag, const std::string& fallback = "") const;
  double get_double(const std::string& flag, double fallback) const;
  long get_int(const std::string& flag, long fallback) const;
  // Every value of a repeatable option, in command-line order (get() gives the last).
  std::vector<std::string> get_all(const std::string& flag) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_values_;
  std::vector<std::string> positional_;
};

struct Command {
  std::string name;
  std::string summary;  // one line for `facetrack --help`
  std::function<int(int argc, char** argv)> run;  // argv[0] is the subcommand name
};

std::map<std::string, Command>& registry();

struct Registrar {
  explicit Registrar(Command c) { registry()[c.name] = std::move(c); }
};

// Thrown by parsers for a bad option value; main() prints it and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ft::cli

#define FT_CLI_CONCAT2(a, b) a##b
#define FT_CLI_CONCAT(a, b) FT_CLI_CONCAT2(a, b)
#define FT_REGISTER_COMMAND(name, summary, fn) \
  static ::ft::cli::Registrar FT_CLI_CONCAT(ft_cli_registrar_, __LINE__)({name, summary, fn})
