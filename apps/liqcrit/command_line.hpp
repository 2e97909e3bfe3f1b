// Command-line parsing shared by the subcommands: the visible options, one positional argument
// and Boost.Program_options errors turned into one-line InputErrors naming the subcommand (an
// unknown option with the nearest known names); times with units (Seconds).
#pragma once

#include <boost/any.hpp>
#include <boost/program_options.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace liqcrit::app {

// Parses argv (argv[0] = the subcommand name) into a variables_map after notify(); the single
// positional argument is stored in `positionalValue` under the hidden option `positionalName`.
// An unknown option's message suggests the known options nearest to it ("did you mean").
boost::program_options::variables_map parseCommandLine(
    int argc, char** argv, const boost::program_options::options_description& visible,
    const char* positionalName, std::string& positionalValue, const std::string& command);

// The known long options of `options` nearest to `given` (with or without its dashes) by edit
// distance: those within a third of its length (at least 2 edits), closest first, at most 3.
std::vector<std::string> nearestOptions(const std::string& given,
                                        const boost::program_options::options_description& options);

// `message` with every long command-line value in it (an argument, or the VALUE of
// --option=VALUE, longer than liqcrit::shortened keeps) cut by liqcrit::shortened: Boost's
// messages, and any the library did not cut, echo a 5,000-character value whole otherwise.
std::string shortenedArguments(std::string message, int argc, char** argv);

// The message of a Boost.Program_options error, with every '%' in what it quotes of the command
// line turned into '?'. Boost 1.74 builds what() by substituting the quoted argument into its
// message template until no placeholder is left, so an argument that holds one (such as
// "--x%canonical_option%") made what() loop forever.
std::string optionsErrorMessage(const boost::program_options::error& e);

// A command-line time: seconds, or a number with a unit ("0.02 s", "20 ms", "2 min";
// io::parseDuration). po::value<Seconds>() reads it.
struct Seconds {
  double value = 0.0;
};
void validate(boost::any& out, const std::vector<std::string>& values, Seconds*, int);
std::ostream& operator<<(std::ostream& os, const Seconds& s);

}  // namespace liqcrit::app
