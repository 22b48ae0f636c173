#include "store/ledger.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "codec/bytes.h"
#include "store/record_checksum.h"
#include "store/store.h"

namespace swarm::store {

namespace {

using codec::ByteReader;
using codec::ByteWriter;

constexpr char kMagic[8] = {'S', 'W', 'M', 'L', 'D', 'G', '0', '1'};
constexpr size_t kRecordBytes = 40;

std::string encode(const Ledger& l) {
  ByteWriter w;
  w.put_array(kMagic, 8);
  w.put(l.commits);
  w.put(l.job_seq);
  w.put(l.replay_seq);
  w.put(crc64(w.bytes().data(), w.bytes().size()));
  return w.bytes();
}

}  // namespace

LedgerFile::~LedgerFile() {
  if (fd_ >= 0) ::close(fd_);
}

void LedgerFile::open(const std::filesystem::path& path) {
  const bool existed = std::filesystem::exists(path);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw StoreError("cannot open " + path.string() + " (" + std::strerror(errno) + ")");
  if (!existed) {
    // the file's name is durable before anything relies on it
    const int dir = ::open(path.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
    state_ = State::kMissing;
    return;
  }
  std::string bytes(kRecordBytes, '\0');
  const ssize_t n = ::pread(fd_, &bytes[0], kRecordBytes, 0);
  if (n == 0) {
    state_ = State::kEmpty;  // made, never written (a crash right after the first open), or emptied
    return;
  }
  ByteReader r(bytes);
  char magic[8];
  r.get_array(magic, 8);
  Ledger l;
  l.commits = r.get<uint64_t>();
  l.job_seq = r.get<int64_t>();
  l.replay_seq = r.get<int64_t>();
  const uint64_t crc = r.get<uint64_t>();
  if (n != static_cast<ssize_t>(kRecordBytes) || std::memcmp(magic, kMagic, 8) != 0 ||
      crc != crc64(bytes.data(), kRecordBytes - 8)) {
    state_ = State::kDamaged;
    return;
  }
  state_ = State::kOk;
  last_ = l;
}

void LedgerFile::write(const Ledger& l) {
  const std::string bytes = encode(l);
  if (::pwrite(fd_, bytes.data(), bytes.size(), 0) != static_cast<ssize_t>(bytes.size()) ||
      ::fdatasync(fd_) != 0)
    throw StoreError(std::string("the ledger cannot be written (") + std::strerror(errno) + ")",
                     errno == ENOSPC ? 13 /* SQLITE_FULL */ : 10 /* SQLITE_IOERR */);
  last_ = l;
}

std::string record_id(const char* kind, int64_t seq) {
  char id[48];
  std::snprintf(id, sizeof id, "%s-%06lld", kind, static_cast<long long>(seq));
  return id;
}

}  // namespace swarm::store
