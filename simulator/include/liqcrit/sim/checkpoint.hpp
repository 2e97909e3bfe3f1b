// Checkpoints: the whole state of a run in one binary file, written to NAME.partial and renamed,
// so a checkpoint on disk is always complete. A checkpoint holds named blocks in a fixed order
// (the run's phase and loop cursors and counters, run_checkpoint.hpp; the World's grains, pair
// list and walls; the fluid stage); the reader checks every name and size and names the file and
// block in its one-line error. A last block holds a checksum (FNV-1a 64) of everything before it,
// checked when the file is opened: a damaged checkpoint is refused before any block is read. The
// format is this build's memory layout (little-endian doubles, the structs as they are): a
// checkpoint is for continuing a run with the same liqcrit, not an archive. There is no random
// generator to save: the run draws random numbers only when it generates the packing, before the
// first checkpoint.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace liqcrit::sim {

// FNV-1a 64 of `size` bytes (the checkpoint's checksum; also the run identity's hash).
std::uint64_t checkpointChecksum(const char* data, std::size_t size);

// Takes an exclusive advisory lock (flock) on `lockPath`, creating it, for the life of the
// process (the descriptor is closed on exec, and at exit the lock goes). Throws InputError
// "`what` is in use by another liqcrit process" when another process holds it.
void lockForThisProcess(const std::string& lockPath, const std::string& what);

class CheckpointWriter {
 public:
  template <class T>
  void put(const std::string& name, const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    block(name, &value, sizeof(T), 1);
  }
  template <class T>
  void put(const std::string& name, const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    block(name, values.data(), sizeof(T), values.size());
  }
  // The same call as CheckpointReader::io, so that one member list serves both directions.
  template <class T>
  void io(const std::string& name, const T& value) {
    put(name, value);
  }
  void putText(const std::string& name, const std::string& text) {
    block(name, text.data(), 1, text.size());
  }
  // Writes path.partial, then renames it to path (throws InputError naming the path).
  void save(const std::string& path) const;

 private:
  void block(const std::string& name, const void* data, std::size_t size, std::size_t count);
  std::string bytes_;
};

class CheckpointReader {
 public:
  explicit CheckpointReader(const std::string& path);  // throws InputError
  // A checkpoint held in memory (`name` stands for the file in messages; the fuzz target).
  static CheckpointReader fromBytes(const std::string& name, std::string bytes);
  template <class T>
  void get(const std::string& name, T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::string& b = block(name, sizeof(T), false);
    std::memcpy(&value, b.data(), sizeof(T));
  }
  template <class T>
  void get(const std::string& name, std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::string& b = block(name, sizeof(T), true);
    values.resize(b.size() / sizeof(T));
    if (!values.empty()) std::memcpy(values.data(), b.data(), b.size());
  }
  template <class T>
  void io(const std::string& name, T& value) {
    get(name, value);
  }
  std::string getText(const std::string& name) { return block(name, 1, true); }
  const std::string& path() const { return path_; }
  // The format version in the file's first line: 3 (this build's), or 2 (read for old runs).
  int version() const { return version_; }
  // Whether every block has been read (optional blocks at the end: the velocity profile's).
  bool atEnd() const { return at_ >= bytes_.size(); }

 private:
  CheckpointReader() = default;
  void setBytes(std::string bytes);  // checks the magic and the checksum
  // The next block, which must be `name` with elements of `size` bytes (one unless `array`).
  const std::string& block(const std::string& name, std::size_t size, bool array);
  std::string path_, bytes_, current_;
  std::size_t at_ = 0;
  int version_ = 0;
};

}  // namespace liqcrit::sim
