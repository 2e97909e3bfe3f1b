// Checkpoint files (checkpoint.hpp): "liqcrit-checkpoint 1\n", then blocks of
// [name length u32][name][element size u32][count u64][bytes].
#include "liqcrit/sim/checkpoint.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "liqcrit/error.hpp"

namespace liqcrit::sim {

namespace {
const std::string kMagic = "liqcrit-checkpoint 1\n";

template <class T>
void append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
}  // namespace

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
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    os << kMagic << bytes_;
    os.flush();
    if (!os) throw InputError("checkpoint " + tmp + ": cannot write");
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
  bytes_ = os.str();
  if (bytes_.compare(0, kMagic.size(), kMagic) != 0)
    throw InputError("checkpoint " + path + ": not a liqcrit checkpoint");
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
