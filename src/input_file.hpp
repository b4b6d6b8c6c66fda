// Reading a whole input file (a scene PNG, a lights JSON) with the checks a
// command-line tool pointed at arbitrary paths needs: a missing file, a directory,
// a device or FIFO (which could be read forever) and an oversized file each get
// their own message, naming the path, before anything large is allocated.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace raycaster::detail {

// Reads the regular file at `path` into memory. `what` names the kind of file in
// messages ("PNG file", "lights file"). Files above max_bytes are refused without
// being read. Throws std::invalid_argument (missing file, directory, not a regular
// file, too large) or std::runtime_error (open or read failed), each naming `path`.
inline std::vector<std::uint8_t> read_input_file(const std::string& path, const char* what,
                                                 std::uint64_t max_bytes) {
    // O_NONBLOCK: opening a FIFO must not block until a writer appears; the
    // descriptor is checked with fstat before any read, so the flag never
    // matters for the regular files that are actually read.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
        const int err = errno;
        if (err == ENOENT) throw std::invalid_argument(path + ": no such file");
        if (err == ENOTDIR) throw std::invalid_argument(path + ": no such file (a parent is not a directory)");
        throw std::runtime_error(path + ": cannot open " + what + ": " + std::strerror(err));
    }
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};

    struct stat info {};
    if (::fstat(fd, &info) != 0) {
        throw std::runtime_error(path + ": cannot inspect " + what + ": " + std::strerror(errno));
    }
    if (S_ISDIR(info.st_mode)) throw std::invalid_argument(path + ": is a directory, not a " + what);
    if (!S_ISREG(info.st_mode)) throw std::invalid_argument(path + ": is not a regular file (a " + what + " was expected)");
    const auto size = static_cast<std::uint64_t>(info.st_size);
    if (size > max_bytes) {
        throw std::invalid_argument(path + ": " + what + " is " + std::to_string(size) + " bytes, above the limit of " +
                                    std::to_string(max_bytes));
    }

    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw std::runtime_error(path + ": cannot read " + what + ": " + std::strerror(errno));
        if (n == 0) break;  // the file shrank while being read: decode what is there
        done += static_cast<std::size_t>(n);
    }
    bytes.resize(done);
    return bytes;
}

}  // namespace raycaster::detail
