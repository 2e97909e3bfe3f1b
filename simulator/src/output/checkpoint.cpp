// Checkpoint files (checkpoint.hpp): "liqcrit-checkpoint 3\n" (2: written before the compaction
// had checkpoints; still read, see run_checkpoint.hpp), then blocks of
// [name length u32][name][element size u32][count u64][bytes], then a last block "checksum"
// holding the FNV-1a 64 hash of every byte before it (magic included), so that a damaged file
// is refused before any of it is used.
#include "liqcrit/sim/checkpoint.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "liqcrit/error.hpp"

namespace liqcrit::sim {

namespace {
const std::string kMagic = "liqcrit-checkpoint 3\n";
// Older versions this build still reads (their blocks are a subset of this version's).
const std::string kMagicV2 = "liqcrit-checkpoint 2\n";
const std::string kChecksumName = "checksum";
// The checksum block: [u32 8]["checksum"][u32 8][u64 1][u64 hash].
constexpr std::size_t kTrailerSize = 4 + 8 + 4 + 8 + 8;

template <class T>
void append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
}  // namespace

void lockForThisProcess(const std::string& lockPath, const std::string& what) {
  const int fd = ::open(lockPath.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(what + ": cannot create the lock file " + lockPath + " (" +
                     std::strerror(errno) + ")");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw InputError(what + " is in use by another liqcrit process (lock " + lockPath + ")");
  }
  // Kept open on purpose: the lock lasts until this process exits.
}

std::uint64_t checkpointChecksum(const char* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 0; k < size; ++k)
    h = (h ^ static_cast<unsigned char>(data[k])) * 1099511628211ull;
  return h;
}

void CheckpointWriter::block(const std::string& name, const void* data, std::size_t size,
                             std::size_t count) {
  append(bytes_, static_cast<std::uint32_t>(name.size()));
  bytes_ += name;
  append(bytes_, static_cast<std::uint32_t>(size));
  append(bytes_, static_cast<std::uint64_t>(count));
  bytes_.append(static_cast<const char*>(data), size * count);
}

void CheckpointWriter::save(const std::string& path) const {
  const std::string tmp = path + ".partial";
  {
    std::string all = kMagic + bytes_;
    const std::uint64_t sum = checkpointChecksum(all.data(), all.size());
    append(all, static_cast<std::uint32_t>(kChecksumName.size()));
    all += kChecksumName;
    append(all, static_cast<std::uint32_t>(sizeof sum));
    append(all, std::uint64_t{1});
    append(all, sum);
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    os << all;
    os.flush();
    if (!os) {
      const int err = errno;
      os.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);  // no partial checkpoint left behind
      throw InputError("checkpoint " + tmp + ": cannot write (" + std::strerror(err) + ")");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError("checkpoint " + path + ": cannot replace (" + ec.message() + ")");
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("checkpoint " + path + ": cannot open");
  std::ostringstream os;
  os << in.rdbuf();
  setBytes(os.str());
}

CheckpointReader CheckpointReader::fromBytes(const std::string& name, std::string bytes) {
  CheckpointReader r;
  r.path_ = name;
  r.setBytes(std::move(bytes));
  return r;
}

void CheckpointReader::setBytes(std::string bytes) {
  bytes_ = std::move(bytes);
  const std::string kOld = "liqcrit-checkpoint ";
  version_ = bytes_.compare(0, kMagic.size(), kMagic) == 0       ? 3
             : bytes_.compare(0, kMagicV2.size(), kMagicV2) == 0 ? 2
                                                                 : 0;
  if (version_ == 0)
    throw InputError("checkpoint " + path_ +
                     (bytes_.compare(0, kOld.size(), kOld) == 0
                          ? ": written by another version of liqcrit"
                          : ": not a liqcrit checkpoint"));
  if (bytes_.size() < kMagic.size() + kTrailerSize)
    throw InputError("checkpoint " + path_ + ": truncated file (no checksum)");
  const std::size_t body = bytes_.size() - kTrailerSize;
  std::uint32_t len = 0, elem = 0;
  std::uint64_t count = 0, sum = 0;
  std::memcpy(&len, bytes_.data() + body, 4);
  std::memcpy(&elem, bytes_.data() + body + 12, 4);
  std::memcpy(&count, bytes_.data() + body + 16, 8);
  std::memcpy(&sum, bytes_.data() + body + 24, 8);
  if (len != kChecksumName.size() || bytes_.compare(body + 4, 8, kChecksumName) != 0 || elem != 8 ||
      count != 1)
    throw InputError("checkpoint " + path_ + ": truncated file (no checksum)");
  if (sum != checkpointChecksum(bytes_.data(), body))
    throw InputError("checkpoint " + path_ + ": checksum mismatch (damaged file?)");
  bytes_.resize(body);
  at_ = kMagic.size();
}

const std::string& CheckpointReader::block(const std::string& name, std::size_t size, bool array) {
  auto fail = [&](const std::string& what) {
    throw InputError("checkpoint " + path_ + ": block " + name + ": " + what);
  };
  auto take = [&](void* out, std::size_t n) {
    if (bytes_.size() - at_ < n) fail("truncated file");
    std::memcpy(out, bytes_.data() + at_, n);
    at_ += n;
  };
  std::uint32_t len = 0, elem = 0;
  std::uint64_t count = 0;
  take(&len, sizeof len);
  if (bytes_.size() - at_ < len) fail("truncated file");
  const std::string found = bytes_.substr(at_, len);
  at_ += len;
  if (found != name) fail("found " + found + " instead (a checkpoint of another version?)");
  take(&elem, sizeof elem);
  take(&count, sizeof count);
  if (elem != size || (!array && count != 1)) fail("unexpected element size or count");
  if (count > (bytes_.size() - at_) / (size ? size : 1)) fail("truncated file");
  current_ = bytes_.substr(at_, static_cast<std::size_t>(count) * size);
  at_ += static_cast<std::size_t>(count) * size;
  return current_;
}

}  // namespace liqcrit::sim
