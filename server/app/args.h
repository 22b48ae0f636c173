// Command-line parsing for `swarmmap`: strict, every mistake names the argument (exit code 2).
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::app {

// Bad usage: printed with the command's usage hint, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

// "--name value" options and "--flag" switches after the sub-command.
class Args {
 public:
  // `with_value` and `switches` list the accepted options (without the leading "--").
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& with_value,
       const std::vector<std::string>& switches);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  std::string str(const std::string& name, const std::string& fallback) const;
  std::string required(const std::string& name) const;
  int64_t integer(const std::string& name, int64_t fallback, int64_t lo, int64_t hi) const;
  uint64_t u64(const std::string& name, uint64_t fallback) const;
  double number(const std::string& name, double fallback, double lo, double hi) const;
  // "a,b,c" of integers in [lo, hi]
  std::vector<int64_t> integer_list(const std::string& name, const std::vector<int64_t>& fallback,
                                    int64_t lo, int64_t hi, size_t max_items) const;
  // "a,b,c" of names (empty items dropped), at most max_items
  std::vector<std::string> names(const std::string& name, const std::string& fallback,
                                 size_t max_items) const;
  // "a,b" of numbers in [lo, hi]
  std::vector<double> number_list(const std::string& name, size_t count, double lo,
                                  double hi) const;
  bool on_off(const std::string& name, bool fallback) const;

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, bool> flags_;
};

// Strict conversions (whole string, no trailing junk); throw UsageError naming `what`.
int64_t parse_integer(const std::string& text, const std::string& what, int64_t lo, int64_t hi);
double parse_number(const std::string& text, const std::string& what, double lo, double hi);

}  // namespace swarm::app
