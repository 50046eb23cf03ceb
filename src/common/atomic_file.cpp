#include "common/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/check.h"

namespace pointing {

namespace {
std::filesystem::path TemporaryBeside(const std::filesystem::path& path) {
  return path.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}
}  // namespace

void CheckWritable(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw FileError(path.string(), "", "cannot write: it is a folder");
  const std::filesystem::path tmp = TemporaryBeside(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw FileError(path.string(), "", std::string("cannot write: ") + std::strerror(errno));
  }
  std::filesystem::remove(tmp, ec);
}

void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path tmp = TemporaryBeside(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw FileError(path.string(), "", std::string("cannot write: ") + std::strerror(errno));
    try {
      write(out);
    } catch (...) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw;
    }
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw FileError(path.string(), "", "write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw FileError(path.string(), "", "cannot rename temporary file into place");
  }
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  WriteFileAtomically(path, [&](std::ostream& out) { out << content; });
}

void CreateOutputFolder(const std::filesystem::path& dir, const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw FileError(dir.string(), "", "cannot create the " + what + " folder: " + ec.message());
}

std::string ReadTextFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path.string(), "", "file not found");
  // A folder opens as a stream and fails only on the first read.
  if (std::filesystem::is_directory(path, ec))
    throw FileError(path.string(), "", "cannot read the file: it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError(path.string(), "",
                    std::string("cannot read the file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw FileError(path.string(), "", "cannot read the file: read error");
  return ss.str();
}

}  // namespace pointing
