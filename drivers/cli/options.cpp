// options.cpp: the shared command-line parser: options, values, positionals and their errors.
#include "drivers/cli/options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace gyrorts::cli {

namespace {

std::string quoted(std::string_view text) {
  return "'" + std::string(text) + "'";
}

const option* find_option(std::span<const option> options, std::string_view name) {
  const auto it =
      std::find_if(options.begin(), options.end(), [&](const option& o) { return o.name == name; });
  return it == options.end() ? nullptr : &*it;
}

}  // namespace

bool parsed_args::has(std::string_view name) const {
  return std::any_of(values.begin(), values.end(), [&](const auto& v) { return v.first == name; });
}

std::optional<std::string> parsed_args::get(std::string_view name) const {
  for (const auto& [n, v] : values)
    if (n == name) return v;
  return std::nullopt;
}

std::vector<std::string> parsed_args::all(std::string_view name) const {
  std::vector<std::string> out;
  for (const auto& [n, v] : values)
    if (n == name) out.push_back(v);
  return out;
}

parsed_args parse(std::span<const std::string> args, std::span<const option> options,
                  bool allow_positionals) {
  parsed_args out;
  for (const auto& a : args) {
    if (a == "--") break;
    if (a == "--help" || a == "-h") out.help = true;
    if (a == "--version") out.version = true;
  }
  if (out.help || out.version) return out;

  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--") {
      if (!allow_positionals && i + 1 < args.size())
        throw usage_error("unexpected argument " + quoted(args[i + 1]));
      out.positionals.insert(out.positionals.end(), args.begin() + static_cast<long>(i) + 1,
                             args.end());
      break;
    }
    if (a.size() < 3 || a.compare(0, 2, "--") != 0) {
      if (!allow_positionals) throw usage_error("unexpected argument " + quoted(a));
      out.positionals.push_back(a);
      continue;
    }
    const auto eq = a.find('=');
    const std::string name = a.substr(0, eq);
    const option* o = find_option(options, name);
    if (o == nullptr) throw usage_error("unknown option " + quoted(name));
    if (!o->repeatable && out.has(name))
      throw usage_error("option " + quoted(name) + " given twice");
    if (o->value_name.empty()) {
      if (eq != std::string::npos) throw usage_error("option " + quoted(name) + " takes no value");
      out.values.emplace_back(name, "");
      continue;
    }
    if (eq != std::string::npos) {
      out.values.emplace_back(name, a.substr(eq + 1));
      continue;
    }
    if (i + 1 >= args.size() || args[i + 1].compare(0, 2, "--") == 0)
      throw usage_error("option " + quoted(name) + " needs a value (" + std::string(o->value_name) +
                        ")");
    out.values.emplace_back(name, args[++i]);
  }
  return out;
}

parsed_args parse(std::span<char* const> args, std::span<const option> options,
                  bool allow_positionals) {
  const std::vector<std::string> copy(args.begin(), args.end());
  return parse(std::span<const std::string>(copy), options, allow_positionals);
}

double to_double(std::string_view name, std::string_view text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() ||
      !std::isfinite(value))
    throw usage_error("option " + quoted(name) + ": " + quoted(text) + " is not a number");
  return value;
}

std::int64_t to_integer(std::string_view name, std::string_view text, std::int64_t min,
                        std::int64_t max) {
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || value < min ||
      value > max)
    throw usage_error("option " + quoted(name) + ": expected an integer " + std::to_string(min) +
                      ".." + std::to_string(max) + ", got " + quoted(text));
  return value;
}

int report_usage_error(std::ostream& err, std::string_view program, std::string_view message,
                       std::string_view usage_line) {
  err << program << ": " << message << "\n" << usage_line << "\n";
  return exit_usage;
}

std::string_view first_line(std::string_view text) {
  return text.substr(0, text.find('\n'));
}

}  // namespace gyrorts::cli
