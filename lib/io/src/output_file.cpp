#include "liqcrit/io/output_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <utility>

#include "liqcrit/error.hpp"

namespace liqcrit::io {

namespace {
std::string reason() {
  return errno != 0 ? std::string(" (") + std::strerror(errno) + ")" : std::string();
}
}  // namespace

OutputFile::OutputFile(std::string option, std::string path)
    : option_(std::move(option)), path_(std::move(path)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool special = fs::exists(path_, ec) && !fs::is_regular_file(path_, ec);
  writePath_ = special ? path_ : path_ + ".partial";
}

OutputFile::~OutputFile() = default;

std::ostream& OutputFile::stream() {
  if (!opened_) {
    errno = 0;
    os_.open(writePath_, std::ios::binary | std::ios::trunc);
    if (!os_) throw InputError(option_ + " " + path_ + ": cannot open for writing" + reason());
    opened_ = true;
  }
  return os_;
}

void OutputFile::check() {
  if (!opened_) return;
  errno = 0;
  os_.flush();
  if (!os_) throw InputError(option_ + " " + path_ + ": write failed" + reason());
}

void OutputFile::commit() {
  if (committed_) return;
  if (opened_) {
    check();
    errno = 0;
    os_.close();
    if (!os_) throw InputError(option_ + " " + path_ + ": close failed" + reason());
  }
  if (writePath_ != path_) {
    std::error_code ec;
    std::filesystem::rename(writePath_, path_, ec);
    if (ec)
      throw InputError(option_ + " " + path_ + ": cannot rename " + writePath_ + " onto it (" +
                       ec.message() + ")");
  }
  committed_ = true;
}

void checkStdout() {
  errno = 0;
  std::cout.flush();
  if (!std::cout) throw InputError("stdout: write failed" + reason());
}

void refuseOverwritingInput(const std::string& option, const std::string& output,
                            const std::string& input) {
  std::error_code ec;
  if (!output.empty() && output != "-" && std::filesystem::equivalent(output, input, ec))
    throw InputError(option + " " + output + ": is the input file; choose another name");
}

}  // namespace liqcrit::io
