// Outputs that are never left damaged under their final name: an OutputFile writes to
// PATH.partial and commit() renames it onto PATH once everything is written and closed. A run
// that fails or is killed leaves at most PATH.partial (with what it had written), never a
// truncated PATH. Paths that are not regular files (/dev/stdout, a pipe) are written in place.
// Every write is checked: a full disk or a closed pipe gives one InputError naming the option
// and the path, never a silently truncated result.
#pragma once

#include <fstream>
#include <string>

namespace liqcrit::io {

class OutputFile {
 public:
  OutputFile(std::string option, std::string path);
  ~OutputFile();  // an uncommitted file stays as PATH.partial
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Where a writer that opens by name (netCDF) must write.
  const std::string& writePath() const { return writePath_; }
  // The stream, for text outputs (opened on first use).
  std::ostream& stream();
  // Throws InputError when the stream has failed (after a flush).
  void check();
  // Flushes and closes the stream (if any), then renames the file onto its final name.
  void commit();

 private:
  std::string option_, path_, writePath_;
  std::ofstream os_;
  bool opened_ = false, committed_ = false;
};

// Throws when stdout could not take everything written to it (a full disk, a closed pipe).
void checkStdout();

// Throws when `output` names the same file as `input` (analyze in.csv --json in.csv).
void refuseOverwritingInput(const std::string& option, const std::string& output,
                            const std::string& input);

}  // namespace liqcrit::io
