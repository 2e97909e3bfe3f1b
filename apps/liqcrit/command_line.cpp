#include "command_line.hpp"

#include <algorithm>
#include <cstddef>

#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"

namespace po = boost::program_options;

namespace liqcrit::app {

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string withoutDashes(const std::string& s) {
  std::string t = s.substr(0, s.find('='));
  return t.substr(std::min(t.find_first_not_of('-'), t.size()));
}

// Boost's message for a time it cannot read, with the option's name filled in by po::store.
class BadDuration : public po::error_with_option_name {
 public:
  explicit BadDuration(const std::string& value)
      : po::error_with_option_name(
            "'%value%' for option '%canonical_option%' is not a time: expected seconds or a "
            "number with a unit ('0.02 s', '20 ms')") {
    set_substitute("value", value);
  }
};

}  // namespace

std::vector<std::string> nearestOptions(const std::string& given,
                                        const po::options_description& options) {
  const std::string name = withoutDashes(given);
  std::vector<std::pair<std::size_t, std::string>> near;
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  for (const auto& o : options.options()) {
    const std::string known = o->long_name();
    if (known.empty()) continue;
    std::size_t d = editDistance(name, known);
    // A prefix of a known option (--sigma for --sigma-n) is near too.
    if (name.size() >= 3 && known.rfind(name, 0) == 0) d = std::min<std::size_t>(d, 1);
    if (d <= limit) near.emplace_back(d, "--" + known);
  }
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (std::size_t k = 0; k < near.size() && k < 3; ++k) out.push_back(near[k].second);
  return out;
}

namespace {

// A copy of the error whose substitutions (the quoted arguments) hold no '%', so that what()
// cannot find a placeholder in what it substitutes.
struct QuotedWithoutPercent : po::error_with_option_name {
  explicit QuotedWithoutPercent(const po::error_with_option_name& e)
      : po::error_with_option_name(e) {
    for (auto& entry : m_substitutions)
      for (char& c : entry.second)
        if (c == '%') c = '?';
  }
};

}  // namespace

std::string optionsErrorMessage(const po::error& e) {
  if (const auto* named = dynamic_cast<const po::error_with_option_name*>(&e))
    return QuotedWithoutPercent(*named).what();
  return e.what();
}

std::string shortenedArguments(std::string message, int argc, char** argv) {
  std::vector<std::string> values;
  for (int a = 0; a < argc; ++a) {
    const std::string arg = argv[a];
    values.push_back(arg);
    const std::size_t eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) values.push_back(arg.substr(eq + 1));
  }
  // Longest first, so that a value containing another is cut whole.
  std::sort(values.begin(), values.end(),
            [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  for (const std::string& v : values) {
    const std::string cut = shortened(v);
    if (cut.size() >= v.size()) continue;
    for (std::size_t at = message.find(v); at != std::string::npos;
         at = message.find(v, at + cut.size()))
      message.replace(at, v.size(), cut);
  }
  return message;
}

po::variables_map parseCommandLine(int argc, char** argv, const po::options_description& visible,
                                   const char* positionalName, std::string& positionalValue,
                                   const std::string& command) {
  po::options_description hidden;
  hidden.add_options()(positionalName, po::value(&positionalValue));
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description pos;
  pos.add(positionalName, 1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::unknown_option& e) {
    std::string hint;
    for (const std::string& n : nearestOptions(e.get_option_name(), visible))
      hint += (hint.empty() ? "; did you mean " : " or ") + n;
    throw InputError(command + ": " + shortenedArguments(optionsErrorMessage(e), argc, argv) +
                     (hint.empty() ? "" : hint + "?") + " (see liqcrit " + command + " --help)");
  } catch (const po::error& e) {
    throw InputError(command + ": " + shortenedArguments(optionsErrorMessage(e), argc, argv) +
                     " (see liqcrit " + command + " --help)");
  }
  return vm;
}

void validate(boost::any& out, const std::vector<std::string>& values, Seconds*, int) {
  po::validators::check_first_occurrence(out);
  const std::string& s = po::validators::get_single_string(values);
  try {
    out = Seconds{io::parseDuration(s, "time")};
  } catch (const InputError&) {
    throw BadDuration(s);
  }
}

std::ostream& operator<<(std::ostream& os, const Seconds& s) {
  return os << s.value << " s";
}

}  // namespace liqcrit::app
