#include <clearstep/geometry/atomic_file.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>
#include <stdexcept>

namespace clearstep {

namespace {

std::string errnoText(int error) { return std::strerror(error); }

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& text,
                         const std::string& caller) {
  const std::string prefix = caller + "(): " + path + ": ";
  thread_local std::mt19937_64 rng(std::random_device{}() ^
                                   (static_cast<std::uint64_t>(::getpid()) << 32));
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    std::ostringstream name;
    name << path << ".tmp-" << std::hex << rng();
    tmp = name.str();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST)
      throw std::runtime_error(prefix + "cannot create the temporary file " + tmp + ": " +
                               errnoText(errno));
  }
  if (fd < 0) throw std::runtime_error(prefix + "cannot create a temporary file beside it");
  auto abandon = [&](const std::string& what) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error(prefix + what + ": " + errnoText(error));
  };
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t written = ::write(fd, text.data() + done, text.size() - done);
    if (written < 0) {
      if (errno == EINTR) continue;
      abandon("cannot write the temporary file " + tmp);
    }
    done += static_cast<std::size_t>(written);
  }
  if (::fsync(fd) != 0) abandon("cannot flush the temporary file " + tmp);
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) abandon("cannot close the temporary file " + tmp);
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    abandon("cannot rename the temporary file " + tmp + " over the target");
  // Make the rename durable (best effort: a failure here does not undo the write).
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace clearstep
