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

// A scene, study or packing file: a regular, non-empty file of at most 64 MiB (a device such as
// /dev/zero would be read forever). `what` names it in messages ("scene", "study").
std::string readText(const std::string& path, const char* what);

}  // namespace liqcrit::app
