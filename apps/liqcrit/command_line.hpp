// Command-line parsing shared by the subcommands: the visible options, one positional argument
// and Boost.Program_options errors turned into one-line InputErrors naming the subcommand.
#pragma once

#include <boost/program_options.hpp>
#include <string>

namespace liqcrit::app {

// Parses argv (argv[0] = the subcommand name) into a variables_map after notify(); the single
// positional argument is stored in `positionalValue` under the hidden option `positionalName`.
boost::program_options::variables_map parseCommandLine(
    int argc, char** argv, const boost::program_options::options_description& visible,
    const char* positionalName, std::string& positionalValue, const std::string& command);

}  // namespace liqcrit::app
